//! The report's problems (the paper's set-ups and harder chains, each with its run length
//! `t'_end` in units of `v_p / g`), its steppers and its ladder of time steps `dt'`.

use crate::run::{Drive, LawChoice, Scene, StepperChoice, StepperKind};
use rollchain::Friction;

/// One problem of the report: a scene and the length of its run.
#[derive(Clone, Debug)]
pub struct Problem {
    /// Short name.
    pub name: &'static str,
    /// What it shows, beside its parameters ([`Scene::parameters`]).
    pub note: &'static str,
    /// The scene (its `dt` and `steps` are set per run).
    pub scene: Scene,
    /// Length of the run `t'_end`.
    pub t_end: f64,
}

/// A problem's scene: `l` cylinders, `(mu, mu')`, under `drive`, from rest (its `dt` and
/// `steps` are set per run).
fn scene(l: usize, (mu, mu_plane): (f64, f64), drive: Drive) -> Scene {
    Scene::new(l, Friction { mu, mu_plane }, drive, 0.1, 1)
}

/// A problem at constant compression `c` (m g).
fn constant(
    name: &'static str,
    note: &'static str,
    l: usize,
    mu: (f64, f64),
    c: f64,
    t_end: f64,
) -> Problem {
    let scene = scene(l, mu, Drive::Constant { mean: c });
    Problem {
        name,
        note,
        scene,
        t_end,
    }
}

/// The fixed problem set.
pub fn problems() -> Vec<Problem> {
    let mut fig5 = constant("fig5", "spin-up from ω′ = −1", 1, (0.4, 0.3), 4.0, 6.0);
    fig5.scene.omega0 = vec![-1.0];
    let random = Drive::Random {
        mean: 1.6,
        sigma: 0.1,
        correlation_time: 5.0,
        seed: 3,
    };
    vec![
        fig5,
        constant("fig6", "counter-rotation", 2, (0.4, 0.3), 4.0, 15.0),
        constant("fig7_1.4", "steady ++-+", 4, (0.4, 0.3), 1.4, 60.0),
        constant("fig7_1.6", "steady +-+-", 4, (0.4, 0.3), 1.6, 60.0),
        Problem {
            name: "fig8",
            note: "two periods",
            scene: scene(4, (0.4, 0.3), Drive::cosine(1.58, 0.2, 0.2)),
            t_end: 2.0 * std::f64::consts::TAU / 0.2,
        },
        Problem {
            name: "fig10",
            note: "one period",
            scene: scene(8, (0.2, 0.2), Drive::cosine(1.8, 0.1, 5e-3)),
            t_end: std::f64::consts::TAU / 5e-3,
        },
        Problem {
            name: "random",
            note: "seed 3",
            scene: scene(4, (0.4, 0.3), random),
            t_end: 60.0,
        },
        constant("L64", "long chain", 64, (0.05, 0.1), 10.0, 50.0),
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
