//! Stiff and extreme cases, one test per row of `docs/stability.md`.
//!
//! Tolerances: `roundoff(n, L) = 64 (n + 1) L eps` for `n` steps (a few roundings of
//! `eps (1 + |omega'|)` per cylinder and step); the exact reference's zero threshold `1e-12`
//! adds `1e-12 (1 + t a_max)` per cylinder.

use rollchain::{CosineDrive, Friction, RandomDrive};
mod common;
use common::tolerance;

use rollchain::{
    Chain, Compression, Constant, Control, Float, Fluctuating, Forces, Implicit, Oscillating,
    ParamError, ParamProblem, Params, Quantity, Ramp, Regularized, StepError, Stepper, Tanh,
    WallFriction,
};
use rollchain_host::reference::event_driven;
use rollchain_host::reference::oracle;
use rollchain_host::run::{build, Drive, LawChoice, Scene, StepperChoice};
use rollchain_host::studies::precision;

fn roundoff(n: u64, l: usize, eps: f64) -> f64 {
    tolerance::steps(n, l, eps)
}

fn run(scene: &Scene) -> Result<Vec<f64>, StepError> {
    let mut chain = build(scene).expect("valid scene");
    for _ in 0..scene.steps {
        chain.step(None)?;
    }
    Ok(chain.omega().to_vec())
}

fn first_error(scene: &Scene) -> Option<(u64, StepError)> {
    let mut chain = build(scene).expect("valid scene");
    for n in 0..scene.steps {
        if let Err(e) = chain.step(None) {
            return Some((n, e));
        }
    }
    None
}

fn implicit(s: Scene) -> Scene {
    s.with_stepper(StepperChoice::Implicit)
}

/// Max error of `scene` against the exact reference at every step.
fn error_vs_exact(scene: &Scene) -> (f64, event_driven::Trajectory) {
    let t_end = scene.steps as f64 * scene.dt;
    let reference = event_driven::integrate(scene, t_end);
    let mut chain = build(scene).expect("valid scene");
    let mut worst = 0.0f64;
    for n in 1..=scene.steps {
        chain.step(None).expect("step");
        let e = reference.omega_at(n as f64 * scene.dt);
        for (a, b) in chain.omega().iter().zip(&e) {
            worst = worst.max((a - b).abs());
        }
    }
    (worst, reference)
}

const PLUS_MINUS: [f64; 4] = [1.0, -1.0, 1.0, -1.0];

/// mu mu' = 0.9, 0.99, 0.999 (mu' = 0.5): the implicit step reaches the exact +-+-; the sign
/// ansatz lifts a cylinder off by chatter in its first steps; mu mu' >= 1 is refused.
#[test]
fn mu_mu_plane_towards_one() {
    for mu in [1.8, 1.98, 1.998] {
        let s = Scene::new(
            4,
            Friction { mu, mu_plane: 0.5 },
            Drive::Constant { mean: 3.0 },
            0.01,
            3000,
        );
        assert_eq!(run(&implicit(s.clone())).unwrap(), PLUS_MINUS, "mu = {mu}");
        let (n, e) = first_error(&s).expect("sign ansatz fails");
        assert!(
            n <= 2 && matches!(e, StepError::ChatterLiftOff { .. }),
            "{e}"
        );
    }
    for mu in [2.0, 2.5] {
        let e = Params::new(Friction { mu, mu_plane: 0.5 }).unwrap_err();
        assert_eq!(e.name, "mu * mu_plane");
        assert_eq!(e.problem, ParamProblem::Singular);
    }
}

/// mu' = 0.9, 0.99, 0.999 (mu = 0.3, C = 8): implicit exact +-+-; sign chatter lift-off;
/// mu' = 1 makes the implicit pivot `1 - mu'` vanish: a typed `Degenerate`, state untouched.
#[test]
fn mu_plane_towards_one() {
    for mup in [0.9, 0.99, 0.999] {
        let s = Scene::new(
            4,
            Friction {
                mu: 0.3,
                mu_plane: mup,
            },
            Drive::Constant { mean: 8.0 },
            0.01,
            3000,
        );
        assert_eq!(
            run(&implicit(s.clone())).unwrap(),
            PLUS_MINUS,
            "mu' = {mup}"
        );
        assert!(matches!(
            first_error(&s),
            Some((_, StepError::ChatterLiftOff { .. }))
        ));
    }
    let p = Params::new(Friction {
        mu: 0.3,
        mu_plane: 1.0,
    })
    .unwrap();
    let mut c = Chain::<f64, 4>::new(p, Control::Total, Constant::new(8.0).unwrap(), 0.01)
        .unwrap()
        .with_stepper(Implicit::default());
    let before = *c.omega();
    assert!(matches!(c.step(), Err(StepError::Degenerate { .. })));
    assert_eq!(*c.omega(), before);
    assert_eq!(c.steps(), 0);
}

/// mu = 0.9, 0.99, 0.999, 1 (mu' = 0.3): implicit exact +-+-; sign chatter lift-off.
#[test]
fn mu_towards_one() {
    for mu in [0.9, 0.99, 0.999, 1.0] {
        let s = Scene::new(
            4,
            Friction { mu, mu_plane: 0.3 },
            Drive::Constant { mean: 3.0 },
            0.01,
            3000,
        );
        assert_eq!(run(&implicit(s.clone())).unwrap(), PLUS_MINUS, "mu = {mu}");
        assert!(matches!(
            first_error(&s),
            Some((_, StepError::ChatterLiftOff { .. }))
        ));
    }
}

/// mu = 0: the cylinders are independent; each spins up at 2 mu' and rolls at exactly 1, as
/// the exact reference says (to round-off), at dt = 0.1 for the implicit step.
#[test]
fn frictionless_contacts() {
    let s = implicit(Scene::new(
        4,
        Friction {
            mu: 0.0,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 3.0 },
        0.1,
        100,
    ));
    let (e, reference) = error_vs_exact(&s);
    assert!(reference.outcome.is_ok());
    assert!(e <= roundoff(100, 4, f64::EPSILON), "{e}");
    assert_eq!(run(&s).unwrap(), vec![1.0; 4]);
    // The sign ansatz chatters within one step of the lock: |omega' - 1| <= dt 2 mu'.
    let w = run(&Scene::new(
        4,
        Friction {
            mu: 0.0,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 3.0 },
        0.01,
        1000,
    ))
    .unwrap();
    for x in w {
        assert!((x - 1.0).abs() <= 0.01 * 2.0 * 0.3 + 1e-12);
    }
}

/// mu' = 0: nothing drives the chain; from rest nothing moves, from a counter-rotating start
/// the interparticle friction stops it, as the exact reference says.
#[test]
fn frictionless_plane() {
    let s = implicit(Scene::new(
        3,
        Friction {
            mu: 0.4,
            mu_plane: 0.0,
        },
        Drive::Constant { mean: 2.0 },
        0.1,
        100,
    ));
    assert_eq!(run(&s).unwrap(), vec![0.0; 3]);
    let mut s = s;
    s.omega0 = vec![0.5, 0.2, -0.1];
    let (e, reference) = error_vs_exact(&s);
    assert!(reference.outcome.is_ok());
    assert!(
        e <= roundoff(100, 3, f64::EPSILON) + tolerance::rest_snap(3, 0.0, 0.0),
        "{e}"
    );
}

/// Large wall friction: mu'' = 1 jams a single cylinder at omega' = 0 (wall contact stuck,
/// docs/wall-friction.md), exactly; at mu'' = 2, 3 the sticking wall force would lift the
/// cylinder off: the implicit step and the exact reference both report it.
#[test]
fn large_wall_friction() {
    let mut s = implicit(Scene::new(
        1,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 1.0 },
        0.01,
        1000,
    ));
    s.mu_wall = 1.0;
    assert_eq!(run(&s).unwrap(), vec![0.0]);
    for mw in [2.0, 3.0] {
        s.mu_wall = mw;
        assert!(matches!(
            first_error(&s),
            Some((0, StepError::LiftsOff { cylinder: 1, .. }))
        ));
        assert!(event_driven::integrate(&s, 1.0).outcome.is_err());
    }
}

/// Forces of a steady chain, L = 256, f64 and f32: the implicit step from rest until a step
/// leaves every `omega'` unchanged (the steady state, zero acceleration), then Eq. (10) read from the reported forces,
/// `T_{i-1} + T_i + S_i = 0` for every cylinder (the step builds (8) and (9) into its sweep,
/// but (10) holds only if it found the right stuck forces), Eq. (9)
/// `R_i = 1 - T_i + T_{i-1}` (which a wrong build would break), and every force inside its
/// Coulomb cone, `|T_k| <= mu N_k`, `|S_i| <= mu' R_i`. Residuals relative to the size of
/// the terms, `|T_{i-1}| + |T_i| + |S_i|` and `mu N_k` or `mu' R_i`: returns the worst of each
/// and the steps taken.
fn rest_residual<F: Float>() -> (f64, f64, u64) {
    let p = Params::<F>::new(Friction {
        mu: F::from_f64(0.05),
        mu_plane: F::from_f64(0.1),
    })
    .unwrap();
    let mut c = Chain::<F, 256>::new(
        p,
        Control::Total,
        Constant::new(F::from_f64(40.0)).unwrap(),
        F::from_f64(0.05),
    )
    .unwrap()
    .with_stepper(Implicit::default());
    let mut f = Forces::<F, 256>::default();
    let mut steps = 0;
    loop {
        let before = *c.omega();
        c.step_observed(&mut f).unwrap();
        steps += 1;
        if *c.omega() == before || steps == 20_000 {
            break;
        }
    }
    let (mu, mup) = (0.05, 0.1);
    let (mut balance, mut cone) = (0.0f64, 0.0f64);
    let mut t_prev = f.t_left.to_f64();
    for j in 0..256 {
        let (n, t) = (f.normal[j].to_f64(), f.tangential[j].to_f64());
        let (r, s) = (f.reaction[j].to_f64(), f.plane[j].to_f64());
        let size = t_prev.abs() + t.abs() + s.abs();
        balance = balance.max((t_prev + t + s).abs() / size);
        // (9), built into the sweep: a wrong build shows here, not in (10)
        balance = balance.max((r - (1.0 - t + t_prev)).abs() / (1.0 + t.abs() + t_prev.abs()));
        let mu_k = if j == 255 { 0.0 } else { mu };
        cone = cone
            .max((t.abs() - mu_k * n) / (mu * n))
            .max((s.abs() - mup * r) / (mup * r));
        t_prev = t;
    }
    (balance, cone, steps)
}

#[test]
fn long_chain_force_balance() {
    for (name, (balance, cone, steps), eps) in [
        ("f64", rest_residual::<f64>(), f64::EPSILON),
        ("f32", rest_residual::<f32>(), f32::EPSILON as f64),
    ] {
        assert!(steps < 20_000, "{name}: no rest in {steps} steps");
        // Two roundings of the three-term sum and one of each force: 4 eps of the terms'
        // size. Measured: 0.32 / 0.63 eps (f64), 0.33 / 1.12 eps (f32), after 1002 steps.
        let tol = 4.0 * eps;
        assert!(
            balance <= tol,
            "{name}: Eq. (10) residual {balance} > {tol}"
        );
        assert!(cone <= tol, "{name}: a force {cone} outside its cone");
    }
}

/// The closed forms with alpha^L3 and ((1 + mu)/(1 - mu))^i at L = 256, mu' = 0.9
/// (alpha = 19, alpha^256 ~ 1e327 overflows f64) take their limits instead of overflowing:
/// Eq. (17) with `T_{i0} = -0.2`, `T_{i0+L3} = 0` tends to `4 mu' (T_{i0} + mu'/2) = 0.9`
/// (the correction is `alpha^-L3 < 1e-81`); the weights `p_l` are 0 and 1 at the ends and
/// `alpha^(l - L3)` in the middle; the phase-I force `T_i = q^(i-1) T_1` with `q = 19`,
/// `T_1 = -9` is finite up to `19^127` and a typed "not representable" error at `19^255`.
/// Tolerances: a few roundings of the log-exp evaluation, relative `1e-12`.
#[test]
fn closed_forms_do_not_overflow() {
    let rel = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
    let ln19 = 19f64.ln();
    for l3 in [64, 128, 256] {
        let a = oracle::counter_rotating_accel(0.9, l3, -0.2, 0.0).unwrap();
        assert!(rel(a, 0.9), "L3 = {l3}: {a}");
        assert_eq!(oracle::weight(0.9, l3, 0).unwrap(), 0.0);
        assert_eq!(oracle::weight(0.9, l3, l3).unwrap(), 1.0);
        let mid = oracle::weight(0.9, l3, l3 / 2).unwrap();
        assert!(
            rel(mid, (-(l3 as f64 / 2.0) * ln19).exp()),
            "L3 = {l3}: {mid}"
        );
    }
    for i in [1, 128] {
        let t = oracle::phase1_tangential(0.9, 0.0, 1.0, i).unwrap();
        assert!(
            rel(t, -9.0 * ((i as f64 - 1.0) * ln19).exp()),
            "i = {i}: {t}"
        );
    }
    let e = oracle::phase1_tangential(0.9, 0.0, 1.0, 256).unwrap_err();
    assert_eq!(e.quantity, "phase-I force");
    assert!(e.reason.contains("not representable"), "{e}");
}

/// At and just past the admissibility limit: one cylinder sliding (omega' < 1) between
/// frictionless walls has `N_1 = N_0 + mu'`, so `N_0 = (C - mu') / 2`. C = mu' gives N_0 = 0
/// (accepted); C just below is refused as `ChainOpens` at the left wall, state untouched, by
/// every stepper.
#[test]
fn admissibility_limit() {
    for st in [StepperChoice::Sign, StepperChoice::Implicit] {
        let s = Scene::new(
            1,
            Friction {
                mu: 0.4,
                mu_plane: 0.3,
            },
            Drive::Constant { mean: 0.3 },
            0.01,
            10,
        )
        .with_stepper(st);
        assert!(run(&s).is_ok(), "{st:?} at the limit");
        let mut past = s.clone();
        past.drive = Drive::Constant { mean: 0.3 - 1e-9 };
        let mut chain = build(&past).unwrap();
        match chain.step(None) {
            Err(StepError::ChainOpens {
                contact: 0, normal, ..
            }) => assert!(normal < 0.0 && normal > -1e-9),
            other => panic!("{st:?}: {other:?}"),
        }
        assert_eq!(chain.omega(), &[0.0]);
    }
}

/// Exactly at the threshold between ++-+ and +-+- (Fig. 7's chain): the compression where the
/// sign pattern of the exact reference at t' = 80 changes, bisected to 1e-10. There the
/// counter-rotating array barely accelerates; on either side the implicit step follows the
/// reference to round-off and shows its pattern.
#[test]
fn threshold_between_patterns() {
    let t_end = 80.0;
    let signs = |w: &[f64]| w.iter().map(|x| x.signum()).collect::<Vec<_>>();
    let pattern = |c: f64| {
        let s = Scene::new(
            4,
            Friction {
                mu: 0.4,
                mu_plane: 0.3,
            },
            Drive::Constant { mean: c },
            0.1,
            800,
        );
        signs(&event_driven::integrate(&s, t_end).omega_at(t_end))
    };
    let (mut lo, mut hi) = (1.4, 1.6);
    let p_lo = pattern(lo);
    assert_eq!(p_lo, vec![1.0, 1.0, -1.0, 1.0]);
    assert_ne!(pattern(hi), p_lo);
    while hi - lo > 1e-10 {
        let mid = 0.5 * (lo + hi);
        if pattern(mid) == p_lo {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    for c in [lo, hi] {
        let s = implicit(Scene::new(
            4,
            Friction {
                mu: 0.4,
                mu_plane: 0.3,
            },
            Drive::Constant { mean: c },
            0.1,
            800,
        ));
        let (e, _) = error_vs_exact(&s);
        let a_max = common::accel_bound(&s, c);
        assert!(
            e <= roundoff(800, 4, f64::EPSILON) + tolerance::rest_snap(4, t_end, a_max),
            "C = {c}: {e}"
        );
        assert_eq!(signs(&run(&s).unwrap()), pattern(c), "C = {c}");
    }
}

/// The high-load case: L = 4, mu = 0.6, mu' = 0.25, total 3.5, from rest, dt = 0.001.
/// The sign ansatz fails with `ChatterLiftOff` within its first steps; the exact motion is
/// admissible and ends at +-+-, and so does the implicit step (to round-off).
#[test]
fn high_load_chatter() {
    let s = Scene::new(
        4,
        Friction {
            mu: 0.6,
            mu_plane: 0.25,
        },
        Drive::Constant { mean: 3.5 },
        0.001,
        40_000,
    );
    let (n, e) = first_error(&s).expect("sign ansatz fails");
    assert!(
        n <= 2 && matches!(e, StepError::ChatterLiftOff { .. }),
        "{n}: {e}"
    );
    let (err, reference) = error_vs_exact(&implicit(s.clone()));
    assert!(reference.outcome.is_ok());
    assert_eq!(reference.omega_at(40.0), PLUS_MINUS);
    assert!(
        err <= roundoff(40_000, 4, f64::EPSILON) + tolerance::rest_snap(4, 40.0, 1.0),
        "{err}"
    );
    assert_eq!(run(&implicit(s)).unwrap(), PLUS_MINUS);
}

/// Drives near the transition time (period 30, Fig. 7's chain locks within ~22-36 time
/// units) and very slow (2 pi nu = 1e-4 over 2e4 time units, 2e5 steps): the implicit step
/// against the exact reference, within the release allowance (`common::release_allowance`,
/// `|a1| |C'| dt^2 / 8` per contact transition) and the round-off of the run. Measured:
/// 2.1e-7 against 2.0e-5 (9 transitions) at period 30; 4.2e-11 against 1.6e-8 on the slow
/// drive, where the allowance is 1e-10 and the tolerance is the round-off bound
/// `64 (n + 1) L eps` of 2e5 steps (a worst-case linear sum; the measured round-off grows like
/// a random walk). The drive at the wrong time level (`C(t + dt)` for the step mean) fails
/// both: 1.9e-3 and 1.9e-4.
#[test]
fn slow_and_transition_time_drives() {
    for (w, dt, steps) in [
        (std::f64::consts::TAU / 30.0, 0.05, 2400),
        (1e-4, 0.1, 200_000),
    ] {
        let mut s = implicit(Scene::new(
            4,
            Friction {
                mu: 0.4,
                mu_plane: 0.3,
            },
            Drive::Constant { mean: 1.5 },
            dt,
            steps,
        ));
        s.drive = Drive::cosine(1.5, 0.1, w);
        let (e, reference) = error_vs_exact(&s);
        assert!(reference.outcome.is_ok());
        let tol = common::release_allowance(&s, &reference) + roundoff(steps, 4, f64::EPSILON);
        assert!(e <= tol, "w = {w}: {e} > {tol}");
    }
}

/// dt = 1e-6 for 1e7 steps. Time is `n dt` (one rounding, no accumulation). The angles are a
/// compensated sum: a cylinder rolling at exactly 1 adds the same increment `dt` 1e7 times and
/// ends within 2 ulps of `n dt` (a plain sum drifts by up to 1e7 half-ulps, ~1e-9). Fig. 5's
/// spin-up from -1 ends at the exact angle `-t* + mu' t*^2 + (t - t*)`, `t* = 1 / mu'`,
/// within what the velocity's own rounding allows: `omega'` carries up to `n* eps` after the
/// `n* = t* / dt` steps of spin-up, over a time `t`.
#[test]
fn tiny_time_step_keeps_time_and_angles() {
    let p = Params::new(Friction {
        mu: 0.4,
        mu_plane: 0.3,
    })
    .unwrap();
    let dt = 1e-6;
    let n = 10_000_000u64;
    let mk = |w0: f64| {
        Chain::<f64, 1>::new(p, Control::Total, Constant::new(4.0).unwrap(), dt)
            .unwrap()
            .with_omega([w0])
            .unwrap()
            .with_stepper(Implicit::default())
            .with_angles()
    };
    let mut rolling = mk(1.0);
    rolling.run(n).unwrap();
    let t = rolling.time();
    assert_eq!(t, n as f64 * dt);
    assert_eq!(rolling.omega()[0], 1.0);
    assert!(
        (rolling.angles()[0] - t).abs() <= tolerance::compensated_angle(t),
        "{}",
        rolling.angles()[0] - t
    );
    let mut c = mk(-1.0);
    c.run(n).unwrap();
    let ts = 1.0 / 0.3;
    let exact_angle = -ts + 0.3 * ts * ts + (t - ts);
    let err = (c.angles()[0] - exact_angle).abs();
    assert!(err <= tolerance::rounded_increments(ts / dt, t), "{err}");
    assert_eq!(c.omega()[0], 1.0);
}

/// dt = 1 and 10: the implicit step locates the events inside the step, so Fig. 7's chain
/// follows the exact reference to round-off; the sign ansatz runs (its chatter at these steps
/// is of order `dt a_max`, but every state stays admissible) to a finite state.
#[test]
fn huge_time_steps() {
    for dt in [1.0, 10.0] {
        for c in [1.4, 1.6] {
            let steps = (600.0 / dt) as u64;
            let s = implicit(Scene::new(
                4,
                Friction {
                    mu: 0.4,
                    mu_plane: 0.3,
                },
                Drive::Constant { mean: c },
                dt,
                steps,
            ));
            let (e, reference) = error_vs_exact(&s);
            assert!(reference.outcome.is_ok());
            let a_max = common::accel_bound(&s, c);
            assert!(
                e <= roundoff(steps, 4, f64::EPSILON) + tolerance::rest_snap(4, 600.0, a_max),
                "dt = {dt}, C = {c}: {e}"
            );
            let w = run(&Scene::new(
                4,
                Friction {
                    mu: 0.4,
                    mu_plane: 0.3,
                },
                Drive::Constant { mean: c },
                dt,
                steps,
            ))
            .expect("admissible");
            assert!(w.iter().all(|x| x.is_finite()), "dt = {dt}, C = {c}: {w:?}");
        }
    }
}

/// The regularised law from eps = 1e-2 down to 1e-8 on Fig. 6's pair: the explicit step
/// refuses dt above `eps / max(...)` with `Unstable` (and runs just below it); the implicit
/// step runs at dt = 0.01 and ends within `L eps` of the exact state, or, at the stiffest
/// eps, reports `NewtonFails`, never a wrong state.
#[test]
fn regularized_eps_range() {
    let p = Params::new(Friction {
        mu: 0.4,
        mu_plane: 0.3,
    })
    .unwrap();
    let reference = event_driven::integrate(
        &Scene::new(
            2,
            Friction {
                mu: 0.4,
                mu_plane: 0.3,
            },
            Drive::Constant { mean: 4.0 },
            0.01,
            1,
        ),
        10.0,
    );
    let exact_end = reference.omega_at(10.0);
    for eps in [1e-2, 1e-4, 1e-6, 1e-8] {
        let mut c = Chain::<f64, 2>::new(p, Control::Total, Constant::new(4.0).unwrap(), 0.01)
            .unwrap()
            .with_stepper(Regularized::<f64, Ramp>::explicit(eps).unwrap());
        let limit = match c.step() {
            Err(StepError::Unstable { limit, .. }) => limit,
            other => panic!("eps = {eps}: {other:?}"),
        };
        let mut ok =
            Chain::<f64, 2>::new(p, Control::Total, Constant::new(4.0).unwrap(), 0.5 * limit)
                .unwrap()
                .with_stepper(Regularized::<f64, Ramp>::explicit(eps).unwrap());
        ok.run(200).unwrap();
        for law in [LawChoice::Ramp, LawChoice::Tanh] {
            let s = Scene::new(
                2,
                Friction {
                    mu: 0.4,
                    mu_plane: 0.3,
                },
                Drive::Constant { mean: 4.0 },
                0.01,
                1000,
            )
            .with_stepper(StepperChoice::RegularizedImplicit { law, epsilon: eps });
            match run(&s) {
                Ok(w) => {
                    for (a, b) in w.iter().zip(&exact_end) {
                        assert!((a - b).abs() <= 2.0 * eps + 1e-12, "eps {eps}: {w:?}");
                    }
                }
                Err(e) => assert!(
                    eps <= 1e-6 && matches!(e, StepError::NewtonFails { .. }),
                    "eps {eps} {law:?}: {e}"
                ),
            }
        }
    }
    let _ = Regularized::<f64, Tanh>::implicit(1e-8).unwrap();
}

/// omega' far outside [-1, 1] (1e6): every contact slides, the exact motion is linear, and
/// both the sign ansatz and the implicit step follow it to round-off relative to 1e6.
#[test]
fn huge_initial_spin() {
    for st in [StepperChoice::Sign, StepperChoice::Implicit] {
        let mut s = Scene::new(
            4,
            Friction {
                mu: 0.4,
                mu_plane: 0.3,
            },
            Drive::Constant { mean: 3.0 },
            0.01,
            100,
        )
        .with_stepper(st);
        s.omega0 = vec![1e6, 2e6, -3e6, 4e6];
        let (e, reference) = error_vs_exact(&s);
        assert!(reference.outcome.is_ok());
        assert!(e <= roundoff(100, 4, f64::EPSILON) * 1e6, "{st:?}: {e}");
    }
}

/// A schedule that turns NaN: every stepper refuses the step with `NotFinite` and leaves the
/// chain as it was.
#[derive(Clone, Copy, Debug)]
struct NanAfter(f64);

impl Compression<f64> for NanAfter {
    fn at(&self, t: f64) -> f64 {
        if t >= self.0 {
            f64::NAN
        } else {
            2.0
        }
    }
}

fn refuses_nan<M: Stepper<f64, 2>>(m: M) {
    let p = Params::new(Friction {
        mu: 0.4,
        mu_plane: 0.3,
    })
    .unwrap();
    let mut c = Chain::<f64, 2, NanAfter>::new(p, Control::Total, NanAfter(0.05), 0.01)
        .unwrap()
        .with_stepper(m);
    let mut err = None;
    for _ in 0..10 {
        let before = c.clone();
        if let Err(e) = c.step() {
            assert_eq!(c.omega(), before.omega());
            assert_eq!(c.steps(), before.steps());
            err = Some(e);
            break;
        }
    }
    assert!(
        matches!(
            err,
            Some(StepError::NotFinite {
                quantity: Quantity::Compression,
                ..
            })
        ),
        "{err:?}"
    );
}

/// NaN or infinity in any input is a `ParamError` naming the parameter and value.
#[test]
fn non_finite_inputs() {
    let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    let check = |r: Result<(), ParamError>, name: &str| {
        let e = r.expect_err(name);
        assert_eq!(e.name, name);
        assert_eq!(e.problem, ParamProblem::NotFinite);
    };
    for x in bad {
        check(
            Params::new(Friction {
                mu: x,
                mu_plane: 0.3,
            })
            .map(|_| ()),
            "mu",
        );
        check(
            Params::new(Friction {
                mu: 0.4,
                mu_plane: x,
            })
            .map(|_| ()),
            "mu_plane",
        );
        check(WallFriction::new(x).map(|_| ()), "mu_wall");
        check(Constant::new(x).map(|_| ()), "compression");
        check(
            Oscillating::new(CosineDrive {
                mean: 1.0,
                amplitude: x,
                angular_frequency: 0.1,
            })
            .map(|_| ()),
            "amplitude",
        );
        check(
            Oscillating::new(CosineDrive {
                mean: 1.0,
                amplitude: 0.1,
                angular_frequency: x,
            })
            .map(|_| ()),
            "angular_frequency",
        );
        check(Regularized::<f64, Ramp>::explicit(x).map(|_| ()), "epsilon");
        let p = Params::new(Friction {
            mu: 0.4,
            mu_plane: 0.3,
        })
        .unwrap();
        check(
            Chain::<f64, 2>::new(p, Control::Total, Constant::new(1.0).unwrap(), x).map(|_| ()),
            "dt",
        );
        let mut c =
            Chain::<f64, 2>::new(p, Control::Total, Constant::new(1.0).unwrap(), 0.1).unwrap();
        let e = c.set_omega([0.0, x]).unwrap_err();
        assert_eq!((e.name, e.index), ("omega", Some(2)));
        assert_eq!(c.omega(), &[0.0, 0.0]);
    }
    for x in [0.0, -1e-3] {
        let e = Regularized::<f64, Ramp>::implicit(x).unwrap_err();
        assert_eq!((e.name, e.problem), ("epsilon", ParamProblem::NotPositive));
    }
    refuses_nan(rollchain::Sign);
    refuses_nan(Implicit::<2>::default());
    refuses_nan(Regularized::<f64, Ramp>::explicit(1e-1).unwrap());
    refuses_nan(Regularized::<f64, Tanh>::implicit(1e-3).unwrap());
}

/// f32 against f64 on every scene of the precision report (dt = 0.1, the implicit step and
/// the sign ansatz): the implicit step's f32 state stays within the round-off bound
/// `roundoff(n, L, eps_f32)` of f64; the sign ansatz's within that plus L chatter bands
/// `dt a_max` (its chatter sequence may differ).
macro_rules! f32_vs_f64 {
    ($ps:expr, $($l:literal),*) => {
        match $ps.scene.cylinders {
            $( $l => compare::<$l>(&$ps), )*
            l => panic!("no f32 comparison for L = {l}"),
        }
    };
}

fn compare<const L: usize>(ps: &precision::Problem) {
    let s = &ps.scene;
    let dt = 0.1;
    let steps = (ps.t_end / dt).round() as u64;
    fn chain<F: Float, M: Stepper<F, L>, const L: usize>(
        s: &Scene,
        dt: f64,
        m: M,
    ) -> Chain<F, L, TestDrive<F>, rollchain::Frictionless, rollchain::NoAngles, M> {
        let p = Params::new(Friction {
            mu: F::from_f64(s.mu),
            mu_plane: F::from_f64(s.mu_plane),
        })
        .unwrap();
        let c = F::from_f64(s.drive.mean());
        let drive = match s.drive {
            Drive::Random {
                sigma,
                correlation_time,
                seed,
                ..
            } => TestDrive::Random(
                Fluctuating::new(RandomDrive {
                    mean: c,
                    sigma: F::from_f64(sigma),
                    correlation_time: F::from_f64(correlation_time),
                    seed,
                })
                .unwrap(),
            ),
            Drive::Cosine {
                amplitude,
                angular_frequency,
                ..
            } => TestDrive::Cosine(
                Oscillating::new(CosineDrive {
                    mean: c,
                    amplitude: F::from_f64(amplitude),
                    angular_frequency: F::from_f64(angular_frequency),
                })
                .unwrap(),
            ),
            Drive::Constant { .. } => TestDrive::Cosine(
                Oscillating::new(CosineDrive {
                    mean: c,
                    amplitude: F::ZERO,
                    angular_frequency: F::ZERO,
                })
                .unwrap(),
            ),
        };
        let mut w = [F::ZERO; L];
        for (x, y) in w.iter_mut().zip(&s.omega0) {
            *x = F::from_f64(*y);
        }
        Chain::<F, L, TestDrive<F>>::new(p, s.control, drive, F::from_f64(dt))
            .unwrap()
            .with_omega(w)
            .unwrap()
            .with_stepper(m)
    }
    let mut a = chain::<f32, _, L>(s, dt, Implicit::<L>::default());
    let mut b = chain::<f64, _, L>(s, dt, Implicit::<L>::default());
    let mut worst = 0.0f64;
    for _ in 0..steps {
        a.step().unwrap();
        b.step().unwrap();
        for j in 0..L {
            worst = worst.max((a.omega()[j] as f64 - b.omega()[j]).abs());
        }
    }
    let tol = roundoff(steps, L, f32::EPSILON as f64);
    assert!(
        worst <= tol,
        "{}: implicit f32 vs f64 {worst} > {tol}",
        ps.name
    );
    println!("{}: implicit f32 - f64 max {worst:.2e}", ps.name);
    let mut a = chain::<f32, _, L>(s, dt, rollchain::Sign);
    let mut b = chain::<f64, _, L>(s, dt, rollchain::Sign);
    // the drive's swing: the cosine's amplitude, or 4 standard deviations of the random drive
    let swing = match s.drive {
        Drive::Cosine { amplitude, .. } => amplitude,
        Drive::Random { sigma, .. } => 4.0 * sigma,
        Drive::Constant { .. } => 0.0,
    };
    let band = L as f64 * dt * common::accel_bound(s, s.drive.mean() + swing + 1.0);
    let mut worst = 0.0f64;
    for _ in 0..steps {
        if a.step().is_err() || b.step().is_err() {
            break;
        }
        for j in 0..L {
            worst = worst.max((a.omega()[j] as f64 - b.omega()[j]).abs());
        }
    }
    assert!(
        worst <= tol + 2.0 * band,
        "{}: sign f32 vs f64 {worst}",
        ps.name
    );
    println!("{}: sign f32 - f64 max {worst:.2e}", ps.name);
}

/// The precision scenes' drives in a precision `F`.
#[derive(Clone, Copy, Debug)]
enum TestDrive<F> {
    Cosine(Oscillating<F>),
    Random(Fluctuating<F>),
}

impl<F: Float> Compression<F> for TestDrive<F> {
    fn at(&self, t: F) -> F {
        match self {
            TestDrive::Cosine(c) => c.at(t),
            TestDrive::Random(r) => r.at(t),
        }
    }
    fn mean_over(&self, t0: F, t1: F) -> F {
        match self {
            TestDrive::Cosine(c) => c.mean_over(t0, t1),
            TestDrive::Random(r) => r.mean_over(t0, t1),
        }
    }
    fn linear_until(&self, t: F) -> Option<F> {
        match self {
            TestDrive::Cosine(c) => c.linear_until(t),
            TestDrive::Random(r) => r.linear_until(t),
        }
    }
}

#[test]
fn f32_against_f64_on_the_precision_scenes() {
    for ps in precision::problems() {
        f32_vs_f64!(ps, 1, 2, 4, 8, 64);
    }
}
