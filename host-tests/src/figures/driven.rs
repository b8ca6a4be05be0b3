//! Figs. 8-11: chains under a cosine drive `C + A cos(w t')`: the patterns passed through, their
//! fractions of time, the switching times against the quasi-static prediction, and Fig. 9's
//! polar angle-time plot.

use super::record::{heading, record, Recorded, T_LABEL};
use super::setups::{fig10_scene, fig8_scene, pattern_at, quasi_static_mean};
use super::table::{num_row, text_row, FigureError, Row};
use crate::plot;
use crate::reference::oracle;
use crate::run::record::{csv_header, csv_row, write_csv_atomic, Sample};
use crate::run::{Drive, Scene};
use std::path::Path;

pub(super) fn fig8(out: &Path, rows: &mut Vec<Row>) -> Result<(), FigureError> {
    for mean in [1.5, 1.58] {
        let mut columns = Vec::new();
        let mut title = None;
        for w in [0.02, 0.2, 2.0] {
            let r = record(fig8_scene(mean, w), 4000)?;
            let name = format!("fig8_{mean}_w{w}");
            let t_from = std::f64::consts::TAU / w;
            let tail: Vec<&Sample> = r.samples.iter().filter(|s| s.t >= t_from).collect();
            let frac = tail.iter().filter(|s| s.omega[1] > 0.0).count() as f64 / tail.len() as f64;
            let qs = (quasi_static_mean(&r.scene, t_from)[1] + 1.0) / 2.0;
            let dominant = pattern_at(&r.scene, mean).unwrap_or_default();
            rows.push(Row {
                scene: name.clone(),
                quantity: "time fraction omega'_2 > 0 (quasi-static / dominant at mean)".into(),
                measured: format!("{frac:.3}"),
                analytic: format!(
                    "{qs:.3} / {}",
                    if dominant.chars().nth(1) == Some('+') {
                        "1"
                    } else {
                        "0"
                    }
                ),
                error: None,
            });
            let rows_csv: Vec<Vec<f64>> = r.samples.iter().map(csv_row).collect();
            write_csv_atomic(
                &out.join(format!("{name}.csv")),
                &csv_header(4, false),
                &rows_csv,
            )?;
            columns.push(r.column(format!("2πν = {w}"), 1..2)?);
            if mean == 1.58 && w == 0.02 {
                r.write_polar(out, "fig9", "Fig. 9")?;
            }
            // one title for the three frequencies
            let mut h = heading("Fig. 8", &r.scene, Vec::new());
            h.title = h.title.replace(&format!("cos({w} t′)"), "cos(2πν t′)");
            title = Some(h);
        }
        plot::lines(
            &out.join(format!("fig8_{mean}.svg")),
            &title.unwrap_or_default(),
            T_LABEL,
            &columns,
            (1380, 640),
        )?;
    }
    Ok(())
}

/// Rotation pattern of `omega'`: the sign of each cylinder's rotation (`+`, `-`, `0`).
pub(super) fn sign_pattern(omega: &[f64]) -> String {
    omega
        .iter()
        .map(|&w| match w.partial_cmp(&0.0) {
            Some(core::cmp::Ordering::Greater) => '+',
            Some(core::cmp::Ordering::Less) => '-',
            _ => '0',
        })
        .collect()
}

/// Per rotation pattern: the fraction of the run's samples in it, and the fraction of the
/// same instants at which the oracle's quasi-static pattern ([`oracle::rolling_pattern`] at
/// `C(t')`) is it. Sorted by quasi-static fraction, then measured.
pub fn pattern_fractions(r: &Recorded) -> Vec<(String, f64, f64)> {
    let s = &r.scene;
    let n = r.samples.len() as f64;
    let mut table: Vec<(String, f64, f64)> = Vec::new();
    let mut add = |p: String, measured: f64, qs: f64| match table.iter_mut().find(|e| e.0 == p) {
        Some(e) => {
            e.1 += measured;
            e.2 += qs;
        }
        None => table.push((p, measured, qs)),
    };
    for smp in &r.samples {
        add(sign_pattern(&smp.omega), 1.0 / n, 0.0);
        let c = s.drive.deterministic_at(smp.t);
        if let Ok(Some(p)) = oracle::rolling_pattern(s.cylinders, &s.coefficients(), s.control, c) {
            add(p.pattern, 0.0, 1.0 / n);
        }
    }
    table.sort_by(|a, b| b.2.total_cmp(&a.2).then(b.1.total_cmp(&a.1)));
    table
}

/// Time the chain takes, at constant compression `c` (stick-capturing stepper, dt' = 0.1),
/// to go from the rotation pattern `from` (as `+-1`) to `to`; `None` if not within `t_max`.
pub fn switch_time(
    s: &Scene,
    from: &str,
    to: &str,
    c: f64,
    t_max: f64,
) -> Result<Option<f64>, FigureError> {
    let mut q = s.clone();
    q.drive = Drive::Constant { mean: c };
    q.dt = 0.1;
    q.steps = 0;
    q.omega0 = from
        .chars()
        .map(|ch| if ch == '+' { 1.0 } else { -1.0 })
        .collect();
    q.stepper = crate::run::StepperChoice::Implicit;
    let mut chain = crate::run::build(&q)?;
    while chain.time() < t_max {
        chain.step(None)?;
        if sign_pattern(chain.omega()) == to {
            return Ok(Some(chain.time()));
        }
    }
    Ok(None)
}

/// Figs. 10 and 11. Rows: the mean `omega'_i` against the quasi-static expectation (an error
/// only where the chain follows it, Fig. 11); per rotation pattern, the fraction of time the
/// chain spends in it against the quasi-static fraction; and, for each quasi-static pattern the
/// chain never reaches, why: the time the switch takes at the drive's extreme compression
/// against the time per period the drive spends where that pattern is predicted.
pub(super) fn fig10_11(
    out: &Path,
    rows: &mut Vec<Row>,
    w: f64,
    name: &str,
) -> Result<(), FigureError> {
    let r = record(fig10_scene(w), 5000)?;
    let figure = format!("Fig. {}", &name[3..]);
    r.write_polar(out, name, &figure)?;
    r.write(out, name, &figure)?;
    let t_end = r.summary.t_end;
    let measured: Vec<f64> = r.summary.theta.iter().map(|th| th / t_end).collect();
    let qs = quasi_static_mean(&r.scene, 0.0);
    let fractions = pattern_fractions(&r);
    // The chain follows the quasi-static sequence when it spends, in every pattern, the
    // predicted fraction of the time to within FOLLOWS (5 % of a period); only then is the
    // quasi-static mean the expectation, and its distance an error.
    const FOLLOWS: f64 = 0.05;
    let follows = fractions.iter().all(|(_, m, q)| (m - q).abs() <= FOLLOWS);
    for i in 0..8 {
        let quantity = format!("mean omega'_{} (quasi-static)", i + 1);
        let mut row = num_row(name, &quantity, measured[i], qs[i]);
        if !follows {
            row.error = None;
        }
        rows.push(row);
    }
    for (p, m, q) in &fractions {
        if *m >= 0.01 || *q > 0.0 {
            rows.push(text_row(
                name,
                &format!("time fraction in rotation pattern {p} (measured / quasi-static)"),
                &format!("{m:.3}"),
                &format!("{q:.3}"),
            ));
        }
    }
    let dominant = fractions
        .iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|e| e.0.clone())
        .unwrap_or_default();
    let period = std::f64::consts::TAU / w;
    let s = &r.scene;
    for (p, _, q) in fractions.iter().filter(|e| e.2 > 0.0 && e.0 != dominant) {
        // the extreme of the drive at which `p` is predicted
        let (mean, amplitude) = match s.drive {
            Drive::Cosine {
                mean, amplitude, ..
            } => (mean, amplitude),
            d => (d.mean(), 0.0),
        };
        let extreme = [mean + amplitude, mean - amplitude].into_iter().find(|&c| {
            oracle::rolling_pattern(s.cylinders, &s.coefficients(), s.control, c)
                .ok()
                .flatten()
                .is_some_and(|x| &x.pattern == p)
        });
        if let Some(c) = extreme {
            let t = switch_time(s, &dominant, p, c, 10.0 * period)?;
            rows.push(text_row(
                name,
                &format!("switch {dominant} -> {p} at constant C = {c:.3} (drive extreme): time taken / time per period with {p} predicted"),
                &t.map_or("never".into(), |t| format!("t' = {t:.0}")),
                &format!("{:.0}", q * period),
            ));
        }
    }
    Ok(())
}
