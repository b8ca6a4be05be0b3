//! The runs of the comparison, as every engine reports them (`<engine>.json`, the format of
//! `peers/common.py`): `omega'` (units of `v_p / R`) at the case's sample times, the wall
//! forces `N_0`, `N_L` (m g) of the last step, and the wall-clock seconds per step; and
//! rollchain's own steppers run on the same cases and samples in this process.

use super::cases::{cases, CaseFile, PeerCase, SpeedScene};
use crate::run::{build, Drive, DynChain, LawChoice, Scene, StepperKind};
use rollchain::Control;
use std::time::Instant;

/// One engine's file.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct EngineFile {
    /// Engine name.
    pub peer: String,
    /// Its version.
    pub version: String,
    /// What runs the step loop (a Python loop over the engine's step, or native).
    #[serde(rename = "loop")]
    pub step_loop: String,
    /// Setting name -> what it sets.
    pub settings: std::collections::BTreeMap<String, String>,
    /// Every run.
    pub runs: Vec<Run>,
    /// Time per step on the speed scene.
    pub speed: Vec<SpeedRow>,
    /// Cases the engine cannot express.
    #[serde(default)]
    pub unsupported: Vec<String>,
}

/// One run of one case.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Run {
    /// Case name.
    pub case: String,
    /// Setting (an engine's "default" or "accurate"; rollchain's stepper).
    pub setting: String,
    /// Time step.
    pub dt: f64,
    /// Steps taken.
    pub steps: u64,
    /// "ok" or the engine's error.
    pub status: String,
    /// `omega'` at every sample.
    pub omega: Vec<Vec<f64>>,
    /// `N_0` of the last step.
    pub n0: Option<f64>,
    /// `N_L` of the last step.
    pub nl: Option<f64>,
    /// Wall-clock seconds per step.
    pub seconds_per_step: Option<f64>,
    /// The forces of the step that ends at each sample after the first (contacts `k =
    /// 0..=L`, cylinders `i = 1..=L`, the paper's signs: [`super::balance`]), with `accel` the
    /// step's `(omega'(t + dt) - omega'(t)) / dt`; empty where the engine reports none (and
    /// for rollchain, whose stick-capturing step holds several force states, one per piece
    /// between its events: the kernel's own tests check Eqs. (8)-(10) at every solve).
    #[serde(default)]
    pub forces: Vec<SampleForces>,
}

/// The forces of one sampled step as an engine reports them.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct SampleForces {
    /// The paper's forces and `d omega' / d t'`.
    #[serde(flatten)]
    pub forces: crate::run::DynForces,
    /// Each cylinder's translational acceleration `[d v'_x / d t', d v'_y / d t']` of the
    /// step (units of g; empty where the engine reports none): [`super::balance::momentum`].
    #[serde(default)]
    pub translation: Vec<[f64; 2]>,
}

/// Time per step of the speed scene at one length.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct SpeedRow {
    /// `L`.
    pub cylinders: usize,
    /// Setting.
    pub setting: String,
    /// Time step.
    pub dt: f64,
    /// Timed steps.
    pub steps: u64,
    /// Seconds per step.
    pub seconds_per_step: Option<f64>,
    /// Seconds per step in the engine's own loop of steps, where it has one (MuJoCo's
    /// `mj_step` with `nstep`).
    #[serde(default)]
    pub native_steps: Option<f64>,
    /// Seconds per step of the Python loop alone, with one trivial call into the engine.
    #[serde(default)]
    pub loop_only: Option<f64>,
    /// "ok" or the engine's error.
    pub status: String,
}

/// rollchain's steppers as the comparison runs them (the regularised ones with the ramp law
/// at `eps = 1e-3`, the precision report's default).
fn stepper_choices() -> Vec<crate::run::StepperChoice> {
    StepperKind::ALL
        .iter()
        .map(|k| k.with(LawChoice::Ramp, 1e-3))
        .collect()
}

/// Seconds per step of `steps` steps of `scene` from a fresh chain: the median of up to five
/// timed passes within `budget` seconds (a pass that fails is not timed).
fn seconds_per_step(scene: &Scene, warmup: u64, steps: u64, budget: f64) -> Option<f64> {
    let mut times = Vec::new();
    while times.len() < 5 && times.iter().sum::<f64>() < budget {
        let mut chain = build(scene).ok()?;
        for _ in 0..warmup {
            chain.step(None).ok()?;
        }
        let start = Instant::now();
        for _ in 0..steps {
            chain.step(None).ok()?;
        }
        times.push(start.elapsed().as_secs_f64() / steps.max(1) as f64);
    }
    times.sort_by(f64::total_cmp);
    times.get(times.len() / 2).copied()
}

/// One case with one of rollchain's steppers at `dt` (untimed: [`rollchain_runs`] times it).
pub fn run_case(c: &PeerCase, stepper: crate::run::StepperChoice, dt: f64) -> Run {
    let stride = (c.sample_every / dt).round() as u64;
    let samples = (c.t_end / c.sample_every).round() as u64;
    let mut scene = c.scene.clone().with_stepper(stepper);
    scene.dt = dt;
    let mut run = Run {
        case: c.name.into(),
        setting: stepper.name().into(),
        dt,
        steps: stride * samples,
        status: "ok".into(),
        omega: Vec::new(),
        n0: None,
        nl: None,
        seconds_per_step: None,
        forces: Vec::new(),
    };
    let mut chain: Box<dyn DynChain> = match build(&scene) {
        Ok(ch) => ch,
        Err(e) => {
            run.status = e.to_string();
            return run;
        }
    };
    run.omega.push(chain.omega().to_vec());
    let mut forces = Default::default();
    for n in 1..=run.steps {
        if let Err(e) = chain.step(Some(&mut forces)) {
            run.status = e.to_string();
            return run;
        }
        if n % stride == 0 {
            run.omega.push(chain.omega().to_vec());
        }
    }
    run.n0 = forces.normal.first().copied();
    run.nl = forces.normal.last().copied();
    run
}

/// The speed scene with one of rollchain's steppers.
fn speed_rows(sp: &SpeedScene, stepper: crate::run::StepperChoice) -> Vec<SpeedRow> {
    sp.cylinders
        .iter()
        .zip(&sp.compressions)
        .map(|(&l, &c)| {
            let mut s = Scene::new(
                l,
                rollchain::Friction {
                    mu: sp.scene.mu,
                    mu_plane: sp.scene.mu_plane,
                },
                Drive::Constant { mean: c },
                sp.dt,
                sp.steps,
            )
            .with_stepper(stepper);
            s.mu_wall = sp.scene.mu_wall;
            s.control = Control::Left;
            let t = seconds_per_step(&s, sp.warmup, sp.steps, 0.5);
            // why it cannot run: the first step's error
            let status = match t {
                Some(_) => "ok".into(),
                None => build(&s)
                    .map_err(|e| e.to_string())
                    .and_then(|mut ch| ch.step(None).map_err(|e| e.to_string()))
                    .err()
                    .unwrap_or_else(|| "failed".into()),
            };
            SpeedRow {
                cylinders: l,
                setting: stepper.name().into(),
                dt: sp.dt,
                steps: sp.steps,
                seconds_per_step: t,
                native_steps: None,
                loop_only: None,
                status,
            }
        })
        .collect()
}

/// rollchain's steppers on every case of `file` at its time steps and on its speed scene, in
/// this process.
pub fn rollchain_runs(file: &CaseFile, mut progress: impl FnMut(&str)) -> EngineFile {
    let mut runs = Vec::new();
    let known = cases(false);
    for rec in &file.cases {
        let Some(c) = known.iter().find(|c| c.name == rec.name) else {
            progress(&format!("rollchain: unknown case {}", rec.name));
            continue;
        };
        let mut c = c.clone();
        c.time_steps.clone_from(&rec.time_steps);
        for st in stepper_choices() {
            for &dt in &c.time_steps {
                let mut r = run_case(&c, st, dt);
                if r.status == "ok" {
                    let mut scene = c.scene.clone().with_stepper(st);
                    scene.dt = dt;
                    r.seconds_per_step = seconds_per_step(&scene, 0, r.steps, 0.5);
                }
                progress(&format!(
                    "rollchain {} {} dt {dt}: {}",
                    c.name, r.setting, r.status
                ));
                runs.push(r);
            }
        }
    }
    let speed = stepper_choices()
        .into_iter()
        .flat_map(|st| speed_rows(&file.speed, st))
        .collect();
    EngineFile {
        peer: "rollchain".into(),
        version: env!("CARGO_PKG_VERSION").into(),
        step_loop: "native (Rust), behind a trait object of run-time length".into(),
        settings: stepper_choices()
            .iter()
            .map(|s| (s.name().to_string(), "the stepper".to_string()))
            .collect(),
        runs,
        speed,
        unsupported: Vec::new(),
    }
}
