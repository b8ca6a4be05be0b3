//! The kernel's contract: typed errors that leave the state untouched, exact time and angles,
//! zero-cost variants that compute the same bits, f32 against f64.

use rollchain::{CosineDrive, Friction, Rig};
use rollchain_host::run::Drive;
mod common;
use common::tolerance;
use rollchain::{
    Chain, Compression, Constant, Control, Forces, Frictionless, Oscillating, ParamError,
    ParamProblem, Params, PiecewiseLinear, Quantity, SiScales, StepError, WallFriction,
};

#[test]
fn parameters_are_validated_with_name_and_value() {
    let e = Params::new(Friction {
        mu: -0.1,
        mu_plane: 0.3,
    })
    .unwrap_err();
    assert_eq!(
        (e.name, e.value, e.problem),
        ("mu", -0.1, ParamProblem::Negative)
    );
    let e = Params::new(Friction {
        mu: 0.4,
        mu_plane: f64::NAN,
    })
    .unwrap_err();
    assert_eq!((e.name, e.problem), ("mu_plane", ParamProblem::NotFinite));
    let e = Params::new(Friction {
        mu: 2.0,
        mu_plane: 0.5,
    })
    .unwrap_err();
    assert_eq!(
        (e.name, e.value, e.problem),
        ("mu * mu_plane", 1.0, ParamProblem::Singular)
    );
    let e = Params::with_wall_friction(
        Friction {
            mu: 0.4,
            mu_plane: 0.5,
        },
        2.5,
    )
    .unwrap_err();
    assert_eq!(
        (e.name, e.value, e.problem),
        ("mu_wall * mu_plane", 1.25, ParamProblem::Singular)
    );
    let e = Params::with_wall_friction(
        Friction {
            mu: 0.4,
            mu_plane: 0.5,
        },
        f64::INFINITY,
    )
    .unwrap_err();
    assert_eq!((e.name, e.problem), ("mu_wall", ParamProblem::NotFinite));
    assert!(e.to_string().contains("mu_wall"));
    // just below the singular limit is accepted
    assert!(Params::new(Friction {
        mu: 1.99,
        mu_plane: 0.5
    })
    .is_ok());
    let p = Params::new(Friction {
        mu: 0.4,
        mu_plane: 0.3,
    })
    .unwrap();
    for dt in [0.0, -1.0, f64::NAN] {
        let e =
            Chain::<f64, 2>::new(p, Control::Total, Constant::new(1.0).unwrap(), dt).unwrap_err();
        assert_eq!(e.name, "dt");
    }
    let e = Constant::new(f64::NAN).unwrap_err();
    assert_eq!(e.name, "compression");
    let e = Oscillating::new(CosineDrive {
        mean: 1.0,
        amplitude: 0.2,
        angular_frequency: -1.0,
    })
    .unwrap_err();
    assert_eq!(
        (e.name, e.problem),
        ("angular_frequency", ParamProblem::Negative)
    );
    let e = PiecewiseLinear::new([0.0, 1.0, 1.0], [1.0, 2.0, 3.0]).unwrap_err();
    assert_eq!(
        (e.name, e.index, e.problem),
        ("times", Some(2), ParamProblem::NotIncreasing)
    );
    let mut chain =
        Chain::<f64, 3>::new(p, Control::Total, Constant::new(2.0).unwrap(), 0.01).unwrap();
    let e: ParamError = chain.set_omega([0.0, f64::INFINITY, 0.0]).unwrap_err();
    assert_eq!((e.name, e.index), ("omega", Some(2)));
    assert_eq!(
        chain.omega(),
        &[0.0; 3],
        "a rejected omega leaves the chain unchanged"
    );
    let e = SiScales::new(Rig {
        radius: 0.0125,
        mass: 0.0561,
        gravity: 0.0,
        plane_speed: 75e-6,
    })
    .unwrap_err();
    assert_eq!(e.name, "gravity");
}

/// Left control with N_0 < mu' on one cylinder: once omega' passes 1 the plane friction
/// reverses, S_1 = -mu' R_1 with R_1 = 1 (frictionless walls), so N_1 = N_0 - mu' < 0 (the
/// paper's remark after Fig. 5). The error names contact 1 with exactly that value, and the
/// failed step changes nothing.
#[test]
fn failed_step_names_the_contact_and_leaves_the_state_untouched() {
    let p = Params::new(Friction {
        mu: 0.4,
        mu_plane: 0.3,
    })
    .unwrap();
    let mut chain = Chain::<f64, 1>::new(p, Control::Left, Constant::new(0.2).unwrap(), 0.01)
        .unwrap()
        .with_omega([0.95])
        .unwrap()
        .with_angles();
    // omega' reaches 1 at rate 2 mu' R_1 = 0.6: after 0.05 / 0.6 / dt ~ 9 steps, and the next
    // step fails; 100 steps bound the search, so that a lost check fails rather than hangs
    let err = (0..100)
        .find_map(|_| {
            let before = chain.clone();
            let e = chain.step().err()?;
            assert_eq!(chain.omega(), before.omega());
            assert_eq!(chain.angles(), before.angles());
            assert_eq!(chain.steps(), before.steps());
            Some(e)
        })
        .expect("N_1 < 0 refused within 100 steps");
    match err {
        StepError::ChainOpens {
            contact,
            normal,
            time,
        } => {
            assert_eq!(contact, 1);
            assert!((normal - (0.2 - 0.3)).abs() <= tolerance::one_operation(1.0));
            assert_eq!(time, chain.time());
            assert!(chain.omega()[0] > 1.0);
        }
        e => panic!("unexpected {e}"),
    }
    assert!(err.to_string().contains("N_1"));
    // repeated failing steps stay failed and keep the state
    let snapshot = chain.omega()[0].to_bits();
    assert!(chain.step().is_err());
    assert_eq!(chain.omega()[0].to_bits(), snapshot);
}

/// A compression below L mu' cannot hold a chain at rest closed: N_i = N_0 + i mu' from rest
/// with total control gives N_0 = (C - L mu') / 2.
#[test]
fn inadmissible_compression_is_reported_at_the_first_step() {
    let p = Params::new(Friction {
        mu: 0.4,
        mu_plane: 0.3,
    })
    .unwrap();
    let mut chain =
        Chain::<f64, 4>::new(p, Control::Total, Constant::new(0.5).unwrap(), 0.01).unwrap();
    match chain.step() {
        Err(StepError::ChainOpens {
            contact: 0, normal, ..
        }) => {
            assert!((normal - (0.5 - 1.2) / 2.0).abs() < 1e-15)
        }
        r => panic!("unexpected {r:?}"),
    }
    // An absurd compression either steps or fails with a typed error: never a non-finite state.
    let mut chain =
        Chain::<f64, 4>::new(p, Control::Total, Constant::new(1e300).unwrap(), 0.01).unwrap();
    chain.step().unwrap();
    // from rest no contact slides (sgn(0) = 0): each cylinder spins up at exactly 2 mu'
    assert_eq!(chain.omega(), &[0.01 * 2.0 * 0.3; 4]);
    let mut failed = false;
    for _ in 0..100 {
        if chain.step().is_err() {
            failed = true;
            break;
        }
        assert!(chain.omega().iter().all(|w| w.is_finite()));
    }
    assert!(failed, "overflowing forces end in a typed error");
    struct Nan;
    impl Compression<f64> for Nan {
        fn at(&self, _: f64) -> f64 {
            f64::NAN
        }
    }
    let mut chain = Chain::<f64, 4, Nan>::new(p, Control::Total, Nan, 0.01).unwrap();
    assert!(matches!(
        chain.step(),
        Err(StepError::NotFinite {
            quantity: Quantity::Compression,
            ..
        })
    ));
}

/// Frictionless walls by type and WallFriction(0) by value compute the same bits.
#[test]
fn frictionless_type_equals_zero_wall_friction_bitwise() {
    let a = Params::new(Friction {
        mu: 0.4,
        mu_plane: 0.3,
    })
    .unwrap();
    let b = Params::with_wall_friction(
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        0.0,
    )
    .unwrap();
    let drive = Oscillating::new(CosineDrive {
        mean: 1.58,
        amplitude: 0.2,
        angular_frequency: 0.2,
    })
    .unwrap();
    let mut x = Chain::<f64, 4, _, Frictionless>::new(a, Control::Total, drive, 0.015)
        .unwrap()
        .with_angles();
    let mut y = Chain::<f64, 4, _, WallFriction<f64>>::new(b, Control::Total, drive, 0.015)
        .unwrap()
        .with_angles();
    for _ in 0..20_000 {
        x.step().unwrap();
        y.step().unwrap();
    }
    for i in 0..4 {
        assert_eq!(x.omega()[i].to_bits(), y.omega()[i].to_bits());
        assert_eq!(x.angles()[i].to_bits(), y.angles()[i].to_bits());
    }
}

/// Observing forces or keeping angles does not change the trajectory.
#[test]
fn observation_does_not_change_the_trajectory() {
    let p = Params::new(Friction {
        mu: 0.4,
        mu_plane: 0.3,
    })
    .unwrap();
    let c = Constant::new(1.4).unwrap();
    let mut x = Chain::<f64, 4>::new(p, Control::Total, c, 0.01).unwrap();
    let mut y = Chain::<f64, 4>::new(p, Control::Total, c, 0.01)
        .unwrap()
        .with_angles();
    let mut f = Forces::default();
    for _ in 0..5000 {
        x.step().unwrap();
        y.step_observed(&mut f).unwrap();
        // the forces close the chain: N_0 + N_L = C to round-off
        assert!((f.n_left + f.normal[3] - 1.4).abs() <= tolerance::short_sum(1.0));
    }
    assert_eq!(x.omega(), y.omega());
}

/// Constant acceleration (one cylinder spinning up): the trapezoid angle is exact,
/// theta' = omega0 t + mu' t^2, and the time is n dt with a single rounding.
#[test]
fn angles_and_time_are_exact_under_constant_acceleration() {
    let p = Params::new(Friction {
        mu: 0.4,
        mu_plane: 0.3,
    })
    .unwrap();
    let mut chain = Chain::<f64, 1>::new(p, Control::Total, Constant::new(4.0).unwrap(), 0.001)
        .unwrap()
        .with_omega([-1.0])
        .unwrap()
        .with_angles();
    for n in 1..=3000u64 {
        chain.step().unwrap();
        let t = chain.time();
        assert_eq!(t, n as f64 * 0.001);
        let exact = -t + 0.3 * t * t;
        assert!(
            (chain.angles()[0] - exact).abs() <= tolerance::trapezoid_angle(n),
            "n {n}"
        );
    }
}

#[test]
fn piecewise_linear_schedule_interpolates_and_holds() {
    let s = PiecewiseLinear::<f64, 3>::new([0.0, 10.0, 20.0], [1.4, 1.6, 1.5]).unwrap();
    assert_eq!(s.at(-5.0), 1.4);
    assert_eq!(s.at(0.0), 1.4);
    assert!((s.at(5.0) - 1.5).abs() < 1e-15);
    assert_eq!(s.at(10.0), 1.6);
    assert!((s.at(15.0) - 1.55).abs() < 1e-15);
    assert_eq!(s.at(25.0), 1.5);
    // the step mean is the exact integral over the pieces (by hand: 15.625 / 10 over
    // [5, 15], 15.125 / 10 over [15, 25], held after the last point, 14.25 / 10 over [-5, 5],
    // held before the first), and the plain trapezoid inside a piece
    for ((t0, t1), mean) in [
        ((5.0, 15.0), 1.5625),
        ((15.0, 25.0), 1.5125),
        ((-5.0, 5.0), 1.425),
    ] {
        let m = s.mean_over(t0, t1);
        assert!(
            (m - mean).abs() <= tolerance::short_sum(1.6),
            "[{t0}, {t1}]: {m}"
        );
    }
    assert_eq!(s.mean_over(11.0, 13.0), 0.5 * (s.at(11.0) + s.at(13.0)));
    let one = PiecewiseLinear::new([3.0], [2.0]).unwrap();
    assert_eq!(one.at(0.0), 2.0);
    assert_eq!(one.at(9.0), 2.0);
    // used as a drive: the chain's compression follows it
    let p = Params::new(Friction {
        mu: 0.4,
        mu_plane: 0.3,
    })
    .unwrap();
    let mut chain = Chain::<f64, 4, _>::new(p, Control::Total, s, 0.01).unwrap();
    let mut f = Forces::default();
    for _ in 0..1500 {
        let t = chain.time();
        chain.step_observed(&mut f).unwrap();
        assert_eq!(f.compression, s.at(t));
    }
}

/// f32 reproduces the f64 physics of Fig. 7 (patterns; slopes within the chatter band).
#[test]
fn f32_reproduces_fig7() {
    for (c, pattern) in [(1.4f32, "++-+"), (1.6, "+-+-")] {
        let p = Params::<f32>::new(Friction {
            mu: 0.4,
            mu_plane: 0.3,
        })
        .unwrap();
        let mut chain =
            Chain::<f32, 4>::new(p, Control::Total, Constant::new(c).unwrap(), 0.01).unwrap();
        let mut mean = [0.0f64; 4];
        for n in 0..6000 {
            chain.step().unwrap();
            if n >= 5400 {
                for (m, &w) in mean.iter_mut().zip(chain.omega()) {
                    *m += w as f64 / 600.0;
                }
            }
        }
        assert_eq!(rollchain_host::run::record::pattern_of(&mean), pattern);
    }
}

#[test]
fn si_scales_of_the_experiment() {
    let e = SiScales::EXPERIMENT;
    // rolling omega' = 1 is v_p / R = 6e-3 rad/s = 0.344 deg/s, the paper's omega_p
    assert!((e.rad_per_second(1.0) - 6e-3).abs() < 1e-15);
    assert!((e.rad_per_second(1.0).to_degrees() - 0.3438).abs() < 1e-4);
    // t' = 1000 is 1000 v_p / g = 7.6 ms (the paper's T_trans bound)
    assert!((e.seconds(1000.0) - 1000.0 * 75e-6 / 9.81).abs() < 1e-18);
    assert!((e.reduced_time(e.seconds(123.0)) - 123.0).abs() < 1e-12);
    assert!((e.newtons(1.0) - 0.0561 * 9.81).abs() < 1e-15);
    assert!((e.radians(1.0) - 75e-6 * 75e-6 / (9.81 * 0.0125)).abs() < 1e-20);
}

/// The kernel's trajectory against the independent dense implementation of the same scheme
/// (`dense_solve::step`, Gaussian elimination of the 5L+2 system), step by step from the same
/// start. Both round differently (about eps per operation), so the trajectories agree to
/// accumulated round-off, `n * 64 L eps` after n steps (a relative velocity rounding to the
/// other side of zero in one of them would break this; it does not happen on these scenes).
#[test]
fn trajectory_matches_the_dense_reference() {
    use rollchain_host::figures::{fig5_scene, fig6_scene, fig7_scene, fig8_scene};
    use rollchain_host::reference::dense_solve;
    let mut scenes = vec![
        fig5_scene(),
        fig6_scene(),
        fig7_scene(1.4),
        fig7_scene(1.6),
        fig8_scene(1.58, 0.2),
    ];
    let mut long = rollchain_host::run::Scene::new(
        16,
        Friction {
            mu: 0.1,
            mu_plane: 0.2,
        },
        Drive::Constant { mean: 3.6 },
        0.01,
        0,
    );
    long.mu_wall = 0.1;
    scenes.push(long);
    for mut s in scenes {
        s.steps = 1500;
        let mut chain = rollchain_host::run::build(&s).unwrap();
        let mut w: Vec<f64> = if s.omega0.is_empty() {
            vec![0.0; s.cylinders]
        } else {
            s.omega0.clone()
        };
        let drive = s.drive.schedule().unwrap();
        for n in 1..=s.steps {
            let t = (n - 1) as f64 * s.dt;
            let c = rollchain::Compression::at(&drive, t);
            w = dense_solve::step(s.mu, s.mu_plane, s.mu_wall, s.control, c, &w, s.dt).unwrap();
            chain.step(None).unwrap();
            let tol = tolerance::steps(n - 1, s.cylinders, f64::EPSILON);
            for (a, b) in chain.omega().iter().zip(&w) {
                assert!(
                    (a - b).abs() <= tol,
                    "L = {}, step {n}: {a} vs {b}",
                    s.cylinders
                );
            }
        }
    }
}

/// Long chains update the state in place (short ones in a local array): a failed step must
/// leave it as it was there too. L = 16, mu = mu' = 0.2, C = 3.6 from rest: the chatter lifts a
/// cylinder off within the first steps (a `ChatterLiftOff`: the sticking forces are admissible).
#[test]
fn failed_step_leaves_a_long_chain_untouched() {
    let p = Params::new(Friction {
        mu: 0.2,
        mu_plane: 0.2,
    })
    .unwrap();
    let mut chain = Chain::<f64, 16>::new(p, Control::Total, Constant::new(3.6).unwrap(), 0.01)
        .unwrap()
        .with_angles();
    for _ in 0..1000 {
        let before = chain.clone();
        if let Err(e) = chain.step() {
            assert!(matches!(e, StepError::ChatterLiftOff { .. }), "{e}");
            for i in 0..16 {
                assert_eq!(chain.omega()[i].to_bits(), before.omega()[i].to_bits());
                assert_eq!(chain.angles()[i].to_bits(), before.angles()[i].to_bits());
            }
            assert_eq!(chain.steps(), before.steps());
            return;
        }
    }
    panic!("expected a lift-off within 1000 steps");
}

/// A step whose angles or end time would overflow is refused with `NotFinite` naming the
/// quantity and the cylinder (1-based), and changes nothing; short (in-register) and long
/// chains alike. At `dt = 1e154` every step adds `dt omega' ~ dt^2 a ~ 1e307` to the angle
/// of cylinder 1 (it overshoots rolling by `dt a` each step), so a handful of steps
/// overflow it.
#[test]
fn overflowing_angles_are_refused_and_leave_the_state_untouched() {
    fn check<const L: usize>() {
        let p = Params::new(Friction {
            mu: 0.4,
            mu_plane: 0.3,
        })
        .unwrap();
        let c = Constant::new(L as f64 * 0.3 + 2.0).unwrap();
        let mut chain = Chain::<f64, L>::new(p, Control::Total, c, 1e154)
            .unwrap()
            .with_angles();
        for n in 0..100 {
            let (w, th) = (*chain.omega(), chain.angles());
            match chain.step() {
                Ok(()) => assert!(chain.angles().iter().all(|x| x.is_finite())),
                Err(StepError::NotFinite {
                    quantity: Quantity::Theta,
                    index: 1,
                    time,
                }) => {
                    assert!(n >= 1 && time == n as f64 * 1e154, "L = {L}: step {n}");
                    assert_eq!((chain.omega(), chain.angles(), chain.steps()), (&w, th, n));
                    return;
                }
                Err(e) => panic!("L = {L}: expected a non-finite theta'_1, got {e:?}"),
            }
        }
        panic!("L = {L}: the angles never overflowed");
    }
    check::<2>();
    check::<16>();
    // Without angles, the time `n dt` is what overflows: at dt = 1e307 the 18th step would end
    // at 1.8e308 > f64::MAX (omega' stays near dt a ~ 1e307, finite).
    let p = Params::new(Friction {
        mu: 0.4,
        mu_plane: 0.3,
    })
    .unwrap();
    let mut chain =
        Chain::<f64, 1>::new(p, Control::Total, Constant::new(4.0).unwrap(), 1e307).unwrap();
    chain.run(17).unwrap();
    let w = *chain.omega();
    assert!(matches!(
        chain.step(),
        Err(StepError::NotFinite {
            quantity: Quantity::Time,
            index: 0,
            ..
        })
    ));
    assert_eq!((chain.steps(), chain.omega()), (17, &w));
}

/// Messages: values outside 1e-4..1e15 in scientific notation (no 300-digit integers),
/// cylinders numbered from 1 and named as such, the singular implicit solve names `mu'`.
#[test]
fn error_messages_are_readable() {
    let e = StepError::ChainOpens {
        contact: 0,
        normal: -1e-300,
        time: 1e300,
    };
    assert_eq!(
        e.to_string(),
        "inadmissible at t' = 1e300: normal force N_0 = -1e-300 < 0 (the chain opens)"
    );
    let e = StepError::NotFinite {
        quantity: Quantity::Omega,
        index: 1,
        time: 12.5,
    };
    assert_eq!(
        e.to_string(),
        "non-finite omega' of cylinder 1 in the step from t' = 12.5"
    );
    let e = StepError::NotFinite {
        quantity: Quantity::Normal,
        index: 0,
        time: 0.0,
    };
    assert!(e.to_string().contains("N_0 (contact 0)"));
    let e = StepError::Degenerate {
        cylinder: 2,
        time: 0.0,
    };
    assert!(e.to_string().contains("mu' = 1"), "{e}");
    let e = Params::new(Friction {
        mu: 0.4,
        mu_plane: 1e20,
    })
    .unwrap_err();
    assert!(e.to_string().contains("= 4e19 "), "{e}");
}

/// The contact accessors of `Forces` against the balance laws, on Fig. 7's chain with rough
/// walls under the sign ansatz (which computes the accelerations from the forces): Eq. (8)
/// `S_i = N_i - N_{i-1}`, Eq. (9) `R_i = 1 - T_i + T_{i-1}` and Eq. (10)
/// `a_i = 2 (T_{i-1} + T_i + S_i)` read through `normal_at(k)` and `tangential_at(k)`,
/// `k = 0..=L`, every step while the chain spins up; both accessors give `None` past the
/// right wall. Residuals: a few roundings of forces of size `C`, `16 eps (1 + C)`.
#[test]
fn force_accessors_satisfy_the_balance_laws() {
    let c = 1.6;
    let p = Params::with_wall_friction(
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        0.2,
    )
    .unwrap();
    let drive = Constant::new(c).unwrap();
    let mut chain =
        Chain::<f64, 4, _, WallFriction<f64>>::new(p, Control::Total, drive, 0.01).unwrap();
    assert_eq!(Constant::new(c).unwrap().value(), c);
    let mut f = Forces::<f64, 4>::default();
    let tol = tolerance::closed_form(c);
    for _ in 0..500 {
        chain.step_observed(&mut f).unwrap();
        assert_eq!(f.compression, c);
        assert_eq!((f.normal_at(5), f.tangential_at(5)), (None, None));
        for i in 1..=4 {
            let (n, m) = (f.normal_at(i).unwrap(), f.normal_at(i - 1).unwrap());
            let (t, tl) = (f.tangential_at(i).unwrap(), f.tangential_at(i - 1).unwrap());
            let (r, s, a) = (f.reaction[i - 1], f.plane[i - 1], f.accel[i - 1]);
            assert!((s - (n - m)).abs() <= tol, "(8) at {i}: {s} vs {}", n - m);
            assert!((r - (1.0 - t + tl)).abs() <= tol, "(9) at {i}");
            assert!((a - 2.0 * (tl + t + s)).abs() <= 2.0 * tol, "(10) at {i}");
        }
    }
}

/// The regularisations' potentials `H` (the even convex antiderivatives of `reg`): `H(0) = 0`,
/// even, and `H' = reg` and `reg' = slope` by central differences `h = 1e-5` on
/// `[-4, 4]`, within the difference's truncation `h^2 max|reg''| / 6 <= 1e-10` and its
/// round-off `eps max|H| / h <= 1e-10` (the ramp's kinks at `+-1` are stepped over).
#[test]
fn regularisation_potentials_are_antiderivatives() {
    use rollchain::{Law, Ramp, Tanh};
    fn check<G: Law<f64>>(name: &str) {
        assert_eq!(G::potential(0.0), 0.0, "{name}");
        let h = 1e-5;
        for i in -400..=400 {
            let x = i as f64 / 100.0 + 0.003;
            assert_eq!(G::potential(x), G::potential(-x), "{name} even at {x}");
            let d = (G::potential(x + h) - G::potential(x - h)) / (2.0 * h);
            assert!(
                (d - G::reg(x)).abs() <= 2e-10,
                "{name}: H'({x}) = {d} vs {}",
                G::reg(x)
            );
            let s = (G::reg(x + h) - G::reg(x - h)) / (2.0 * h);
            if (x.abs() - 1.0).abs() > h {
                assert!((s - G::slope(x)).abs() <= 2e-10, "{name}: reg'({x})");
            }
        }
    }
    check::<Ramp>("ramp");
    check::<Tanh>("tanh");
}

/// The one finiteness check of a force record: a NaN planted in any entry is the one named,
/// with its contact (`N`, `T`: `k = 0..=L`) or cylinder (1-based) index, and an earlier entry
/// (in the documented order) wins over a later one.
#[test]
fn forces_name_their_first_non_finite_entry() {
    const L: usize = 3;
    let clean = Forces::<f64, L>::default();
    assert_eq!(clean.first_non_finite(), None);
    type Plant = fn(&mut Forces<f64, L>, usize);
    let fields: [(Quantity, Plant, std::ops::RangeInclusive<usize>); 6] = [
        (Quantity::Normal, |f, k| set_contact(f, k, true), 0..=L),
        (Quantity::Tangential, |f, k| set_contact(f, k, false), 0..=L),
        (
            Quantity::Reaction,
            |f, i| f.reaction[i - 1] = f64::NAN,
            1..=L,
        ),
        (
            Quantity::Plane,
            |f, i| f.plane[i - 1] = f64::INFINITY,
            1..=L,
        ),
        (Quantity::Accel, |f, i| f.accel[i - 1] = f64::NAN, 1..=L),
        (
            Quantity::Compression,
            |f, _| f.compression = f64::NAN,
            0..=0,
        ),
    ];
    for (q, plant, range) in fields {
        for index in range {
            let mut f = clean;
            plant(&mut f, index);
            assert_eq!(f.first_non_finite(), Some((q, index)), "{q:?} {index}");
            // a NaN acceleration of the last cylinder, the last entry, does not hide it
            f.accel[L - 1] = f64::NAN;
            assert_eq!(
                f.first_non_finite(),
                Some((q, index)),
                "{q:?} {index} + accel"
            );
        }
    }
}

fn set_contact(f: &mut Forces<f64, 3>, k: usize, normal: bool) {
    match (k, normal) {
        (0, true) => f.n_left = f64::NAN,
        (0, false) => f.t_left = f64::NEG_INFINITY,
        (k, true) => f.normal[k - 1] = f64::NAN,
        (k, false) => f.tangential[k - 1] = f64::NAN,
    }
}

/// Every quantity's message names its symbol and index.
#[test]
fn non_finite_messages_name_the_quantity() {
    let cases = [
        (Quantity::Compression, 0, "non-finite compression in"),
        (Quantity::Normal, 2, "normal force N_2 (contact 2)"),
        (Quantity::Tangential, 0, "tangential force T_0 (contact 0)"),
        (Quantity::Reaction, 3, "plane reaction R_3 of cylinder 3"),
        (Quantity::Plane, 1, "plane force S_1 of cylinder 1"),
        (Quantity::Accel, 4, "acceleration of cylinder 4"),
        (Quantity::Omega, 2, "omega' of cylinder 2"),
        (Quantity::Theta, 5, "angle theta' of cylinder 5"),
        (Quantity::Time, 0, "non-finite time in"),
    ];
    for (quantity, index, text) in cases {
        let e = StepError::NotFinite {
            quantity,
            index,
            time: 1.5,
        };
        let s = e.to_string();
        assert!(s.contains(text) && s.ends_with("t' = 1.5"), "{s}");
    }
}

/// `Float::unit_sign` (the sign step's branch-free contact sign) is the paper's `sgn` exactly:
/// `+-1` for every non-zero finite value, including subnormals and the extremes, and `+0`
/// (not `-0`, whose sign would reach the forces as `-0 x`) for both zeros. A sign slip, an
/// ordered compare that drops negatives or a `-0` leaks out here.
#[test]
fn unit_sign_is_sgn_bit_for_bit() {
    use rand::{Rng, SeedableRng};
    use rollchain::Float;
    fn check<F: Float + core::fmt::Debug>(x: F, bits: fn(F) -> u64) {
        let want = match x.sgn() {
            1 => F::ONE,
            -1 => -F::ONE,
            _ => F::ZERO,
        };
        assert_eq!(bits(x.unit_sign()), bits(want), "unit_sign({x:?})");
    }
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(11);
    let edges = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        f64::MIN_POSITIVE,
        -5e-324,
        f64::MAX,
        f64::MIN,
    ];
    for x in edges
        .into_iter()
        .chain((0..100_000).map(|_| f64::from_bits(rng.gen())))
    {
        if x.is_finite() {
            check(x, f64::to_bits);
            check(x as f32, |y: f32| y.to_bits() as u64);
        }
    }
}

/// A step whose forces are finite and admissible but whose new `omega'` overflows is refused
/// with `NotFinite` naming `omega'`, and changes nothing. At `dt = f64::MAX` the update's
/// `2 dt` is infinite: from rest the forces are the rest forces (finite, `N >= 0`, `R = 1`),
/// and the first cylinder's `omega' = 0 + (inf (T_l + T_r) + 2 dt mu' s R)` is not finite.
/// Only the finiteness part of the step's admissibility test can refuse it.
#[test]
fn overflowing_velocities_with_admissible_forces_are_refused() {
    fn check<const L: usize>() {
        let p = Params::new(Friction {
            mu: 0.4,
            mu_plane: 0.3,
        })
        .unwrap();
        let c = Constant::new(L as f64 * 0.3 + 2.0).unwrap();
        let mut chain = Chain::<f64, L>::new(p, Control::Total, c, f64::MAX).unwrap();
        let w = *chain.omega();
        match chain.step() {
            Err(StepError::NotFinite {
                quantity: Quantity::Omega,
                index,
                ..
            }) => assert!((1..=L).contains(&index), "L = {L}: index {index}"),
            r => panic!("L = {L}: expected a non-finite omega', got {r:?}"),
        }
        assert_eq!((chain.omega(), chain.steps()), (&w, 0));
    }
    check::<1>();
    check::<2>();
    check::<16>();
    // the ensemble's lanes take the same test: lane 0 fails first, nothing moves
    let p = [Params::new(Friction {
        mu: 0.4,
        mu_plane: 0.3,
    })
    .unwrap(); 2];
    let c = [Constant::new(2.6).unwrap(); 2];
    let mut lanes = rollchain::Ensemble::<f64, 2, 2>::new(p, Control::Total, c, f64::MAX).unwrap();
    let e = lanes.step().unwrap_err();
    assert!(matches!(
        (e.lane, e.error),
        (
            0,
            StepError::NotFinite {
                quantity: Quantity::Omega,
                ..
            }
        )
    ));
    assert_eq!(
        (lanes.lane(0), lanes.lane(1), lanes.steps()),
        ([0.0; 2], [0.0; 2], 0)
    );
}
