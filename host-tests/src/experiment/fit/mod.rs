//! What a measured angle record says about the confinement: the push's parameters of each
//! model ([`prior`]) inferred from the statistics of Secs. II and IV
//! ([`crate::experiment::statistics`]) by approximate Bayesian computation ([`abc`]), the fit
//! judged and the models compared by a synthetic likelihood at each estimate ([`goodness`]).
//!
//! ```text
//! for each model:   M draws u_j ~ prior, S_j = statistics of the set-up simulated at u_j
//!                   posterior of u given S_obs: semi-automatic ABC, regression-adjusted
//!                   estimate = posterior median, interval = 5 %..95 % posterior quantiles
//!                   R replicas at the estimate: each statistic against their 90 % band, AIC_SL
//! ```
//!
//! Why ABC and not a synthetic likelihood explored by MCMC: one batch of independent draws,
//! run in parallel and seeded draw by draw, serves every parameter and costs `M` simulations
//! per model instead of `R` per MCMC step; its intervals are checked for coverage on
//! synthetic experiments (`docs/fit.md`). Each simulation is the quasi-static chain
//! ([`crate::experiment::quasi_static`]), filmed and analysed as the measured record was.
//! Draw `j` is seeded by `(seed, model, j)` alone ([`prior::replica_seed`]), so a fit is the
//! same on any number of threads.

pub mod abc;
pub mod goodness;
pub mod prior;
pub mod report;

use crate::experiment::quasi_static::{self, Patterns};
use crate::experiment::setups::{analyse, options, ExperimentError, Setup};
use crate::experiment::statistics::Statistics;
use goodness::Check;
use prior::{replica_seed, uniforms, Model, Parameter, Purpose};
use rayon::prelude::*;
use serde::Serialize;

/// How a fit runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Draws from the prior per model with more than one parameter (the constant push takes a
    /// quarter); half fit the summaries, half are the ABC sample.
    pub simulations: usize,
    /// Fraction of the ABC half accepted.
    pub accept: f64,
    /// Replicas at each estimate.
    pub replicas: usize,
    /// Seed of the draws and replicas.
    pub seed: u64,
    /// The models fitted.
    pub models: Vec<Model>,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            simulations: 4000,
            accept: 0.1,
            replicas: 200,
            seed: 1,
            models: Model::ALL.to_vec(),
        }
    }
}

/// Why a fit could not be made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FitError {
    /// The set-up could not be simulated.
    #[error(transparent)]
    Experiment(#[from] ExperimentError),
    /// The record does not fit the set-up.
    #[error("the record has {record} {field}, the set-up {setup}")]
    Mismatch {
        /// What differs.
        field: &'static str,
        /// The record's.
        record: f64,
        /// The set-up's.
        setup: f64,
    },
    /// The record could not be analysed.
    #[error(transparent)]
    Analysis(#[from] crate::experiment::analysis::AnalysisError),
    /// An option out of its range.
    #[error("{name} = {value}: {expected}")]
    Option {
        /// The option.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
}

/// One parameter's estimate.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Estimate {
    /// The parameter and its prior.
    pub parameter: Parameter,
    /// Posterior median (natural units).
    pub estimate: f64,
    /// 5 % posterior quantile.
    pub lo: f64,
    /// 95 % posterior quantile.
    pub hi: f64,
    /// The 90 % interval's width over the prior's 90 % width (in `u`): near 1, the angles say
    /// little about it.
    pub width_ratio: f64,
    /// `R^2` of its summary over the prior ([`abc`]).
    pub r_squared: f64,
}

impl Estimate {
    /// Whether the angles pin it down: its interval at most half the prior's.
    pub fn pinned(&self) -> bool {
        self.width_ratio <= 0.5
    }
}

/// One model's fit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModelFit {
    /// The model.
    pub model: Model,
    /// Its parameters' estimates (`None`: too few draws simulated).
    pub estimates: Option<Vec<Estimate>>,
    /// Draws simulated.
    pub simulations: usize,
    /// Draws that failed (no steady pattern on the way, or an undefined statistic), and the
    /// first reason.
    pub failed: (usize, Option<String>),
    /// Each statistic against the replicas at the estimate.
    pub checks: Vec<Check>,
    /// Synthetic log-likelihood at the estimate.
    pub log_likelihood: f64,
    /// `AIC_SL` ([`goodness`]).
    pub criterion: f64,
    /// The posterior sample (working coordinates) and weights, for figures and coverage.
    #[serde(skip)]
    pub posterior: Option<abc::Posterior>,
}

/// A fit of every model.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Fit {
    /// The set-up's name.
    pub setup: String,
    /// The seed.
    pub seed: u64,
    /// The statistics matched.
    pub statistics: Vec<String>,
    /// Their measured values.
    pub measured: Vec<f64>,
    /// Each model.
    pub models: Vec<ModelFit>,
    /// The model of the lowest `AIC_SL`.
    pub best: Option<Model>,
}

/// The set-up of a measured `record` (its camera's interval and duration replace the set-up
/// file's) and the record's statistics, analysed as every replica is
/// ([`crate::experiment::setups::analyse`]).
pub fn measure(
    setup: &Setup,
    record: &crate::experiment::analysis::Series,
) -> Result<(Setup, Statistics), FitError> {
    let l = record.theta.len();
    if l != setup.cylinders {
        return Err(FitError::Mismatch {
            field: "cylinders",
            record: l as f64,
            setup: setup.cylinders as f64,
        });
    }
    let mut s = setup.clone();
    s.snapshot = record.interval;
    s.duration = record.interval * (record.theta[0].len().saturating_sub(1)) as f64;
    let report = crate::experiment::analysis::analyze(record, &options(&s))?;
    let stats = Statistics::of(&report, s.cylinder);
    Ok((s, stats))
}

/// One simulated record's statistics, or why there are none.
fn simulate(setup: &Setup, patterns: &Patterns) -> Result<Statistics, String> {
    let out = quasi_static::simulate(setup, patterns).map_err(|e| e.to_string())?;
    let report = analyse(setup, &out).map_err(|e| e.to_string())?;
    Ok(Statistics::of(&report, setup.cylinder))
}

/// Fits every model of `opt` to `measured`, the statistics of a record of `setup` (its camera
/// the record's), calling `tick` after each simulation.
pub fn fit(
    setup: &Setup,
    measured: &Statistics,
    opt: &Options,
    tick: &(dyn Fn() + Sync),
) -> Result<Fit, FitError> {
    check(opt)?;
    let patterns = Patterns::of(setup)?;
    let keep: Vec<usize> = (0..measured.values.len())
        .filter(|&k| measured.values[k].is_finite())
        .collect();
    let pick = |s: &Statistics| -> Vec<f64> { keep.iter().map(|&k| s.values[k]).collect() };
    let observed = pick(measured);
    // the prior draws of every model
    let mut batches = Vec::new();
    for &model in &opt.models {
        let params = model.parameters(setup);
        let m = draws_of(model, opt.simulations);
        let runs: Vec<Run> = (0..m as u64)
            .into_par_iter()
            .map(|j| {
                let v = uniforms(opt.seed, model, j, params.len());
                let u: Vec<f64> = params.iter().zip(&v).map(|(p, &v)| p.draw(v)).collect();
                let x: Vec<f64> = params.iter().zip(&u).map(|(p, &u)| p.natural(u)).collect();
                let seed = replica_seed(opt.seed, model, Purpose::Prior, j);
                let s = model.setup_at(setup, &x, seed);
                let r = simulate(&s, &patterns).map(|s| pick(&s));
                tick();
                (u, r)
            })
            .collect();
        batches.push((model, params, runs));
    }
    // statistics that vary over the prior, and their floors
    let all: Vec<&Vec<f64>> = batches
        .iter()
        .flat_map(|b| b.2.iter().filter_map(|r| r.1.as_ref().ok()))
        .filter(|s| s.iter().all(|x| x.is_finite()))
        .collect();
    let spread = spreads(&all, observed.len());
    let used: Vec<usize> = (0..observed.len()).filter(|&k| spread[k] > 0.0).collect();
    let sub = |s: &[f64]| -> Vec<f64> { used.iter().map(|&k| s[k]).collect() };
    let names: Vec<String> = used
        .iter()
        .map(|&k| measured.names[keep[k]].clone())
        .collect();
    let observed = sub(&observed);
    let floor: Vec<f64> = used.iter().map(|&k| 0.01 * spread[k]).collect();
    let selected: Vec<usize> = used.iter().map(|&k| keep[k]).collect();
    let mut models = Vec::new();
    for (model, params, runs) in batches {
        let ctx = Context {
            setup,
            patterns: &patterns,
            opt,
            names: &names,
            observed: &observed,
            floor: &floor,
            selected: &selected,
            tick,
        };
        models.push(ctx.model_fit(model, &params, &runs, &sub));
    }
    let best = models
        .iter()
        .filter(|m| m.criterion.is_finite())
        .min_by(|a, b| a.criterion.total_cmp(&b.criterion))
        .map(|m| m.model);
    Ok(Fit {
        setup: setup.name.clone(),
        seed: opt.seed,
        statistics: names,
        measured: observed,
        models,
        best,
    })
}

/// The draws from the prior of `model`: a quarter for the one-parameter constant push.
pub fn draws_of(model: Model, simulations: usize) -> usize {
    match model {
        Model::Constant => simulations.div_ceil(4),
        _ => simulations,
    }
}

fn check(opt: &Options) -> Result<(), FitError> {
    let bad = |name, value: f64, expected| {
        Err(FitError::Option {
            name,
            value,
            expected,
        })
    };
    if opt.simulations < 100 {
        return bad("simulations", opt.simulations as f64, "at least 100");
    }
    if !(opt.accept > 0.0 && opt.accept <= 1.0) {
        return bad("accept", opt.accept, "in (0, 1]");
    }
    if opt.replicas < 10 {
        return bad("replicas", opt.replicas as f64, "at least 10");
    }
    if opt.models.is_empty() {
        return bad("models", 0.0, "at least one");
    }
    Ok(())
}

/// The standard deviation of each statistic over `rows`.
fn spreads(rows: &[&Vec<f64>], d: usize) -> Vec<f64> {
    let n = rows.len().max(1) as f64;
    (0..d)
        .map(|k| {
            let m = rows.iter().map(|r| r[k]).sum::<f64>() / n;
            (rows.iter().map(|r| (r[k] - m).powi(2)).sum::<f64>() / n).sqrt()
        })
        .collect()
}

/// What every model's fit shares.
struct Context<'a> {
    setup: &'a Setup,
    patterns: &'a Patterns,
    opt: &'a Options,
    names: &'a [String],
    observed: &'a [f64],
    floor: &'a [f64],
    /// Indices of the matched statistics in a [`Statistics`].
    selected: &'a [usize],
    tick: &'a (dyn Fn() + Sync),
}

/// A prior draw: its working coordinates and its statistics, or why there are none.
type Run = (Vec<f64>, Result<Vec<f64>, String>);
type Runs = [Run];

impl Context<'_> {
    fn model_fit(
        &self,
        model: Model,
        params: &[Parameter],
        runs: &Runs,
        sub: &dyn Fn(&[f64]) -> Vec<f64>,
    ) -> ModelFit {
        let mut failed = (0, None);
        let (mut pilot, mut abc_half) = (abc::Draws::default(), abc::Draws::default());
        for (j, (u, r)) in runs.iter().enumerate() {
            let s = match r {
                Ok(s) if s.iter().all(|x| x.is_finite()) => Some(sub(s)),
                Ok(_) => {
                    failed
                        .1
                        .get_or_insert_with(|| "a statistic undefined".to_string());
                    None
                }
                Err(e) => {
                    failed.1.get_or_insert_with(|| e.clone());
                    None
                }
            };
            let Some(s) = s else {
                failed.0 += 1;
                continue;
            };
            let half = if j % 2 == 0 {
                &mut pilot
            } else {
                &mut abc_half
            };
            half.u.push(u.clone());
            half.stats.push(s);
        }
        let boxes: Vec<(f64, f64)> = params.iter().map(|p| p.box_).collect();
        let posterior = abc::posterior(&pilot, &abc_half, self.observed, self.opt.accept, &boxes);
        let mut fit = ModelFit {
            model,
            estimates: None,
            simulations: runs.len(),
            failed,
            checks: Vec::new(),
            log_likelihood: f64::NEG_INFINITY,
            criterion: f64::INFINITY,
            posterior: None,
        };
        let Some(post) = posterior else {
            return fit;
        };
        let estimates = estimates(params, &post);
        let x: Vec<f64> = estimates.iter().map(|e| e.estimate).collect();
        let replicas = self.replicas(model, &x);
        if replicas.len() >= 2 {
            let (checks, l) = goodness::compare(self.names, self.observed, &replicas, self.floor);
            fit.checks = checks;
            fit.log_likelihood = l;
            fit.criterion = -2.0 * l + 2.0 * params.len() as f64;
        }
        fit.estimates = Some(estimates);
        fit.posterior = Some(post);
        fit
    }

    /// The statistics of the replicas at `x` that simulate and have every statistic defined.
    fn replicas(&self, model: Model, x: &[f64]) -> Vec<Vec<f64>> {
        let seed = self.opt.seed;
        let out: Vec<Option<Vec<f64>>> = (0..self.opt.replicas as u64)
            .into_par_iter()
            .map(|j| {
                let s = model.setup_at(
                    self.setup,
                    x,
                    replica_seed(seed, model, Purpose::Replica, j),
                );
                let r = simulate(&s, self.patterns).ok();
                (self.tick)();
                r.map(|r| self.selected.iter().map(|&k| r.values[k]).collect())
            })
            .collect();
        out.into_iter()
            .flatten()
            .filter(|s: &Vec<f64>| s.iter().all(|x| x.is_finite()))
            .collect()
    }
}

/// The posterior's median and 90 % interval of each parameter.
fn estimates(params: &[Parameter], post: &abc::Posterior) -> Vec<Estimate> {
    params
        .iter()
        .enumerate()
        .map(|(q, p)| {
            let v: Vec<f64> = post.samples.iter().map(|s| s[q]).collect();
            let at = |f| abc::quantile(&v, &post.weights, f);
            let (lo, mid, hi) = (at(0.05), at(0.5), at(0.95));
            Estimate {
                parameter: *p,
                estimate: p.natural(mid),
                lo: p.natural(lo),
                hi: p.natural(hi),
                width_ratio: (hi - lo) / (0.9 * (p.box_.1 - p.box_.0)),
                r_squared: post.r_squared[q],
            }
        })
        .collect()
}
