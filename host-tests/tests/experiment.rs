//! The simulated experiments: the block's push against its closed form, the log-normal drive's
//! exact step mean, the whole-duration run exact at any step (two step sizes agree to
//! round-off), and the phase fractions that Eqs. (24)-(27) infer from the measured total angles
//! against the true time fractions.

use rollchain::Compression;
use rollchain_host::experiment::push::KnotPush;
use rollchain_host::experiment::setups::{phase1_length, simulate, transitions, Name, Setup};

/// `N_0 = mu_b M_b / m`: Fig. 2's 7.5 g block with `mu_b = 0.3` on 56.1 g cylinders.
#[test]
fn the_block_pushes_with_its_friction() {
    let s = Setup::of(Name::Fig2);
    assert!((s.push() - 0.3 * 7.5 / 56.1).abs() < 1e-15, "{}", s.push());
    assert!((s.omega_p() - 0.34377).abs() < 1e-5);
    assert_eq!(Setup::of(Name::Fig12).cylinder, 7);
}

/// The log-normal push is positive, passes through its knots `N_g exp(s z_k)`, is linear
/// between them (so `linear_until` is the next knot; midpoint against the mean of the ends to
/// 1e-12 relative, the rounding of the knot index `(t - phi) / h`), and its step mean over
/// several knots equals the trapezoids between the knots (round-off of some 40 additions,
/// 1e-13 relative).
#[test]
fn the_log_normal_push_is_piecewise_linear_and_positive() {
    let p = KnotPush::log_normal(0.04, 0.8, 100.0, 9).unwrap();
    let mut t = 3.0;
    let mut knots = Vec::new();
    for _ in 0..50 {
        let next = p.linear_until(t).unwrap();
        assert!(next > t);
        // linear between t and next: the midpoint is the mean of the ends
        let mid = p.at(0.5 * (t + next));
        let ends = 0.5 * (p.at(t) + p.at(next));
        // x = (t - phi) / h carries the rounding of t / h (up to 50 here): 1e-12 relative
        assert!((mid - ends).abs() <= 1e-12 * ends, "{mid} {ends}");
        assert!(p.at(next) > 0.0);
        knots.push((next, p.at(next)));
        t = next;
    }
    let (t0, t1) = (knots[2].0 + 1.0, knots[40].0 - 1.0);
    let mut pts = vec![(t0, p.at(t0))];
    pts.extend(knots.iter().copied().filter(|&(tk, _)| tk > t0 && tk < t1));
    pts.push((t1, p.at(t1)));
    let integral: f64 = pts
        .windows(2)
        .map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0))
        .sum();
    let mean = p.mean_over(t0, t1);
    assert!(
        (mean * (t1 - t0) - integral).abs() <= 1e-13 * integral,
        "{mean}"
    );
}

/// The experiments' runs are exact at any step: each set-up over its whole 6870 s, with its
/// own push (log deviation 0.8), with 9 steps per snapshot and with 1 (1 s and 9 s, about
/// 1.3e5 and 1.2e6 reduced time units, each step holding knots of the drive and pattern
/// changes), gives the same angles at every snapshot to the round-off of their sums: some
/// 7e4 pieces each add a rounding of the reduced angle (up to 6e8, an ulp of 1.2e-7, which is
/// 3e-13 deg), 8e-11 deg as a random walk; bound 1e-9 deg, measured at most 2.2e-11.
/// Planted, each caught: a release whose margin starts just beyond one round-off below zero
/// not taken at once (0.43 deg on `fig16`); a release due within the time's resolution not
/// taken at once (0.99 deg on `fig2`: the zero-length splits exhaust the step's budget); the
/// budget of splits per step, not per piece of the drive (4.5 deg on `fig2`).
#[test]
fn the_whole_run_is_exact_at_any_step() {
    for name in [Name::Fig2, Name::Fig12, Name::Fig16] {
        let mut s = Setup::of(name);
        let fine = simulate(&s).unwrap();
        s.substeps = 1;
        let coarse = simulate(&s).unwrap();
        let worst = fine
            .exact
            .iter()
            .zip(&coarse.exact)
            .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
            .fold(0.0f64, f64::max);
        assert!(
            worst < 1e-9,
            "{name:?}: largest angle difference {worst} deg"
        );
        assert!(
            fine.changes > 3000,
            "{name:?}: {} pattern changes",
            fine.changes
        );
    }
}

/// Eqs. (24)-(27) on the measured total angles against the true time fractions of each
/// phase-I length (the pattern at every step) on Fig. 2's whole run: they differ by at most the
/// fraction of steps caught in a transient plus the camera's rounding of two angles over
/// `Theta_max` (`2 * 0.5 deg / (omega_p T)`), both of which Eq. (24) cannot see.
#[test]
fn inferred_phase_fractions_match_the_true_ones() {
    let s = Setup::of(Name::Fig2);
    let out = simulate(&s).unwrap();
    let report = rollchain_host::experiment::setups::analyse(&s, &out).unwrap();
    let l = s.cylinders;
    let theta_max = report.phase.theta_max;
    let allowance = out.fractions[l + 1] + 2.0 * 0.5 * s.resolution / theta_max;
    for (l1, (p, q)) in report
        .phase
        .p_l1
        .iter()
        .zip(&out.fractions[..=l])
        .enumerate()
    {
        assert!(
            (p - q).abs() <= allowance,
            "L_1 = {l1}: inferred {p}, true {q}, allowance {allowance}"
        );
    }
    let spread = out.fractions[..=l].iter().filter(|&&f| f > 0.01).count();
    assert!(
        spread >= 4,
        "phase I takes {spread} lengths: {:?}",
        out.fractions
    );
}

/// A steady pattern's phase-I length; `None` off the pattern.
#[test]
fn phase1_length_reads_steady_patterns() {
    assert_eq!(phase1_length(&[1.0, 1.0, -1.0, 1.0]), Some(2));
    assert_eq!(phase1_length(&[-1.0, 1.0, -1.0]), Some(0));
    assert_eq!(phase1_length(&[1.0, 1.0, 1.0]), Some(3));
    assert_eq!(phase1_length(&[1.0, -1.0, -1.0]), None);
    assert_eq!(phase1_length(&[1.0, 0.5, -1.0]), None);
}

/// The transitions between the drive's two-sigma extremes settle far below `10^3` reduced time
/// units (the paper's `T'_trans << 10^3`), and change phase I's length.
#[test]
fn transitions_are_short() {
    for x in transitions(&Setup::of(Name::Fig2)).unwrap() {
        assert!(x.duration < 1e3, "{x:?}");
        assert_ne!(x.l1.0, x.l1.1, "{x:?}");
    }
}
