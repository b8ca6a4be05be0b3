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

/// Least-squares slope of `y` on `x` with intercept, written out here (the test's own, not
/// the module's).
fn ls_slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (sx, sy) = (x.iter().sum::<f64>(), y.iter().sum::<f64>());
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| a * b).sum();
    let sxx: f64 = x.iter().map(|a| a * a).sum();
    (n * sxy - sx * sy) / (n * sxx - sx * sx)
}

/// The spectrum fit needs two frequencies, `m <= N / 16` with `m = 1, 2`: a series of
/// `2 * 16 - 1` samples is refused (naming the minimum, 32), one of 32 is analysed.
#[test]
fn the_shortest_series_has_two_spectrum_frequencies() {
    let series = |n: usize| Series {
        interval: 1.0,
        theta: vec![(0..n).map(|j| (j as f64).sqrt()).collect()],
    };
    let o = Options {
        lag: 1,
        max_lag: 4,
        omega_p: 1.0,
    };
    assert_eq!(
        analyze(&series(31), &o).unwrap_err(),
        AnalysisError::TooShort {
            samples: 31,
            min: 32
        }
    );
    let r = analyze(&series(32), &o).unwrap();
    assert_eq!(r.samples, 32);
    assert_eq!(r.spectra[0].len(), 32 / 2 + 1);
}

/// The spectrum's slope is fitted over `1 <= m <= N / 16`, exactly: a sum of cosines at whole
/// numbers of cycles, `theta_j = sum_m a_m cos(2 pi m j / N)`, has `S(f_m) = (a_m / 2)^2` at
/// each `m < N / 2`, and with `a_m = 1 / m` for `m <= 2` and `4 / m^2` beyond, the slope over the
/// band is the least-squares slope of `(ln m, 2 ln a_m)` over `m = 1 .. N / 16` (about -3.6 at
/// N = 512, where the first two frequencies alone give -2). Tolerance 1e-9: the FFT's
/// round-off, relative 1e-13 in `S`, through the logarithms and the fit.
#[test]
fn the_spectrum_slope_is_fitted_over_the_band() {
    let n = 512;
    let a = |m: usize| {
        if m <= 2 {
            1.0 / m as f64
        } else {
            4.0 / (m * m) as f64
        }
    };
    let theta: Vec<f64> = (0..n)
        .map(|j| {
            (1..n / 2)
                .map(|m| a(m) * (std::f64::consts::TAU * (m * j) as f64 / n as f64).cos())
                .sum()
        })
        .collect();
    let series = Series {
        interval: 0.5,
        theta: vec![theta],
    };
    let r = analyze(&series, &opts(1.0)).unwrap();
    let band: Vec<usize> = (1..=n / 16).collect();
    let x: Vec<f64> = band.iter().map(|&m| (m as f64).ln()).collect();
    let y: Vec<f64> = band.iter().map(|&m| 2.0 * a(m).ln()).collect();
    let expected = ls_slope(&x, &y);
    assert!(expected < -3.0, "{expected}");
    let got = r.cylinder[0].spectrum_slope;
    assert!((got - expected).abs() < 1e-9, "{got} against {expected}");
    // and the spectrum itself: `f_m = m / (N dt)`, `|Theta~| = a_m / 2` (absolute 1e-15: the
    // sums' round-off on angles of size 2, measured 6e-17)
    for (m, &(f, s)) in r.spectra[0].iter().enumerate().take(n / 2).skip(1) {
        assert_eq!(f, m as f64 / (n as f64 * 0.5), "m = {m}");
        let want = a(m) / 2.0;
        assert!(
            (s.sqrt() - want).abs() < 1e-15,
            "m = {m}: {s} against {want}^2"
        );
    }
}

/// The variance of the increments over `k = 1 .. K`, `K = clamp(N / 10, 2, 200)`, and `2 D` its
/// slope over the first half, against the closed form of a quadratic angle `theta_j = j^2`:
/// `Delta_k theta_j = 2 k j + k^2`, whose variance over `j = 0 .. N - k - 1` is
/// `4 k^2 ((N - k)^2 - 1) / 12`. At `N = 600` (`K = 60`) and `N = 3000` (`K = 200`, the cap).
/// Tolerance: relative 1e-12 on each variance (sums of 600 squares of numbers up to 1e7),
/// 1e-9 on the slope.
#[test]
fn the_variance_curve_and_two_d_of_a_quadratic_angle() {
    for (n, k_max) in [(600usize, 60usize), (3000, 200)] {
        let dt = 0.25;
        let series = Series {
            interval: dt,
            theta: vec![(0..n).map(|j| (j * j) as f64).collect()],
        };
        let r = analyze(&series, &opts(1.0)).unwrap();
        let v = &r.cylinder[0].variance;
        assert_eq!(v.len(), k_max, "N = {n}");
        let exact = |k: usize| {
            let m = (n - k) as f64;
            4.0 * (k * k) as f64 * (m * m - 1.0) / 12.0
        };
        for (i, p) in v.iter().enumerate() {
            let k = i + 1;
            assert_eq!(p[0], k as f64 * dt);
            assert!((p[1] / exact(k) - 1.0).abs() < 1e-12, "N = {n}, k = {k}");
        }
        let half = k_max / 2;
        let x: Vec<f64> = (1..=half).map(|k| k as f64 * dt).collect();
        let y: Vec<f64> = (1..=half).map(exact).collect();
        let expected = ls_slope(&x, &y);
        let got = r.cylinder[0].two_d;
        assert!(
            (got / expected - 1.0).abs() < 1e-9,
            "N = {n}: {got} against {expected}"
        );
    }
}

/// The zero of a measured angle is arbitrary: every result depends on differences of angles
/// only, so an offset of each cylinder's series (here `10^k` degrees on cylinder `k`) changes
/// nothing (round-off: 1e-12 on quantities of size one, the offsets being 1e4 at most).
#[test]
fn an_offset_of_the_angles_changes_nothing() {
    let s = patterns_series(5, &[1, 3, 0], &[200, 150, 250], 0.34, 9.0);
    let mut shifted = s.clone();
    for (k, th) in shifted.theta.iter_mut().enumerate() {
        th.iter_mut().for_each(|x| *x += 10f64.powi(k as i32));
    }
    let (a, b) = (
        analyze(&s, &opts(0.34)).unwrap(),
        analyze(&shifted, &opts(0.34)).unwrap(),
    );
    let close = |x: &[f64], y: &[f64]| x.iter().zip(y).all(|(p, q)| (p - q).abs() < 1e-12);
    assert!(
        close(&a.phase.p_l1, &b.phase.p_l1),
        "{:?} {:?}",
        a.phase,
        b.phase
    );
    assert!(close(&a.phase.t_i, &b.phase.t_i));
    assert!(close(&a.cross_correlation, &b.cross_correlation));
    for (p, q) in a.cylinder.iter().zip(&b.cylinder) {
        assert!((p.two_d - q.two_d).abs() < 1e-12 * (1.0 + p.two_d.abs()));
    }
}

/// The options' limits, at the limit: `lag` and `max_lag` up to `N - 2` samples (the
/// autocorrelation and the short-time angles need two values), `omega_p > 0`; one beyond is
/// refused, naming the option and the value.
#[test]
fn options_are_refused_exactly_beyond_their_limits() {
    let s = patterns_series(3, &[1], &[99], 1.0, 1.0); // N = 100 samples
    let n = 100;
    let with = |lag, max_lag, omega_p| Options {
        lag,
        max_lag,
        omega_p,
    };
    assert!(analyze(&s, &with(n - 2, 10, 1.0)).is_ok());
    assert!(analyze(&s, &with(1, n - 2, 1.0)).is_ok());
    let refused = |o: Options| match analyze(&s, &o) {
        Err(AnalysisError::Option { name, value, .. }) => Some((name, value)),
        _ => None,
    };
    assert_eq!(refused(with(n - 1, 10, 1.0)), Some(("lag", (n - 1) as f64)));
    assert_eq!(
        refused(with(1, n - 1, 1.0)),
        Some(("max_lag", (n - 1) as f64))
    );
    assert_eq!(refused(with(1, 10, 0.0)), Some(("omega_p", 0.0)));
    assert_eq!(
        refused(with(1, 10, f64::INFINITY)),
        Some(("omega_p", f64::INFINITY))
    );
}

/// Increments with a mean and an exact alternating part, `f_i = 0.5 + (-1)^i` (an even number
/// of them): Eq. (21) subtracts the mean, so `A(k) = (-1)^k` exactly, and Bartlett's error is
/// `sqrt((2 k - 1) / N)` for `k >= 1` (each `A(j)^2 = 1`). Round-off: 1e-14 (sums of 1000
/// terms of size one). A direct call asks for lags beyond the series and gets its `N` lags.
#[test]
fn autocorrelation_of_an_alternating_series_with_a_mean() {
    let n = 1000;
    let mut theta = vec![0.0];
    for i in 0..n {
        let f = 0.5 + if i % 2 == 0 { 1.0 } else { -1.0 };
        theta.push(theta[i] + f);
    }
    let series = Series {
        interval: 1.0,
        theta: vec![theta],
    };
    let r = analyze(&series, &opts(1.0)).unwrap();
    let (a, b) = (&r.cylinder[0].autocorrelation, &r.cylinder[0].bartlett);
    assert_eq!(a.len(), 11);
    for k in 0..=10 {
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        assert!((a[k] - sign).abs() < 1e-14, "A({k}) = {}", a[k]);
        if k >= 1 {
            let want = ((2 * k - 1) as f64 / n as f64).sqrt();
            assert!(
                (b[k] - want).abs() < 1e-14,
                "Bartlett({k}) = {} against {want}",
                b[k]
            );
        }
    }
    assert_eq!(autocorrelation(&[1.0, 3.0, 2.0], 10).len(), 3);
}
