//! The push models a fit compares and their priors: each parameter uniform in a working
//! coordinate `u` (its logarithm for a scale, itself for a shape), over a box set by the
//! set-up:
//!
//! ```text
//! mean push   N        ln N  in [ln(N_s / 10), ln(10 N_s)]         m g  (N_s the set-up's mean)
//! log-normal  s        s     in [0, 1.5]                           log deviation of the knots
//!             T        ln T  in [ln(delta t / 100), ln(T_run / 20)] s    correlation time
//! gaussian    r        r     in [0, 1.5]                           relative deviation (clipped at 0)
//!             T        as the log-normal's
//! telegraph   a        a     in [0, 0.95]                          half the levels' difference / N
//!             lambda   ln lambda in [ln(10 / T_run), ln(50 / delta t)] 1/s (correlation time 1 / (2 lambda))
//! ```
//!
//! `delta t` the snapshot interval, `T_run` the duration. A draw's push is seeded apart from
//! every other ([`replica_seed`]).

use crate::experiment::push::PushModel;
use crate::experiment::setups::{Confinement, Setup};
use serde::Serialize;

/// A push model a fit can infer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Model {
    /// `N_0 = N`: one parameter.
    Constant,
    /// Log-normal knots: `N`, `s`, `T`.
    LogNormal,
    /// Gaussian knots clipped at zero: `N`, `r`, `T`.
    Gaussian,
    /// Two levels: `N`, `a`, `lambda`.
    Telegraph,
}

impl Model {
    /// Every model, in the order of the reports.
    pub const ALL: [Model; 4] = [
        Model::Constant,
        Model::LogNormal,
        Model::Gaussian,
        Model::Telegraph,
    ];

    /// The name of the set-up files and reports.
    pub fn name(self) -> &'static str {
        match self {
            Model::Constant => "constant",
            Model::LogNormal => "log-normal",
            Model::Gaussian => "gaussian",
            Model::Telegraph => "telegraph",
        }
    }

    /// The model's parameters and their priors for `setup` (module docs).
    pub fn parameters(self, setup: &Setup) -> Vec<Parameter> {
        let ln = f64::ln;
        let mean = Parameter {
            name: "N",
            unit: "m g",
            what: "mean push",
            log: true,
            box_: (ln(setup.push() / 10.0), ln(10.0 * setup.push())),
        };
        let time = Parameter {
            name: "T",
            unit: "s",
            what: "correlation time",
            log: true,
            box_: (ln(setup.snapshot / 100.0), ln(setup.duration / 20.0)),
        };
        let shape = |name, what, hi| Parameter {
            name,
            unit: "",
            what,
            log: false,
            box_: (0.0, hi),
        };
        match self {
            Model::Constant => vec![mean],
            Model::LogNormal => vec![mean, shape("s", "log deviation", 1.5), time],
            Model::Gaussian => vec![mean, shape("r", "relative deviation", 1.5), time],
            Model::Telegraph => vec![
                mean,
                shape("a", "contrast", 0.95),
                Parameter {
                    name: "lambda",
                    unit: "1/s",
                    what: "switching rate",
                    log: true,
                    box_: (ln(10.0 / setup.duration), ln(50.0 / setup.snapshot)),
                },
            ],
        }
    }

    /// `setup` with this model's push at `values` (natural units, in the order of
    /// [`Model::parameters`]) seeded by `seed`.
    pub fn setup_at(self, base: &Setup, values: &[f64], seed: u64) -> Setup {
        let mut s = base.clone();
        s.confinement = Confinement::Push { mean: values[0] };
        s.push_model = match self {
            Model::Constant => PushModel::Constant,
            Model::LogNormal => PushModel::LogNormal {
                log_deviation: values[1],
                correlation_time: values[2],
                seed,
            },
            Model::Gaussian => PushModel::Gaussian {
                relative_deviation: values[1],
                correlation_time: values[2],
                seed,
            },
            Model::Telegraph => PushModel::Telegraph {
                contrast: values[1],
                switching_rate: values[2],
                seed,
            },
        };
        s
    }

    /// The model of a set-up's push and its parameters (natural units), if it is one of these.
    pub fn of(setup: &Setup) -> (Model, Vec<f64>) {
        let n = setup.push();
        match setup.push_model {
            PushModel::Constant => (Model::Constant, vec![n]),
            PushModel::LogNormal {
                log_deviation,
                correlation_time,
                ..
            } => (Model::LogNormal, vec![n, log_deviation, correlation_time]),
            PushModel::Gaussian {
                relative_deviation,
                correlation_time,
                ..
            } => (
                Model::Gaussian,
                vec![n, relative_deviation, correlation_time],
            ),
            PushModel::Telegraph {
                contrast,
                switching_rate,
                ..
            } => (Model::Telegraph, vec![n, contrast, switching_rate]),
        }
    }

    fn index(self) -> u64 {
        Model::ALL.iter().position(|&m| m == self).unwrap_or(0) as u64
    }
}

/// One parameter of a model: uniform in `u` over `box_` (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Parameter {
    /// Its symbol (`N`, `s`, `T`, `r`, `a`, `lambda`).
    pub name: &'static str,
    /// Its unit (empty: none).
    pub unit: &'static str,
    /// What it is.
    pub what: &'static str,
    /// `u = ln x` (a scale) or `u = x`.
    pub log: bool,
    /// The prior's box in `u`.
    #[serde(rename = "prior_box_u")]
    pub box_: (f64, f64),
}

impl Parameter {
    /// `x` of working coordinate `u`.
    pub fn natural(&self, u: f64) -> f64 {
        if self.log {
            u.exp()
        } else {
            u
        }
    }
    /// `u` of `x`.
    pub fn working(&self, x: f64) -> f64 {
        if self.log {
            x.ln()
        } else {
            x
        }
    }
    /// The prior draw at uniform `v` in `[0, 1)`.
    pub fn draw(&self, v: f64) -> f64 {
        self.box_.0 + (self.box_.1 - self.box_.0) * v
    }
}

/// SplitMix64's output function: a bijection of `u64` that scatters neighbouring inputs.
pub fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// What a fit's simulation `j` is for: a draw from the prior, or a replica at the estimate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Purpose {
    /// The `j`-th draw from the prior.
    Prior,
    /// A replica at the estimate.
    Replica,
}

/// The seed of simulation `j` of `model` in a fit seeded by `seed`: its top bit set, so it is
/// never a seed below `2^63` (the recovery's synthetic experiments take theirs there).
pub fn replica_seed(seed: u64, model: Model, purpose: Purpose, j: u64) -> u64 {
    let tag = model.index() << 1 | u64::from(purpose == Purpose::Replica);
    mix(mix(mix(seed) ^ tag) ^ j) | 1 << 63
}

/// The `i`-th uniform number in `[0, 1)` of the stream `stream` (53 bits of [`mix`]).
pub fn uniform(stream: u64, i: u64) -> f64 {
    (mix(stream ^ mix(i + 1)) >> 11) as f64 / (1u64 << 53) as f64
}

/// Uniform numbers in `[0, 1)` for the prior draw of simulation `j` (one per parameter), from
/// the same stream as its seed.
pub fn uniforms(seed: u64, model: Model, j: u64, k: usize) -> Vec<f64> {
    let base = replica_seed(seed, model, Purpose::Prior, j);
    (0..k as u64).map(|i| uniform(base, i)).collect()
}
