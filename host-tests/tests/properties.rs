//! Property tests (proptest) over random parameters, kernel against the oracle and against
//! the independent dense solve.

use rollchain::Friction;
use rollchain_host::run::Drive;
mod common;
use common::*;
use proptest::prelude::*;
use rollchain::{Control, StepError};
use rollchain_host::reference::dense_solve;
use rollchain_host::reference::oracle;
use rollchain_host::run::{build, Scene, StepperChoice};

/// Round-off of `n` steps of an L-cylinder chain ([`tolerance::steps`]).
fn roundoff(n: u64, l: usize) -> f64 {
    tolerance::steps(n, l, f64::EPSILON)
}

/// Angular velocities with exact zeros of the relative velocities mixed in, so that the
/// `sgn(0) = 0` branches are exercised.
fn omega_strategy(l: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(
        prop_oneof![-2.0..2.0f64, Just(0.0), Just(1.0), Just(-1.0)],
        l,
    )
}

proptest! {
    #![proptest_config(config(256))]

    /// The O(L) recurrence against the dense 5L+2 system: same forces and accelerations to
    /// round-off. Both are backward-stable solves of the same system; the bound is
    /// `64 L eps` times the largest force (the recurrence's factors are at most
    /// `(1 + mu mu')/(1 - mu mu') <= 2.3` here, so growth stays below that scale).
    #[test]
    fn recurrence_matches_dense_solve(
        l in 1usize..=24,
        mu in 0.0..0.6f64,
        mu_plane in 0.0..0.6f64,
        mu_wall in prop_oneof![Just(0.0), 0.0..0.6f64],
        total in any::<bool>(),
        c in 0.0..6.0f64,
        seed_omega in omega_strategy(24),
    ) {
        let mut omega: Vec<f64> = seed_omega[..l].to_vec();
        // make some contacts exactly counter-rotating
        for j in (1..l).step_by(3) { omega[j] = -omega[j - 1]; }
        let control = if total { Control::Total } else { Control::Left };
        let mut s = Scene::new(l, Friction { mu, mu_plane }, Drive::Constant { mean: c }, 0.01, 1);
        s.mu_wall = mu_wall;
        s.control = control;
        s.omega0 = omega.clone();
        let chain = build(&s).unwrap();
        let dense = dense_solve::solve(mu, mu_plane, mu_wall, control, c, &omega).unwrap();
        let scale = dense.normal.iter().chain(&dense.tangential).chain(&dense.reaction).fold(1.0f64, |m, x| m.max(x.abs()));
        let tol = tolerance::force_solve_chain(l, scale);
        match chain.forces() {
            Ok(f) => {
                for (a, b) in f.normal.iter().zip(&dense.normal) { prop_assert!((a - b).abs() <= tol, "N {a} vs {b}"); }
                for (a, b) in f.tangential.iter().zip(&dense.tangential) { prop_assert!((a - b).abs() <= tol, "T {a} vs {b}"); }
                for (a, b) in f.reaction.iter().zip(&dense.reaction) { prop_assert!((a - b).abs() <= tol, "R {a} vs {b}"); }
                for (a, b) in f.plane.iter().zip(&dense.plane) { prop_assert!((a - b).abs() <= tol, "S {a} vs {b}"); }
                for (a, b) in f.accel.iter().zip(&dense.accel) { prop_assert!((a - b).abs() <= 4.0 * tol, "accel {a} vs {b}"); }
                // the solve is admissible: the dense one must be too (to round-off)
                prop_assert!(dense.normal.iter().all(|&n| n >= -tol));
                prop_assert!(dense.reaction.iter().all(|&r| r >= -tol));
            }
            Err(StepError::ChainOpens { contact, normal, .. }) => {
                prop_assert!(normal < 0.0);
                prop_assert!((normal - dense.normal[contact]).abs() <= tol);
            }
            Err(StepError::LiftsOff { cylinder, reaction, .. }) => {
                prop_assert!(reaction < 0.0);
                prop_assert!((reaction - dense.reaction[cylinder - 1]).abs() <= tol);
                prop_assert!(dense.normal.iter().all(|&n| n >= -tol), "a negative N must be reported first");
            }
            Err(e) => prop_assert!(false, "unexpected {e}"),
        }
    }
}

proptest! {
    #![proptest_config(config(48))]

    /// Frictionless walls, from rest, constant total compression: the steady state holds only
    /// omega' = +-1 (each mean within `L` chatter bands `dt a_max`), and the pattern is the one
    /// the oracle predicts from the transient structure (phase I + counter-rotating array,
    /// Eq. (17)). The phase-I length obeys the corrected closed-form bound `L1 <= X + 1`,
    /// and `X < L1` when no cylinder decelerates from the start (docs/errata.md).
    #[test]
    fn steady_states_are_plus_minus_one_and_match_the_oracle(
        l in 1usize..=8,
        mu in 0.1..0.5f64,
        mu_plane in 0.1..0.4f64,
        excess in 0.1..0.8f64,
    ) {
        steady_states_are_plus_minus_one_and_match_the_oracle_case(l, mu, mu_plane, excess)?;
    }

    /// A chain started counter-rotating, omega' = (a, -a, a, ...) with |a| < 1 between
    /// frictionless walls, is one counter-rotating array (T_0 = T_L = 0): under the
    /// stick-capturing step (no chatter, so no lift-off of the sign ansatz to reject) it
    /// accelerates by Eq. (17) and its tangential forces are those of Eq. (18) in every step,
    /// to round-off (amplified by at most alpha per contact of the recurrence (16)).
    #[test]
    fn counter_rotating_array_accelerates_as_eq17(
        l in 2usize..=12,
        mu in 0.3..0.8f64,
        mu_plane in 0.05..0.4f64,
        a in prop_oneof![-0.5..-0.1f64, 0.1..0.5f64],
        extra in 1.0..3.0f64,
    ) {
        counter_rotating_array_accelerates_as_eq17_case(l, mu, mu_plane, a, extra)?;
    }

    /// Phase-I force growth: in the steady state, the time-averaged tangential forces of the
    /// rolling cylinders (both contacts sliding) follow T_i = ((1+mu)/(1-mu))^(i-1) T_1,
    /// T_1 = -mu (1+mu'') N_0 / (1-mu), with the averaged N_0. The averaged equations are exact
    /// but for the residual mean acceleration `r` of the window (at most `2 band / T_w`), which
    /// (13) turns into an error `mu r / (2 (1 - mu))` per cylinder, amplified by
    /// q = (1+mu)/(1-mu) per cylinder along the phase.
    ///
    /// The compression is drawn from the set where the oracle predicts a phase I of at least
    /// three cylinders with a transient (`phase1_excesses`), not rejected after the draw: over
    /// `mu` in [0.11, 0.25] and `mu'` in [0.22, 0.4] that set is never empty (a scan of the
    /// oracle; outside, `mu > 0.3` or small `mu'` leave it empty).
    #[test]
    fn phase1_forces_grow_geometrically(
        mu in 0.11..0.25f64,
        mu_plane in 0.22..0.4f64,
        pick in 0.0..1.0f64,
    ) {
        let excesses = phase1_excesses(mu, mu_plane);
        prop_assert!(!excesses.is_empty(), "no phase-I compression at mu {mu}, mu' {mu_plane}");
        let excess = excesses[((pick * excesses.len() as f64) as usize).min(excesses.len() - 1)];
        phase1_forces_grow_geometrically_case(mu, mu_plane, excess)?;
    }
}

proptest! {
    #![proptest_config(config(48))]

    /// Wall friction (mu'' > 0) adds a third steady value: omega' = 0, a cylinder jammed
    /// against a wall (and neighbours jammed against it). One cylinder between rough walls
    /// accelerates at 2 mu'/(1 - mu' mu'') - 2 mu'' C while 0 < omega' < 1 and at
    /// 2 mu'/(1 + mu' mu'') + 2 mu'' C > 0 below 0, so it ends at 0 when the former is negative,
    /// at 1 otherwise. Longer chains: every steady mean is within `L` chatter bands of -1, 0 or 1,
    /// and of the state that the exact reference reaches by the same time (which of the three).
    #[test]
    fn wall_friction_adds_the_jammed_state(
        l in 1usize..=6,
        mu in 0.1..0.5f64,
        mu_plane in 0.1..0.4f64,
        mu_wall in 0.05..0.6f64,
        excess in 0.1..1.5f64,
    ) {
        wall_friction_adds_the_jammed_state_case(l, mu, mu_plane, mu_wall, excess)?;
    }
}

fn steady_states_are_plus_minus_one_and_match_the_oracle_case(
    l: usize,
    mu: f64,
    mu_plane: f64,
    excess: f64,
) -> Result<(), TestCaseError> {
    let c = l as f64 * mu_plane + excess;
    let s = Scene::new(
        l,
        Friction { mu, mu_plane },
        Drive::Constant { mean: c },
        0.005,
        0,
    );
    let pred = oracle::steady_pattern(l, &s.coefficients(), Control::Total, c).unwrap();
    prop_assume!(pred.is_some());
    let pred = pred.unwrap();
    let tr = &pred.transient;
    prop_assume!(tr.l1 == l || tr.accel.abs() >= 0.01);
    let band = chatter(&s, c);
    let steady = steady_state(&s, band)?;
    // A cylinder k contacts along a stuck cluster from a rolling one deviates by up to k + 1
    // one-step bands (each stuck contact's relative velocity stays within one band).
    let tol = l as f64 * band;
    for w in &steady.omega_mean {
        prop_assert!(
            (w.abs() - 1.0).abs() <= tol,
            "mean omega' {w} not within {tol} of +-1 ({:?})",
            steady.omega_mean
        );
    }
    prop_assert_eq!(
        rollchain_host::run::record::pattern_of(&steady.omega_mean),
        pred.pattern.clone()
    );
    if tr.l1 >= 1 && tr.l1 < l {
        let x = oracle::phase1_bound(&s.coefficients(), tr.normal[0]).unwrap();
        // Lower bound: when the phase is cut by the force criterion, not by a cylinder
        // that decelerates from the start.
        let spin_up = oracle::all_sliding_accel(l, &s.coefficients(), Control::Total, c);
        if spin_up.iter().take_while(|&&a| a > 0.0).count() > tr.l1 {
            prop_assert!(tr.l1 as f64 > x - 1e-9, "L1 = {} but X = {x}", tr.l1);
        }
        if tr.l1 >= 2 {
            prop_assert!(
                tr.l1 as f64 <= x + 1.0 + 1e-9,
                "L1 = {} but X + 1 = {}",
                tr.l1,
                x + 1.0
            );
        }
        prop_assert_eq!(pred.leading_plus, tr.l1 + usize::from(tr.accel > 0.0));
    }
    Ok(())
}

fn counter_rotating_array_accelerates_as_eq17_case(
    l: usize,
    mu: f64,
    mu_plane: f64,
    a: f64,
    extra: f64,
) -> Result<(), TestCaseError> {
    let c = l as f64 * mu_plane + extra;
    let mut s = Scene::new(
        l,
        Friction { mu, mu_plane },
        Drive::Constant { mean: c },
        0.002,
        0,
    )
    .with_stepper(StepperChoice::Implicit);
    let tr = oracle::two_phase(l, &s.coefficients(), Control::Total, c, 0).unwrap();
    prop_assume!(tr.array_sticks && tr.admissible);
    let accel = oracle::counter_rotating_accel(mu_plane, l, 0.0, 0.0).unwrap();
    prop_assert!((accel - tr.accel).abs() <= 1e-12);
    // run until the first cylinder has moved by 0.4 (or 100 time units)
    let t_run = (0.4 / accel.abs()).min(100.0);
    s.steps = (t_run / s.dt) as u64;
    s.omega0 = (0..l).map(|i| if i % 2 == 0 { a } else { -a }).collect();
    let r = try_record(&s);
    prop_assert!(r.is_ok(), "the stick-capturing step failed: {:?}", r.err());
    let r = r.unwrap();
    // Every step is the exact motion of the array to round-off: the velocity carries at
    // most `roundoff(n)` and the slope over the window twice that over its length.
    let (measured, tol) = endpoint_slope(&r.omega_series(0), roundoff(s.steps, l) * (1.0 + c));
    prop_assert!(
        (measured - accel).abs() <= tol,
        "slope {measured} vs Eq. (17) {accel}, tol {tol}"
    );
    // every step's tangential forces against Eq. (18): the recurrence (16) amplifies a
    // rounding by at most alpha per contact
    let alpha = oracle::alpha(mu_plane).unwrap();
    let tol_t = tolerance::counter_rotating_forces(c, alpha, l);
    for k in 1..l {
        let exact = oracle::counter_rotating_tangential(mu_plane, l, 0.0, 0.0, k).unwrap();
        for x in r.samples.iter().filter(|x| x.t > 0.0) {
            let t = x.forces.as_ref().unwrap().tangential[k];
            prop_assert!(
                (t - exact).abs() <= tol_t,
                "T_{k} at t' = {}: {t} vs Eq. (18) {exact}, tol {tol_t}",
                x.t
            );
        }
    }
    Ok(())
}

/// Chain length of the phase-I property.
const PHASE1_L: usize = 8;

/// Excesses `C - L mu'` on a grid of 0.005 in (0, 1.5] at which the oracle predicts a steady
/// phase I of at least three cylinders reached through a transient (`|a| > 0.01`).
fn phase1_excesses(mu: f64, mu_plane: f64) -> Vec<f64> {
    let l = PHASE1_L;
    (1..=300)
        .map(|k| 0.005 * k as f64)
        .filter(|e| {
            let c = l as f64 * mu_plane + e;
            let s = Scene::new(
                l,
                Friction { mu, mu_plane },
                Drive::Constant { mean: c },
                0.005,
                0,
            );
            oracle::steady_pattern(l, &s.coefficients(), Control::Total, c)
                .unwrap()
                .is_some_and(|p| p.leading_plus >= 3 && p.transient.accel.abs() > 0.01)
        })
        .collect()
}

fn phase1_forces_grow_geometrically_case(
    mu: f64,
    mu_plane: f64,
    excess: f64,
) -> Result<(), TestCaseError> {
    let l = PHASE1_L;
    let c = l as f64 * mu_plane + excess;
    let s = Scene::new(
        l,
        Friction { mu, mu_plane },
        Drive::Constant { mean: c },
        0.005,
        0,
    );
    let pred = oracle::steady_pattern(l, &s.coefficients(), Control::Total, c).unwrap();
    // never true of a generated draw (the compression comes from `phase1_excesses`); the
    // recorded counterexamples from before that generator still meet it
    prop_assume!(pred
        .as_ref()
        .is_some_and(|p| p.leading_plus >= 3 && p.transient.accel.abs() > 0.01));
    let pred = pred.unwrap();
    let band = chatter(&s, c);
    // where the sign ansatz lifts off in its chatter, the stick-capturing stepper (no
    // chatter: its steady state is exact to round-off) takes the same scene
    let steady = match steady_state(&s, band) {
        Err(TestCaseError::Reject(_)) => {
            steady_state(&s.clone().with_stepper(StepperChoice::Implicit), 1e-9)?
        }
        other => other?,
    };
    let q = (1.0 + mu) / (1.0 - mu);
    let per = mu * steady.residual / (2.0 * (1.0 - mu)) + 1e-12;
    let n0 = steady.normal_mean[0];
    let mut tol = 0.0;
    // contacts 1..leading_plus-1 join two rolling cylinders
    for i in 1..pred.leading_plus {
        tol = q * tol + per;
        let exact = oracle::phase1_tangential(mu, 0.0, n0, i).unwrap();
        let mean_t = steady.tangential_mean[i];
        prop_assert!(
            (mean_t - exact).abs() <= tol,
            "T_{i}: {mean_t} vs {exact} (tol {tol})"
        );
    }
    Ok(())
}

fn wall_friction_adds_the_jammed_state_case(
    l: usize,
    mu: f64,
    mu_plane: f64,
    mu_wall: f64,
    excess: f64,
) -> Result<(), TestCaseError> {
    let c = l as f64 * mu_plane + excess;
    let mut s = Scene::new(
        l,
        Friction { mu, mu_plane },
        Drive::Constant { mean: c },
        0.005,
        0,
    );
    s.mu_wall = mu_wall;
    let band = chatter(&s, c);
    let steady = steady_state(&s, band)?;
    // as above: up to L one-step bands along a stuck cluster
    let tol = l as f64 * band;
    for w in &steady.omega_mean {
        let d = [(w - 1.0).abs(), w.abs(), (w + 1.0).abs()]
            .into_iter()
            .fold(f64::INFINITY, f64::min);
        prop_assert!(
            d <= tol,
            "mean omega' {w} not within {tol} of -1, 0, 1 ({:?})",
            steady.omega_mean
        );
    }
    // which state: the exact reference's, run to the same time
    let reference = rollchain_host::reference::event_driven::integrate(&s, steady.t_end);
    // Rough walls can leave the exact reference without a consistent set of contact states
    // (2 of the 48 draws, at a contact with zero relative velocity against a wall): those
    // draws say nothing about which state is reached.
    prop_assume!(reference.outcome.is_ok());
    let exact_end = reference.omega_at(steady.t_end);
    for (w, e) in steady.omega_mean.iter().zip(&exact_end) {
        prop_assert!(
            (w - e).abs() <= tol,
            "mean omega' {w} vs the exact reference's {e} ({:?} vs {exact_end:?})",
            steady.omega_mean
        );
    }
    if l == 1 {
        let up = oracle::one_cylinder_accel(mu_plane, mu_wall, c, 1.0);
        prop_assume!(up.abs() > 1e-3);
        let expected = if up < 0.0 { 0.0 } else { 1.0 };
        prop_assert!((steady.omega_mean[0] - expected).abs() <= band);
    }
    Ok(())
}

/// The counterexamples proptest once shrank to (they were kept in
/// `properties.proptest-regressions`, which a fixed-seed run with persistence off never read),
/// replayed as ordinary cases. Four run to their checks and must pass. Three are now rejected
/// by assumptions that were added after they were found (no oracle prediction, a phase I
/// shorter than 3): they are replayed and must be rejected by exactly that assumption, so
/// that widening the generators moves them into the first list.
#[test]
fn recorded_counterexamples() {
    use steady_states_are_plus_minus_one_and_match_the_oracle_case as steady;
    // (case, result, None if it must run to its checks and pass, or the assumption that
    // must reject it)
    let cases: [(&str, Result<(), TestCaseError>, Option<&str>); 7] = [
        (
            "walls L = 6",
            wall_friction_adds_the_jammed_state_case(
                6,
                0.2527301523820909,
                0.1976126500853639,
                0.10204730058767099,
                1.1568014857226274,
            ),
            None,
        ),
        (
            "steady L = 2",
            steady(2, 0.3991834902965996, 0.1, 0.1),
            None,
        ),
        (
            "steady L = 3",
            steady(
                3,
                0.14480928181724742,
                0.11849344548731411,
                0.5175483412295787,
            ),
            Some("pred.is_some()"),
        ),
        (
            "steady L = 4",
            steady(
                4,
                0.24253643118542828,
                0.16177100749896992,
                0.2759601447987652,
            ),
            None,
        ),
        (
            "phase1 a",
            phase1_forces_grow_geometrically_case(
                0.12462362240267343,
                0.24158544799539225,
                0.20755340386432744,
            ),
            Some("leading_plus >= 3"),
        ),
        (
            "phase1 b",
            phase1_forces_grow_geometrically_case(0.12300489721988217, 0.15, 0.1451106534763684),
            Some("leading_plus >= 3"),
        ),
        (
            "eq17 L = 4",
            counter_rotating_array_accelerates_as_eq17_case(
                4,
                0.7127335419065364,
                0.11792750830214835,
                0.0,
                1.0,
            ),
            None,
        ),
    ];
    let wrong: Vec<String> = cases
        .iter()
        .filter_map(|(name, r, why)| match (r, why) {
            (Ok(()), None) => None,
            (Err(TestCaseError::Reject(m)), Some(w)) if m.message().contains(w) => None,
            _ => Some(format!("{name}: {r:?} (expected {why:?})")),
        })
        .collect();
    assert!(wrong.is_empty(), "{wrong:#?}");
}
