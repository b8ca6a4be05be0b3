//! Each closed form of the oracle against the kernel's force solve or simulation, over many
//! parameter values, and the printed formulas the simulation contradicts (docs/errata.md).

use rollchain::Friction;
use rollchain_host::run::Drive;
mod common;
use common::*;
use proptest::prelude::*;
use rollchain::Control;
use rollchain_host::reference::oracle::{self, Coefficients};
use rollchain_host::run::{build, Scene};

proptest! {
    #![proptest_config(config(256))]

    /// Eq. (14): with every contact sliding forward (omega' = 0.5 everywhere), an interior
    /// cylinder accelerates at exactly 4 (T_{i-1} - T*), with `T_{i-1}` from the independent
    /// dense solve (`dense_solve::solve`), not the kernel's. Round-off: the kernel's accel is a
    /// sum of O(C) terms and the dense solve is backward stable, bound 64 eps (1 + C). A
    /// draw whose state is inadmissible is not rejected: the kernel must refuse it exactly
    /// when the dense solve has a negative `N` or `R`. (Eq. (14) is the state `s = sigma = +1`
    /// of every contact; other sign slots have no closed form of this kind, and are covered by
    /// `recurrence_matches_dense_solve` over random velocities.)
    #[test]
    fn eq14_t_star(l in 3usize..=12, mu in 0.0..0.9f64, mu_plane in 0.0..0.9f64, extra in 0.0..3.0f64) {
        let c = l as f64 * mu_plane + extra;
        let mut s = Scene::new(l, Friction { mu, mu_plane }, Drive::Constant { mean: c }, 0.01, 0);
        s.omega0 = vec![0.5; l];
        let f = build(&s).unwrap().forces();
        let dense = rollchain_host::reference::dense_solve::solve(mu, mu_plane, 0.0, Control::Total, c, &s.omega0).unwrap();
        // Where the kernel refuses the state, the dense solve has a negative force: a chain
        // that opens or a cylinder that lifts off (beyond round-off of the forces' size).
        let slack = 1e-9 * (1.0 + c);
        let lowest = dense.normal.iter().chain(&dense.reaction).fold(f64::INFINITY, |m, &x| m.min(x));
        if lowest.abs() <= slack {
            return Ok(()); // on the admissibility boundary to round-off: either answer is right
        }
        prop_assert_eq!(f.is_err(), lowest < 0.0, "kernel {:?}, dense minimum force {}", f.as_ref().err(), lowest);
        let Ok(f) = f else { return Ok(()) };
        // the kernel's accelerations against Eq. (14) on the dense solve's T_0..T_L
        let residual = oracle::eq14_residual(mu, mu_plane, &dense.tangential, &f.accel);
        prop_assert!(residual <= tolerance::force_solve(c), "{residual}");
        // and the closed form of the whole start-up state
        let start = oracle::all_sliding_accel(l, &Coefficients { mu, mu_plane, mu_wall: 0.0 }, Control::Total, c);
        for (a, b) in f.accel.iter().zip(&start) {
            prop_assert!((a - b).abs() <= tolerance::force_solve(c));
        }
    }

    /// One cylinder with wall friction: d omega'/dt' = 2 mu'/(1 - mu' mu'' sgn) - 2 mu'' sgn C
    /// (constant while the sign holds; the explicit step is exact, round-off per step).
    #[test]
    fn one_cylinder_spin_up(mu_plane in 0.0..0.9f64, mu_wall in 0.0..0.9f64, c in 0.5..5.0f64, w0 in prop_oneof![-0.9..-0.1f64, 0.1..0.9f64]) {
        let mut s = Scene::new(1, Friction { mu: 0.4, mu_plane }, Drive::Constant { mean: c }, 0.01, 0);
        s.mu_wall = mu_wall;
        s.omega0 = vec![w0];
        let f = build(&s).unwrap().forces();
        prop_assume!(f.is_ok());
        let a = f.unwrap().accel[0];
        let exact = oracle::one_cylinder_accel(mu_plane, mu_wall, c, w0.signum());
        prop_assert!((a - exact).abs() <= tolerance::closed_form(c), "{a} vs {exact}");
    }

    /// Eq. (20): for a long counter-rotating array (p_1 ~ 0) its first internal contact sticks,
    /// by Eqs. (15), (18), (19), exactly when T_{i0} lies between the lower bound and T**.
    /// Checked on the oracle's own Eq. (18) forces just inside and just outside T**.
    #[test]
    fn eq20_t_star_star_bounds_the_left_force(mu in 0.05..0.9f64, mu_plane in 0.05..0.6f64) {
        let l3 = 200;
        let tss = oracle::t_star_star(mu, mu_plane);
        let sticks = |t0: f64| {
            let t1 = oracle::counter_rotating_tangential(mu_plane, l3, t0, 0.0, 1).unwrap();
            let n0 = -t0 / mu;
            let n1 = n0 + mu_plane - mu_plane * (t1 - t0); // Eq. (15), l = 1
            t1.abs() <= mu * n1
        };
        let d = 1e-6;
        prop_assert!(sticks(tss - d));
        prop_assert!(!sticks(tss + d));
        prop_assert!(oracle::t_star_star(mu, mu_plane) > oracle::t_star(mu, mu_plane));
    }

    /// Long chains: the closed forms stay finite (alpha^L3 and q^i evaluated through
    /// logarithms): p_l in [0, 1], monotone, and Eq. (17) finite for L3 = 256 at mu' = 0.9.
    #[test]
    fn closed_forms_do_not_overflow(mu_plane in 0.0..0.95f64, l3 in 1usize..=256) {
        let a = oracle::counter_rotating_accel(mu_plane, l3, -0.1, 0.0).unwrap();
        prop_assert!(a.is_finite());
        let mut prev = 0.0;
        for l in 0..=l3 {
            let p = oracle::weight(mu_plane, l3, l).unwrap();
            prop_assert!((0.0..=1.0 + 1e-12).contains(&p) && p >= prev - 1e-15);
            prev = p;
        }
        prop_assert!((oracle::weight(mu_plane, l3, l3).unwrap() - 1.0).abs() < 1e-12);
    }
}

/// The printed phase-I bound `L1 <= X` fails on the paper's own Fig. 7 at 1.4: the simulated
/// transient phase I is cylinder 1 (it alone rolls while cylinders 2-4 accelerate as one
/// array) while X = 0.67; the corrected `X < L1 <= X + 1` holds (docs/errata.md, E1).
#[test]
fn erratum_phase1_bound_on_fig7() {
    let c = Coefficients {
        mu: 0.4,
        mu_plane: 0.3,
        mu_wall: 0.0,
    };
    let s = Scene::new(
        4,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 1.4 },
        0.002,
        7_500,
    );
    let r = record(&s);
    // at t' = 15 cylinder 1 rolls, cylinders 2..4 counter-rotate with |omega'| < 1
    let smp = &r.samples[7_500];
    let band = chatter(&s, r.n_max());
    assert!((smp.omega[0] - 1.0).abs() <= band);
    assert!(smp.omega[1..]
        .iter()
        .all(|w| w.abs() < rollchain_host::run::record::ROLLING));
    assert!(
        (smp.omega[1] + smp.omega[2]).abs() <= band && (smp.omega[2] + smp.omega[3]).abs() <= band
    );
    // the simulated transient phase I: the leading cylinders rolling with the plane at t' = 15
    let measured_l1 = smp
        .omega
        .iter()
        .take_while(|w| (*w - 1.0).abs() <= band)
        .count();
    assert!(measured_l1 >= 1);
    // the measured mean N_0 of the transient, against the oracle's transient structure
    let tail: Vec<f64> = r.samples[5_000..]
        .iter()
        .map(|x| x.forces.as_ref().unwrap().normal[0])
        .collect();
    let n0 = tail.iter().sum::<f64>() / tail.len() as f64;
    let tr = oracle::two_phase(4, &c, Control::Total, 1.4, 1).unwrap();
    assert!(
        (n0 - tr.normal[0]).abs() < 0.01,
        "N_0 {n0} vs {}",
        tr.normal[0]
    );
    let x = oracle::phase1_bound(&c, n0).unwrap();
    assert!(
        measured_l1 as f64 > x,
        "printed bound L1 <= X would hold: X = {x}"
    );
    assert!(x < measured_l1 as f64 && measured_l1 as f64 <= x + 1.0);
    assert_eq!(oracle::phase1_length(&c, n0, 4).unwrap(), measured_l1);
}
