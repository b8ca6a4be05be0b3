//! The comparison's table and figure: every run's errors against the case's exact samples
//! (module docs of [`super`]), `peers.csv` (one row per run), `peers.md` (accuracy per case,
//! speed per length, each engine's settings) and the work-precision figure `peers.svg`
//! (time-averaged error against the run time to `t'_end`, one panel per case).

use super::balance::{balance, momentum, Balance, Cones};
use super::cases::{CaseFile, CaseRecord};
use super::runs::{EngineFile, Run};
use crate::plot::{Heading, Marker, Series};
use crate::run::files::{write_atomic, FileError};
use std::path::Path;

/// One run's figures.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Row {
    /// Engine.
    pub engine: String,
    /// Setting or stepper.
    pub setting: String,
    /// Case.
    pub case: String,
    /// Time step.
    pub dt: f64,
    /// Steps.
    pub steps: u64,
    /// "ok" or the failure.
    pub status: String,
    /// Max over samples of `e`.
    pub err_max: f64,
    /// Mean over samples of `e`.
    pub err_mean: f64,
    /// `e` at `t'_end`.
    pub err_end: f64,
    /// `max - min` of the signed error of each cylinder over the last quarter of the samples
    /// (the largest over cylinders): a creeping or chattering lock.
    pub drift: f64,
    /// `N_0` of the last step (m g).
    pub n0: f64,
    /// `N_L` of the last step (m g).
    pub nl: f64,
    /// The control's residual at the end, `|N_0 + N_L - C|` (total control) or `|N_0 - C|`
    /// (left control), m g.
    pub control_err: f64,
    /// The largest residual of Eqs. (8)-(10) over the cylinders and the samples (m g;
    /// [`super::balance`]); NaN where the engine reports no forces.
    pub balance_err: f64,
    /// The same at `t'_end` alone (the last step's forces): a transient spent, or not.
    pub balance_end: f64,
    /// The largest excess of a force read back over its Coulomb cone (m g).
    pub cone_excess: f64,
    /// The largest residual of the forces in the engine's own equations of translation, with
    /// the cylinders' accelerations (m g; [`super::balance::momentum`]); NaN
    /// where the engine reports no accelerations.
    pub momentum_err: f64,
    /// Seconds per step.
    pub seconds_per_step: f64,
    /// Run time to `t'_end` (s): seconds per step times steps.
    pub run_time: f64,
}

/// The errors of `run` against `case`'s exact samples.
pub fn row(engine: &str, run: &Run, case: &CaseRecord) -> Row {
    let nan = f64::NAN;
    let mut r = Row {
        engine: engine.into(),
        setting: run.setting.clone(),
        case: run.case.clone(),
        dt: run.dt,
        steps: run.steps,
        status: run.status.clone(),
        err_max: nan,
        err_mean: nan,
        err_end: nan,
        drift: nan,
        n0: run.n0.unwrap_or(nan),
        nl: run.nl.unwrap_or(nan),
        control_err: nan,
        balance_err: nan,
        balance_end: nan,
        cone_excess: nan,
        momentum_err: nan,
        seconds_per_step: run.seconds_per_step.unwrap_or(nan),
        run_time: run.seconds_per_step.unwrap_or(nan) * run.steps as f64,
    };
    if run.status != "ok" {
        return r;
    }
    if run.omega.len() != case.omega.len() {
        r.status = format!(
            "{} samples where the case has {}",
            run.omega.len(),
            case.omega.len()
        );
        return r;
    }
    let signed: Vec<Vec<f64>> = run
        .omega
        .iter()
        .zip(&case.omega)
        .map(|(w, we)| w.iter().zip(we).map(|(a, b)| a - b).collect())
        .collect();
    let e: Vec<f64> = signed
        .iter()
        .map(|d| d.iter().fold(0.0f64, |m, x| m.max(x.abs())))
        .collect();
    r.err_max = e.iter().copied().fold(0.0, f64::max);
    r.err_mean = e.iter().sum::<f64>() / e.len() as f64;
    r.err_end = *e.last().unwrap_or(&nan);
    let tail = &signed[signed.len() - signed.len().div_ceil(4)..];
    r.drift = (0..case.chain.cylinders)
        .map(|i| {
            let (lo, hi) = tail
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), d| {
                    (lo.min(d[i]), hi.max(d[i]))
                });
            hi - lo
        })
        .fold(0.0, f64::max);
    let c = case.chain.compression;
    r.control_err = if case.chain.control == "total" {
        (r.n0 + r.nl - c).abs()
    } else {
        (r.n0 - c).abs()
    };
    if let Some((worst, end)) = balance_of(run, case) {
        (r.balance_err, r.balance_end, r.cone_excess) = (worst.equations(), end, worst.cone);
    }
    r.momentum_err = momentum_of(run, case).unwrap_or(nan);
    r
}

/// The worst balance of `run`'s forces over its samples and the residual of Eqs. (8)-(10)
/// at the last one (None where it reports none, or forces of another length than the
/// case's chain).
fn balance_of(run: &Run, case: &CaseRecord) -> Option<(Balance, f64)> {
    let cones = Cones {
        mu: case.chain.mu,
        mu_plane: case.chain.mu_plane,
        mu_wall: case.chain.mu_wall,
    };
    let mut worst: Option<Balance> = None;
    let mut end = f64::NAN;
    for f in &run.forces {
        let b = balance(&f.forces, case.chain.cylinders, cones).ok()?;
        worst = Some(worst.map_or(b, |w| w.worst(b)));
        end = b.equations();
    }
    worst.map(|w| (w, end))
}

/// The worst residual of `run`'s forces in the engine's own equations of translation over its
/// samples (None where a sample has no translational accelerations).
fn momentum_of(run: &Run, case: &CaseRecord) -> Option<f64> {
    let mut worst: Option<f64> = None;
    for f in &run.forces {
        let m = momentum(&f.forces, &f.translation, case.chain.cylinders).ok()?;
        worst = Some(match worst {
            Some(w) if w.is_nan() || m.is_nan() => f64::NAN,
            Some(w) => w.max(m),
            None => m,
        });
    }
    worst
}

/// Every run of every engine, against the cases of `file`.
pub fn rows(file: &CaseFile, engines: &[EngineFile]) -> Vec<Row> {
    let mut out = Vec::new();
    for eng in engines {
        for run in &eng.runs {
            if let Some(c) = file.cases.iter().find(|c| c.name == run.case) {
                out.push(row(&eng.peer, run, c));
            }
        }
    }
    out
}

/// A number as the tables print it.
fn fmt(x: f64) -> String {
    if x.is_nan() {
        "-".into()
    } else if x == 0.0 {
        "0".into()
    } else {
        format!("{x:.1e}")
    }
}

/// A run's status in a table cell (the precision report's short words for rollchain's
/// errors; an engine's own status cut to 32 characters).
fn short(status: &str) -> String {
    crate::studies::precision::short_status(status)
        .chars()
        .take(32)
        .collect()
}

/// A figure of a run, by name, for the tables.
type Column<'a> = (&'a str, &'a dyn Fn(&Row) -> f64);

/// A table with one row per case, engine and setting: the mean error at each time step where
/// `per_dt`, then `cols` at the case's finest time step.
fn case_table(file: &CaseFile, rows: &[Row], per_dt: bool, cols: &[Column]) -> String {
    let dts: Vec<f64> = match file.cases.first() {
        Some(c) if per_dt => c.time_steps.clone(),
        _ => vec![],
    };
    let mut s = String::from("| case | engine | setting |");
    for dt in &dts {
        s.push_str(&format!(" mean err, Δt′ = {dt} |"));
    }
    for (name, _) in cols {
        s.push_str(&format!(" {name} |"));
    }
    s.push_str("\n|---|---|---|");
    s.push_str(&"---|".repeat(dts.len() + cols.len()));
    s.push('\n');
    for c in &file.cases {
        let mut keys: Vec<(&str, &str)> = Vec::new();
        for r in rows.iter().filter(|r| r.case == c.name) {
            if !keys.contains(&(r.engine.as_str(), r.setting.as_str())) {
                keys.push((&r.engine, &r.setting));
            }
        }
        for (engine, setting) in keys {
            let at = |dt: f64| {
                rows.iter().find(|r| {
                    r.case == c.name && r.engine == engine && r.setting == setting && r.dt == dt
                })
            };
            let cell = |r: Option<&Row>, f: &dyn Fn(&Row) -> f64| match r {
                Some(r) if r.status == "ok" => fmt(f(r)),
                Some(r) => short(&r.status),
                None => "-".into(),
            };
            s.push_str(&format!("| {} | {engine} | {setting} |", c.name));
            for &dt in &dts {
                s.push_str(&format!(" {} |", cell(at(dt), &|r| r.err_mean)));
            }
            let fine = at(c.time_steps.last().copied().unwrap_or(f64::NAN));
            for (_, f) in cols {
                s.push_str(&format!(" {} |", cell(fine, f)));
            }
            s.push('\n');
        }
    }
    s
}

/// The accuracy table: per case, engine and setting, the mean error at each time step, and at
/// the case's finest one the end error, the drift and the seconds per step.
pub fn accuracy_table(file: &CaseFile, rows: &[Row]) -> String {
    case_table(
        file,
        rows,
        true,
        &[
            ("end err", &|r| r.err_end),
            ("drift", &|r| r.drift),
            ("µs / step", &|r| r.seconds_per_step * 1e6),
        ],
    )
}

/// The forces table: per case, engine and setting at the case's finest time step, the
/// control's residual and `N_0`, the residuals of Eqs. (8)-(10) over the samples and at
/// `t'_end`, the residual in the engine's own equations of translation and the cone excess.
pub fn forces_table(file: &CaseFile, rows: &[Row]) -> String {
    case_table(
        file,
        rows,
        false,
        &[
            ("control err", &|r| r.control_err),
            ("N_0", &|r| r.n0),
            ("Eqs. (8)-(10) err, max", &|r| r.balance_err),
            ("at t′_end", &|r| r.balance_end),
            ("own translation err", &|r| r.momentum_err),
            ("cone excess", &|r| r.cone_excess),
        ],
    )
}

/// The summary: per engine and setting, the mean error at `dt' = 0.01` on a few cases (the
/// event cases' worst), and the microseconds per step of the speed scene at the shortest and
/// longest chain but one (`L = 4`, `L = 64`).
pub fn summary_table(file: &CaseFile, rows: &[Row], engines: &[EngineFile]) -> String {
    let cols = ["fig5", "fig7_1.4", "fig7_left", "L8_wall", "events", "L64"];
    let mut s = String::from("| engine | setting |");
    for c in cols {
        s.push_str(&format!(
            " {} |",
            if c == "events" { "events (worst)" } else { c }
        ));
    }
    s.push_str(" µs / step, L = 4 | µs / step, L = 64 |\n|---|---|");
    s.push_str(&"---:|".repeat(cols.len() + 2));
    s.push('\n');
    let dt = 0.01;
    for eng in engines {
        let mut settings: Vec<&str> = Vec::new();
        for r in rows.iter().filter(|r| r.engine == eng.peer) {
            if !settings.contains(&r.setting.as_str()) {
                settings.push(&r.setting);
            }
        }
        for st in settings {
            s.push_str(&format!("| {} | {st} |", eng.peer));
            for c in cols {
                let picked: Vec<&Row> = rows
                    .iter()
                    .filter(|r| r.engine == eng.peer && r.setting == st && r.dt == dt)
                    .filter(|r| {
                        if c == "events" {
                            r.case.starts_with("events")
                        } else {
                            r.case == c
                        }
                    })
                    .collect();
                let present = file
                    .cases
                    .iter()
                    .any(|k| k.name == c || (c == "events" && k.name.starts_with("events")));
                let cell = if !present || picked.is_empty() {
                    "-".to_string()
                } else if let Some(bad) = picked.iter().find(|r| r.status != "ok") {
                    short(&bad.status)
                } else {
                    fmt(picked.iter().map(|r| r.err_mean).fold(0.0, f64::max))
                };
                s.push_str(&format!(" {cell} |"));
            }
            for l in [4, 64] {
                let r = eng
                    .speed
                    .iter()
                    .find(|r| r.setting == st && r.cylinders == l);
                let cell = match r {
                    Some(r) if r.status == "ok" => r
                        .seconds_per_step
                        .map_or("-".into(), |t| format!("{:.3}", t * 1e6)),
                    Some(r) => short(&r.status),
                    None => "-".into(),
                };
                s.push_str(&format!(" {cell} |"));
            }
            s.push('\n');
        }
    }
    s
}

/// The speed table: microseconds per step of the speed scene at each length.
pub fn speed_table(file: &CaseFile, engines: &[EngineFile]) -> String {
    let ls = &file.speed.cylinders;
    let mut s = String::from("| engine | setting | step loop |");
    for l in ls {
        s.push_str(&format!(" L = {l} |"));
    }
    s.push_str("\n|---|---|---|");
    s.push_str(&"---:|".repeat(ls.len()));
    s.push('\n');
    for eng in engines {
        let mut settings: Vec<&str> = Vec::new();
        for r in &eng.speed {
            if !settings.contains(&r.setting.as_str()) {
                settings.push(&r.setting);
            }
        }
        for st in settings {
            s.push_str(&format!("| {} | {st} | {} |", eng.peer, eng.step_loop));
            for &l in ls {
                let r = eng
                    .speed
                    .iter()
                    .find(|r| r.setting == st && r.cylinders == l);
                let us = |t: Option<f64>| t.map_or("-".into(), |t| format!("{:.3}", t * 1e6));
                let cell = match r {
                    Some(r) if r.status == "ok" => match (r.native_steps, r.loop_only) {
                        (Some(n), _) => {
                            format!("{} ({} own loop)", us(r.seconds_per_step), us(Some(n)))
                        }
                        (_, Some(p)) => {
                            format!("{} ({} loop alone)", us(r.seconds_per_step), us(Some(p)))
                        }
                        _ => us(r.seconds_per_step),
                    },
                    Some(r) => short(&r.status),
                    None => "-".into(),
                };
                s.push_str(&format!(" {cell} |"));
            }
            s.push('\n');
        }
    }
    s
}

/// The settings of every engine, and the cases it leaves out.
pub fn settings_list(engines: &[EngineFile]) -> String {
    let mut s = String::new();
    for eng in engines {
        s.push_str(&format!(
            "- **{}** {} ({}):\n",
            eng.peer, eng.version, eng.step_loop
        ));
        for (name, what) in &eng.settings {
            s.push_str(&format!("  - `{name}`: {what}\n"));
        }
        if !eng.unsupported.is_empty() {
            s.push_str(&format!(
                "  - cases it cannot express: {}\n",
                eng.unsupported.join(", ")
            ));
        }
    }
    s
}

/// The marker of an engine in the figure.
fn marker(engine: &str) -> Marker {
    match engine {
        "rollchain" => Marker::Circle,
        "siconos" => Marker::Square,
        "rapier" => Marker::Triangle,
        _ => Marker::Diamond,
    }
}

/// The work-precision figure (module docs): one panel per case, one series per engine and
/// setting, its points labelled by `dt'`.
pub fn figure(path: &Path, file: &CaseFile, rows: &[Row]) -> Result<(), crate::plot::PlotError> {
    let mut keys: Vec<(String, String)> = Vec::new();
    for r in rows {
        let k = (r.engine.clone(), r.setting.clone());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    let mut panels = Vec::new();
    for c in &file.cases {
        let mut series = Vec::new();
        for (k, (engine, setting)) in keys.iter().enumerate() {
            // rollchain's steppers in the first four colours; a peer's setting in black
            // (default) or orange (accurate), its engine told by the marker
            let style = match (engine.as_str(), setting.as_str()) {
                ("rollchain", _) => k,
                (_, "default") => 6,
                _ => 5,
            };
            let runs: Vec<&Row> = rows
                .iter()
                .filter(|r| r.case == c.name && &r.engine == engine && &r.setting == setting)
                .filter(|r| r.status == "ok" && r.run_time > 0.0 && r.err_mean.is_finite())
                .collect();
            if runs.is_empty() {
                continue;
            }
            let mut s = Series::new(
                format!("{engine} {setting}"),
                runs.iter().map(|r| (r.run_time, r.err_mean)).collect(),
                style,
            );
            s.marker = marker(engine);
            s.notes = runs.iter().map(|r| format!("{}", r.dt)).collect();
            series.push(s);
        }
        panels.push((
            format!(
                "{} ({}; t′_{{end}} = {:.0}): L = {}, μ = {}, μ′ = {}, μ″ = {}, {} = {}",
                c.name.replace('_', "\\_"),
                c.note,
                c.t_end,
                c.chain.cylinders,
                c.chain.mu,
                c.chain.mu_plane,
                c.chain.mu_wall,
                if c.chain.control == "total" {
                    "N_0 + N_L"
                } else {
                    "N_0"
                },
                c.chain.compression
            ),
            series,
        ));
    }
    let heading = Heading {
        title: "Peers: time-averaged error of ω′ against the run time to t′_{end}".into(),
        subtitle: vec![
            "error against the exact event-driven reference, sampled every 0.1 t′; points \
             labelled by Δt′; run time = wall-clock time per step × steps (one machine, one run); \
             errors below 10⁻¹⁷ drawn at 10⁻¹⁷"
                .into(),
        ],
    };
    crate::plot::work_precision(path, &heading, &panels, 1e-17)
}

/// The report could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PeersError {
    /// A file.
    #[error(transparent)]
    File(#[from] FileError),
    /// A JSON file that does not parse.
    #[error("{path}: {source}")]
    Json {
        /// The file.
        path: String,
        /// Why.
        source: serde_json::Error,
    },
    /// The CSV.
    #[error("peers.csv: {0}")]
    Csv(#[from] csv::Error),
    /// The figure.
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
}

/// Reads a JSON file.
pub fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, PeersError> {
    let bytes = std::fs::read(path).map_err(|e| FileError::new(path, e))?;
    serde_json::from_slice(&bytes).map_err(|source| PeersError::Json {
        path: path.display().to_string(),
        source,
    })
}

/// What the summary table holds.
const SUMMARY: &str = "Mean error of ω′ (units of v_p / R) over the samples at Δt′ = 0.01 (the \
     worst of the four event cases), '-' where the engine cannot express the case (rapier: \
     total control); microseconds per step of the speed scene.";

/// What the accuracy table holds.
const ACCURACY: &str = "Mean error of ω′ (units of v_p / R) over the samples at each Δt′; at \
     the case's finest Δt′ the error at t′_end, the drift of the error over the last quarter of \
     the run (a lock that creeps or chatters) and the time per step.";

/// What the forces table holds.
const FORCES: &str = "At each case's finest Δt′, in the forces each engine reports for the \
     step that ends at each sample (m g): the control's residual at t′_end, |N_0 + N_L − C| or \
     |N_0 − C|, and N_0 (where stuck contacts make the chain hyperstatic the forces are not \
     unique, so N_0 may differ between engines that are all right); the largest residual of \
     the paper's per-cylinder balance, Eqs. (8)-(10), over the samples and at t′_end (a sign, \
     inertia or lever arm that is not the paper's shows as a residual of order one, a cylinder \
     that moves off its place as a residual of (8) or (9)); the largest residual of the same \
     forces in the engine's own equations of translation, (8) and (9) with each cylinder's \
     acceleration (round-off where the forces are read back right, whatever the chain does); \
     the largest excess of a force over its Coulomb cone. '-' for rollchain, whose step holds \
     one force state per piece between its events (its own tests check Eqs. (8)-(10) at every \
     solve).";

/// What the speed table holds (after the scene).
const SPEED: &str = "for a Python loop, in brackets, the same steps in the engine's own loop \
     (MuJoCo's `mj_step` with `nstep`) or the loop alone with one trivial call into the engine \
     a step (Siconos).";

/// Writes `peers.csv`, `peers.md` and `peers.svg` into `out` (each atomically); returns the
/// markdown.
pub fn write(out: &Path, file: &CaseFile, engines: &[EngineFile]) -> Result<String, PeersError> {
    std::fs::create_dir_all(out).map_err(|e| FileError::new(out, e))?;
    let rows = rows(file, engines);
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in &rows {
        w.serialize(r)?;
    }
    let csv = w
        .into_inner()
        .map_err(|e| csv::Error::from(e.into_error()))?;
    write_atomic(&out.join("peers.csv"), &csv)?;
    let md = format!(
        "## Summary\n\n{SUMMARY}\n\n{}\n## Accuracy\n\n{ACCURACY}\n\n{}\n## Forces\n\n\
         {FORCES}\n\n{}\n## Speed\n\nMicroseconds per step of the speed scene (the bench scene \
         of `rollchain bench` under left control: μ = {}, μ′ = {}, N_0 = 0.02 L + 0.5, from \
         rest, Δt′ = {}, {} steps after {}); {SPEED}\n\n{}\n## Settings\n\n{}",
        summary_table(file, &rows, engines),
        accuracy_table(file, &rows),
        forces_table(file, &rows),
        file.speed.scene.mu,
        file.speed.scene.mu_plane,
        file.speed.dt,
        file.speed.steps,
        file.speed.warmup,
        speed_table(file, engines),
        settings_list(engines)
    );
    write_atomic(&out.join("peers.md"), md.as_bytes())?;
    figure(&out.join("peers.svg"), file, &rows)?;
    Ok(md)
}
