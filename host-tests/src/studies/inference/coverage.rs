//! Coverage: do the fit's intervals cover the truth as often as they say? Truths drawn from
//! the fit's own prior ([`crate::experiment::fit::prior`]), records by the quasi-static chain
//! with seeds below `2^63`, each fitted with its own model; the `l`-interval (posterior
//! quantiles `(1 - l)/2 .. (1 + l)/2`) should cover the truth a fraction `l` of the time,
//! within the binomial error `sqrt(l (1 - l) / n)`:
//!
//! ```text
//! u ~ prior(seed j) -> record (quasi-static, seed j) -> posterior -> covered_l = [u in interval_l]
//! coverage_l = mean_j covered_l                     levels l = 0.5, 0.8, 0.9, 0.95
//! ```

use crate::experiment::fit::abc::quantile;
use crate::experiment::fit::prior::{mix, uniform, Model};
use crate::experiment::fit::{self, FitError, Options};
use crate::experiment::quasi_static::{self, Patterns};
use crate::experiment::setups::{analyse, Setup};
use crate::experiment::statistics::Statistics;
use crate::plot::{self, Column, Heading, Panel, PlotError, Series};
use std::fmt::Write as _;
use std::path::Path;

/// The nominal levels.
pub const LEVELS: [f64; 4] = [0.5, 0.8, 0.9, 0.95];

/// Coverage of one model's parameters: `covered[p][l]` records out of `records`.
#[derive(Clone, Debug, PartialEq)]
pub struct Coverage {
    /// The model.
    pub model: Model,
    /// Its parameters' names.
    pub names: Vec<&'static str>,
    /// Records fitted.
    pub records: usize,
    /// Records whose truth had no steady pattern on the way (skipped).
    pub skipped: usize,
    /// `covered[p][l]`: records whose `LEVELS[l]` interval of parameter `p` covers the truth.
    pub covered: Vec<Vec<usize>>,
}

/// `records` truths of `model` on `setup`, each fitted with `opt` (its `models` ignored).
pub fn coverage(
    setup: &Setup,
    model: Model,
    records: usize,
    opt: &Options,
    tick: &(dyn Fn() + Sync),
) -> Result<Coverage, FitError> {
    let params = model.parameters(setup);
    let patterns = Patterns::of(setup)?;
    let mut c = Coverage {
        model,
        names: params.iter().map(|p| p.name).collect(),
        records: 0,
        skipped: 0,
        covered: vec![vec![0; LEVELS.len()]; params.len()],
    };
    let one = Options {
        models: vec![model],
        ..opt.clone()
    };
    for j in 0..records as u64 {
        // the truth's seed and uniforms, below 2^63
        let seed = mix(0xC0FF_EE00 ^ j) >> 1;
        let u: Vec<f64> = (0..params.len())
            .map(|i| params[i].draw(uniform(seed, i as u64)))
            .collect();
        let x: Vec<f64> = params.iter().zip(&u).map(|(p, &u)| p.natural(u)).collect();
        let s = model.setup_at(setup, &x, seed);
        let Ok(out) = quasi_static::simulate(&s, &patterns) else {
            c.skipped += 1;
            continue;
        };
        let measured = Statistics::of(&analyse(&s, &out)?, s.cylinder);
        let f = fit::fit(setup, &measured, &one, tick)?;
        let Some(post) = f.models[0].posterior.as_ref() else {
            c.skipped += 1;
            continue;
        };
        c.records += 1;
        for (p, &truth) in u.iter().enumerate() {
            let v: Vec<f64> = post.samples.iter().map(|s| s[p]).collect();
            for (l, level) in LEVELS.iter().enumerate() {
                let lo = quantile(&v, &post.weights, (1.0 - level) / 2.0);
                let hi = quantile(&v, &post.weights, (1.0 + level) / 2.0);
                c.covered[p][l] += usize::from(lo <= truth && truth <= hi);
            }
        }
    }
    Ok(c)
}

/// The coverage table (markdown): each level's coverage and its binomial standard error.
pub fn table(results: &[Coverage], setup: &Setup, opt: &Options) -> String {
    let mut s = format!(
        "# Coverage of the fit's intervals\n\n{} set-up over {} s; truths from the prior, records by the \
         quasi-static chain, {} draws per fit. Coverage (± binomial standard error at the nominal level).\n\n\
         | model | parameter | records |",
        setup.name, setup.duration, opt.simulations
    );
    for l in LEVELS {
        let _ = write!(s, " {:.0} % |", 100.0 * l);
    }
    s.push_str("\n|---|---|---|");
    s.push_str(&"---|".repeat(LEVELS.len()));
    s.push('\n');
    for c in results {
        for (p, name) in c.names.iter().enumerate() {
            let _ = write!(s, "| {} | {name} | {} |", c.model.name(), c.records);
            for (l, level) in LEVELS.iter().enumerate() {
                let n = c.records.max(1) as f64;
                let _ = write!(
                    s,
                    " {:.2} ± {:.2} |",
                    c.covered[p][l] as f64 / n,
                    (level * (1.0 - level) / n).sqrt()
                );
            }
            s.push('\n');
        }
    }
    s
}

/// The coverage figure: empirical against nominal level, one curve per model and parameter,
/// the diagonal and its binomial 2-sigma band.
pub fn figure(path: &Path, results: &[Coverage], setup: &Setup) -> Result<(), PlotError> {
    let n = results.iter().map(|c| c.records).min().unwrap_or(1).max(1) as f64;
    let band = |sign: f64| -> Vec<(f64, f64)> {
        LEVELS
            .iter()
            .map(|&l| (l, l + sign * 2.0 * (l * (1.0 - l) / n).sqrt()))
            .collect()
    };
    let mut series = vec![
        Series::new("nominal", LEVELS.iter().map(|&l| (l, l)).collect(), 0),
        Series::new(
            format!("nominal + 2 binomial σ ({n} records)"),
            band(1.0),
            7,
        ),
        Series::new("nominal − 2 binomial σ", band(-1.0), 7),
    ];
    let mut style = 1;
    for c in results {
        for (p, name) in c.names.iter().enumerate() {
            let pts = LEVELS
                .iter()
                .enumerate()
                .map(|(l, &level)| (level, c.covered[p][l] as f64 / c.records.max(1) as f64))
                .collect();
            series.push(Series::new(
                format!("{} {name}", c.model.name()),
                pts,
                style,
            ));
            style += 1;
        }
    }
    let heading = Heading {
        title: "Coverage of the fit's intervals: empirical against nominal level".into(),
        subtitle: vec![format!(
            "{} set-up, {} s; truths drawn from the prior, records by the quasi-static chain",
            setup.name, setup.duration
        )],
    };
    let column = Column {
        heading: String::new(),
        panels: vec![Panel {
            y_label: "fraction of records whose interval covers the truth".into(),
            series,
            weight: 1,
            y_range: Some((0.3, 1.02)),
        }],
    };
    plot::lines(
        path,
        &heading,
        "nominal level of the interval",
        &[column],
        (900, 600),
    )
}
