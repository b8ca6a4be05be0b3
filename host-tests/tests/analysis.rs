//! The estimators of `rollchain_host::experiment::analysis` on synthetic series whose answers are known in
//! closed form: exact steady patterns and a known mix of them (exact to round-off), independent
//! and MA(1) increments (autocorrelation against Bartlett's band), a random telegraph velocity
//! (`D = omega_p^2 tau_bar`), a Brownian angle (spectrum slope -2). Statistical checks use a
//! fixed seed and a tolerance of 4 standard errors, each measured from independent replicas.

use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, Exp, StandardNormal};
use rand_xoshiro::Xoshiro256PlusPlus;
use rollchain_host::experiment::analysis::{
    analyze, autocorrelation, bartlett, AnalysisError, Options, Series,
};

/// Pattern with phase I of length `l1`: `+` for `n <= l1`, then `-, +, -, ...`.
fn pattern(l: usize, l1: usize) -> Vec<f64> {
    (1..=l)
        .map(|n| {
            if n <= l1 || (n - l1) & 1 == 0 {
                1.0
            } else {
                -1.0
            }
        })
        .collect()
}

/// Angles of a chain that holds pattern `l1s[s]` during `durations[s]` samples in turn, at
/// `omega_p` per unit time, sampled every `dt`.
fn patterns_series(l: usize, l1s: &[usize], durations: &[usize], omega_p: f64, dt: f64) -> Series {
    let mut theta = vec![vec![0.0]; l];
    for (&l1, &d) in l1s.iter().zip(durations) {
        let s = pattern(l, l1);
        for _ in 0..d {
            for (th, si) in theta.iter_mut().zip(&s) {
                let last = *th.last().unwrap();
                th.push(last + si * omega_p * dt);
            }
        }
    }
    Series {
        interval: dt,
        theta,
    }
}

fn opts(omega_p: f64) -> Options {
    Options {
        lag: 1,
        max_lag: 10,
        omega_p,
    }
}

/// A steady pattern held all the time: `C(i, i+1) = s_i s_{i+1}` and the phase fractions are
/// those of the pattern (`p(L_1) = 1` at its `L_1`), to round-off (a few operations on values of
/// size one: 1e-14).
#[test]
fn steady_patterns_are_exact() {
    for l1 in 0..=5 {
        let s = patterns_series(5, &[l1], &[400], 0.34, 9.0);
        let r = analyze(&s, &opts(0.34)).unwrap();
        let p = pattern(5, l1);
        for i in 0..4 {
            assert!(
                (r.cross_correlation[i] - p[i] * p[i + 1]).abs() < 1e-14,
                "{r:?}"
            );
        }
        for (k, &q) in r.phase.p_l1.iter().enumerate() {
            let want = if k == l1 { 1.0 } else { 0.0 };
            assert!(
                (q - want).abs() < 1e-14,
                "L1 = {l1}: p = {:?}",
                r.phase.p_l1
            );
        }
    }
}

/// A known mix of steady patterns (L = 4: `L_1 = 0` for 30 %, 2 for 50 %, 4 for 20 % of the
/// time): Eqs. (24)-(27) recover the time fractions, `t_I`, `t_III^+`, `t_III^-` and `p(L_1)`,
/// to round-off.
#[test]
fn a_mix_of_patterns_gives_its_time_fractions() {
    let (l1s, durations) = ([0usize, 2, 4], [300usize, 500, 200]);
    let s = patterns_series(4, &l1s, &durations, 1.0, 0.5);
    let r = analyze(&s, &opts(1.0)).unwrap();
    let total: usize = durations.iter().sum();
    let mut want_p = [0.0; 5];
    let (mut t_i, mut plus, mut minus) = ([0.0; 4], [0.0; 4], [0.0; 4]);
    for (&l1, &d) in l1s.iter().zip(&durations) {
        let w = d as f64 / total as f64;
        want_p[l1] += w;
        for (n, &sn) in pattern(4, l1).iter().enumerate() {
            if n < l1 {
                t_i[n] += w;
            } else if sn > 0.0 {
                plus[n] += w;
            } else {
                minus[n] += w;
            }
        }
    }
    let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-13);
    assert!(close(&r.phase.p_l1, &want_p), "{:?}", r.phase.p_l1);
    assert!(close(&r.phase.t_i, &t_i), "{:?}", r.phase.t_i);
    assert!(
        close(&r.phase.t_iii_plus, &plus),
        "{:?}",
        r.phase.t_iii_plus
    );
    assert!(
        close(&r.phase.t_iii_minus, &minus),
        "{:?}",
        r.phase.t_iii_minus
    );
}

/// Independent normal increments (N = 4000): `A(k)`, `k = 1 .. 20`, lies inside 4 Bartlett
/// errors, and at most 3 of the 20 outside 2 (about 1 expected); MA(1) increments
/// `e_t + b e_{t-1}` have `A(1) = b / (1 + b^2)` within 4 standard errors and the rest inside
/// the band that Bartlett's formula then gives.
#[test]
fn autocorrelation_of_independent_and_ma1_increments() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(11);
    let e: Vec<f64> = (0..4001).map(|_| StandardNormal.sample(&mut rng)).collect();
    let white = &e[1..];
    let a = autocorrelation(white, 20);
    let band = bartlett(&a, white.len());
    assert_eq!(a[0], 1.0);
    let outside2 = (1..=20).filter(|&k| a[k].abs() > 2.0 * band[k]).count();
    assert!((1..=20).all(|k| a[k].abs() <= 4.0 * band[k]), "{a:?}");
    assert!(outside2 <= 3, "{outside2} of 20 outside 2 sigma");
    let b = 0.6;
    let ma: Vec<f64> = e.windows(2).map(|w| w[1] + b * w[0]).collect();
    let a = autocorrelation(&ma, 20);
    let band = bartlett(&a, ma.len());
    let a1 = b / (1.0 + b * b);
    assert!(
        (a[1] - a1).abs() <= 4.0 * band[1],
        "A(1) = {} against {a1}",
        a[1]
    );
    assert!((2..=20).all(|k| a[k].abs() <= 4.0 * band[k]), "{a:?}");
}

/// Bartlett's formula against the spread it predicts: over 400 MA(1) series (`b = 0.9`,
/// `A(1) = 0.497`, N = 1000), the standard deviation of the estimated `A(2)` matches the mean
/// Bartlett error of lag 2, `sqrt((1 + 2 A(1)^2) / N)`, within 4 standard errors of a standard
/// deviation from 400 values (`1 / sqrt(800)`, 3.5 %); leaving out the `A(1)` term is 22 % off.
#[test]
fn bartlett_error_is_the_spread_of_the_estimate() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
    let b = 0.9;
    let (mut a2, mut band2) = (Vec::new(), Vec::new());
    for _ in 0..400 {
        let e: Vec<f64> = (0..1001).map(|_| StandardNormal.sample(&mut rng)).collect();
        let ma: Vec<f64> = e.windows(2).map(|w| w[1] + b * w[0]).collect();
        let a = autocorrelation(&ma, 2);
        band2.push(bartlett(&a, ma.len())[2]);
        a2.push(a[2]);
    }
    let (m, _) = mean_se(&a2);
    let sd = (a2.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / 399.0).sqrt();
    let (band, _) = mean_se(&band2);
    let ratio = sd / band;
    assert!(
        (ratio - 1.0).abs() <= 4.0 / 800f64.sqrt(),
        "sd {sd} against Bartlett {band}"
    );
}

/// Angles of a telegraph velocity: at events with exponential intervals of mean `tau_bar` the
/// velocity is drawn anew, `+-omega_p` with equal probability (the paper's "collisions"), so
/// `D = omega_p^2 tau_bar` (Eq. (22) with `var omega = omega_p^2`). Integrated exactly and
/// sampled every `dt`.
fn telegraph(
    rng: &mut Xoshiro256PlusPlus,
    n: usize,
    dt: f64,
    omega_p: f64,
    tau_bar: f64,
) -> Vec<f64> {
    let exp = Exp::new(1.0 / tau_bar).unwrap();
    let mut theta = vec![0.0; n];
    let (mut t, mut th) = (0.0, 0.0);
    let mut w = if rng.gen::<bool>() { omega_p } else { -omega_p };
    let mut next = exp.sample(rng);
    for (j, out) in theta.iter_mut().enumerate() {
        let tj = j as f64 * dt;
        while next < tj {
            th += w * (next - t);
            t = next;
            w = if rng.gen::<bool>() { omega_p } else { -omega_p };
            next += exp.sample(rng);
        }
        th += w * (tj - t);
        t = tj;
        *out = th;
    }
    theta
}

/// Mean and standard error of `xs`.
fn mean_se(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let m = xs.iter().sum::<f64>() / n;
    let v = xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0);
    (m, (v / n).sqrt())
}

/// The telegraph velocity (`omega_p = 0.34`, `tau_bar = 0.2`, `dt = 1`, 16 series of 20000
/// samples): the variance at `dt`, `2 D` and `tau_bar` are recovered within 4 standard errors of
/// the replicas, and the standard error of `2 D` is below 3 % (so the check has teeth).
/// Measured: `2 D = 0.0472 +- 0.0012` against 0.0462, `tau_bar = 0.204 +- 0.005`.
#[test]
fn telegraph_velocity_gives_d_and_tau_bar() {
    let (omega_p, tau_bar, dt) = (0.34, 0.2, 1.0);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(5);
    let (mut two_d, mut tau, mut var1) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..16 {
        let s = Series {
            interval: dt,
            theta: vec![telegraph(&mut rng, 20_000, dt, omega_p, tau_bar)],
        };
        let c = &analyze(&s, &opts(omega_p)).unwrap().cylinder[0];
        two_d.push(c.two_d);
        tau.push(c.tau_bar_lower_bound);
        assert_eq!(c.variance[0][0], dt);
        var1.push(c.variance[0][1]);
    }
    // var Delta Theta(dt) = 2 D (dt - tau_bar (1 - exp(-dt / tau_bar))) for this process.
    let d = omega_p * omega_p * tau_bar;
    let want1 = 2.0 * d * (dt - tau_bar * (1.0 - (-dt / tau_bar).exp()));
    let (m, se) = mean_se(&var1);
    assert!(
        (m - want1).abs() <= 4.0 * se,
        "var(dt) = {m} +- {se}, want {want1}"
    );
    let want = 2.0 * omega_p * omega_p * tau_bar;
    let (m, se) = mean_se(&two_d);
    assert!(
        (m - want).abs() <= 4.0 * se && se < 0.03 * want,
        "2D = {m} +- {se}, want {want}"
    );
    let (m, se) = mean_se(&tau);
    assert!((m - tau_bar).abs() <= 4.0 * se, "tau_bar = {m} +- {se}");
}

/// A Brownian angle (normal increments, 16 series of 4096 samples): the spectrum slope is -2
/// within 4 standard errors, the standard error below 0.05. Measured: -1.966 +- 0.023.
#[test]
fn brownian_angle_has_an_f_minus_2_spectrum() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
    let slopes: Vec<f64> = (0..16)
        .map(|_| {
            let mut th = 0.0;
            let theta: Vec<f64> = (0..4096)
                .map(|_| {
                    th += <StandardNormal as Distribution<f64>>::sample(&StandardNormal, &mut rng);
                    th
                })
                .collect();
            let s = Series {
                interval: 9.0,
                theta: vec![theta],
            };
            analyze(&s, &opts(1.0)).unwrap().cylinder[0].spectrum_slope
        })
        .collect();
    let (m, se) = mean_se(&slopes);
    assert!(
        (m + 2.0).abs() <= 4.0 * se && se < 0.05,
        "slope {m} +- {se}"
    );
}

/// Bad input is refused with the option or the sample count named.
#[test]
fn bad_input_is_refused() {
    let s = patterns_series(3, &[1], &[100], 1.0, 1.0);
    let mut o = opts(1.0);
    o.lag = 0;
    assert!(matches!(
        analyze(&s, &o),
        Err(AnalysisError::Option { name: "lag", .. })
    ));
    o = opts(-1.0);
    assert!(matches!(
        analyze(&s, &o),
        Err(AnalysisError::Option {
            name: "omega_p",
            ..
        })
    ));
    let short = patterns_series(3, &[1], &[10], 1.0, 1.0);
    assert!(matches!(
        analyze(&short, &opts(1.0)),
        Err(AnalysisError::TooShort { samples: 11, .. })
    ));
}

/// The numbers that Sec. IV computes, derived from their inputs (`docs/errata.md`, E4):
/// `omega_p = v_p / R`, the angle per snapshot, `tau_bar >= D / omega_p^2` (Eq. (22)), and the
/// fractions of Eq. (23)'s exponential intervals below 1e-2 s and above 9 s. Each printed value
/// is checked to the digits it is printed with; the last one is a fraction, not a percentage.
#[test]
fn section_iv_numbers_from_their_inputs() {
    let (v_p, r, snapshot, two_d): (f64, f64, f64, f64) = (75e-6, 12.5e-3, 9.0, 0.04);
    let omega_p = (v_p / r).to_degrees(); // deg/s
    assert!((omega_p - 0.34).abs() < 0.005, "omega_p = {omega_p}");
    assert!(
        (omega_p * snapshot - 3.1).abs() < 0.05,
        "{}",
        omega_p * snapshot
    );
    let tau_bar = 0.5 * two_d / (omega_p * omega_p);
    assert!((tau_bar - 0.169).abs() < 5e-4, "tau_bar >= {tau_bar}");
    // printed 0.16 s: within the one digit of 2D ~ 0.04 (0.035 .. 0.045 give 0.148 .. 0.190)
    assert!(0.5 * 0.035 / (omega_p * omega_p) < 0.16 && 0.16 < 0.5 * 0.045 / (omega_p * omega_p));
    let below = |tau: f64, tb: f64| 1.0 - (-tau / tb).exp();
    assert!(
        (below(1e-2, 0.16) - 0.06).abs() < 0.005,
        "{}",
        below(1e-2, 0.16)
    );
    assert!(
        (below(1e-2, tau_bar) - 0.06).abs() < 0.005,
        "{}",
        below(1e-2, tau_bar)
    );
    let above = |tb: f64| (-9.0 / tb).exp();
    // the printed 1e-24, as a fraction, is tau_bar = 0.163 s; as a percentage it would need
    // tau_bar = 9 / ln(1e26) = 0.150 s, below the bound
    let tb_fraction = 9.0 / 1e24f64.ln();
    let tb_percent = 9.0 / 1e26f64.ln();
    assert!((above(tb_fraction) - 1e-24).abs() < 1e-30);
    assert!(
        tb_fraction > 0.16 && tb_percent < 0.16,
        "{tb_fraction} {tb_percent}"
    );
    assert!(
        (above(0.16) / 3.7e-25 - 1.0).abs() < 0.01,
        "{}",
        above(0.16)
    );
}
