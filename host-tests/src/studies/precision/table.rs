//! The report's tables and files: the errors at equal run time, the condensed and full markdown
//! tables, `precision.csv`, `precision.md` and the work-precision figure `precision.svg`.

use super::measure::Measurement;
use super::problems::steppers;

use super::problems::problems;

/// Ratio of the sign ansatz's time-averaged error to the implicit stepper's at equal run
/// time on `scene`: for each implicit run whose run time lies within the sign runs' range,
/// the sign error at that run time by log-log interpolation; the median ratio. `None` without
/// overlap.
pub fn equal_time_ratio(ms: &[Measurement], scene: &str) -> Option<f64> {
    let pick = |name: &str| -> Vec<(f64, f64)> {
        let mut v: Vec<(f64, f64)> = ms
            .iter()
            .filter(|m| m.scene == scene && m.stepper == name && m.status == "ok")
            .map(|m| (m.run_time, m.err_mean))
            .filter(|(t, e)| *t > 0.0 && *e > 0.0)
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v
    };
    let sign = pick("sign");
    let floor = f64::EPSILON;
    let imp: Vec<(f64, f64)> = ms
        .iter()
        .filter(|m| m.scene == scene && m.stepper == "implicit" && m.status == "ok")
        .map(|m| (m.run_time, m.err_mean.max(floor)))
        .collect();
    let mut ratios = Vec::new();
    for (t, e) in imp {
        if let Some(w) = sign.windows(2).find(|w| w[0].0 <= t && t <= w[1].0) {
            let (t0, e0) = w[0];
            let (t1, e1) = w[1];
            let f = if t1 > t0 {
                (t.ln() - t0.ln()) / (t1.ln() - t0.ln())
            } else {
                0.0
            };
            let es = (e0.ln() + f * (e1.ln() - e0.ln())).exp();
            ratios.push(es / e);
        }
    }
    if ratios.is_empty() {
        return None;
    }
    ratios.sort_by(f64::total_cmp);
    Some(ratios[ratios.len() / 2])
}

/// A short word for a failed run's status.
pub fn short_status(status: &str) -> String {
    if status == "ok" {
        "ok".into()
    } else if status.contains("stability bound") {
        "refused: dt > bound".into()
    } else if status.contains("chatter") {
        "ChatterLiftOff".into()
    } else if status.contains("Newton") {
        "NewtonFails".into()
    } else if status.contains("lifts off") {
        "LiftsOff".into()
    } else if status.contains("opens") {
        "ChainOpens".into()
    } else {
        status.chars().take(40).collect()
    }
}

pub(super) fn fmt(x: f64) -> String {
    if x.is_nan() {
        "-".into()
    } else if x.is_infinite() {
        "never".into()
    } else if x == 0.0 {
        "0".into()
    } else {
        format!("{x:.2e}")
    }
}

/// The short table: per scene and stepper, the time-averaged error and run time at dt = 0.1
/// and at the fine step (1e-3, or the smallest of the ladder when it stops above), the
/// lock-time error at the fine step and the end error at 0.1.
pub fn condensed(ms: &[Measurement]) -> String {
    let smallest = ms.iter().map(|m| m.dt).fold(f64::INFINITY, f64::min);
    let fine = if smallest <= 1e-3 { 1e-3 } else { smallest };
    let find = |scene: &str, st: &str, dt: f64| {
        ms.iter()
            .find(|m| m.scene == scene && m.stepper == st && (m.dt - dt).abs() < 1e-12 * dt)
    };
    let cell = |m: Option<&Measurement>, f: &dyn Fn(&Measurement) -> String| match m {
        Some(m) if m.status == "ok" => f(m),
        Some(m) => short_status(&m.status),
        None => "-".into(),
    };
    let mut s = format!(
        "| scene | stepper | mean err, dt 0.1 | run time (s), dt 0.1 | mean err, dt {fine} | run time (s), dt {fine} | lock-time err, dt {fine} | end err, dt 0.1 |\n|---|---|---|---|---|---|---|---|\n",
    );
    let mut names: Vec<&str> = Vec::new();
    for m in ms {
        if !names.contains(&m.scene.as_str()) {
            names.push(&m.scene);
        }
    }
    for scene in names {
        let mut steppers: Vec<&str> = Vec::new();
        for m in ms.iter().filter(|m| m.scene == scene) {
            if !steppers.contains(&m.stepper.as_str()) {
                steppers.push(&m.stepper);
            }
        }
        for st in steppers {
            let a = find(scene, st, 0.1);
            let b = find(scene, st, fine);
            s.push_str(&format!(
                "| {scene} | {st} | {} | {} | {} | {} | {} | {} |\n",
                cell(a, &|m| fmt(m.err_mean)),
                cell(a, &|m| fmt(m.run_time)),
                cell(b, &|m| fmt(m.err_mean)),
                cell(b, &|m| fmt(m.run_time)),
                cell(b, &|m| fmt(m.lock_err)),
                cell(a, &|m| fmt(m.end_err)),
            ));
        }
    }
    s
}

/// The markdown table of all measurements, and the equal-run-time summary.
pub fn markdown(ms: &[Measurement], eps: f64) -> String {
    let mut s = String::new();
    s.push_str(&condensed(ms));
    s.push('\n');
    s.push_str(&summary(ms));
    s.push('\n');
    s.push_str(&format!(
        "Errors against the exact event-driven reference; run time of the stepping loop \
         (median of repeats). Regularised steppers: ramp law, eps = {eps:e}.\n\n"
    ));
    s.push_str("| scene | stepper | dt | steps | run time (s) | max err | mean err | lock-time err | end err | status |\n");
    s.push_str("|---|---|---|---|---|---|---|---|---|---|\n");
    for m in ms {
        let status = short_status(&m.status);
        s.push_str(&format!(
            "| {} | {} | {:e} | {} | {} | {} | {} | {} | {} | {} |\n",
            m.scene,
            m.stepper,
            m.dt,
            m.steps,
            fmt(m.run_time),
            fmt(m.err_max),
            fmt(m.err_mean),
            fmt(m.lock_err),
            fmt(m.end_err),
            status
        ));
    }
    s
}

/// Equal-run-time ratios (sign / implicit) of the time-averaged error, per scene.
pub fn summary(ms: &[Measurement]) -> String {
    let mut s = String::new();
    s.push_str("| scene | sign / implicit mean error at equal run time (median) |\n|---|---|\n");
    let mut names: Vec<&str> = Vec::new();
    for m in ms {
        if !names.contains(&m.scene.as_str()) {
            names.push(&m.scene);
        }
    }
    for n in names {
        let r = equal_time_ratio(ms, n).map_or("no overlap".to_string(), |r| format!("{r:.2e}"));
        s.push_str(&format!("| {n} | {r} |\n"));
    }
    s
}

/// The report could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// A file (or the output directory).
    #[error(transparent)]
    File(#[from] crate::run::files::FileError),
    /// A measurement could not be serialised.
    #[error("precision.csv: {0}")]
    Csv(#[from] csv::Error),
    /// The figure.
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
}

/// Writes `precision.csv`, `precision.md` and `precision.svg` into `out` (each atomically).
pub fn write(out: &std::path::Path, ms: &[Measurement], eps: f64) -> Result<String, ReportError> {
    use crate::run::files::{write_atomic, FileError};
    std::fs::create_dir_all(out).map_err(|e| FileError::new(out, e))?;
    let mut w = csv::Writer::from_writer(Vec::new());
    for m in ms {
        w.serialize(m)?;
    }
    let csv = w
        .into_inner()
        .map_err(|e| csv::Error::from(e.into_error()))?;
    write_atomic(&out.join("precision.csv"), &csv)?;
    let md = markdown(ms, eps);
    write_atomic(&out.join("precision.md"), md.as_bytes())?;
    let mut panels = Vec::new();
    for ps in problems() {
        let mut series = Vec::new();
        // a stepper keeps its style (colour) in every panel; each point is labelled by its dt
        for (style, st) in steppers(eps).iter().enumerate() {
            let runs: Vec<&Measurement> = ms
                .iter()
                .filter(|m| m.scene == ps.name && m.stepper == st.name() && m.status == "ok")
                .filter(|m| m.run_time > 0.0)
                .collect();
            if !runs.is_empty() {
                let mut s = crate::plot::Series::new(
                    st.name(),
                    runs.iter().map(|m| (m.run_time, m.err_mean)).collect(),
                    style,
                );
                s.notes = runs.iter().map(|m| format!("{}", m.dt)).collect();
                series.push(s);
            }
        }
        let t_end = ps.t_end;
        panels.push((
            format!(
                "{} ({}, t′_{{end}} = {t_end:.0}): {}",
                ps.name.replace('_', "\\_"),
                ps.note,
                ps.scene.parameters()
            ),
            series,
        ));
    }
    let heading = crate::plot::Heading {
        title: "Work-precision: time-averaged error against run time".into(),
        subtitle: vec![format!(
            "error of ω′ against the exact event-driven reference; points labelled by Δt′; \
             regularised steppers: ramp law, ε = {eps}; errors below 10⁻¹⁷ drawn at 10⁻¹⁷ (exact)"
        )],
    };
    crate::plot::work_precision(&out.join("precision.svg"), &heading, &panels, 1e-17)?;
    Ok(md)
}
