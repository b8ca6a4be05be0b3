//! One row per run of the comparison: its errors of `omega'` (units of `v_p / R`) against the
//! case's exact samples, the control's residual and the balance of its forces (m g,
//! [`super::balance`]), its time per step.

use super::balance::{balance, momentum, Balance, Cones};
use super::cases::{CaseFile, CaseRecord};
use super::runs::{EngineFile, Run};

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
