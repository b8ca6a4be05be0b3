//! Compression schedules `C(t')`: the imposed confining force (units of m g) as a function of
//! reduced time `t' = t g / v_p`.
//!
//! A schedule is any type implementing [`Compression`]; a constant one evaluates no cosine.

use crate::error::{ParamError, ParamProblem};
use crate::float::Float;
use crate::params::{finite, non_negative};

/// A compression schedule: `C(t')` in units of m g. Implement it for your own drive.
pub trait Compression<F: Float> {
    /// The imposed force at reduced time `t`. Returning a non-finite value makes the step fail
    /// with [`crate::StepError::NotFinite`].
    fn at(&self, t: F) -> F;

    /// The mean `(1 / (t1 - t0)) integral_{t0}^{t1} C(t') dt'` over a step, used by the
    /// implicit steppers (the accelerations are affine in `C` while the contact states hold, so
    /// the step is exact with the mean). Default: the trapezoid `(C(t0) + C(t1)) / 2`, exact
    /// for a schedule that is linear on `[t0, t1]` ([`PiecewiseLinear`] and [`crate::Fluctuating`]
    /// sum their pieces).
    fn mean_over(&self, t0: F, t1: F) -> F {
        F::HALF * (self.at(t0) + self.at(t1))
    }

    /// For a schedule that is linear between knots: `Some(t_k)`, its first knot after `t`
    /// (`F::MAX` when it is linear from `t` on). The implicit stepper then splits its steps at
    /// the knots and locates every change of contact state inside them, which makes it exact
    /// to round-off. `None` (the default) for any other schedule: that stepper then takes the
    /// mean over each step and is second order in `dt` wherever a stuck force leaves its cone.
    fn linear_until(&self, _t: F) -> Option<F> {
        None
    }
}

/// Constant compression `C` (units of m g). Evaluates no transcendental function.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Constant<F>(F);

impl<F: Float> Constant<F> {
    /// `value`: finite (units of m g). Admissibility (positive normal forces) is checked at
    /// every force solve, since it depends on the angular velocities.
    pub fn new(value: F) -> Result<Self, ParamError> {
        finite("compression", value).map(Self)
    }
    /// The constant value.
    pub fn value(&self) -> F {
        self.0
    }
}

impl<F: Float> Compression<F> for Constant<F> {
    #[inline(always)]
    fn at(&self, _t: F) -> F {
        self.0
    }
    #[inline(always)]
    fn mean_over(&self, _t0: F, _t1: F) -> F {
        self.0
    }
    #[inline(always)]
    fn linear_until(&self, _t: F) -> Option<F> {
        Some(F::MAX)
    }
}

/// The cosine and sine an [`Oscillating`] drive evaluates (zero-sized): [`Libm`] by default;
/// with the `micromath` feature, `Micromath`, a faster approximation for f32.
pub trait Trig<F>: Copy + Default {
    /// `cos(x)`, `x` in radians.
    fn cos(x: F) -> F;
    /// `sin(x)`, `x` in radians.
    fn sin(x: F) -> F;
    /// `sin(x) / x` (1 at 0); default: `1 - x^2 / 6` below `|x| = 1e-4`, where it is exact to
    /// round-off, `sin(x) / x` above.
    #[inline(always)]
    fn sinc(x: F) -> F
    where
        F: Float,
    {
        if x.abs() < F::from_f64(1e-4) {
            F::ONE - x * x / F::from_f64(6.0)
        } else {
            Self::sin(x) / x
        }
    }
}

/// `libm`'s cosine and sine, the reference on every target (zero-sized; the default).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Libm;

impl<F: Float> Trig<F> for Libm {
    #[inline(always)]
    fn cos(x: F) -> F {
        x.cos()
    }
    #[inline(always)]
    fn sin(x: F) -> F {
        x.sin()
    }
}

/// `micromath`'s parabolic approximation of the f32 cosine and sine (zero-sized; feature
/// `micromath`). Its documented error is at most 0.002 absolute (measured here: 1.1e-3 over
/// Fig. 8's drive); f32 arithmetic only, so the same bits on every target. On a Cortex-M4F
/// (single-precision FPU) one cosine costs some 70 instructions against some 1300 for `libm`'s
/// `cosf`, which reduces its argument in double precision (README, Hosts: the verdict).
#[cfg(feature = "micromath")]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Micromath;

#[cfg(feature = "micromath")]
impl Trig<f32> for Micromath {
    #[inline(always)]
    fn cos(x: f32) -> f32 {
        micromath::F32Ext::cos(x)
    }
    #[inline(always)]
    fn sin(x: f32) -> f32 {
        micromath::F32Ext::sin(x)
    }
    /// The Taylor series to `x^6` below `|x| = 0.5` (error below 1e-8): the approximation's
    /// slope at 0 is 0.987, so `sin(x) / x` would be off by 1.3 % for small `x`, the usual
    /// argument of a step's mean.
    #[inline(always)]
    fn sinc(x: f32) -> f32 {
        if x.abs() < 0.5 {
            let x2 = x * x;
            1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0))
        } else {
            micromath::F32Ext::sin(x) / x
        }
    }
}

/// `C(t') = mean + amplitude cos(angular_frequency t')`, the drive of the paper's Figs. 8-11
/// (`angular_frequency = 2 pi nu` in units of `g / v_p`), its cosine from `T` ([`Libm`] by
/// default; [`Oscillating::with_trig`] picks another).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Oscillating<F, T = Libm> {
    mean: F,
    amplitude: F,
    angular_frequency: F,
    trig: T,
}

/// The parameters of `C(t') = mean + amplitude cos(angular_frequency t')`, by name
/// ([`Oscillating::new`] checks them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CosineDrive<F> {
    /// The mean `C` (finite, units of m g).
    pub mean: F,
    /// The amplitude `A` (finite, units of m g).
    pub amplitude: F,
    /// The angular frequency `w = 2 pi nu` (finite, `>= 0`, units of g / v_p).
    pub angular_frequency: F,
}

impl<F: Float> Oscillating<F> {
    /// The cosine drive of `p` (libm's cosine), or the parameter it refuses.
    pub fn new(p: CosineDrive<F>) -> Result<Self, ParamError> {
        let CosineDrive {
            mean,
            amplitude,
            angular_frequency,
        } = p;
        Ok(Self {
            mean: finite("compression", mean)?,
            amplitude: finite("amplitude", amplitude)?,
            angular_frequency: non_negative("angular_frequency", angular_frequency)?,
            trig: Libm,
        })
    }
}

impl<F: Float, T: Trig<F>> Oscillating<F, T> {
    /// The same drive with its cosine and sine from `U`.
    pub fn with_trig<U: Trig<F>>(self) -> Oscillating<F, U> {
        Oscillating {
            mean: self.mean,
            amplitude: self.amplitude,
            angular_frequency: self.angular_frequency,
            trig: U::default(),
        }
    }
    /// Mean compression.
    pub fn mean(&self) -> F {
        self.mean
    }
    /// Amplitude `A`.
    pub fn amplitude(&self) -> F {
        self.amplitude
    }
    /// Angular frequency `w = 2 pi nu`.
    pub fn angular_frequency(&self) -> F {
        self.angular_frequency
    }
}

impl<F: Float, T: Trig<F>> Compression<F> for Oscillating<F, T> {
    #[inline]
    fn at(&self, t: F) -> F {
        self.mean + self.amplitude * T::cos(self.angular_frequency * t)
    }
    /// Exact: `mean + A cos(w tm) sin(w h) / (w h)` with `tm = (t0 + t1) / 2`,
    /// `h = (t1 - t0) / 2` (no cancellation for small steps).
    #[inline]
    fn mean_over(&self, t0: F, t1: F) -> F {
        let w = self.angular_frequency;
        let h = F::HALF * (t1 - t0);
        self.mean + self.amplitude * T::cos(w * F::HALF * (t0 + t1)) * T::sinc(w * h)
    }
}

/// Piecewise-linear compression through `K` points `(t_j, C_j)`, held constant before the
/// first and after the last point. Slopes are precomputed, so evaluation has no division.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PiecewiseLinear<F, const K: usize> {
    times: [F; K],
    values: [F; K],
    slopes: [F; K],
}

impl<F: Float, const K: usize> PiecewiseLinear<F, K> {
    const NONEMPTY: () = assert!(K > 0, "a piecewise-linear table needs at least one point");

    /// `times` strictly increasing, all finite; `values` finite (units of m g).
    pub fn new(times: [F; K], values: [F; K]) -> Result<Self, ParamError> {
        #[allow(clippy::let_unit_value)]
        let () = Self::NONEMPTY;
        for j in 0..K {
            finite("times", times[j]).map_err(|e| e.at(j))?;
            finite("values", values[j]).map_err(|e| e.at(j))?;
            if j > 0 && times[j] <= times[j - 1] {
                return Err(ParamError::new(
                    "times",
                    times[j].to_f64(),
                    ParamProblem::NotIncreasing,
                )
                .at(j));
            }
        }
        let mut slopes = [F::ZERO; K];
        for j in 0..K.saturating_sub(1) {
            slopes[j] = (values[j + 1] - values[j]) / (times[j + 1] - times[j]);
        }
        Ok(Self {
            times,
            values,
            slopes,
        })
    }
}

impl<F: Float, const K: usize> Compression<F> for PiecewiseLinear<F, K> {
    fn at(&self, t: F) -> F {
        // Index of the last point with times[j] <= t (binary search), or hold the first value.
        if t <= self.times[0] {
            return self.values[0];
        }
        let (mut lo, mut hi) = (0usize, K);
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if self.times[mid] <= t {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        if lo + 1 == K {
            self.values[lo]
        } else {
            self.values[lo] + self.slopes[lo] * (t - self.times[lo])
        }
    }

    /// Exact: the trapezoids over the pieces between the table's points inside `[t0, t1]`
    /// (the plain trapezoid `(C(t0) + C(t1)) / 2` when there are none).
    fn mean_over(&self, t0: F, t1: F) -> F {
        let start = F::HALF * (self.at(t0) + self.at(t1));
        if !self.times.iter().any(|&tj| tj > t0 && tj < t1) {
            return start;
        }
        let (mut t_prev, mut c_prev) = (t0, self.at(t0));
        let mut sum = F::ZERO;
        for (&tj, &cj) in self.times.iter().zip(&self.values) {
            if tj > t0 && tj < t1 {
                sum += F::HALF * (c_prev + cj) * (tj - t_prev);
                (t_prev, c_prev) = (tj, cj);
            }
        }
        sum += F::HALF * (c_prev + self.at(t1)) * (t1 - t_prev);
        sum / (t1 - t0)
    }

    /// The first table time after `t` (`F::MAX` past the last one, or for a NaN `t`).
    fn linear_until(&self, t: F) -> Option<F> {
        Some(
            self.times
                .iter()
                .copied()
                .find(|&tj| tj > t)
                .unwrap_or(F::MAX),
        )
    }
}
