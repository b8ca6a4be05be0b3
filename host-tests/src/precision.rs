//! Error against run time: every stepper on a fixed set of scenes at time steps spanning four
//! decades, measured against the exact event-driven reference ([`crate::event_driven`]).
//!
//! For each run: the maximum over cylinders and steps of `|omega' - omega'_exact|`, its time
//! average (the mean over steps of the maximum over cylinders), the largest error of the time
//! at which a contact first locks (the stepper's lock time is the first zero crossing of the
//! contact's relative velocity, interpolated linearly within the step), the error at the end
//! of the run (steady state), and the run time of the stepping loop alone (median of repeats,
//! measured in this process).

// Index loops over the chain read like the equations (i-1, i, i+1); NaN-catching
// negated comparisons are deliberate.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use crate::event_driven::{self, ContactId, Trajectory};
use crate::sim::{build, LawChoice, Scene, StepperChoice, StepperKind};
use std::time::Instant;

/// One scene of the report.
#[derive(Clone, Debug)]
pub struct PrecisionScene {
    /// Short name.
    pub name: &'static str,
    /// What it shows, beside its parameters ([`Scene::parameters`]).
    pub note: &'static str,
    /// The scene (its `dt` and `steps` are set per run).
    pub scene: Scene,
    /// Length of the run `t'_end`.
    pub t_end: f64,
}

/// The fixed scene set.
pub fn scenes() -> Vec<PrecisionScene> {
    let mut fig5 = Scene::new(1, 0.4, 0.3, 4.0, 0.1, 1);
    fig5.omega0 = vec![-1.0];
    let mut fig8 = Scene::new(4, 0.4, 0.3, 1.58, 0.1, 1);
    fig8.amplitude = 0.2;
    fig8.angular_frequency = 0.2;
    let mut fig10 = Scene::new(8, 0.2, 0.2, 1.8, 0.1, 1);
    fig10.amplitude = 0.1;
    fig10.angular_frequency = 5e-3;
    let mut random = Scene::new(4, 0.4, 0.3, 1.6, 0.1, 1);
    random.noise = Some(crate::sim::Noise {
        sigma: 0.1,
        correlation_time: 5.0,
        seed: 3,
    });
    vec![
        PrecisionScene {
            name: "fig5",
            note: "spin-up from ω′ = −1",
            scene: fig5,
            t_end: 6.0,
        },
        PrecisionScene {
            name: "fig6",
            note: "counter-rotation",
            scene: Scene::new(2, 0.4, 0.3, 4.0, 0.1, 1),
            t_end: 15.0,
        },
        PrecisionScene {
            name: "fig7_1.4",
            note: "steady ++-+",
            scene: Scene::new(4, 0.4, 0.3, 1.4, 0.1, 1),
            t_end: 60.0,
        },
        PrecisionScene {
            name: "fig7_1.6",
            note: "steady +-+-",
            scene: Scene::new(4, 0.4, 0.3, 1.6, 0.1, 1),
            t_end: 60.0,
        },
        PrecisionScene {
            name: "fig8",
            note: "two periods",
            scene: fig8,
            t_end: 2.0 * std::f64::consts::TAU / 0.2,
        },
        PrecisionScene {
            name: "fig10",
            note: "one period",
            scene: fig10,
            t_end: std::f64::consts::TAU / 5e-3,
        },
        PrecisionScene {
            name: "random",
            note: "seed 3",
            scene: random,
            t_end: 60.0,
        },
        PrecisionScene {
            name: "L64",
            note: "long chain",
            scene: Scene::new(64, 0.05, 0.1, 10.0, 0.1, 1),
            t_end: 50.0,
        },
    ]
}

/// The steppers of the report (regularised ones with the ramp law and `eps`).
pub fn steppers(eps: f64) -> Vec<StepperChoice> {
    StepperKind::ALL
        .iter()
        .map(|k| k.with(LawChoice::Ramp, eps))
        .collect()
}
/// The time steps: 1 down to 1e-4 (four decades), or a shorter ladder.
pub fn time_steps(quick: bool) -> Vec<f64> {
    if quick {
        vec![0.3, 0.1, 0.03, 0.01, 0.003]
    } else {
        vec![1.0, 0.3, 0.1, 0.03, 0.01, 3e-3, 1e-3, 3e-4, 1e-4]
    }
}

/// The figures of one run.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Measurement {
    /// Scene name.
    pub scene: String,
    /// Stepper name.
    pub stepper: String,
    /// Time step.
    pub dt: f64,
    /// Steps.
    pub steps: u64,
    /// Median run time of the stepping loop (s).
    pub run_time: f64,
    /// Repeats behind the median.
    pub repeats: usize,
    /// Max over cylinders and steps of the error.
    pub err_max: f64,
    /// Time average of the max over cylinders.
    pub err_mean: f64,
    /// Largest lock-time error (infinite when a contact never locks in the run).
    pub lock_err: f64,
    /// Max over cylinders of the error at the end.
    pub end_err: f64,
    /// "ok" or the error that stopped the run.
    pub status: String,
}

/// Relative velocity of contact `id` (plane: `1 - omega'`).
fn contact_velocity(w: &[f64], id: ContactId) -> f64 {
    let l = w.len();
    match id {
        ContactId::Plane(i) => 1.0 - w[i - 1],
        ContactId::Contact(0) => w[0],
        ContactId::Contact(k) if k == l => w[l - 1],
        ContactId::Contact(k) => w[k - 1] + w[k],
    }
}

/// Runs `scene` with `stepper` at `dt` against the reference `exact`.
pub fn measure(
    ps: &PrecisionScene,
    exact: &Trajectory,
    stepper: StepperChoice,
    dt: f64,
    time_budget: f64,
) -> Measurement {
    // The run covers round(t_end / dt) steps, which may end up to dt / 2 past t_end: the
    // reference is integrated beyond t_end by the largest step (see `report`).
    let steps = (ps.t_end / dt).round() as u64;
    let t_end = steps as f64 * dt;
    let mut scene = ps.scene.clone().with_stepper(stepper);
    scene.dt = dt;
    scene.steps = steps;
    let mut m = Measurement {
        scene: ps.name.to_string(),
        stepper: stepper.name().to_string(),
        dt,
        steps,
        run_time: f64::NAN,
        repeats: 0,
        err_max: f64::NAN,
        err_mean: f64::NAN,
        lock_err: f64::NAN,
        end_err: f64::NAN,
        status: "ok".into(),
    };
    // Errors, with lock detection.
    let mut chain = match build(&scene) {
        Ok(c) => c,
        Err(e) => {
            m.status = e.to_string();
            return m;
        }
    };
    let locks = &exact.locks;
    let mut first_lock: Vec<Option<f64>> = vec![None; locks.len()];
    // A regularised law never locks exactly: it locks when |v_rel| enters its band eps.
    let band = match stepper {
        StepperChoice::Regularized { epsilon, .. }
        | StepperChoice::RegularizedImplicit { epsilon, .. } => epsilon,
        _ => 0.0,
    };
    let mut slope: Vec<f64> = vec![0.0; locks.len()];
    let mut prev_u: Vec<f64> = locks
        .iter()
        .map(|(id, _)| contact_velocity(chain.omega(), *id))
        .collect();
    // A contact is watched for its first lock once it has moved (|v_rel| above the band);
    // locks at t' = 0 are initial states, not events, and are left out.
    let mut armed: Vec<bool> = prev_u.iter().map(|u| u.abs() > band).collect();
    let (mut emax, mut esum) = (0.0f64, 0.0f64);
    let mut end_err = 0.0;
    for n in 1..=steps {
        if let Err(e) = chain.step(None) {
            m.status = e.to_string();
            return m;
        }
        let t = n as f64 * dt;
        let w = chain.omega();
        let we = exact.omega_at(t);
        let e = w
            .iter()
            .zip(&we)
            .fold(0.0f64, |s, (a, b)| s.max((a - b).abs()));
        emax = emax.max(e);
        esum += e;
        end_err = e;
        for (k, (id, _)) in locks.iter().enumerate() {
            if first_lock[k].is_some() {
                continue;
            }
            let u = contact_velocity(w, *id);
            let u0 = prev_u[k];
            if !armed[k] {
                armed[k] = u.abs() > band;
                slope[k] = (u - u0) / dt;
                prev_u[k] = u;
                continue;
            }
            if u.abs() <= band || (u0 != 0.0 && u.signum() != u0.signum()) {
                // Within the step where it locks: where the last step's slope reaches the
                // band (a stuck end state says nothing about where in the step it stuck),
                // else the linear interpolation of the crossing.
                let reach = if u.abs() <= band && slope[k] * u0 < 0.0 {
                    ((u0.abs() - band) / slope[k].abs()).clamp(0.0, dt)
                } else if u0 != u {
                    (dt * (u0.abs() - band) / (u0 - u).abs()).clamp(0.0, dt)
                } else {
                    dt
                };
                first_lock[k] = Some(t - dt + reach);
            }
            slope[k] = (u - u0) / dt;
            prev_u[k] = u;
        }
    }
    m.err_max = emax;
    m.err_mean = if steps > 0 { esum / steps as f64 } else { 0.0 };
    m.end_err = end_err;
    m.lock_err = locks
        .iter()
        .zip(&first_lock)
        .filter(|((_, te), _)| *te > 0.0 && *te <= t_end.min(exact.end()))
        .map(|((_, te), ts)| ts.map_or(f64::INFINITY, |ts| (ts - te).abs()))
        .fold(0.0, f64::max);
    // Run time of the stepping loop alone: median of repeats within the budget.
    let mut times = Vec::new();
    loop {
        let mut chain = build(&scene).expect("built above");
        let start = Instant::now();
        for _ in 0..steps {
            if chain.step(None).is_err() {
                break;
            }
        }
        times.push(start.elapsed().as_secs_f64());
        let spent: f64 = times.iter().sum();
        if times.len() >= 5 || spent > time_budget {
            break;
        }
    }
    times.sort_by(f64::total_cmp);
    m.repeats = times.len();
    m.run_time = times[times.len() / 2];
    m
}

/// How many runs [`report`] makes (for a progress bar).
pub fn run_count(quick: bool, eps: f64) -> usize {
    scenes().len() * steppers(eps).len() * time_steps(quick).len()
}

/// The whole report: measurements of every scene, stepper and time step.
pub fn report(quick: bool, eps: f64, mut progress: impl FnMut(&str)) -> Vec<Measurement> {
    let mut out = Vec::new();
    let budget = if quick { 0.2 } else { 2.0 };
    let dt_max = time_steps(quick).into_iter().fold(0.0, f64::max);
    for ps in scenes() {
        let exact = event_driven::integrate(&ps.scene, ps.t_end + dt_max);
        progress(&format!(
            "{}: exact reference, {} events, {}",
            ps.name,
            exact.events,
            match &exact.outcome {
                Ok(()) => "admissible throughout".to_string(),
                Err(e) => e.to_string(),
            }
        ));
        for st in steppers(eps) {
            for &dt in &time_steps(quick) {
                let m = measure(&ps, &exact, st, dt, budget);
                progress(&format!(
                    "  {} dt {dt:e}: err_mean {:.3e} in {:.3e} s ({})",
                    m.stepper, m.err_mean, m.run_time, m.status
                ));
                out.push(m);
            }
        }
    }
    out
}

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
fn short_status(status: &str) -> String {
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

fn fmt(x: f64) -> String {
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
pub enum ReportError {
    /// A file (or the output directory).
    #[error(transparent)]
    File(#[from] crate::files::FileError),
    /// A measurement could not be serialised.
    #[error("precision.csv: {0}")]
    Csv(#[from] csv::Error),
    /// The figure.
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
}

/// Writes `precision.csv`, `precision.md` and `precision.svg` into `out` (each atomically).
pub fn write(out: &std::path::Path, ms: &[Measurement], eps: f64) -> Result<String, ReportError> {
    use crate::files::{write_atomic, FileError};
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
    for ps in scenes() {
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
