//! What `rollchain fit --out DIR` writes, every file atomically: `fit.md` (the estimates and
//! their intervals, the models compared, each statistic against the replicas' band, what the
//! angles cannot pin down), `fit.json` (the same as `--json`), and the figures
//! `fit_cross_correlation.svg`, `fit_two_d.svg`, `fit_p_L1.svg` and `fit_temporal.svg`: each
//! statistic measured against the 90 % band of the replicas at every model's estimate.

use crate::experiment::fit::goodness::Check;
use crate::experiment::fit::{Fit, ModelFit};
use crate::experiment::setups::Setup;
use crate::plot::{self, Column, Heading, Panel, PlotError, Series};
use crate::run::files::{write_atomic, FileError};
use std::fmt::Write as _;
use std::path::Path;

/// Why the report could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// A file.
    #[error(transparent)]
    File(#[from] FileError),
    /// A figure.
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// The JSON.
    #[error("fit.json: {0}")]
    Json(#[from] serde_json::Error),
}

/// Writes the report of `fit` into `out`; returns `fit.md`.
pub fn write(out: &Path, setup: &Setup, fit: &Fit) -> Result<String, ReportError> {
    std::fs::create_dir_all(out).map_err(|e| FileError::new(out, e))?;
    let md = markdown(setup, fit);
    write_atomic(&out.join("fit.md"), md.as_bytes())?;
    write_atomic(
        &out.join("fit.json"),
        serde_json::to_string_pretty(fit)?.as_bytes(),
    )?;
    figures(out, setup, fit)?;
    Ok(md)
}

fn number(x: f64) -> String {
    if x == 0.0 || (1e-3..1e4).contains(&x.abs()) {
        format!("{x:.4}")
    } else {
        format!("{x:.3e}")
    }
}

/// `fit.md`.
pub fn markdown(setup: &Setup, fit: &Fit) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Fit of {}: the push the angles imply\n\nL = {}, δt = {} s, {} s; {} statistics matched; seed {}. \
         Method: ABC with semi-automatic summaries and regression adjustment on draws from the prior \
         (quasi-static chain); estimate = posterior median, interval = 5 %..95 %; models compared by \
         AIC_SL = −2 ln SL + 2k at each estimate (synthetic likelihood of the statistics over the \
         replicas). Definitions: `host-tests/src/experiment/fit/`.\n",
        fit.setup,
        setup.cylinders,
        setup.snapshot,
        setup.duration,
        fit.statistics.len(),
        fit.seed
    );
    s.push_str("## Estimates\n\n| model | parameter | estimate | 90 % interval | prior | interval / prior | R² | pinned down |\n|---|---|---|---|---|---|---|---|\n");
    for m in &fit.models {
        for e in m.estimates.iter().flatten() {
            let p = &e.parameter;
            let unit = if p.unit.is_empty() {
                String::new()
            } else {
                format!(" {}", p.unit)
            };
            let _ = writeln!(
                s,
                "| {} | {} ({}) | {}{unit} | [{}, {}] | [{}, {}] | {:.2} | {:.2} | {} |",
                m.model.name(),
                p.name,
                p.what,
                number(e.estimate),
                number(e.lo),
                number(e.hi),
                number(p.natural(p.box_.0)),
                number(p.natural(p.box_.1)),
                e.width_ratio,
                e.r_squared,
                if e.pinned() { "yes" } else { "no" }
            );
        }
    }
    s.push_str("\n## Models compared\n\n| model | ln SL | AIC_SL | Δ AIC_SL | statistics outside the replicas' 90 % band | draws failed |\n|---|---|---|---|---|---|\n");
    let best = fit
        .models
        .iter()
        .map(|m| m.criterion)
        .fold(f64::INFINITY, f64::min);
    for m in &fit.models {
        let outside = m.checks.iter().filter(|c| !c.inside()).count();
        let _ = writeln!(
            s,
            "| {} | {:.1} | {:.1} | {:.1} | {} of {} | {} of {}{} |",
            m.model.name(),
            m.log_likelihood,
            m.criterion,
            m.criterion - best,
            outside,
            m.checks.len(),
            m.failed.0,
            m.simulations,
            m.failed
                .1
                .as_ref()
                .map(|r| format!(" ({r})"))
                .unwrap_or_default()
        );
    }
    if let Some(b) = fit.best {
        let _ = writeln!(s, "\nBest by AIC_SL: **{}**.", b.name());
    }
    statistics_table(&mut s, fit);
    s.push_str("\n## What the angles cannot pin down\n\n");
    for line in unpinned(fit) {
        let _ = writeln!(s, "- {line}");
    }
    s
}

fn statistics_table(s: &mut String, fit: &Fit) {
    s.push_str("\n## Each statistic against the replicas at each estimate\n\nmean [5 %, 95 %] of the replicas; `*` where the measured value is outside.\n\n| statistic | measured |");
    for m in &fit.models {
        let _ = write!(s, " {} |", m.model.name());
    }
    s.push_str("\n|---|---|");
    s.push_str(&"---|".repeat(fit.models.len()));
    s.push('\n');
    for (k, name) in fit.statistics.iter().enumerate() {
        let _ = write!(s, "| {name} | {} |", number(fit.measured[k]));
        for m in &fit.models {
            match m.checks.get(k) {
                Some(c) => {
                    let _ = write!(
                        s,
                        " {} [{}, {}]{} |",
                        number(c.mean),
                        number(c.lo),
                        number(c.hi),
                        if c.inside() { "" } else { " *" }
                    );
                }
                None => s.push_str(" - |"),
            }
        }
        s.push('\n');
    }
}

/// What the angles leave open, with the evidence: parameters whose interval is more than half
/// the prior's, estimates at the prior's edge, and intervals that reach an edge (a bound on one
/// side only).
pub fn unpinned(fit: &Fit) -> Vec<String> {
    let mut out = Vec::new();
    for m in &fit.models {
        for e in m.estimates.iter().flatten() {
            let p = &e.parameter;
            let head = format!("{} {} ({})", m.model.name(), p.name, p.what);
            let (u0, u1) = p.box_;
            let near = |x: f64, edge: f64, f: f64| (p.working(x) - edge).abs() <= f * (u1 - u0);
            if near(e.estimate, u0, 0.02) || near(e.estimate, u1, 0.02) {
                out.push(format!(
                    "{head}: the estimate {} lies at the prior's edge: no value in the prior reproduces the statistics (the model's checks above).",
                    number(e.estimate)
                ));
            } else if !e.pinned() {
                out.push(format!(
                    "{head}: its 90 % interval [{}, {}] spans {:.0} % of the prior's; the statistics explain R² = {:.2} of its prior variance.",
                    number(e.lo),
                    number(e.hi),
                    100.0 * e.width_ratio,
                    e.r_squared
                ));
            } else if near(e.lo, u0, 0.05) {
                out.push(format!(
                    "{head}: bounded above only, {} < {}{}: the angles tell no value below from the prior's lower end {}.",
                    p.name,
                    number(e.hi),
                    if p.unit.is_empty() { String::new() } else { format!(" {}", p.unit) },
                    number(p.natural(u0))
                ));
            } else if near(e.hi, u1, 0.05) {
                out.push(format!(
                    "{head}: bounded below only, {} > {}: the angles tell no value above from the prior's upper end {}.",
                    p.name,
                    number(e.lo),
                    number(p.natural(u1))
                ));
            }
        }
    }
    if out.is_empty() {
        out.push("nothing: every parameter of every model has a 90 % interval at most half its prior's, inside it.".into());
    }
    out
}

/// The band of `m.checks[k]` for `k` in `idx`, at `x(k)`: the outline of the 5 %..95 % region
/// (forward along the lower edge, back along the upper, closed).
fn band(m: &ModelFit, idx: &[usize], x: &dyn Fn(usize) -> f64, style: usize) -> Series {
    let c: Vec<(f64, &Check)> = idx
        .iter()
        .filter_map(|&k| m.checks.get(k).map(|c| (x(k), c)))
        .collect();
    let mut pts: Vec<(f64, f64)> = c.iter().map(|(x, c)| (*x, c.lo)).collect();
    pts.extend(c.iter().rev().map(|(x, c)| (*x, c.hi)));
    if let Some(&p) = pts.first() {
        pts.push(p);
    }
    Series::new(format!("{}: 90 % of replicas", m.model.name()), pts, style)
}

fn group_figure(
    path: &Path,
    fit: &Fit,
    prefix: &str,
    title: &str,
    (x_label, y_label): (&str, &str),
    x_of: &dyn Fn(&str) -> f64,
) -> Result<(), PlotError> {
    let idx: Vec<usize> = (0..fit.statistics.len())
        .filter(|&k| fit.statistics[k].starts_with(prefix))
        .collect();
    let x = |k: usize| x_of(&fit.statistics[k]);
    let mut series = vec![Series::new(
        "measured",
        idx.iter().map(|&k| (x(k), fit.measured[k])).collect(),
        0,
    )];
    for (j, m) in fit.models.iter().enumerate() {
        if !m.checks.is_empty() {
            series.push(band(m, &idx, &x, j + 1));
        }
    }
    let heading = Heading {
        title: format!("Fit of {}: {title}", fit.setup),
        subtitle: vec!["the measured statistic and the 90 % band of 200 replicas at each model's estimate (quasi-static chain)".into()],
    };
    let column = Column {
        heading: String::new(),
        panels: vec![Panel {
            y_label: y_label.into(),
            series,
            weight: 1,
            y_range: None,
        }],
    };
    plot::lines(path, &heading, x_label, &[column], (900, 560))
}

/// The first number in `name`: `C(3,4)` -> 3 (and `5` -> 5).
fn index_in(name: &str) -> f64 {
    let digits: String = name
        .chars()
        .skip_while(|c| !c.is_ascii_digit())
        .take_while(|c| c.is_ascii_digit())
        .collect();
    digits.parse().unwrap_or(f64::NAN)
}

fn figures(out: &Path, _setup: &Setup, fit: &Fit) -> Result<(), PlotError> {
    group_figure(
        &out.join("fit_cross_correlation.svg"),
        fit,
        "C(",
        "cross-correlation of neighbours C(i, i+1) (Fig. 3)",
        ("cylinder i", "C(i, i+1)"),
        &index_in,
    )?;
    group_figure(
        &out.join("fit_two_d.svg"),
        fit,
        "2D_",
        "slope 2D of var ΔΘ(Δt) per cylinder (Fig. 15)",
        ("cylinder i", "2D (deg²/s)"),
        &|n: &str| index_in(&n[3..]),
    )?;
    group_figure(
        &out.join("fit_p_L1.svg"),
        fit,
        "p(L1",
        "phase-I length distribution p(L₁), Eqs. (24)-(27) (Fig. 17)",
        ("phase-I length L₁", "p(L₁)"),
        &|n: &str| index_in(n.split('=').nth(1).unwrap_or("")),
    )?;
    temporal(&out.join("fit_temporal.svg"), fit)
}

/// A(δt) and the spectrum's slope: one panel each, the models side by side along x.
fn temporal(path: &Path, fit: &Fit) -> Result<(), PlotError> {
    let panel = |name: &str, y_label: &str| -> Panel {
        let k = fit.statistics.iter().position(|n| n == name);
        let mut series = Vec::new();
        if let Some(k) = k {
            let n = fit.models.len() as f64;
            series.push(Series::new(
                "measured",
                vec![(0.5, fit.measured[k]), (n + 0.5, fit.measured[k])],
                0,
            ));
            for (j, m) in fit.models.iter().enumerate() {
                if let Some(c) = m.checks.get(k) {
                    let x = (j + 1) as f64;
                    series.push(Series::new(
                        format!("{} (x = {}): 90 % of replicas", m.model.name(), j + 1),
                        vec![
                            (x - 0.15, c.lo),
                            (x + 0.15, c.lo),
                            (x + 0.15, c.hi),
                            (x - 0.15, c.hi),
                            (x - 0.15, c.lo),
                        ],
                        j + 1,
                    ));
                }
            }
        }
        Panel {
            y_label: y_label.into(),
            series,
            weight: 1,
            y_range: None,
        }
    };
    let heading = Heading {
        title: format!("Fit of {}: the filmed cylinder's temporal statistics (Figs. 13, 14)", fit.setup),
        subtitle: vec!["the measured value (line) and the 90 % band of the replicas at each model's estimate (boxes)".into()],
    };
    let column = Column {
        heading: String::new(),
        panels: vec![panel("A(dt)", "A(δt)"), panel("slope", "d ln S / d ln f")],
    };
    plot::lines(
        path,
        &heading,
        "model (x as in the legend)",
        &[column],
        (900, 700),
    )
}
