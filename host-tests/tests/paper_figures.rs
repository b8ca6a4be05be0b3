//! Kernel against the oracle on the paper's cases (Figs. 5-8). Tolerances come from the
//! sign ansatz's chatter amplitude `dt a_max` (see `common::chatter`), or round-off where the
//! motion has constant acceleration.

mod common;
use common::*;
use rollchain::Control;
use rollchain_host::figures::{fig5_scene, fig6_scene, fig7_scene, fig8_scene};
use rollchain_host::reference::oracle;

/// Fig. 5: from omega' = -1 the cylinder spins up at exactly 2 mu' (constant acceleration:
/// the Euler step is exact, error is round-off, n eps per step), then stays within one step
/// of omega' = 1.
#[test]
fn fig5_spin_up_slope_and_lock() {
    for dt in [0.02, 0.005, 0.001] {
        let mut s = fig5_scene();
        s.dt = dt;
        s.steps = (8.0 / dt) as u64;
        let r = record(&s);
        let rate = oracle::one_cylinder_accel(s.mu_plane, 0.0, 4.0, -1.0);
        assert_eq!(rate, 2.0 * s.mu_plane);
        let mut locked = false;
        for (n, smp) in r.samples.iter().enumerate() {
            let w = smp.omega[0];
            if !locked && w < 1.0 {
                let exact = -1.0 + rate * smp.t;
                assert!(
                    (w - exact).abs() <= tolerance::one_cylinder_steps(n as u64),
                    "dt {dt}: {w} vs {exact}"
                );
            } else {
                locked = true;
                assert!(
                    (w - 1.0).abs() <= dt * rate * (1.0 + 1e-9),
                    "dt {dt}: omega' = {w} left the band"
                );
            }
        }
        assert!(locked);
        assert!((r.summary.omega_mean[0] - 1.0).abs() <= dt * rate);
    }
}

/// Fig. 6: two cylinders counter-rotate, then accelerate together at 2 mu'^2 = 0.18 until the
/// first rolls; steady pattern + -.
#[test]
fn fig6_collective_slope() {
    for dt in [0.01, 0.005, 0.001] {
        let mut s = fig6_scene();
        s.dt = dt;
        s.steps = (15.0 / dt) as u64;
        let r = record(&s);
        let window: Vec<(f64, f64)> = r
            .omega_series(0)
            .into_iter()
            .filter(|p| p.1 > 0.3 && p.1 < 0.8)
            .collect();
        let (measured, tol) = endpoint_slope(&window, chatter(&s, r.n_max()));
        let exact = oracle::two_cylinder_accel(s.mu_plane);
        assert!((exact - 0.18).abs() < 1e-15);
        assert!(
            (measured - exact).abs() <= tol,
            "dt {dt}: slope {measured} vs {exact} (tol {tol})"
        );
        assert_eq!(r.summary.pattern, "+-");
    }
}

/// Fig. 7: L = 4 at 1.4 and 1.6: the paper's patterns, the oracle's pattern, and the
/// counter-rotating array's acceleration, Eq. (17).
#[test]
fn fig7_patterns_and_array_acceleration() {
    for (c, paper) in [(1.4, "++-+"), (1.6, "+-+-")] {
        for dt in [0.01, 0.002] {
            let mut s = fig7_scene(c);
            s.dt = dt;
            s.steps = (60.0 / dt) as u64;
            let r = record(&s);
            let pred = oracle::steady_pattern(4, &s.coefficients(), Control::Total, c)
                .unwrap()
                .unwrap();
            assert_eq!(r.summary.pattern, paper, "C = {c}, dt {dt}");
            assert_eq!(pred.pattern, paper);
            assert_eq!(pred.transient.l1, 1);
            let window: Vec<(f64, f64)> = r
                .omega_series(1)
                .into_iter()
                .filter(|p| p.0 > 5.0 && p.1.abs() > 0.2 && p.1.abs() < 0.8)
                .collect();
            let (measured, tol) = endpoint_slope(&window, chatter(&s, r.n_max()));
            assert!(
                (measured - pred.transient.accel).abs() <= tol,
                "C = {c}, dt {dt}: {measured} vs {} (tol {tol})",
                pred.transient.accel
            );
            // steady state: every cylinder within the chatter band of +-1
            let band = chatter(&s, r.n_max());
            for (i, w) in r.summary.omega_mean.iter().enumerate() {
                assert!(
                    (w.abs() - 1.0).abs() <= band,
                    "C = {c}: cylinder {} mean {w}",
                    i + 1
                );
            }
        }
    }
}

/// Fig. 8: 1.5 and 1.58 + 0.2 cos(w t'). At low frequency the chain follows the quasi-static
/// patterns (fraction of time with omega'_2 > 0 close to the fraction of the cycle in which the
/// oracle predicts `+` for cylinder 2, to within the transition time over the period); at high
/// frequency it stays in the pattern of the mean compression.
#[test]
fn fig8_low_and_high_frequency() {
    for (mean, dominant_positive) in [(1.5, true), (1.58, false)] {
        // low frequency: period 314 against transition times of ~ 20-40
        let s = fig8_scene(mean, 0.02);
        let mut samples = Vec::new();
        rollchain_host::run::record::run(&s, 10, false, |x| samples.push(x.clone())).unwrap();
        let t_from = std::f64::consts::TAU / 0.02;
        let tail: Vec<_> = samples.iter().filter(|x| x.t >= t_from).collect();
        let frac = tail.iter().filter(|x| x.omega[1] > 0.0).count() as f64 / tail.len() as f64;
        let qs = (rollchain_host::figures::quasi_static_mean(&s, t_from)[1] + 1.0) / 2.0;
        // Each switch lags by at most one transition time (< 40 here) per half period (157).
        assert!(
            (frac - qs).abs() <= 2.0 * 40.0 / 314.0,
            "mean {mean}: {frac} vs quasi-static {qs}"
        );
        // high frequency
        let s = fig8_scene(mean, 2.0);
        let mut samples = Vec::new();
        rollchain_host::run::record::run(&s, 10, false, |x| samples.push(x.clone())).unwrap();
        let tail: Vec<_> = samples.iter().filter(|x| x.t >= 100.0).collect();
        let frac = tail.iter().filter(|x| x.omega[1] > 0.0).count() as f64 / tail.len() as f64;
        let expected = if dominant_positive { 1.0 } else { 0.0 };
        assert!(
            (frac - expected).abs() <= 0.05,
            "mean {mean}: fraction {frac}"
        );
        let at_mean = oracle::steady_pattern(4, &s.coefficients(), Control::Total, mean)
            .unwrap()
            .unwrap();
        assert_eq!(at_mean.pattern.as_bytes()[1] == b'+', dominant_positive);
    }
}

/// Figs. 10 and 11 (L = 8, 1.8 + 0.1 cos(w t')): the chain follows the quasi-static sequence
/// of rotation patterns only when the drive holds each pattern longer than the switch into it
/// takes. Even at the drive's maximum 1.9, the switch `+++-+-+- -> ++-+-+-+` takes longer
/// (t' = 451) than the part of a period in which the oracle predicts it at w = 0.005
/// (`0.205 T = 257`), so Fig. 10 barely enters that pattern; at w = 0.001 that window is five
/// times longer (1191) and Fig. 11's fractions agree with the quasi-static ones within 5 % of
/// the period.
#[test]
fn fig10_11_follow_the_quasi_static_patterns_only_when_the_switch_fits() {
    use rollchain_host::figures::{fig10_scene, pattern_fractions, record, switch_time};
    let slow = record(fig10_scene(1e-3), 5000).unwrap();
    for (p, m, q) in pattern_fractions(&slow) {
        assert!((m - q).abs() <= 0.05, "fig11 {p}: {m} vs quasi-static {q}");
    }
    let fast = record(fig10_scene(5e-3), 5000).unwrap();
    let f = pattern_fractions(&fast);
    let high = f
        .iter()
        .find(|e| e.0 == "++-+-+-+")
        .expect("predicted at high C");
    assert!(high.2 > 0.2 && high.1 < 0.05, "fig10 ++-+-+-+: {high:?}");
    let window = high.2 * std::f64::consts::TAU / 5e-3;
    let t = switch_time(&fast.scene, "+++-+-+-", "++-+-+-+", 1.9, 1e4).unwrap();
    let t = t.expect("the switch happens at constant 1.9");
    assert!(t > window, "switch {t} fits in the window {window}");
}
