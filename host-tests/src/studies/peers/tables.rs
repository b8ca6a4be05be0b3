//! The comparison's tables (markdown): the summary (mean error at `dt' = 0.01` on six cases
//! and the time per step at `L = 4` and 64), the accuracy per case (mean error of `omega'`,
//! units of `v_p / R`, at every `dt'`), the forces read back (m g) and the speed per length
//! (microseconds per step), each with the sentence that says what it holds, and each
//! engine's settings.

use super::cases::CaseFile;
use super::rows::Row;
use super::runs::EngineFile;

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

/// What the summary table holds.
pub(super) const SUMMARY: &str =
    "Mean error of ω′ (units of v_p / R) over the samples at Δt′ = 0.01 (the \
     worst of the four event cases), '-' where the engine cannot express the case (rapier: \
     total control); microseconds per step of the speed scene.";

/// What the accuracy table holds.
pub(super) const ACCURACY: &str =
    "Mean error of ω′ (units of v_p / R) over the samples at each Δt′; at \
     the case's finest Δt′ the error at t′_end, the drift of the error over the last quarter of \
     the run (a lock that creeps or chatters) and the time per step.";

/// What the forces table holds.
pub(super) const FORCES: &str =
    "At each case's finest Δt′, in the forces each engine reports for the \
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
pub(super) const SPEED: &str =
    "for a Python loop, in brackets, the same steps in the engine's own loop \
     (MuJoCo's `mj_step` with `nstep`) or the loop alone with one trivial call into the engine \
     a step (Siconos).";
