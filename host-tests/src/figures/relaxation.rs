//! Figs. 5-7: chains relaxing at constant compression (one cylinder spinning up from
//! `omega' = -1`, Eq. (13); the counter-rotating pair; four cylinders at total 1.4 and 1.6,
//! the transition time of Eq. (14) and the final patterns).

use super::record::{record, slope};
use super::setups::{fig5_scene, fig6_scene, fig7_scene, pattern_at};
use super::table::{num_row, text_row, FigureError, Row};
use crate::reference::oracle;
use rollchain::Control;
use std::path::Path;

pub(super) fn fig5(out: &Path, rows: &mut Vec<Row>) -> Result<(), FigureError> {
    let r = record(fig5_scene(), 2000)?;
    r.write(out, "fig5", "Fig. 5")?;
    let s = &r.scene;
    let before: Vec<(f64, f64)> = r
        .omega_series(0)
        .into_iter()
        .take_while(|p| p.1 < 1.0)
        .collect();
    let &(t1, w1) = before.last().ok_or(FigureError::Unexpected {
        scene: "fig5",
        what: "no spin-up samples",
    })?;
    rows.push(num_row(
        "fig5",
        "spin-up slope d omega'/dt'",
        (w1 + 1.0) / t1,
        oracle::one_cylinder_accel(s.mu_plane, 0.0, 4.0, -1.0),
    ));
    rows.push(num_row(
        "fig5",
        "locked omega' (mean of last 10 %)",
        r.summary.omega_mean[0],
        1.0,
    ));
    Ok(())
}

pub(super) fn fig6(out: &Path, rows: &mut Vec<Row>) -> Result<(), FigureError> {
    let r = record(fig6_scene(), 3000)?;
    r.write(out, "fig6", "Fig. 6")?;
    let window: Vec<(f64, f64)> = r
        .omega_series(0)
        .into_iter()
        .filter(|p| p.1 > 0.3 && p.1 < 0.8)
        .collect();
    rows.push(num_row(
        "fig6",
        "collective slope d omega'_1/dt'",
        slope(&window),
        oracle::two_cylinder_accel(0.3),
    ));
    rows.push(text_row(
        "fig6",
        "steady pattern",
        &r.summary.pattern,
        &pattern_at(&r.scene, 4.0).unwrap_or_default(),
    ));
    Ok(())
}

pub(super) fn fig7(out: &Path, rows: &mut Vec<Row>) -> Result<(), FigureError> {
    for (c, paper) in [(1.4, "++-+"), (1.6, "+-+-")] {
        let r = record(fig7_scene(c), 3000)?;
        let name = format!("fig7_{}", if c < 1.5 { "1.4" } else { "1.6" });
        r.write(out, &name, "Fig. 7")?;
        let pred = oracle::steady_pattern(4, &r.scene.coefficients(), Control::Total, c)?.ok_or(
            FigureError::Unexpected {
                scene: "fig7",
                what: "no prediction",
            },
        )?;
        let window: Vec<(f64, f64)> = r
            .omega_series(1)
            .into_iter()
            .filter(|p| p.1.abs() > 0.2 && p.1.abs() < 0.8)
            .collect();
        rows.push(text_row(
            &name,
            "steady pattern (paper / oracle)",
            &r.summary.pattern,
            &format!("{paper} / {}", pred.pattern),
        ));
        rows.push(num_row(
            &name,
            "array acceleration d omega'_2/dt', Eq. (17)",
            slope(&window),
            pred.transient.accel,
        ));
    }
    Ok(())
}
