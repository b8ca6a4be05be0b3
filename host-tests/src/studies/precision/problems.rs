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

/// The fixed problem set.
pub fn problems() -> Vec<Problem> {
    let mut fig5 = Scene::new(
        1,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 4.0 },
        0.1,
        1,
    );
    fig5.omega0 = vec![-1.0];
    let mut fig8 = Scene::new(
        4,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 1.58 },
        0.1,
        1,
    );
    fig8.drive = Drive::cosine(1.58, 0.2, 0.2);
    let mut fig10 = Scene::new(
        8,
        Friction {
            mu: 0.2,
            mu_plane: 0.2,
        },
        Drive::Constant { mean: 1.8 },
        0.1,
        1,
    );
    fig10.drive = Drive::cosine(1.8, 0.1, 5e-3);
    let mut random = Scene::new(
        4,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 1.6 },
        0.1,
        1,
    );
    random.drive = Drive::Random {
        mean: 1.6,
        sigma: 0.1,
        correlation_time: 5.0,
        seed: 3,
    };
    vec![
        Problem {
            name: "fig5",
            note: "spin-up from ω′ = −1",
            scene: fig5,
            t_end: 6.0,
        },
        Problem {
            name: "fig6",
            note: "counter-rotation",
            scene: Scene::new(
                2,
                Friction {
                    mu: 0.4,
                    mu_plane: 0.3,
                },
                Drive::Constant { mean: 4.0 },
                0.1,
                1,
            ),
            t_end: 15.0,
        },
        Problem {
            name: "fig7_1.4",
            note: "steady ++-+",
            scene: Scene::new(
                4,
                Friction {
                    mu: 0.4,
                    mu_plane: 0.3,
                },
                Drive::Constant { mean: 1.4 },
                0.1,
                1,
            ),
            t_end: 60.0,
        },
        Problem {
            name: "fig7_1.6",
            note: "steady +-+-",
            scene: Scene::new(
                4,
                Friction {
                    mu: 0.4,
                    mu_plane: 0.3,
                },
                Drive::Constant { mean: 1.6 },
                0.1,
                1,
            ),
            t_end: 60.0,
        },
        Problem {
            name: "fig8",
            note: "two periods",
            scene: fig8,
            t_end: 2.0 * std::f64::consts::TAU / 0.2,
        },
        Problem {
            name: "fig10",
            note: "one period",
            scene: fig10,
            t_end: std::f64::consts::TAU / 5e-3,
        },
        Problem {
            name: "random",
            note: "seed 3",
            scene: random,
            t_end: 60.0,
        },
        Problem {
            name: "L64",
            note: "long chain",
            scene: Scene::new(
                64,
                Friction {
                    mu: 0.05,
                    mu_plane: 0.1,
                },
                Drive::Constant { mean: 10.0 },
                0.1,
                1,
            ),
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
