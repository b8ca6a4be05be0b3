//! The steppers against the closed forms, the exact event-driven reference and each other.
//!
//! Tolerances: a step adds a few roundings of size `eps (1 + |omega'| + dt |a|)` per cylinder,
//! so `n` steps of `L` cylinders stay within `roundoff(n, L) = 64 (n + 1) L eps`. The exact
//! reference treats velocities within `1e-12` as zero and locates events to round-off, so a
//! run against it may differ by `1e-12 (1 + t_end a_max)` on top.

use rollchain::Friction;
mod common;
use common::tolerance;

use proptest::prelude::*;
use rollchain::{
    Chain, Constant, Control, Forces, Implicit, Params, Ramp, Regularized, StepError, Tanh,
};
use rollchain_host::reference::event_driven::{self, EventError};
use rollchain_host::reference::oracle;
use rollchain_host::run::{build, Drive, DynForces, LawChoice, Scene, StepperChoice};

fn roundoff(n: u64, l: usize) -> f64 {
    tolerance::steps(n, l, f64::EPSILON)
}

fn omega_series(scene: &Scene) -> Vec<Vec<f64>> {
    let mut chain = build(scene).expect("valid scene");
    let mut out = vec![chain.omega().to_vec()];
    for _ in 0..scene.steps {
        chain.step(None).expect("step");
        out.push(chain.omega().to_vec());
    }
    out
}

/// Steady states of the implicit step are exact (+-1 with frictionless walls) even at
/// dt = 0.1: Figs. 6 and 7.
#[test]
fn implicit_steady_states_are_exact_at_dt_0_1() {
    for (scene, pattern) in [
        (
            Scene::new(
                2,
                Friction {
                    mu: 0.4,
                    mu_plane: 0.3,
                },
                Drive::Constant { mean: 4.0 },
                0.1,
                300,
            ),
            vec![1.0, -1.0],
        ),
        (
            Scene::new(
                4,
                Friction {
                    mu: 0.4,
                    mu_plane: 0.3,
                },
                Drive::Constant { mean: 1.4 },
                0.1,
                600,
            ),
            vec![1.0, 1.0, -1.0, 1.0],
        ),
        (
            Scene::new(
                4,
                Friction {
                    mu: 0.4,
                    mu_plane: 0.3,
                },
                Drive::Constant { mean: 1.6 },
                0.1,
                600,
            ),
            vec![1.0, -1.0, 1.0, -1.0],
        ),
    ] {
        let w = omega_series(&scene.with_stepper(StepperChoice::Implicit));
        assert_eq!(w.last().unwrap(), &pattern);
    }
}

/// Fig. 6 at dt = 0.1: while the counter-rotating pair accelerates (contact 1 stuck from the
/// start, plane contacts sliding), every step's slope is Eq. (17)'s `2 mu'^2`; the difference
/// quotient of values near 1 carries `4 eps / dt` of round-off.
#[test]
fn implicit_two_cylinder_slope_at_dt_0_1() {
    let dt = 0.1;
    let scene = Scene::new(
        2,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 4.0 },
        dt,
        80,
    )
    .with_stepper(StepperChoice::Implicit);
    let w = omega_series(&scene);
    let slope = oracle::two_cylinder_accel(0.3);
    // omega'_1 climbs from rest to 1 at that slope.
    let t_lock = 1.0 / slope;
    let mut checked = 0;
    for n in 0..w.len() - 1 {
        if (n as f64 + 1.0) * dt < t_lock - 1e-9 {
            let s = (w[n + 1][0] - w[n][0]) / dt;
            assert!(
                (s - slope).abs() <= tolerance::one_operation(2.0 / dt),
                "step {n}: {s} vs {slope}"
            );
            assert_eq!(w[n + 1][1], -w[n + 1][0]);
            checked += 1;
        }
    }
    assert!(checked >= 50);
    assert_eq!(w.last().unwrap(), &vec![1.0, -1.0]);
}

/// Fig. 7 at total 1.4, dt = 0.1: once cylinder 1 rolls, cylinders 2-4 form a counter-rotating
/// array whose acceleration is Eq. (17) with `T_{i0} = T_1` (sliding contact) and
/// `T_{i0+L3} = 0` (frictionless wall), `T_1` taken from the exact reference, to round-off in
/// every step without a change of state. The implicit step's reported tangential forces are
/// the exact reference's in every such step, `T_0..T_L`.
#[test]
fn implicit_counter_rotating_accel_matches_eq17() {
    let dt = 0.1;
    let scene = Scene::new(
        4,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 1.4 },
        dt,
        300,
    )
    .with_stepper(StepperChoice::Implicit);
    let reference = event_driven::integrate(&scene, 30.0);
    let lock = |id| {
        reference
            .locks
            .iter()
            .find(|(c, _)| *c == id)
            .map(|(_, t)| *t)
            .expect("lock")
    };
    let t1 = lock(event_driven::ContactId::Plane(1));
    let t2 = lock(event_driven::ContactId::Plane(2));
    let mut chain = build(&scene).unwrap();
    let mut f = DynForces::default();
    let mut checked = 0;
    for n in 0..scene.steps {
        let before = chain.omega().to_vec();
        chain.step(Some(&mut f)).unwrap();
        let (ta, tb) = (n as f64 * dt, (n + 1) as f64 * dt);
        if ta > t1 && tb < t2 {
            let exact_t = reference.tangential_at(0.5 * (ta + tb));
            let a = (chain.omega()[1] - before[1]) / dt;
            let eq17 = oracle::counter_rotating_accel(0.3, 3, exact_t[1], 0.0).unwrap();
            assert!(
                (a - eq17).abs() <= tolerance::short_sum(1.0 / dt),
                "t' = {tb}: {a} vs Eq. (17) {eq17}"
            );
            for (k, (x, y)) in f.tangential.iter().zip(&exact_t).enumerate() {
                assert!(
                    (x - y).abs() <= tolerance::closed_form(0.4),
                    "T_{k}: {x} vs {y}"
                );
            }
            checked += 1;
        }
    }
    assert!(checked > 100, "{checked}");
}

/// The kernel's contact states against the exact reference, after every step of Fig. 7 at
/// 1.6 (dt = 0.05): a contact the kernel holds stuck is at rest in the exact motion (relative
/// velocity within round-off, `1e-12`), and one at rest in the exact motion is stuck in the
/// kernel, with exactly zero relative velocity there.
#[test]
fn stuck_contacts_do_not_move() {
    let p = Params::new(Friction {
        mu: 0.4,
        mu_plane: 0.3,
    })
    .unwrap();
    let dt = 0.05;
    let mut chain = Chain::<f64, 4>::new(p, Control::Total, Constant::new(1.6).unwrap(), dt)
        .unwrap()
        .with_stepper(Implicit::default());
    let reference = event_driven::integrate(
        &Scene::new(
            4,
            Friction {
                mu: 0.4,
                mu_plane: 0.3,
            },
            Drive::Constant { mean: 1.6 },
            dt,
            1200,
        ),
        60.0 + dt,
    );
    assert!(reference.outcome.is_ok());
    let mut stuck_seen = 0;
    for n in 1..=1200 {
        chain.step().unwrap();
        let w = *chain.omega();
        let e = reference.omega_at(n as f64 * dt);
        let (plane, contact, _) = chain.stepper().states();
        // (kernel stuck, kernel relative velocity, exact relative velocity)
        let mut checks = Vec::new();
        for j in 0..4 {
            checks.push((plane[j] == 0, 1.0 - w[j], 1.0 - e[j]));
        }
        for k in 1..4 {
            checks.push((contact[k] == 0, w[k - 1] + w[k], e[k - 1] + e[k]));
        }
        for (i, (stuck, u, ue)) in checks.into_iter().enumerate() {
            assert_eq!(
                stuck,
                ue.abs() <= 1e-12,
                "step {n}, contact {i}: exact u = {ue}"
            );
            if stuck {
                assert_eq!(u, 0.0, "step {n}, contact {i}");
                stuck_seen += 1;
            }
        }
    }
    assert!(stuck_seen > 1000);
}

/// The implicit step's reported forces and accelerations against the exact reference, every
/// step of Fig. 7 at 1.6 and 1.4 (dt = 0.05, 60 time units), through the spin-up, the locks
/// and the steady state, whose stuck cluster is hyperstatic (several stuck plane contacts
/// ground it, and the selection rule decides their share): the reported acceleration is the
/// step's mean, `(omega'(t + dt) - omega'(t)) / dt` of the exact motion, and in steps without
/// a contact transition the tangential forces `T_0..T_L` are the exact ones. Round-off:
/// velocities within `1e-12`, so accelerations within `2e-12 / dt`; forces within
/// `16 eps (1 + C)`.
#[test]
fn implicit_forces_are_the_exact_reference_s() {
    let dt = 0.05;
    for c in [1.6, 1.4] {
        let p = Params::new(Friction {
            mu: 0.4,
            mu_plane: 0.3,
        })
        .unwrap();
        let mut chain = Chain::<f64, 4>::new(p, Control::Total, Constant::new(c).unwrap(), dt)
            .unwrap()
            .with_stepper(Implicit::default());
        let reference = event_driven::integrate(
            &Scene::new(
                4,
                Friction {
                    mu: 0.4,
                    mu_plane: 0.3,
                },
                Drive::Constant { mean: c },
                dt,
                1200,
            ),
            60.0 + dt,
        );
        assert!(reference.outcome.is_ok());
        let mut f = Forces::<f64, 4>::default();
        let mut forces_checked = 0;
        for n in 0..1200 {
            let (t0, t1) = (n as f64 * dt, (n + 1) as f64 * dt);
            chain.step_observed(&mut f).unwrap();
            let (e0, e1) = (reference.omega_at(t0), reference.omega_at(t1));
            for j in 0..4 {
                let a = (e1[j] - e0[j]) / dt;
                assert!(
                    (f.accel[j] - a).abs() <= 2e-12 / dt,
                    "C = {c}, step {n}, a_{j}"
                );
            }
            if reference.transitions.iter().any(|&t| t > t0 && t <= t1) {
                continue;
            }
            let te = reference.tangential_at(0.5 * (t0 + t1));
            assert_eq!(te.len(), 5);
            for (k, exact_k) in te.iter().enumerate() {
                let tk = f.tangential_at(k).unwrap();
                assert!(
                    (tk - exact_k).abs() <= tolerance::closed_form(c),
                    "C = {c}, step {n}: T_{k} = {tk} vs exact {exact_k}"
                );
            }
            forces_checked += 1;
        }
        assert!(forces_checked > 1100, "{forces_checked}");
    }
}

/// A cylinder jammed against the rough right wall alone (L = 3, mu = mu' = 0.2, mu'' = 0.3,
/// total 0.8: cylinders 1 and 2 roll, cylinder 3 sticks to the wall while its plane contact
/// slides): the stick-capturing step holds it at exactly 0 and the others at exactly 1, the
/// state the exact reference reaches.
#[test]
fn jammed_against_the_right_wall_is_exactly_at_rest() {
    let mut scene = Scene::new(
        3,
        Friction {
            mu: 0.2,
            mu_plane: 0.2,
        },
        Drive::Constant { mean: 0.8 },
        0.01,
        5000,
    )
    .with_stepper(StepperChoice::Implicit);
    scene.mu_wall = 0.3;
    let reference = event_driven::integrate(&scene, 50.0);
    assert!(reference.outcome.is_ok());
    let w = omega_series(&scene);
    assert_eq!(w.last().unwrap(), &vec![1.0, 1.0, 0.0]);
    for (a, b) in w.last().unwrap().iter().zip(reference.omega_at(50.0)) {
        assert!((a - b).abs() <= 1e-12, "{a} vs exact {b}");
    }
}

/// Before any contact can stick (Fig. 5, spin-up from -1), the sign ansatz and the implicit
/// step are both the exact linear motion.
#[test]
fn all_steppers_are_exact_while_everything_slides() {
    let mut scene = Scene::new(
        1,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 4.0 },
        0.01,
        300,
    );
    scene.omega0 = vec![-1.0];
    let reference = event_driven::integrate(&scene, 3.0);
    for st in [StepperChoice::Sign, StepperChoice::Implicit] {
        let w = omega_series(&scene.clone().with_stepper(st));
        for (n, wn) in w.iter().enumerate() {
            let e = reference.omega_at(n as f64 * 0.01)[0];
            assert!(
                (wn[0] - e).abs() <= roundoff(n as u64, 1),
                "{st:?} step {n}"
            );
        }
    }
}

fn stepper_error(scene: &Scene, reference: &event_driven::Trajectory) -> Result<f64, StepError> {
    let mut chain = build(scene).expect("valid scene");
    let mut worst = 0.0f64;
    for n in 1..=scene.steps {
        chain.step(None)?;
        let e = reference.omega_at(n as f64 * scene.dt);
        for (a, b) in chain.omega().iter().zip(&e) {
            worst = worst.max((a - b).abs());
        }
    }
    Ok(worst)
}

proptest! {
    #![proptest_config(common::config(48))]

    /// Random scenes at constant compression (wall friction, left control and initial spins
    /// included): where the exact motion is admissible, the implicit stepper follows it to
    /// round-off at any dt (events are located inside the step), and so do the angles (each
    /// piece of a split step integrated by its own trapezoid). Every draw starts spinning:
    /// from rest, 9 of 48 draws were a chain that never moves (from-rest starts are the
    /// paper's scenes, tested one by one).
    #[test]
    fn implicit_follows_the_exact_reference(
        l in 1usize..=8,
        mu in 0.0f64..0.6,
        mu_plane in 0.05f64..0.5,
        mu_wall in prop::sample::select(vec![0.0, 0.0, 0.1, 0.4]),
        extra in 0.1f64..3.0,
        dt in prop::sample::select(vec![0.2, 0.1, 0.03]),
        left in any::<bool>(),
        spin in prop::collection::vec(-2.0f64..2.0, 8).prop_map(Some),
    ) {
        let c = l as f64 * mu_plane + extra;
        let t_end = 30.0;
        let mut scene = Scene::new(l, Friction { mu, mu_plane }, Drive::Constant { mean: c }, dt, (t_end / dt) as u64);
        scene.mu_wall = mu_wall;
        if left {
            scene.control = Control::Left;
            scene.drive = Drive::Constant { mean: extra };
        }
        if let Some(w) = spin {
            scene.omega0 = w[..l].to_vec();
        }
        let scene = scene.with_stepper(StepperChoice::Implicit);
        let reference = event_driven::integrate(&scene, t_end);
        prop_assume!(reference.outcome.is_ok());
        let a_max = common::accel_bound(&scene, c + l as f64 * mu_plane);
        let tol = roundoff(scene.steps, l) + tolerance::rest_snap(l, t_end, a_max);
        let tol_theta = t_end * tol + tolerance::compensated_angle(t_end * (2.0 + a_max * t_end));
        match angle_and_velocity_errors(&scene, &reference) {
            Ok((e, e_theta)) => {
                prop_assert!(e <= tol, "error {e} > {tol}");
                prop_assert!(e_theta <= tol_theta, "angle error {e_theta} > {tol_theta}");
            }
            Err(err) => prop_assert!(false, "implicit failed where the exact motion is admissible: {err}"),
        }
    }
}

proptest! {
    #![proptest_config(common::config(24))]

    /// Random scenes under `C + A cos(w t')`: within the release allowance
    /// (`common::release_allowance`, `|a1| |C'| dt^2 / 8` per contact transition of the exact
    /// reference) and the round-off of the run. The largest `error / tolerance` of the 24 cases
    /// is 0.18 (1.1e-6 against 6.4e-6, 4 transitions); the drive at the wrong time level
    /// (`C(t + dt)` for the step mean) fails it (5.4e-8 against 2.8e-10 in the first case).
    #[test]
    fn implicit_follows_the_exact_reference_under_random_drives(
        l in 1usize..=6,
        mu in 0.0f64..0.6,
        mu_plane in 0.05f64..0.5,
        extra in 0.3f64..3.0,
        amp in 0.0f64..0.3,
        w in 0.01f64..1.0,
        dt in prop::sample::select(vec![0.1, 0.03]),
    ) {
        let c = l as f64 * mu_plane + extra;
        let t_end = 30.0;
        let mut scene = Scene::new(l, Friction { mu, mu_plane }, Drive::Constant { mean: c }, dt, (t_end / dt) as u64);
        scene.drive = Drive::cosine(c, amp, w);
        let scene = scene.with_stepper(StepperChoice::Implicit);
        let reference = event_driven::integrate(&scene, t_end);
        prop_assume!(reference.outcome.is_ok());
        let a_max = common::accel_bound(&scene, c + amp + l as f64 * mu_plane);
        let tol = common::release_allowance(&scene, &reference)
            + roundoff(scene.steps, l)
            + 1e-12 * (1.0 + t_end * a_max) * l as f64;
        match stepper_error(&scene, &reference) {
            Ok(e) => prop_assert!(e <= tol, "error {e} > {tol}"),
            Err(err) => prop_assert!(false, "implicit failed where the exact motion is admissible: {err}"),
        }
    }
}

proptest! {
    #![proptest_config(common::config(48))]

    /// Random scenes under the fluctuating drive (piecewise linear between knots; wall
    /// friction, left control and initial spins included): the implicit stepper splits its
    /// steps at the knots and locates releases (linear in time) and captures (quadratic) inside
    /// them, so where the exact motion is admissible it follows it to round-off at any `dt`,
    /// with the tolerance of the constant-compression test (no allowance for releases; the
    /// reference's rest snap dominates it); the angles too, each piece's exact integral
    /// summed. The largest `error / tolerance` of the 48 cases is 0.0045 (1.9e-12 against
    /// 4.2e-10, 8 transitions), 0.0012 for the angles (1.6e-11 against 1.3e-8). Planted, each
    /// fails: captures without the velocities' curvature (2.5e-6), releases not located
    /// (7.1e-3), steps not split at the knots (2.4e-3), the mean drive's states not checked at
    /// the piece's start (7.3e-3); for the angles, the trapezoid over a split step (3.1e-4)
    /// and a wrong sign in the cubic term of a piece's integral (3.2e-2).
    #[test]
    fn implicit_is_exact_under_the_random_drive(
        l in 1usize..=6,
        mu in 0.0f64..0.6,
        mu_plane in 0.05f64..0.5,
        mu_wall in prop::sample::select(vec![0.0, 0.0, 0.1, 0.4]),
        extra in 0.3f64..3.0,
        sigma in 0.02f64..0.3,
        correlation_time in 0.5f64..10.0,
        seed in any::<u64>(),
        dt in prop::sample::select(vec![1.0, 0.3, 0.1, 0.03]),
        left in any::<bool>(),
        spin in prop::option::of(prop::collection::vec(-2.0f64..2.0, 6)),
    ) {
        let c = l as f64 * mu_plane + extra;
        let t_end = 30.0;
        let mut scene = Scene::new(l, Friction { mu, mu_plane }, Drive::Constant { mean: c }, dt, (t_end / dt).round() as u64);
        scene.mu_wall = mu_wall;
        if left {
            scene.control = Control::Left;
            scene.drive = Drive::Constant { mean: extra };
        }
        if let Some(w) = spin {
            scene.omega0 = w[..l].to_vec();
        }
        scene.drive = Drive::Random {
            mean: scene.drive.mean(),
            sigma,
            correlation_time,
            seed,
        };
        let scene = scene.with_stepper(StepperChoice::Implicit);
        let reference = event_driven::integrate(&scene, t_end + dt);
        prop_assume!(reference.outcome.is_ok());
        let a_max = common::accel_bound(&scene, c + 4.0 * sigma + l as f64 * mu_plane);
        let tol = roundoff(scene.steps, l) + tolerance::rest_snap(l, t_end, a_max);
        // The angles integrate the velocities' error, and add the compensated sum's rounding.
        let tol_theta = t_end * tol + tolerance::compensated_angle(t_end * (2.0 + a_max * t_end));
        match angle_and_velocity_errors(&scene, &reference) {
            Ok((e, e_theta)) => {
                prop_assert!(e <= tol, "error {e} > {tol} ({} transitions)", reference.transitions.len());
                prop_assert!(e_theta <= tol_theta, "angle error {e_theta} > {tol_theta}");
            }
            Err(err) => prop_assert!(false, "implicit failed where the exact motion is admissible: {err}"),
        }
    }
}

/// The largest errors of `omega'` and of `theta'` over the run against the exact reference.
fn angle_and_velocity_errors(
    scene: &Scene,
    reference: &event_driven::Trajectory,
) -> Result<(f64, f64), StepError> {
    let mut chain = build(scene).expect("valid scene");
    let (mut worst, mut worst_theta) = (0.0f64, 0.0f64);
    for n in 1..=scene.steps {
        chain.step(None)?;
        let t = n as f64 * scene.dt;
        let e = reference.omega_at(t);
        for (a, b) in chain.omega().iter().zip(&e) {
            worst = worst.max((a - b).abs());
        }
        for (a, b) in chain.theta().iter().zip(&reference.theta_at(t)) {
            worst_theta = worst_theta.max((a - b).abs());
        }
    }
    Ok((worst, worst_theta))
}

/// The scene where the state iteration alone cycles (L = 5, mu = 0.305, mu' = 0.382,
/// mu'' = 0.158, total 2.636, from rest): the complete search finds the exact motion,
/// `omega'_1 = 0.348 t'` until cylinder 1 rolls at `t' = 2.871`, the others at `-+0.0503 t'`.
#[test]
fn the_search_completes_the_state_iteration() {
    let mut scene = Scene::new(
        5,
        Friction {
            mu: 0.305,
            mu_plane: 0.382,
        },
        Drive::Constant { mean: 2.636 },
        0.1,
        60,
    );
    scene.mu_wall = 0.158;
    let scene = scene.with_stepper(StepperChoice::Implicit);
    let reference = event_driven::integrate(&scene, 6.1);
    assert!(reference.outcome.is_ok(), "{:?}", reference.outcome);
    let w = reference.omega_at(1.0);
    assert!(
        (w[0] - 0.348).abs() < 5e-4 && (w[1] + 0.0503).abs() < 5e-5,
        "{w:?}"
    );
    let a_max = common::accel_bound(&scene, 2.636 + 5.0 * 0.382);
    let tol = roundoff(scene.steps, 5) + tolerance::rest_snap(5, 6.0, a_max);
    let e = stepper_error(&scene, &reference).expect("the exact motion is admissible");
    assert!(e <= tol, "error {e} > {tol}");
    // A scene (found by the proptest below) whose only consistent states at rest lift
    // cylinder 7: the step names that force, as the exact reference does, where the iteration
    // alone reported `NoConvergence`.
    let mut scene = Scene::new(
        7,
        Friction {
            mu: 0.2213917167801973,
            mu_plane: 0.39342353113016704,
        },
        Drive::Constant { mean: 0.0 },
        0.1,
        10,
    );
    scene.drive = Drive::Constant {
        mean: 7.0 * scene.mu_plane + 0.6468845418807726,
    };
    scene.mu_wall = 0.3062722938550661;
    let scene = scene.with_stepper(StepperChoice::Implicit);
    let reference = event_driven::integrate(&scene, 1.0);
    assert!(
        matches!(reference.outcome, Err(EventError::LiftsOff { cylinder: 7, time, .. }) if time == 0.0),
        "{:?}",
        reference.outcome
    );
    let first = build(&scene).expect("valid scene").step(None);
    assert!(
        matches!(first, Err(StepError::LiftsOff { cylinder: 7, .. })),
        "{first:?}"
    );
}

proptest! {
    #![proptest_config(common::config(400))]

    /// Random scenes from rest (L = 2-7, wall friction, `mu'` up to 0.45): where the exact
    /// motion is admissible, the implicit stepper follows it to round-off; where the state
    /// iteration alone does not settle, the complete search finds the states; where the exact
    /// motion is inadmissible from the start, the first step names the negative force
    /// (`ChainOpens` or `LiftsOff`, not `NoConvergence`). Without the search the 177th case
    /// fails (`NoConvergence` at t' = 0, L = 6); 2 x 2000 cases with other seeds pass.
    #[test]
    fn implicit_finds_the_states_of_random_scenes_from_rest(
        l in 2usize..=7,
        mu in 0.0f64..0.6,
        mu_plane in 0.05f64..0.45,
        mu_wall in 0.0f64..0.45,
        extra in 0.1f64..3.0,
        left in any::<bool>(),
    ) {
        let c = l as f64 * mu_plane + extra;
        let t_end = 10.0;
        let mut scene = Scene::new(l, Friction { mu, mu_plane }, Drive::Constant { mean: c }, 0.1, 100);
        scene.mu_wall = mu_wall;
        if left {
            scene.control = Control::Left;
            scene.drive = Drive::Constant { mean: extra };
        }
        let scene = scene.with_stepper(StepperChoice::Implicit);
        let reference = event_driven::integrate(&scene, t_end + 0.1);
        if let Err(EventError::Opens { time, .. } | EventError::LiftsOff { time, .. }) = reference.outcome {
            // No admissible motion from the start: the step names the negative force.
            if time == 0.0 {
                let first = build(&scene).expect("valid scene").step(None);
                prop_assert!(
                    matches!(first, Err(StepError::ChainOpens { .. } | StepError::LiftsOff { .. })),
                    "{first:?} where the exact motion is inadmissible: {:?}", reference.outcome
                );
            }
        }
        prop_assume!(reference.outcome.is_ok());
        let a_max = common::accel_bound(&scene, c + l as f64 * mu_plane);
        let tol = roundoff(scene.steps, l) + tolerance::rest_snap(l, t_end, a_max);
        match stepper_error(&scene, &reference) {
            Ok(e) => prop_assert!(e <= tol, "error {e} > {tol}"),
            Err(err) => prop_assert!(false, "implicit failed where the exact motion is admissible: {err}"),
        }
    }
}

/// Oscillating drive (Fig. 8's 1.58 + 0.2 cos(0.2 t'), 60 time units): the implicit step is
/// second order in `dt`. Between events it is exact for the step-mean compression (the
/// accelerations are affine in `C`, and the mean is exact); a release (a stuck force leaving
/// its cone) is taken at the start of the step in which the step-mean force leaves the cone,
/// but at a release under a continuous drive the relative acceleration starts from zero and
/// grows like `a_C |C'|` (`a_C = d a / d C`), so a release `delta <= dt` before the step's end
/// costs `O(a_C |C'| delta^2)`. The error is therefore not smooth in `dt` (it depends on where
/// each release falls in its step: dt = 0.0125 and 0.00625 give the same 5.95e-8), but it is
/// bounded by `K dt^2`: over the ladder 0.1 .. 0.003125 (a factor 32) the largest `e / dt^2`
/// measured is 1.52e-3 (at dt = 0.00625), and `K = 2e-3`. A first-order error of the drive
/// (the end-of-step value `C(t + dt)` instead of the step mean: 4e-3 at dt = 0.05, `K dt^2 =
/// 5e-6`) fails it by orders of magnitude, and at every rung.
#[test]
fn implicit_follows_the_exact_reference_under_an_oscillating_drive() {
    let mut base = Scene::new(
        4,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 1.58 },
        0.1,
        600,
    );
    base.drive = Drive::cosine(1.58, 0.2, 0.2);
    let reference = event_driven::integrate(&base, 60.0 + 0.1);
    assert!(reference.outcome.is_ok());
    let errors: Vec<(f64, f64)> = [0.1, 0.05, 0.025, 0.0125, 0.00625, 0.003125]
        .into_iter()
        .map(|dt| {
            let mut s = base.clone().with_stepper(StepperChoice::Implicit);
            s.dt = dt;
            s.steps = (60.0 / dt).round() as u64;
            (dt, stepper_error(&s, &reference).unwrap())
        })
        .collect();
    for &(dt, e) in &errors {
        assert!(
            e <= 2e-3 * dt * dt,
            "dt = {dt}: error {e} > 2e-3 dt^2 ({errors:?})"
        );
    }
}

/// The explicit regularised step refuses a time step above its stability bound with a typed
/// error and leaves the chain untouched; below it, it runs.
#[test]
fn explicit_regularized_refuses_unstable_steps() {
    let p = Params::new(Friction {
        mu: 0.4,
        mu_plane: 0.3,
    })
    .unwrap();
    let eps = 1e-3;
    let chain = Chain::<f64, 4>::new(p, Control::Total, Constant::new(1.6).unwrap(), 1e-2)
        .unwrap()
        .with_stepper(Regularized::<f64, Ramp>::explicit(eps).unwrap());
    let mut c = chain.clone();
    match c.step() {
        Err(StepError::Unstable { dt, limit, .. }) => {
            assert_eq!(dt, 1e-2);
            // bound eps / max(2 mu N_{i-1} + 2 mu N_i + mu' R_i) with N <= C, R <= 1 + 2 mu C
            let worst = 4.0 * 0.4 * 1.6 + 0.3 * (1.0 + 2.0 * 0.4 * 1.6);
            assert!(limit >= eps / worst && limit < 1e-2, "{limit}");
            assert_eq!(c.omega(), chain.omega());
            assert_eq!(c.steps(), 0);
            let mut ok =
                Chain::<f64, 4>::new(p, Control::Total, Constant::new(1.6).unwrap(), 0.9 * limit)
                    .unwrap()
                    .with_stepper(Regularized::<f64, Ramp>::explicit(eps).unwrap());
            // the limit is the Gershgorin bound of the forces at the start of the step, with
            // frictionless walls (mu_0 = mu_L = 0)
            let mut f = Forces::<f64, 4>::default();
            ok.step_observed(&mut f).unwrap();
            let mu_k = |k: usize| if k == 0 || k == 4 { 0.0 } else { 0.4 };
            let mut rows = [0.0f64; 4];
            for (j, row) in rows.iter_mut().enumerate() {
                let (nl, nr) = (f.normal_at(j).unwrap(), f.normal_at(j + 1).unwrap());
                *row = 2.0 * mu_k(j) * nl.abs() + 2.0 * mu_k(j + 1) * nr.abs();
                *row += 0.3 * f.reaction[j].abs();
            }
            let expected = eps / rows.iter().fold(0.0f64, |m, r| m.max(*r));
            assert!(
                (limit - expected).abs() <= tolerance::one_operation(expected),
                "{limit} vs {expected}"
            );
            ok.run(100).unwrap();
        }
        other => panic!("expected Unstable, got {other:?}"),
    }
}

/// The regularised law's steady state creeps within its band: each stuck contact's relative
/// velocity stays within `eps`, so a cylinder `k` contacts away from its ground is within
/// `k eps` of the exact `+-1`; both laws, both variants, on Figs. 6 and 7.
#[test]
fn regularized_steady_states_are_within_the_band() {
    for scene in [
        Scene::new(
            2,
            Friction {
                mu: 0.4,
                mu_plane: 0.3,
            },
            Drive::Constant { mean: 4.0 },
            1e-4,
            150_000,
        ),
        Scene::new(
            4,
            Friction {
                mu: 0.4,
                mu_plane: 0.3,
            },
            Drive::Constant { mean: 1.6 },
            1e-4,
            600_000,
        ),
    ] {
        let l = scene.cylinders;
        let reference = event_driven::integrate(&scene, scene.steps as f64 * scene.dt);
        let exact_end = reference.omega_at(scene.steps as f64 * scene.dt);
        for law in [LawChoice::Ramp, LawChoice::Tanh] {
            for st in [
                StepperChoice::Regularized { law, epsilon: 1e-2 },
                StepperChoice::RegularizedImplicit { law, epsilon: 1e-2 },
            ] {
                let mut s = scene.clone().with_stepper(st);
                if matches!(st, StepperChoice::RegularizedImplicit { .. }) {
                    s.dt = 1e-2;
                    s.steps /= 100;
                }
                let w = omega_series(&s);
                let end = w.last().unwrap();
                for (a, b) in end.iter().zip(&exact_end) {
                    assert!(
                        (a - b).abs() <= l as f64 * 1e-2,
                        "{st:?} L = {l}: {end:?} vs {exact_end:?}"
                    );
                }
            }
        }
    }
}

/// Explicit (forward Euler) and implicit (backward Euler) regularised steps solve the same
/// ODE, each to first order, with leading errors of opposite sign: their largest difference
/// over the run is `c dt` to leading order, so a quarter of the step divides it by 4.
/// Measured on Fig. 6's chain (tanh, eps = 1e-2, 2 time units through the spin-up and
/// capture): ratio 4.09, held to `4 +- 0.25`; a stepper that were the other one (difference 0)
/// or of the wrong order (ratio 1 or 16) fails.
#[test]
fn regularized_explicit_and_implicit_agree() {
    let eps = 1e-2;
    let p = Params::new(Friction {
        mu: 0.4,
        mu_plane: 0.3,
    })
    .unwrap();
    let diff = |dt: f64| {
        let chain = Chain::<f64, 2>::new(p, Control::Total, Constant::new(4.0).unwrap(), dt);
        let chain = chain.unwrap();
        let mut a = chain
            .clone()
            .with_stepper(Regularized::<f64, Tanh>::explicit(eps).unwrap());
        let mut b = chain.with_stepper(Regularized::<f64, Tanh>::implicit(eps).unwrap());
        let mut worst = 0.0f64;
        for _ in 0..(2.0 / dt).round() as u64 {
            a.step().unwrap();
            b.step().unwrap();
            for j in 0..2 {
                worst = worst.max((a.omega()[j] - b.omega()[j]).abs());
            }
        }
        worst
    };
    let (coarse, fine) = (diff(1e-3), diff(2.5e-4));
    assert!(fine > 0.0, "explicit and implicit steps coincide");
    let ratio = coarse / fine;
    assert!(
        (ratio - 4.0).abs() <= 0.25,
        "{coarse} / {fine} = {ratio} (first order: 4)"
    );
}

/// Scenes for the regularised steppers: Fig. 7's chain with wall friction, under the left
/// control, and under Fig. 8's drive.
fn regularized_scenes() -> Vec<(&'static str, Scene, f64)> {
    let mut walls = Scene::new(
        4,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 1.6 },
        0.1,
        0,
    );
    walls.mu_wall = 0.25;
    let mut left = Scene::new(
        4,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 0.6 },
        0.1,
        0,
    );
    left.control = Control::Left;
    let mut driven = Scene::new(
        4,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 1.58 },
        0.1,
        0,
    );
    driven.drive = Drive::cosine(1.58, 0.2, 0.2);
    vec![
        ("walls", walls, 40.0),
        ("left", left, 40.0),
        ("driven", driven, 60.0),
    ]
}

/// The regularised steppers against the exact reference, on walls with `mu'' > 0`, under the
/// left control and under a drive, for the whole run: the error is first order in `eps` with
/// its constant. With the ramp a stuck contact creeps at `|u| <= eps` (`T = mu N u / eps`
/// inside the band) and a sliding one feels exactly the Coulomb force, so a cylinder `k`
/// stuck contacts from its ground is within `k eps` of the exact motion, and the release and
/// capture times shift by what it takes to cross the band: `e <= L eps`. Measured:
/// 1.41-1.82 eps for both ramp steppers on all three scenes, at eps = 1e-2 and 1e-3 alike. The
/// tanh law creeps at `eps atanh(T / (mu N))`, which exceeds `eps` once `|T| > 0.76 mu N` and
/// has no band to derive; it is measured, 1.89-4.19 eps, and held to `2 L eps`. At
/// `dt <= eps / 8` the time-step error is below 1 % of this (eps / 8 and eps / 32 agree
/// within 0.7 %). Order one in `eps`: at constant compression the run at `eps / 10` (and
/// `dt / 10`) is the same motion on a tenth of the scale, so the error ratio is 0.1 exactly
/// (measured 0.10000); under the drive it is 0.1001 for the ramp and 0.1161 for tanh, held to
/// `0.1 +- 0.002` and `0.1 +- 0.02`. Dropping wall friction from the regularised law leaves
/// an `O(1)` error on the walls scene.
#[test]
fn regularized_steppers_follow_the_exact_reference_to_order_eps() {
    for (name, base, t_end) in regularized_scenes() {
        let reference = event_driven::integrate(&base, t_end);
        assert!(reference.outcome.is_ok(), "{name}: {:?}", reference.outcome);
        let l = base.cylinders as f64;
        // (law, error constant, first-order ratio tolerance)
        for (law, k, r) in [(LawChoice::Ramp, l, 2e-3), (LawChoice::Tanh, 2.0 * l, 0.02)] {
            let steppers = [
                StepperChoice::Regularized { law, epsilon: 0.0 },
                StepperChoice::RegularizedImplicit { law, epsilon: 0.0 },
            ];
            for st in steppers {
                let err = |eps: f64| {
                    let st = match st {
                        StepperChoice::Regularized { law, .. } => {
                            StepperChoice::Regularized { law, epsilon: eps }
                        }
                        _ => StepperChoice::RegularizedImplicit { law, epsilon: eps },
                    };
                    let mut s = base.clone().with_stepper(st);
                    s.dt = eps / 8.0;
                    s.steps = (t_end / s.dt).round() as u64;
                    stepper_error(&s, &reference).unwrap()
                };
                let (coarse, fine) = (err(1e-2), err(1e-3));
                for (eps, e) in [(1e-2, coarse), (1e-3, fine)] {
                    assert!(e <= k * eps, "{name} {st:?} eps = {eps}: {e} > {k} eps");
                }
                let ratio = fine / coarse;
                assert!(
                    (ratio - 0.1).abs() <= r,
                    "{name} {st:?}: error ratio {ratio} for eps / 10 (first order: 0.1)"
                );
            }
        }
    }
}
