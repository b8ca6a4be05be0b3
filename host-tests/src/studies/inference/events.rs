//! The paper's inference from `2D` (Sec. IV, Eqs. (22)-(23)) against the simulation, which
//! knows when each cylinder's rotation changes sign (the quasi-static chain's events, exact
//! for the piecewise-linear push):
//!
//! ```text
//! Eq. (22)   D = (mean omega^2 - mean^2 omega) tau_bar,  var omega <= omega_p^2  =>  tau_bar >= D / omega_p^2
//! Eq. (23)   P(tau) = exp(-tau / tau_bar) / tau_bar      (printed 1 / tau: docs/errata.md)
//!            P(tau < t) = 1 - exp(-t / tau_bar)
//! ```
//!
//! `D` is half the slope `2D` of the filmed angles' variance (deg^2/s), `omega_p = v_p / R`
//! (deg/s), `tau` the time between two sign changes of one cylinder (s). For a cylinder that
//! flips between `+-omega_p` at random times of rate `1 / tau_bar`, the velocity's
//! autocorrelation is `omega_p^2 exp(-2 t / tau_bar)` and `D = omega_p^2 tau_bar / 2`: Eq. (22)
//! with the factor 1/2 of a velocity that flips at every event (the paper's form redraws it).

use crate::experiment::quasi_static::{self, Patterns};
use crate::experiment::setups::{analyse, ExperimentError, Setup};
use serde::Serialize;

/// One cylinder's sign changes against Eqs. (22)-(23).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Intervals {
    /// The cylinder (1-based).
    pub cylinder: usize,
    /// Its sign changes.
    pub events: usize,
    /// The true mean interval between them, `tau_bar` (s).
    pub mean_interval: f64,
    /// `2D` of its measured angles (deg^2/s).
    pub two_d: f64,
    /// Eq. (22)'s bound `D / omega_p^2` (s).
    pub bound: f64,
    /// Fraction of intervals shorter than `short` s: measured, Eq. (23) at the bound, at the true
    /// `tau_bar`.
    pub below: (f64, f64, f64),
    /// Fraction of intervals of at least a snapshot: measured, Eq. (23) at the bound, at the
    /// true `tau_bar`.
    pub above: (f64, f64, f64),
    /// Kolmogorov-Smirnov distance of the intervals to Eq. (23) at the true `tau_bar`.
    pub ks: f64,
    /// The intervals (s), in order.
    #[serde(skip)]
    pub intervals: Vec<f64>,
}

/// `setup` simulated quasi-statically: cylinder `cylinder`'s intervals against Eqs. (22)-(23),
/// `short` the paper's "transition time" (1e-2 s).
pub fn intervals(setup: &Setup, cylinder: usize, short: f64) -> Result<Intervals, ExperimentError> {
    let patterns = Patterns::of(setup)?;
    let (out, events) = quasi_static::sign_changes(setup, &patterns)?;
    let report = analyse(setup, &out)?;
    let c = cylinder.clamp(1, setup.cylinders);
    let e = &events[c - 1];
    let tau: Vec<f64> = e.windows(2).map(|w| w[1] - w[0]).collect();
    let n = tau.len().max(1) as f64;
    let mean = tau.iter().sum::<f64>() / n;
    let two_d = report.cylinder[c - 1].two_d;
    let w = setup.omega_p();
    let bound = 0.5 * two_d / (w * w);
    let frac = |f: &dyn Fn(f64) -> bool| tau.iter().filter(|&&t| f(t)).count() as f64 / n;
    let cdf = |t: f64, m: f64| 1.0 - (-t / m).exp();
    let mut sorted = tau.clone();
    sorted.sort_by(f64::total_cmp);
    let ks = sorted
        .iter()
        .enumerate()
        .map(|(k, &t)| {
            let f = cdf(t, mean);
            (f - k as f64 / n).abs().max((f - (k + 1) as f64 / n).abs())
        })
        .fold(0.0, f64::max);
    let dt = setup.snapshot;
    Ok(Intervals {
        cylinder: c,
        events: e.len(),
        mean_interval: mean,
        two_d,
        bound,
        below: (frac(&|t| t < short), cdf(short, bound), cdf(short, mean)),
        above: (
            frac(&|t| t >= dt),
            1.0 - cdf(dt, bound),
            1.0 - cdf(dt, mean),
        ),
        ks,
        intervals: tau,
    })
}
