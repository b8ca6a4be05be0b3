//! The confinement's push `N_0(t')` on cylinder 1 (units of m g, reduced time `t' = t g /
//! v_p`): a mean `N` (the block's `mu_b M_b / m`, or given) and one of four models, each
//! piecewise linear and continuous, so that the implicit stepper steps it exactly
//! ([`rollchain::Compression::linear_until`]):
//!
//! ```text
//! constant     N_0 = N
//! log-normal   knots N_k = N exp(s z_k - s^2 / 2)       (N the mean of the knots; never <= 0)
//! gaussian     knots N_k = N max(0, 1 + r z_k)          (clipped: a push never pulls)
//! telegraph    N_0 = N (1 +- a), switching at rate lambda both ways (mean dwell 1 / lambda,
//!              correlation time 1 / (2 lambda)), each switch a ramp of `RAMP` seconds
//! ```
//!
//! `z_k` are the standard normal knots of [`rollchain::Fluctuating`] (spacing `4 T / 3`,
//! correlation time `T`, seeded; the log-normal and the Gaussian push share them), linear
//! between knots. The telegraph's dwell times are `RAMP + Exp(lambda)` from a seeded
//! xoshiro256++ stream, its first level drawn from the same stream.

use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, Exp};
use rand_xoshiro::Xoshiro256PlusPlus;
use rollchain::{Compression, Fluctuating, ParamError, RandomDrive};

/// A telegraph push's switch from one level to the other takes this long (s): short against
/// the chain's relaxation (some 1e-4 s at the paper's `v_p`, a few tens of reduced time units)
/// and against any snapshot, so the push is a two-level one as the camera sees it; a ramp, not
/// a jump, so that the push stays continuous and the stepper exact.
pub const RAMP: f64 = 1e-5;

/// A push model and its parameters, as a set-up file names them (SI units).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum PushModel {
    /// `N_0 = N`.
    Constant,
    /// Log-normal knots: log standard deviation `s` (of the knots), correlation time `T` (s).
    LogNormal {
        /// `s`, >= 0.
        log_deviation: f64,
        /// `T` (s), > 0.
        correlation_time: f64,
        /// Seed of the knots.
        seed: u64,
    },
    /// Gaussian knots clipped at zero: relative standard deviation `r` (of the knots before
    /// the clip), correlation time `T` (s).
    Gaussian {
        /// `r`, >= 0.
        relative_deviation: f64,
        /// `T` (s), > 0.
        correlation_time: f64,
        /// Seed of the knots.
        seed: u64,
    },
    /// Two levels `N (1 - a)` and `N (1 + a)`, switching at `lambda` (1/s) both ways.
    Telegraph {
        /// `a`, in `[0, 1]`: the half difference of the levels over the mean.
        contrast: f64,
        /// `lambda` (1/s), > 0.
        switching_rate: f64,
        /// Seed of the switching times and the first level.
        seed: u64,
    },
}

impl PushModel {
    /// The same model with its random stream seeded by `seed` (a constant push has none).
    pub fn with_seed(self, seed: u64) -> Self {
        match self {
            PushModel::Constant => PushModel::Constant,
            PushModel::LogNormal {
                log_deviation,
                correlation_time,
                ..
            } => PushModel::LogNormal {
                log_deviation,
                correlation_time,
                seed,
            },
            PushModel::Gaussian {
                relative_deviation,
                correlation_time,
                ..
            } => PushModel::Gaussian {
                relative_deviation,
                correlation_time,
                seed,
            },
            PushModel::Telegraph {
                contrast,
                switching_rate,
                ..
            } => PushModel::Telegraph {
                contrast,
                switching_rate,
                seed,
            },
        }
    }

    /// The model in words, with its parameters (for headings and `table.md`).
    pub fn describe(&self) -> String {
        match *self {
            PushModel::Constant => "constant".into(),
            PushModel::LogNormal {
                log_deviation,
                correlation_time,
                ..
            } => format!("log-normal (log deviation {log_deviation}), T = {correlation_time} s"),
            PushModel::Gaussian {
                relative_deviation,
                correlation_time,
                ..
            } => format!(
                "Gaussian clipped at 0 (relative deviation {relative_deviation}), T = {correlation_time} s"
            ),
            PushModel::Telegraph {
                contrast,
                switching_rate,
                ..
            } => format!(
                "telegraph (levels 1 ± {contrast} of the mean), switching rate {switching_rate} /s"
            ),
        }
    }

    /// The push's two "extremes" (m g) for a mean `mean`: the knots' two-sigma values (the
    /// log-normal's `N_g exp(+-2 s)`, the Gaussian's `N (1 +- 2 r)`, clipped), the telegraph's
    /// levels; `None` for a constant push.
    pub fn extremes(&self, mean: f64) -> Option<(f64, f64)> {
        match *self {
            PushModel::Constant => None,
            PushModel::LogNormal {
                log_deviation: s, ..
            } => {
                let g = mean * (-0.5 * s * s).exp();
                Some((g * (-2.0 * s).exp(), g * (2.0 * s).exp()))
            }
            PushModel::Gaussian {
                relative_deviation: r,
                ..
            } => Some((mean * (1.0 - 2.0 * r).max(0.0), mean * (1.0 + 2.0 * r))),
            PushModel::Telegraph { contrast: a, .. } => Some((mean * (1.0 - a), mean * (1.0 + a))),
        }
    }
}

/// The push of a run (reduced units): the model of [`PushModel`] made a schedule.
#[derive(Clone, Debug, PartialEq)]
pub enum Push {
    /// `N`.
    Constant(f64),
    /// Knots on [`Fluctuating`]'s grid.
    Knots(KnotPush),
    /// Two levels.
    Telegraph(TelegraphPush),
}

impl Push {
    /// The push of `model` with mean `mean` (m g); `seconds_to_reduced` converts its times;
    /// the telegraph's switching times are drawn up to `horizon` (reduced), after which it
    /// holds its level.
    pub fn new(
        model: &PushModel,
        mean: f64,
        seconds_to_reduced: f64,
        horizon: f64,
    ) -> Result<Self, ParamError> {
        Ok(match *model {
            PushModel::Constant => Push::Constant(mean),
            PushModel::LogNormal {
                log_deviation,
                correlation_time,
                seed,
            } => Push::Knots(KnotPush::log_normal(
                mean,
                log_deviation,
                correlation_time * seconds_to_reduced,
                seed,
            )?),
            PushModel::Gaussian {
                relative_deviation,
                correlation_time,
                seed,
            } => Push::Knots(KnotPush::gaussian(
                mean,
                relative_deviation,
                correlation_time * seconds_to_reduced,
                seed,
            )?),
            PushModel::Telegraph {
                contrast,
                switching_rate,
                seed,
            } => Push::Telegraph(TelegraphPush::new(
                mean,
                contrast,
                switching_rate / seconds_to_reduced,
                RAMP * seconds_to_reduced,
                horizon,
                seed,
            )),
        })
    }
}

impl Compression<f64> for Push {
    fn at(&self, t: f64) -> f64 {
        match self {
            Push::Constant(c) => *c,
            Push::Knots(k) => k.at(t),
            Push::Telegraph(p) => p.at(t),
        }
    }
    fn mean_over(&self, t0: f64, t1: f64) -> f64 {
        match self {
            Push::Constant(c) => *c,
            Push::Knots(k) => k.mean_over(t0, t1),
            Push::Telegraph(p) => p.mean_over(t0, t1),
        }
    }
    fn linear_until(&self, t: f64) -> Option<f64> {
        match self {
            Push::Constant(_) => Some(f64::MAX),
            Push::Knots(k) => k.linear_until(t),
            Push::Telegraph(p) => p.linear_until(t),
        }
    }
}

/// How a knot's standard normal `z` becomes a push.
#[derive(Clone, Copy, Debug, PartialEq)]
enum KnotMap {
    /// `N_g exp(s z)`, `N_g = N exp(-s^2 / 2)`.
    LogNormal { geometric_mean: f64, s: f64 },
    /// `N max(0, 1 + r z)`.
    Gaussian { mean: f64, r: f64 },
}

/// A push through knots `N_k = f(z_k)` on [`Fluctuating`]'s grid, linear between them (module
/// docs). It says where it is linear, so the implicit stepper steps it exactly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KnotPush {
    knots: Fluctuating<f64>,
    map: KnotMap,
}

/// The standard normal knots of correlation time `t` (reduced) and `seed`: [`Fluctuating`]'s
/// with the process deviation `1 / sqrt(1.5)`, whose knots have deviation one.
fn standard_knots(t: f64, seed: u64) -> Result<Fluctuating<f64>, ParamError> {
    Fluctuating::new(RandomDrive {
        mean: 0.0,
        sigma: 1.0 / 1.5f64.sqrt(),
        correlation_time: t,
        seed,
    })
}

impl KnotPush {
    /// Mean push `mean` (m g), log standard deviation `s` of the knots, correlation time `t`
    /// (reduced) of the knots (spacing `4 t / 3`), `seed`.
    pub fn log_normal(mean: f64, s: f64, t: f64, seed: u64) -> Result<Self, ParamError> {
        Ok(Self {
            knots: standard_knots(t, seed)?,
            map: KnotMap::LogNormal {
                geometric_mean: mean * (-0.5 * s * s).exp(),
                s,
            },
        })
    }
    /// Mean push `mean` (m g) before the clip, relative deviation `r` of the knots, correlation
    /// time `t` (reduced), `seed`.
    pub fn gaussian(mean: f64, r: f64, t: f64, seed: u64) -> Result<Self, ParamError> {
        Ok(Self {
            knots: standard_knots(t, seed)?,
            map: KnotMap::Gaussian { mean, r },
        })
    }
    /// The push at knot `k`.
    pub fn knot(&self, k: i64) -> f64 {
        let z = self.knots.knot(k);
        match self.map {
            KnotMap::LogNormal { geometric_mean, s } => geometric_mean * (s * z).exp(),
            KnotMap::Gaussian { mean, r } => mean * (1.0 + r * z).max(0.0),
        }
    }
    /// `(k, u)`: the knot interval of `t` and the fraction in it.
    fn locate(&self, t: f64) -> (i64, f64) {
        let x = (t - self.knots.knot_time(0)) / self.knots.knot_spacing();
        let k = x.floor();
        (k as i64, x - k)
    }
}

impl Compression<f64> for KnotPush {
    fn at(&self, t: f64) -> f64 {
        let (k, u) = self.locate(t);
        let (a, b) = (self.knot(k), self.knot(k + 1));
        a + (b - a) * u
    }
    fn mean_over(&self, t0: f64, t1: f64) -> f64 {
        if t1 <= t0 || t1.is_nan() {
            return self.at(t0);
        }
        let (k0, _) = self.locate(t0);
        let (mut t, mut c, mut sum) = (t0, self.at(t0), 0.0);
        let mut k = k0 + 1;
        while self.knots.knot_time(k) < t1 {
            let (tk, ck) = (self.knots.knot_time(k), self.knot(k));
            sum += 0.5 * (c + ck) * (tk - t);
            (t, c) = (tk, ck);
            k += 1;
        }
        sum += 0.5 * (c + self.at(t1)) * (t1 - t);
        sum / (t1 - t0)
    }
    fn linear_until(&self, t: f64) -> Option<f64> {
        let (k, _) = self.locate(t);
        let next = self.knots.knot_time(k + 1);
        Some(if next > t {
            next
        } else {
            self.knots.knot_time(k + 2)
        })
    }
}

/// A two-level push (module docs): corners `(times[j], values[j])`, linear between them, the
/// first value held before the first corner and the last after the last.
#[derive(Clone, Debug, PartialEq)]
pub struct TelegraphPush {
    times: Vec<f64>,
    values: Vec<f64>,
}

impl TelegraphPush {
    /// Levels `mean (1 -+ contrast)`, switching at `rate` (per reduced time unit) both ways,
    /// each switch a ramp of `ramp` (reduced), switches drawn up to `horizon`.
    pub fn new(mean: f64, contrast: f64, rate: f64, ramp: f64, horizon: f64, seed: u64) -> Self {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let levels = [mean * (1.0 - contrast), mean * (1.0 + contrast)];
        let mut level: usize = usize::from(rng.gen::<bool>());
        let (mut times, mut values) = (vec![0.0], vec![levels[level]]);
        // a rate that is not positive and finite never switches
        if let Ok(exp) = Exp::new(rate) {
            let mut t = 0.0;
            loop {
                t += ramp + exp.sample(&mut rng);
                if t >= horizon || t.is_nan() {
                    break;
                }
                times.push(t);
                values.push(levels[level]);
                level = 1 - level;
                times.push(t + ramp);
                values.push(levels[level]);
                t += ramp;
            }
        }
        Self { times, values }
    }
    /// The corners `(t, push)`: the start at `t = 0`, then the start and the end of every ramp.
    pub fn corners(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.times.iter().copied().zip(self.values.iter().copied())
    }
    /// Index of the last corner at or before `t` (0 before the first).
    fn index(&self, t: f64) -> usize {
        self.times.partition_point(|&x| x <= t).saturating_sub(1)
    }
}

impl Compression<f64> for TelegraphPush {
    fn at(&self, t: f64) -> f64 {
        let j = self.index(t);
        match (self.times.get(j + 1), t >= self.times[j]) {
            (Some(&t1), true) => {
                let (t0, v0, v1) = (self.times[j], self.values[j], self.values[j + 1]);
                v0 + (v1 - v0) * ((t - t0) / (t1 - t0))
            }
            _ => self.values[j],
        }
    }
    fn mean_over(&self, t0: f64, t1: f64) -> f64 {
        if t1 <= t0 || t1.is_nan() {
            return self.at(t0);
        }
        let (mut t, mut c, mut sum) = (t0, self.at(t0), 0.0);
        for j in self.index(t0) + 1..self.times.len() {
            let tk = self.times[j];
            if tk >= t1 {
                break;
            }
            if tk > t {
                sum += 0.5 * (c + self.values[j]) * (tk - t);
                (t, c) = (tk, self.values[j]);
            }
        }
        sum += 0.5 * (c + self.at(t1)) * (t1 - t);
        sum / (t1 - t0)
    }
    fn linear_until(&self, t: f64) -> Option<f64> {
        let j = self.times.partition_point(|&x| x <= t);
        Some(self.times.get(j).copied().unwrap_or(f64::MAX))
    }
}
