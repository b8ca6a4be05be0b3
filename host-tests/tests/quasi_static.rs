//! The quasi-static chain, the fit's replica (`experiment::quasi_static`), against the full
//! simulation (the stick-capturing stepper, exact) and against the push it is driven by.

use rollchain::Compression;
use rollchain_host::experiment::push::{Push, PushModel};
use rollchain_host::experiment::quasi_static::{self, Patterns};
use rollchain_host::experiment::setups::{simulate, transitions, Name, Setup};

/// Fig. 2's set-up (log-normal push, `T = 1 s`, 6870 s). The quasi-static chain leaves out the
/// transient after each change of pattern; during one, a cylinder's `omega'` differs from its
/// quasi-static `+-1` by at most 2 (`|omega'| <= 1`), for at most the longest transition
/// between the push's extremes, `T'_trans` ([`transitions`]). So every angle differs from the
/// full simulation's by at most `2 T'_trans` per change of pattern (reduced angle), summed over
/// the quasi-static chain's changes; and each phase-I length's time fraction by at most the
/// full simulation's fraction of steps caught in a transient.
#[test]
fn the_quasi_static_chain_follows_the_full_simulation() {
    let setup = Setup::of(Name::Fig2);
    let patterns = Patterns::of(&setup).unwrap();
    let q = quasi_static::simulate(&setup, &patterns).unwrap();
    let f = simulate(&setup).unwrap();
    let t_trans = transitions(&setup)
        .unwrap()
        .iter()
        .map(|t| t.duration)
        .fold(0.0, f64::max);
    let bound = setup
        .scales
        .radians(2.0 * t_trans * q.changes as f64)
        .to_degrees();
    let worst = (0..setup.cylinders)
        .flat_map(|i| {
            q.exact[i]
                .iter()
                .zip(&f.exact[i])
                .map(|(a, b)| (a - b).abs())
        })
        .fold(0.0, f64::max);
    assert!(worst <= bound, "angles differ by {worst} deg > {bound} deg");
    let transient = f.fractions[setup.cylinders + 1];
    for (l1, (a, b)) in q
        .fractions
        .iter()
        .zip(&f.fractions)
        .enumerate()
        .take(setup.cylinders + 1)
    {
        assert!(
            (a - b).abs() <= transient,
            "p(L1 = {l1}): {a} vs {b} (transients {transient})"
        );
    }
    assert_eq!(q.t, f.t);
}

/// A telegraph push spends its time at two levels; the quasi-static chain spends it in the two
/// levels' patterns: the time fraction of each phase-I length is the push's own time at (or
/// ramping across the edge between) its patterns, read from its corners, to round-off (1e-12).
#[test]
fn a_telegraph_push_splits_the_time_between_two_patterns() {
    let mut setup = Setup::of(Name::Fig2);
    setup.push_model = PushModel::Telegraph {
        contrast: 0.6,
        switching_rate: 0.02,
        seed: 5,
    };
    let patterns = Patterns::of(&setup).unwrap();
    let q = quasi_static::simulate(&setup, &patterns).unwrap();
    let push = setup.drive().unwrap();
    let Push::Telegraph(p) = &push else {
        panic!("a telegraph push")
    };
    let (lo, hi) = (setup.push() * 0.4, setup.push() * 1.6);
    let l1 = |n: f64| {
        let b = patterns.band(n);
        patterns
            .pattern(b)
            .unwrap()
            .iter()
            .take_while(|&&s| s > 0.0)
            .count()
    };
    assert_ne!(l1(lo), l1(hi), "the levels have different patterns");
    // the time at the high level's pattern is the time with N above the last edge below it
    let edge = patterns.edges().filter(|&e| e < hi).last().unwrap();
    assert!(edge > lo);
    let end = setup.scales.reduced_time(*q.t.last().unwrap());
    let mut corners: Vec<(f64, f64)> = p.corners().filter(|c| c.0 < end).collect();
    corners.push((end, push.at(end)));
    let high: f64 = corners
        .windows(2)
        .map(|w| time_above(w[0].0, w[0].1, w[1].0, w[1].1, edge))
        .sum();
    let expected = high / end;
    let got = q.fractions[l1(hi)];
    assert!((got - expected).abs() <= 1e-12, "{got} vs {expected}");
}

/// Time of the linear segment from `(t0, v0)` to `(t1, v1)` spent above `e`.
fn time_above(t0: f64, v0: f64, t1: f64, v1: f64, e: f64) -> f64 {
    match (v0 >= e, v1 >= e) {
        (true, true) => t1 - t0,
        (false, false) => 0.0,
        (a, _) => {
            let tc = t0 + (t1 - t0) * (e - v0) / (v1 - v0);
            if a {
                tc - t0
            } else {
                t1 - tc
            }
        }
    }
}

/// Eqs. (22)-(23) on a push whose events are known exactly: a telegraph push whose two levels
/// lie on either side of one pattern edge (`N = edge`, levels `0.7 edge`, `1.3 edge`: within
/// one band's factor `(1 + mu)/(1 - mu) = 2.33` of it), so every switch flips the last
/// cylinder once. Its sign changes are then the push's crossings of the edge, read from the
/// push's corners (to 1e-9 s over 1e6 s; measured 1e-12); their intervals are the dwell times, exponential
/// (Eq. (23), with `1 / tau_bar`: the Kolmogorov-Smirnov distance within its 99 % critical
/// value `1.63 / sqrt(n)`); and the angles' `2D` gives `tau_bar` by Eq. (22) for a velocity
/// that flips at every event, `tau_bar = 2 D / omega_p^2`, within 5 times the estimate's
/// relative error `sqrt(2 W / T_run)` (`W` the widest lag of the slope's fit, `T_run` the
/// run), and the paper's bound `tau_bar >= D / omega_p^2`.
#[test]
fn sign_changes_follow_eqs_22_and_23_under_a_telegraph_push() {
    use rollchain_host::experiment::setups::Confinement;
    use rollchain_host::studies::inference::events::intervals;
    let mut setup = Setup::of(Name::Fig2);
    let edge = Patterns::of(&setup)
        .unwrap()
        .edges()
        .find(|&e| e > 0.03)
        .unwrap();
    setup.confinement = Confinement::Push { mean: edge };
    setup.push_model = PushModel::Telegraph {
        contrast: 0.3,
        switching_rate: 0.05,
        seed: 11,
    };
    setup.duration = 1e6;
    let e = intervals(&setup, setup.cylinders, 1e-2).unwrap();
    // the crossings of the edge, from the push's corners
    let push = setup.drive().unwrap();
    let Push::Telegraph(p) = &push else {
        panic!("a telegraph push")
    };
    let per_s = setup.scales.reduced_time(1.0);
    let end = setup.scales.reduced_time(setup.duration);
    let corners: Vec<(f64, f64)> = p.corners().filter(|c| c.0 < end).collect();
    let crossings: Vec<f64> = corners
        .windows(2)
        .filter(|w| (w[0].1 - edge) * (w[1].1 - edge) < 0.0)
        .map(|w| (w[0].0 + (w[1].0 - w[0].0) * (edge - w[0].1) / (w[1].1 - w[0].1)) / per_s)
        .collect();
    assert_eq!(e.events, crossings.len());
    let (_, events) = quasi_static::sign_changes(&setup, &Patterns::of(&setup).unwrap()).unwrap();
    let late = events[setup.cylinders - 1]
        .iter()
        .zip(&crossings)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(late <= 1e-9, "sign changes off the crossings by {late} s");
    let tau: Vec<f64> = crossings.windows(2).map(|w| w[1] - w[0]).collect();
    let worst = tau
        .iter()
        .zip(&e.intervals)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst <= 1e-9, "intervals differ by {worst} s");
    let n = e.intervals.len() as f64;
    assert!(e.ks <= 1.63 / n.sqrt(), "KS {} > {}", e.ks, 1.63 / n.sqrt());
    let w = setup.omega_p();
    let from_2d = e.two_d / (w * w);
    let widest = 100.0 * setup.snapshot;
    let rel = (2.0 * widest / setup.duration).sqrt();
    assert!(
        (e.mean_interval / from_2d - 1.0).abs() <= 5.0 * rel,
        "tau_bar {} vs 2D / omega_p^2 = {from_2d} (5 x {rel})",
        e.mean_interval
    );
    assert!(e.mean_interval >= e.bound);
}
