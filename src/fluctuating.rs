//! A fluctuating confinement: a stationary random compression, piecewise linear between knots.
//!
//! `C(t') = mean + sigma_k sum_k z_k hat((t' - phi) / h - k)` (units of m g), with
//!
//! * `z_k` independent standard normal numbers, a pure function of the seed and of the knot
//!   index `k` (SplitMix64 at position `2 k` of the seed's stream, Box-Muller through `libm`),
//!   so that the drive is the same bits on every target and for every stepper and time step;
//! * `hat(x) = max(0, 1 - |x|)`: linear interpolation between knots `t'_k = phi + k h`;
//! * knot spacing `h = 4 T / 3` and knot deviation `sigma_k = sigma sqrt(3 / 2)`, where `sigma`
//!   is the standard deviation and `T` the correlation time (both reduced units; `T` of `g /
//!   v_p`); `phi` in `[0, h)` is a seeded phase.
//!
//! Autocorrelation (time average over a long record, or the average over seeds at any time):
//! `rho(tau) = (3 / 2) B3(tau / h)`, with the cubic B-spline `B3(x) = 2/3 - x^2 + |x|^3 / 2` for
//! `|x| <= 1`, `(2 - |x|)^3 / 6` for `1 <= |x| <= 2`, 0 beyond (the hat convolved with itself).
//! So `rho(0) = 1`, `rho` vanishes from `tau = 2 h = 8 T / 3` on, and
//! `T = integral_0^inf rho(tau) dtau = 3 h / 4` as required.
//!
//! Departure from stationarity: at a fixed phase the variance is periodic in `t'` with period
//! `h`, `sigma_k^2 ((1 - u)^2 + u^2)` at the fraction `u` of the way between two knots: from
//! `3 sigma^2 / 2` at the knots to `3 sigma^2 / 4` midway, `sigma^2` on average. The seeded
//! phase makes the ensemble over seeds stationary.

// NaN-catching negated comparisons are deliberate.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::drives::Compression;
use crate::error::ParamError;
use crate::float::Float;
use crate::params::{finite, non_negative, positive};
use rand_core::{RngCore, SeedableRng};
use rand_xoshiro::SplitMix64;

/// A stationary random compression (module docs): mean, standard deviation `sigma` and
/// correlation time `T`, seeded, continuous and piecewise linear between knots.
///
/// ```
/// use rollchain::{Compression, Fluctuating, RandomDrive};
/// let c = Fluctuating::<f64>::new(RandomDrive {
///     mean: 1.6,
///     sigma: 0.1,
///     correlation_time: 5.0,
///     seed: 7,
/// })?;
/// assert_eq!(c.at(12.5), c.at(12.5)); // a pure function of the seed and the time
/// assert_eq!(c.knot_spacing(), 5.0 * 4.0 / 3.0);
/// # Ok::<(), rollchain::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fluctuating<F> {
    mean: F,
    sigma: F,
    correlation_time: F,
    seed: u64,
    /// The knots' deviation `sigma sqrt(3/2)`, in `f64` like the whole drive (so that f32
    /// and f64 chains see the same drive, each rounded once).
    knot_sd: f64,
    h: f64,
    phase: f64,
    /// First state of the seed's knot stream.
    base: u64,
}

/// `2^-53`: a 53-bit integer times this is a uniform number in `[0, 1)`.
const UNIT: f64 = 1.0 / 9_007_199_254_740_992.0;

/// The parameters of a stationary random compression, by name ([`Fluctuating::new`] checks
/// them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RandomDrive<F> {
    /// The mean `C` (finite, units of m g).
    pub mean: F,
    /// The standard deviation `sigma` (finite, `>= 0`, units of m g).
    pub sigma: F,
    /// The correlation time `T = integral_0^inf rho` (finite, `> 0`, units of v_p / g).
    pub correlation_time: F,
    /// The seed of the knots (any).
    pub seed: u64,
}

impl<F: Float> Fluctuating<F> {
    /// The random drive of `p`, or the parameter it refuses.
    pub fn new(p: RandomDrive<F>) -> Result<Self, ParamError> {
        let RandomDrive {
            mean,
            sigma,
            correlation_time,
            seed,
        } = p;
        let mean = finite("compression", mean)?;
        let sigma = non_negative("sigma", sigma)?;
        let correlation_time = positive("correlation_time", correlation_time)?;
        let h = 4.0 * correlation_time.to_f64() / 3.0;
        // A correlation time whose knot spacing overflows is refused like a non-finite one.
        let h = positive("correlation_time", h).map_err(|e| ParamError {
            value: correlation_time.to_f64(),
            ..e
        })?;
        let base = SplitMix64::seed_from_u64(seed).next_u64();
        let phase = h * ((SplitMix64::seed_from_u64(!base).next_u64() >> 11) as f64 * UNIT);
        Ok(Self {
            mean,
            sigma,
            correlation_time,
            seed,
            knot_sd: sigma.to_f64() * libm::sqrt(1.5),
            h,
            phase,
            base,
        })
    }

    /// Mean compression (m g).
    pub fn mean(&self) -> F {
        self.mean
    }
    /// Standard deviation `sigma` (m g).
    pub fn sigma(&self) -> F {
        self.sigma
    }
    /// Correlation time `T = integral_0^inf rho` (reduced time).
    pub fn correlation_time(&self) -> F {
        self.correlation_time
    }
    /// The seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }
    /// Knot spacing `h = 4 T / 3` (reduced time).
    pub fn knot_spacing(&self) -> f64 {
        self.h
    }
    /// Time of knot `k`, `phi + k h`.
    pub fn knot_time(&self, k: i64) -> f64 {
        self.phase + k as f64 * self.h
    }

    /// The value at knot `k`: `mean + sigma_k z_k`.
    pub fn knot(&self, k: i64) -> f64 {
        // positions 2k and 2k + 1 of the stream that starts at `base`
        let start = self
            .base
            .wrapping_add((k as u64).wrapping_mul(2).wrapping_mul(PHI));
        let mut g = SplitMix64::seed_from_u64(start);
        let u1 = ((g.next_u64() >> 11) + 1) as f64 * UNIT; // (0, 1]
        let u2 = (g.next_u64() >> 11) as f64 * UNIT; // [0, 1)
        let z = libm::sqrt(-2.0 * libm::log(u1)) * libm::cos(core::f64::consts::TAU * u2);
        self.mean.to_f64() + self.knot_sd * z
    }

    /// `(k, u)`: the segment `[t'_k, t'_{k+1})` holding `x = (t' - phi) / h` and the fraction
    /// `u` in it; `None` for a non-finite time or one beyond the knot index range.
    fn locate(&self, x: f64) -> Option<(i64, f64)> {
        let k = libm::floor(x);
        if !(k.abs() < 4.0e18) {
            return None;
        }
        Some((k as i64, x - k))
    }

    /// The drive at `x = (t' - phi) / h`, in `f64`.
    fn value(&self, x: f64) -> f64 {
        match self.locate(x) {
            Some((k, u)) => {
                let (c0, c1) = (self.knot(k), self.knot(k + 1));
                c0 + (c1 - c0) * u
            }
            None => f64::NAN,
        }
    }

    /// `integral C dt' / h` from `x0` to `x1` (`x = (t' - phi) / h`, `x0 < x1`): trapezoids
    /// over the pieces between knots, exact for the piecewise-linear drive.
    fn integral(&self, x0: f64, x1: f64) -> f64 {
        let (Some((k0, _)), Some((k1, _))) = (self.locate(x0), self.locate(x1)) else {
            return f64::NAN;
        };
        if k0 == k1 {
            return self.value(0.5 * (x0 + x1)) * (x1 - x0);
        }
        let first = (k0 + 1) as f64;
        let mut sum = 0.5 * (self.value(x0) + self.knot(k0 + 1)) * (first - x0);
        let mut left = self.knot(k0 + 1);
        for k in k0 + 1..k1 {
            let right = self.knot(k + 1);
            sum += 0.5 * (left + right);
            left = right;
        }
        sum + 0.5 * (left + self.value(x1)) * (x1 - k1 as f64)
    }
}

/// SplitMix64's increment (the golden ratio in 64 bits).
const PHI: u64 = 0x9e37_79b9_7f4a_7c15;

impl<F: Float> Compression<F> for Fluctuating<F> {
    #[inline]
    fn at(&self, t: F) -> F {
        F::from_f64(self.value((t.to_f64() - self.phase) / self.h))
    }
    /// Exact for the piecewise-linear drive: the integral over every piece between knots
    /// (its cost grows with the number of knots inside the interval).
    fn mean_over(&self, t0: F, t1: F) -> F {
        let (x0, x1) = (
            (t0.to_f64() - self.phase) / self.h,
            (t1.to_f64() - self.phase) / self.h,
        );
        if !(x1 > x0) {
            return self.at(t0);
        }
        F::from_f64(self.integral(x0, x1) / (x1 - x0))
    }
    /// The first knot time after `t`, rounded to `F` (the drive is linear between knots);
    /// `F::MAX` for a time beyond the knot index range or NaN.
    fn linear_until(&self, t: F) -> Option<F> {
        let Some((k, _)) = self.locate((t.to_f64() - self.phase) / self.h) else {
            return Some(F::MAX);
        };
        // The knot rounded to `F` may fall on `t` itself (f32): then the next one.
        let mut next = F::from_f64(self.knot_time(k + 1));
        if !(next > t) {
            next = F::from_f64(self.knot_time(k + 2));
        }
        Some(next)
    }
}
