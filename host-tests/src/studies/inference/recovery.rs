//! Recovery: records simulated at known push parameters, by the full simulation (the
//! stick-capturing stepper, not the fit's quasi-static replica) with seeds below `2^63` (the
//! fit's own have the top bit set), fitted back with every model:
//!
//! ```text
//! truth -> setups::simulate (full) -> angles -> fit::fit (all models) -> estimate, 90 % interval
//! ```
//!
//! The table gives each parameter's truth, estimate and interval, whether the interval covers
//! it, and the model the fit finds best.

use crate::experiment::fit::prior::Model;
use crate::experiment::fit::{self, FitError, Options};
use crate::experiment::setups::{analyse, simulate, Name, Setup};
use crate::experiment::statistics::Statistics;
use std::fmt::Write as _;

/// One record of the recovery.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// The shipped set-up it uses.
    pub setup: Name,
    /// The true model.
    pub model: Model,
    /// Its parameters (natural units, as [`Model::parameters`]); `N` as a factor of the
    /// set-up's mean push.
    pub truth: Vec<f64>,
}

/// The cases: the paper's three set-ups, the three fluctuating models, spreads and
/// correlation times from well below to above the snapshot interval.
pub fn cases() -> Vec<Case> {
    let c = |setup, model, truth: &[f64]| Case {
        setup,
        model,
        truth: truth.to_vec(),
    };
    vec![
        c(Name::Fig2, Model::LogNormal, &[1.0, 0.4, 0.3]),
        c(Name::Fig2, Model::LogNormal, &[1.0, 0.8, 1.0]),
        c(Name::Fig2, Model::LogNormal, &[2.0, 1.2, 10.0]),
        c(Name::Fig12, Model::LogNormal, &[1.0, 0.8, 1.0]),
        c(Name::Fig16, Model::LogNormal, &[1.0, 0.6, 3.0]),
        c(Name::Fig2, Model::Gaussian, &[1.0, 0.3, 3.0]),
        c(Name::Fig2, Model::Telegraph, &[1.0, 0.5, 0.05]),
        c(Name::Fig12, Model::Telegraph, &[1.0, 0.3, 0.5]),
    ]
}

/// One case's result.
#[derive(Clone, Debug, PartialEq)]
pub struct Recovered {
    /// The case's index in [`cases`].
    pub index: usize,
    /// The case.
    pub case: Case,
    /// The truth in natural units (`N` in m g).
    pub truth: Vec<f64>,
    /// The fit.
    pub fit: fit::Fit,
}

/// Simulates case `k` (seed `1000 + k`, full simulation) and fits it with `opt`.
pub fn recover(k: usize, case: &Case, opt: &Options) -> Result<Recovered, FitError> {
    let base = Setup::of(case.setup);
    let mut truth = case.truth.clone();
    truth[0] *= base.push();
    let s = case.model.setup_at(&base, &truth, 1000 + k as u64);
    let out = simulate(&s)?;
    let measured = Statistics::of(&analyse(&s, &out)?, s.cylinder);
    let fit = fit::fit(&base, &measured, opt, &|| {})?;
    Ok(Recovered {
        index: k,
        case: case.clone(),
        truth,
        fit,
    })
}

/// The recovery table (markdown).
pub fn table(results: &[Recovered], opt: &Options) -> String {
    let mut s = format!(
        "# Recovery: records at known parameters (full simulation) fitted back\n\n\
         Every model fitted ({} draws per model, seed {}); the true model's estimates below. \
         Records seeded 1000 + case.\n\n\
         | case | set-up | true model | parameter | truth | estimate | 90 % interval | covered | best model |\n\
         |---|---|---|---|---|---|---|---|---|\n",
        opt.simulations, opt.seed
    );
    let mut covered = (0, 0);
    for r in results {
        let k = r.index;
        let Some(m) = r.fit.models.iter().find(|m| m.model == r.case.model) else {
            continue;
        };
        let best = r.fit.best.map_or("-", Model::name);
        for (e, t) in m.estimates.iter().flatten().zip(&r.truth) {
            let inside = e.lo <= *t && *t <= e.hi;
            covered.0 += usize::from(inside);
            covered.1 += 1;
            let unit = match e.parameter.unit {
                "" => String::new(),
                u => format!(" ({u})"),
            };
            let _ = writeln!(
                s,
                "| {k} | {} | {} | {}{unit} | {:.4} | {:.4} | [{:.4}, {:.4}] | {} | {best} |",
                r.fit.setup,
                r.case.model.name(),
                e.parameter.name,
                t,
                e.estimate,
                e.lo,
                e.hi,
                if inside { "yes" } else { "**no**" },
            );
        }
    }
    let right = results
        .iter()
        .filter(|r| r.fit.best == Some(r.case.model))
        .count();
    let _ = writeln!(
        s,
        "\n{} of {} intervals cover the truth; the true model is best in {} of {} records.",
        covered.0,
        covered.1,
        right,
        results.len()
    );
    s
}
