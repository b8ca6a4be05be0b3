//! The compression drive of a run, one value from the command line to the kernel: `C(t')` in
//! units of `m g` against reduced time `t' = t g / v_p` (frequencies in `g / v_p`). It is
//! converted once, by [`Drive::schedule`], into the kernel's run-time
//! [`rollchain::Schedule`]; everything else (figure titles, `--json`, the oracle's constant
//! predictions, the exact reference) reads this value, never loose fields.

use rollchain::{Constant, Fluctuating, Oscillating, ParamError, Schedule};
use rollchain::{CosineDrive, RandomDrive};

/// A run's drive.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Drive {
    /// `C(t') = mean`.
    Constant {
        /// `C` (m g).
        mean: f64,
    },
    /// `C(t') = mean + amplitude cos(angular_frequency t')`.
    Cosine {
        /// `C` (m g).
        mean: f64,
        /// `A` (m g).
        amplitude: f64,
        /// `w = 2 pi nu` (g / v_p).
        angular_frequency: f64,
    },
    /// A stationary random compression about `mean` ([`Fluctuating`]).
    Random {
        /// `C` (m g).
        mean: f64,
        /// Standard deviation `sigma` (m g).
        sigma: f64,
        /// Correlation time `T = integral_0^inf rho` (v_p / g).
        correlation_time: f64,
        /// Seed of the drive.
        seed: u64,
    },
}

impl Drive {
    /// The names of the kinds, as `--json` reports them, in the order of the variants.
    pub const KINDS: [&'static str; 3] = ["constant", "cosine", "random"];

    /// `mean + amplitude cos(w t')`, or the constant `mean` when `amplitude` is 0 (the
    /// cosine's mean is then its value: the command line's `--amplitude 0`).
    pub fn cosine(mean: f64, amplitude: f64, angular_frequency: f64) -> Self {
        if amplitude == 0.0 {
            Drive::Constant { mean }
        } else {
            Drive::Cosine {
                mean,
                amplitude,
                angular_frequency,
            }
        }
    }

    /// Its kind's name ([`Drive::KINDS`]).
    pub fn kind(&self) -> &'static str {
        match self {
            Drive::Constant { .. } => Self::KINDS[0],
            Drive::Cosine { .. } => Self::KINDS[1],
            Drive::Random { .. } => Self::KINDS[2],
        }
    }

    /// The mean compression `C` (m g).
    pub fn mean(&self) -> f64 {
        match *self {
            Drive::Constant { mean } | Drive::Cosine { mean, .. } | Drive::Random { mean, .. } => {
                mean
            }
        }
    }

    /// The same drive about another mean.
    pub fn with_mean(self, c: f64) -> Self {
        match self {
            Drive::Constant { .. } => Drive::Constant { mean: c },
            Drive::Cosine {
                amplitude,
                angular_frequency,
                ..
            } => Drive::Cosine {
                mean: c,
                amplitude,
                angular_frequency,
            },
            Drive::Random {
                sigma,
                correlation_time,
                seed,
                ..
            } => Drive::Random {
                mean: c,
                sigma,
                correlation_time,
                seed,
            },
        }
    }

    /// The drive's deterministic part at `t`, as the quasi-static predictions read it:
    /// `C + A cos(w t)` (std's cosine), `C` for a constant or random drive.
    pub fn deterministic_at(&self, t: f64) -> f64 {
        match *self {
            Drive::Cosine {
                mean,
                amplitude,
                angular_frequency,
            } => mean + amplitude * (angular_frequency * t).cos(),
            Drive::Constant { mean } | Drive::Random { mean, .. } => mean,
        }
    }

    /// Whether `C(t')` is constant.
    pub fn is_constant(&self) -> bool {
        matches!(self, Drive::Constant { .. })
    }

    /// The kernel's schedule of this drive, or the parameter it refuses.
    pub fn schedule(&self) -> Result<Schedule<f64>, ParamError> {
        Ok(match *self {
            Drive::Constant { mean } => Constant::new(mean)?.into(),
            Drive::Cosine {
                mean,
                amplitude,
                angular_frequency,
            } => Oscillating::new(CosineDrive {
                mean,
                amplitude,
                angular_frequency,
            })?
            .into(),
            Drive::Random {
                mean,
                sigma,
                correlation_time,
                seed,
            } => Fluctuating::new(RandomDrive {
                mean,
                sigma,
                correlation_time,
                seed,
            })?
            .into(),
        })
    }

    /// `C(t')` as figure titles give it: `1.58`, `1.58 + 0.2 cos(0.02 t′)`, `1.58 ± 0.05
    /// random, T′ = 20`.
    pub fn describe(&self) -> String {
        match *self {
            Drive::Constant { mean } => format!("{mean}"),
            Drive::Cosine {
                mean,
                amplitude,
                angular_frequency,
            } => format!("{mean} + {amplitude} cos({angular_frequency} t′)"),
            Drive::Random {
                mean,
                sigma,
                correlation_time,
                ..
            } => format!("{mean} ± {sigma} random, T′ = {correlation_time}"),
        }
    }
}
