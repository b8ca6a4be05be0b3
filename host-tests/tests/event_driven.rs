//! The exact event-driven reference against the oracle's closed forms (Sec. III B). Every
//! segment's accelerations come from a dense solve, so they agree with a closed form to a few
//! ulps of the largest force: tolerance `64 eps (1 + C)`. Event times are roots of linear
//! functions at constant compression: `64 eps (1 + t)`.

use rollchain::Friction;
use rollchain_host::reference::event_driven::{integrate, ContactId};
use rollchain_host::reference::oracle;
use rollchain_host::run::Drive;
use rollchain_host::run::Scene;

mod common;

fn tol(c: f64) -> f64 {
    common::tolerance::force_solve(c)
}

fn lock(t: &rollchain_host::reference::event_driven::Trajectory, id: ContactId) -> f64 {
    t.locks.iter().find(|(c, _)| *c == id).expect("locks").1
}

/// Fig. 5: from omega' = -1 the cylinder spins up at 2 mu' (also with wall friction, the
/// oracle's one-cylinder rate on either side of 0) and locks at omega' = 1.
#[test]
fn one_cylinder() {
    let mut s = Scene::new(
        1,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 4.0 },
        0.01,
        1,
    );
    s.omega0 = vec![-1.0];
    let t = integrate(&s, 6.0);
    assert!(t.outcome.is_ok());
    let a = t.segments[0].a0[0] + 4.0 * t.segments[0].a1[0];
    assert!((a - oracle::one_cylinder_accel(0.3, 0.0, 4.0, -1.0)).abs() <= tol(4.0));
    let t_lock = lock(&t, ContactId::Plane(1));
    assert!((t_lock - 2.0 / 0.6).abs() <= tol(t_lock));
    assert_eq!(t.omega_at(6.0), vec![1.0]);
    // mu'' = 0.2, C = 1: the rate below and above omega' = 0 (the wall contact reverses).
    let mut s = Scene::new(
        1,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 1.0 },
        0.01,
        1,
    );
    s.mu_wall = 0.2;
    s.omega0 = vec![-0.5];
    let t = integrate(&s, 0.2);
    let a = t.segments[0].a0[0] + t.segments[0].a1[0];
    assert!((a - oracle::one_cylinder_accel(0.3, 0.2, 1.0, -1.0)).abs() <= tol(1.0));
}

/// Fig. 6: the pair counter-rotates from the start (contact 1 stuck), accelerates at Eq. (17)'s
/// `2 mu'^2` and cylinder 1 locks at `1 / (2 mu'^2)`; then exactly +-.
#[test]
fn two_cylinders() {
    let s = Scene::new(
        2,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 4.0 },
        0.01,
        1,
    );
    let t = integrate(&s, 15.0);
    assert!(t.outcome.is_ok());
    assert_eq!(lock(&t, ContactId::Contact(1)), 0.0);
    let a = t.segments[0].a0[0] + 4.0 * t.segments[0].a1[0];
    assert!((a - oracle::two_cylinder_accel(0.3)).abs() <= tol(4.0));
    let t_lock = lock(&t, ContactId::Plane(1));
    assert!((t_lock - 1.0 / 0.18).abs() <= tol(t_lock) / 0.18);
    assert_eq!(t.omega_at(15.0), vec![1.0, -1.0]);
}

/// Fig. 7: after cylinder 1 locks, cylinders 2-4 accelerate as a counter-rotating array at
/// Eq. (17) with `T_{i0} = T_1` (the sliding contact's `-mu N_1`) and the frictionless right
/// wall; the steady patterns are the paper's ++-+ (1.4) and +-+- (1.6), exactly.
#[test]
fn four_cylinders() {
    for (c, pattern) in [(1.4, [1.0, 1.0, -1.0, 1.0]), (1.6, [1.0, -1.0, 1.0, -1.0])] {
        let s = Scene::new(
            4,
            Friction {
                mu: 0.4,
                mu_plane: 0.3,
            },
            Drive::Constant { mean: c },
            0.01,
            1,
        );
        let t = integrate(&s, 80.0);
        assert!(t.outcome.is_ok());
        let t1 = lock(&t, ContactId::Plane(1));
        let seg = t
            .segments
            .iter()
            .find(|g| g.t0 >= t1 && g.t1 > g.t0)
            .expect("array segment");
        let a2 = seg.a0[1] + c * seg.a1[1];
        // The array's own accelerations alternate in sign with equal magnitude.
        let a3 = seg.a0[2] + c * seg.a1[2];
        assert!((a2 + a3).abs() <= tol(c));
        // Eq. (17) from the segment's own T_1 (sliding, -mu N_1) and T_4 = 0.
        let t1_force = seg.tan0[1] + c * seg.tan1[1];
        assert!(t1_force < 0.0);
        let eq17 = oracle::counter_rotating_accel(0.3, 3, t1_force, 0.0).unwrap();
        assert!(
            (a2 - eq17).abs() <= tol(c),
            "C = {c}: {a2} vs Eq. (17) {eq17}"
        );
        assert_eq!(t.omega_at(80.0), pattern.to_vec(), "C = {c}");
    }
}
