//! What `rollchain experiment NAME --out DIR` writes: the measured angles (`angles.csv`, seconds
//! and degrees, the columns that `rollchain analyze` reads), the figures of Figs. 2, 12 and 16
//! (and, through [`crate::experiment::angle_files`], Figs. 3, 13, 14, 15 and 17 with their CSV files), and
//! `table.md`: each feature the paper reports beside what the simulation gives. Every file is
//! written atomically.

use crate::experiment::analysis::Report;
use crate::experiment::angle_files::{self, AngleUnit, TimeUnit, Units, WriteError};
use crate::experiment::setups::{Confinement, Outcome, Setup, Transition};
use crate::plot::{self, Column, Heading, Panel};
use crate::run::files::write_atomic;
use std::fmt::Write as _;
use std::path::Path;

/// Writes every output of the experiment into `out`; returns the table.
pub fn write(
    out: &Path,
    setup: &Setup,
    outcome: &Outcome,
    report: &Report,
    transitions: &[Transition],
) -> Result<String, WriteError> {
    let units = Units {
        time: TimeUnit::S,
        angle: AngleUnit::Deg,
    };
    angle_files::write(out, report, units, setup.cylinder)?;
    write_atomic(&out.join("angles.csv"), angles_csv(outcome).as_bytes())?;
    figures(out, setup, outcome)?;
    let table = table(setup, outcome, report, transitions);
    write_atomic(&out.join("table.md"), table.as_bytes())?;
    Ok(table)
}

fn angles_csv(o: &Outcome) -> String {
    let l = o.measured.len();
    let mut s = String::from("t");
    for i in 1..=l {
        let _ = write!(s, ",theta{i}");
    }
    s.push('\n');
    for (j, t) in o.t.iter().enumerate() {
        let _ = write!(s, "{t}");
        for th in &o.measured {
            let _ = write!(s, ",{}", th[j]);
        }
        s.push('\n');
    }
    s
}

/// The set-up in one line, for the figures' headings.
fn describe(s: &Setup) -> String {
    let confinement = match s.confinement {
        Confinement::Block { mass, friction } => {
            format!("block {:.1} g (μ_b = {})", mass * 1e3, friction)
        }
        Confinement::Push { mean } => format!("a given push of {mean} m g"),
    };
    let walls = if s.mu_wall > 0.0 {
        format!(", μ″ = {}", s.mu_wall)
    } else {
        String::new()
    };
    format!(
        "L = {}, R = {} mm, m = {:.1} g, v_p = {} µm/s, {confinement}, μ = {}, μ′ = {}{walls}, \
         push: mean {:.4} m g, {}",
        s.cylinders,
        s.scales.radius() * 1e3,
        s.scales.mass() * 1e3,
        s.scales.plane_speed() * 1e6,
        s.mu,
        s.mu_plane,
        s.push(),
        s.push_model.describe()
    )
}

/// `p(L_1)` that Eqs. (24)-(27) infer from the measured total angles.
fn report_p(o: &Outcome, s: &Setup) -> Vec<f64> {
    let totals: Vec<f64> = o
        .measured
        .iter()
        .map(|th| th[th.len() - 1] - th[0])
        .collect();
    let duration = o.t.last().copied().unwrap_or(0.0);
    crate::experiment::analysis::phase(&totals, s.omega_p() * duration).p_l1
}

fn figures(out: &Path, s: &Setup, o: &Outcome) -> Result<(), WriteError> {
    let t_end = *o.t.last().unwrap_or(&1.0);
    let w = s.omega_p();
    let sub = vec![
        describe(s),
        format!(
            "snapshots every {} s for {} s, angles rounded to {}°",
            s.snapshot, s.duration, s.resolution
        ),
    ];
    // Fig. 2: polar, the angle scaled so that rolling with the plane makes 4 turns.
    let angles: Vec<Vec<(f64, f64)>> = o
        .measured
        .iter()
        .map(|th| o.t.iter().zip(th).map(|(&t, &a)| (t, a / w)).collect())
        .collect();
    let mut sub2 = sub.clone();
    sub2.push(format!(
        "radius t / t_{{end}}; polar angle 2π·4 Θ / (ω_p t_{{end}}), ω_p = {w:.4}°/s: 4 turns when rolling"
    ));
    plot::polar(
        &out.join("fig2_polar.svg"),
        &Heading {
            title: "Fig. 2: rotation angles against time, polar (simulated experiment)".into(),
            subtitle: sub2,
        },
        t_end,
        4.0,
        &angles,
    )?;
    // Fig. 12: one cylinder's total angle and its angle between snapshots.
    let c = s.cylinder - 1;
    let total: Vec<(f64, f64)> =
        o.t.iter()
            .zip(&o.measured[c])
            .map(|(&t, &a)| (t, a))
            .collect();
    let delta: Vec<(f64, f64)> = total
        .windows(2)
        .map(|p| (p[1].0, p[1].1 - p[0].1))
        .collect();
    let panel = |y: String, pts: Vec<(f64, f64)>, label: &str| Panel {
        y_label: y,
        series: vec![plot::Series::new(label, pts, 0)],
        weight: 1,
        y_range: None,
    };
    plot::lines(
        &out.join("fig12_angles.svg"),
        &Heading {
            title: format!("Fig. 12: rotation angles of cylinder {}", s.cylinder),
            subtitle: sub.clone(),
        },
        "t (s)",
        &[Column {
            heading: String::new(),
            panels: vec![
                panel("Θ (°)".into(), total, "Θ(t)"),
                panel("ΔΘ (°)".into(), delta, "ΔΘ(t)"),
            ],
        }],
        (960, 700),
    )?;
    // Fig. 17 beside the truth: p(L_1) inferred from the total angles, and the true time
    // fractions of the simulation.
    let l = s.cylinders;
    plot::lines(
        &out.join("fig17_inferred_and_true.svg"),
        &Heading {
            title:
                "Fig. 17: p(L_1) from the total angles (Eqs. (24)-(27)) and the true time fractions"
                    .into(),
            subtitle: sub.clone(),
        },
        "L_1",
        &[Column {
            heading: String::new(),
            panels: vec![Panel {
                y_label: "p(L_1)".into(),
                series: vec![
                    plot::Series::new("from Θ", angle_files::histogram(&report_p(o, s)), 0),
                    plot::Series::new("true", angle_files::histogram(&o.fractions[..=l]), 1),
                ],
                weight: 1,
                y_range: None,
            }],
        }],
        (960, 560),
    )?;
    // Fig. 16: every cylinder's total angle; cylinders whose measured angles coincide at every
    // snapshot (the counter-rotating ones of phase II) share one curve and one legend entry.
    let series = coinciding(&o.measured)
        .into_iter()
        .enumerate()
        .map(|(k, group)| {
            let th = &o.measured[group[0]];
            let pts = o.t.iter().zip(th).map(|(&t, &a)| (t, a)).collect();
            plot::Series::new(format!("Θ_{{{}}}", cylinder_list(&group)), pts, k)
        })
        .collect();
    plot::lines(
        &out.join("fig16_total_angles.svg"),
        &Heading {
            title: "Fig. 16: total rotation angles of every cylinder".into(),
            subtitle: sub,
        },
        "t (s)",
        &[Column {
            heading: String::new(),
            panels: vec![Panel {
                y_label: "Θ (°)".into(),
                series,
                weight: 1,
                y_range: None,
            }],
        }],
        (960, 640),
    )?;
    Ok(())
}

/// The cylinders (0-based) grouped by identical series, each group in order of its first.
fn coinciding(series: &[Vec<f64>]) -> Vec<Vec<usize>> {
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for (i, th) in series.iter().enumerate() {
        match groups.iter_mut().find(|g| series[g[0]] == *th) {
            Some(g) => g.push(i),
            None => groups.push(vec![i]),
        }
    }
    groups
}

/// `6,8,10` as the 1-based numbers of 0-based `cylinders`, a run of four or more at equal
/// spacing shortened to `6,8,…,14`.
fn cylinder_list(cylinders: &[usize]) -> String {
    let n: Vec<usize> = cylinders.iter().map(|c| c + 1).collect();
    let even = n.len() >= 4 && n.windows(2).all(|w| w[1] - w[0] == n[1] - n[0]);
    if even {
        format!("{},{},…,{}", n[0], n[1], n[n.len() - 1])
    } else {
        n.iter()
            .map(|c| c.to_string())
            .collect::<Vec<_>>()
            .join(",")
    }
}

/// The paper's features beside the simulation's values.
fn table(s: &Setup, o: &Outcome, r: &Report, tr: &[Transition]) -> String {
    let mut t = String::new();
    let name = &s.name;
    let _ = writeln!(
        t,
        "# Experiment {name}: the paper's features and the simulation's\n"
    );
    let _ = writeln!(t, "{}\n", describe(s));
    let _ = writeln!(t, "| feature | paper | simulation |\n|---|---|---|");
    let cc = &r.cross_correlation;
    let fmt = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.2}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let n = cc.len();
    let _ = writeln!(
        t,
        "| C(i, i+1), i <= 3 (Fig. 3) | strong correlation, ~ +1 | {} |",
        fmt(&cc[..3.min(n)])
    );
    let mid = &cc[3.min(n)..7.min(n)];
    let _ = writeln!(
        t,
        "| C(i, i+1), 4 <= i <= 7 | intermediate | {} |",
        fmt(mid)
    );
    let _ = writeln!(
        t,
        "| C(i, i+1) at the right end | anticorrelation, ~ -1 | {} |",
        fmt(&cc[n.saturating_sub(2)..])
    );
    let c = &r.cylinder[s.cylinder - 1];
    let inside = (1..c.autocorrelation.len())
        .filter(|&k| c.autocorrelation[k].abs() <= 2.0 * c.bartlett[k])
        .count();
    let _ = writeln!(
        t,
        "| A(τ), τ >= δt, cylinder {} (Fig. 13) | inside Bartlett's band | {inside} of {} lags within 2 σ_B; A(δt) = {:.3} |",
        s.cylinder,
        c.autocorrelation.len() - 1,
        c.autocorrelation.get(1).copied().unwrap_or(f64::NAN)
    );
    let _ = writeln!(
        t,
        "| spectrum of Θ (Fig. 14) | f^-2 | slope {:.2} |",
        c.spectrum_slope
    );
    let _ = writeln!(
        t,
        "| var ΔΘ(Δt) (Fig. 15) | linear to ~300 s, 2D ~ 0.04 deg²/s (Fig. 12's set-up) | 2D = {:.4} deg²/s |",
        c.two_d
    );
    let _ = writeln!(
        t,
        "| τ̄ >= D / ω_p² (Eq. (22)) | >= 0.16 s | >= {:.3} s |",
        c.tau_bar_lower_bound
    );
    let l = s.cylinders;
    let _ = writeln!(
        t,
        "| p(L_1), L_1 = 0..{l} (Fig. 17), Eqs. (24)-(27) from the total angles | a distribution over several L_1 | {} |",
        fmt(&r.phase.p_l1)
    );
    let _ = writeln!(
        t,
        "| p(L_1), the true time fractions (steady pattern at every step) | - | {} (transients caught at a step: {:.2e}) |",
        fmt(&o.fractions[..=l]),
        o.fractions[l + 1]
    );
    let _ = writeln!(t, "| changes of steady pattern | - | {} |", o.changes);
    let in_transients = o.fractions[l + 1] * s.duration;
    let per_change = in_transients / (o.changes.max(1) as f64);
    let _ = writeln!(
        t,
        "| mean time out of a steady pattern per change (steps caught in a transient) | T′_trans << 10^3 | {:.0} ({:.2e} s; {:.0} s in all) |",
        s.scales.reduced_time(per_change),
        per_change,
        in_transients
    );
    for x in tr {
        let _ = writeln!(
            t,
            "| T′_trans, push {:.4} -> {:.4} m g (L_1 {} -> {}) | << 10^3 | {:.0} ({:.2e} s) |",
            x.from,
            x.to,
            x.l1.0,
            x.l1.1,
            x.duration,
            s.scales.seconds(x.duration)
        );
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Cylinders whose angle series are equal at every snapshot share a group, in first-seen
    /// order; a series equal to none is a group of its own.
    #[test]
    fn coinciding_groups_equal_series() {
        let (a, b, c) = (vec![0.0, 1.0], vec![0.0, -1.0], vec![0.0, 1.0 + 1e-12]);
        let series = [a.clone(), b.clone(), a, c, b];
        assert_eq!(coinciding(&series), vec![vec![0, 2], vec![1, 4], vec![3]]);
    }

    /// 1-based numbers, a run of four or more at equal spacing shortened with an ellipsis.
    #[test]
    fn cylinder_list_numbers_from_one_and_shortens_even_runs() {
        assert_eq!(cylinder_list(&[5, 7, 9]), "6,8,10");
        assert_eq!(cylinder_list(&[5, 7, 9, 11, 13]), "6,8,…,14");
        assert_eq!(cylinder_list(&[0, 1, 3, 4]), "1,2,4,5");
        assert_eq!(cylinder_list(&[2]), "3");
    }
}
