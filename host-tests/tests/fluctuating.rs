//! The fluctuating drive (`src/fluctuating.rs`) against its documented process: sample mean,
//! standard deviation and autocorrelation against `mean`, `sigma` and
//! `rho(tau) = (3/2) B3(tau / h)` within their statistical errors; the correlation time as
//! the integral of `rho`; bit reproducibility and the exact step mean.

use rollchain::Friction;
use rollchain::RandomDrive;
mod common;
use common::tolerance;
use rollchain::{Compression, Fluctuating};

/// The cubic B-spline (the hat convolved with itself).
fn b3(x: f64) -> f64 {
    let a = x.abs();
    if a <= 1.0 {
        2.0 / 3.0 - a * a + a * a * a / 2.0
    } else if a <= 2.0 {
        (2.0 - a).powi(3) / 6.0
    } else {
        0.0
    }
}

/// The documented autocorrelation.
fn rho(tau: f64, h: f64) -> f64 {
    1.5 * b3(tau / h)
}

/// `integral_a^b f` by Simpson's rule on `n` (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let inner: f64 = (1..n)
        .map(|i| f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
        .sum();
    (f(a) + f(b) + inner) * h / 3.0
}

/// The documented `rho` integrates to `T = 3 h / 4` and starts at 1. `rho` is a cubic on
/// `[0, h]` and `[h, 2 h]`, so Simpson's rule on those pieces is exact to round-off.
#[test]
fn documented_autocorrelation_integrates_to_the_correlation_time() {
    let c = Fluctuating::<f64>::new(RandomDrive {
        mean: 1.0,
        sigma: 0.1,
        correlation_time: 3.0,
        seed: 1,
    })
    .unwrap();
    let h = c.knot_spacing();
    assert_eq!(h, 4.0 * 3.0 / 3.0);
    let integral = simpson(|t| rho(t, h), 0.0, h, 2) + simpson(|t| rho(t, h), h, 2.0 * h, 2);
    assert!(
        (integral - 3.0).abs() <= tolerance::closed_form(3.0),
        "{integral}"
    );
    assert_eq!(rho(0.0, h), 1.0);
}

/// Sample statistics of a long record (`n` samples at an interval incommensurate with the
/// knot spacing, so that the sample times fall evenly between knots) against the documented
/// ones. Statistical errors of a Gaussian process over a record of duration `D`:
/// `var(mean) = 2 sigma^2 T / D`, `var(s^2) = 4 sigma^4 I / D`, and for the autocorrelation
/// at any lag (Bartlett's formula, each of its four terms bounded by Cauchy-Schwarz)
/// `var(rho_hat) <= 16 I / D`, with `I = integral_0^inf rho^2 = (9/4) h (151/630)` (the
/// integral of `B3^2` over the line is `B7(0) = 151/315`). Each estimate is held to 4 of its
/// standard errors; 4 standard deviations or a bias of the variance at a fixed phase (up to
/// 3/2) are caught: the knot deviation without its `sqrt(3/2)` moves the variance by a
/// third, 140 standard errors.
#[test]
fn sample_statistics_match_the_documented_process() {
    let (mean, sigma, t_corr) = (1.6, 0.2, 3.0);
    let c = Fluctuating::<f64>::new(RandomDrive {
        mean,
        sigma,
        correlation_time: t_corr,
        seed: 42,
    })
    .unwrap();
    // the documented knot spacing, from T alone
    let h = 4.0 * t_corr / 3.0;
    let dt = h / std::f64::consts::PI; // incommensurate with h
    let n = 1_300_000usize;
    let x: Vec<f64> = (0..n).map(|i| c.at(i as f64 * dt)).collect();
    let d = n as f64 * dt;
    let m = x.iter().sum::<f64>() / n as f64;
    let cov = |lag: usize| {
        let k = n - lag;
        (0..k).map(|i| (x[i] - m) * (x[i + lag] - m)).sum::<f64>() / k as f64
    };
    let s2 = cov(0);
    let i_rho2 = 2.25 * h * 151.0 / 630.0;
    let se_mean = (2.0 * sigma * sigma * t_corr / d).sqrt();
    let se_var = (4.0 * sigma.powi(4) * i_rho2 / d).sqrt();
    let se_rho = (16.0 * i_rho2 / d).sqrt();
    assert!(
        (m - mean).abs() <= 4.0 * se_mean,
        "mean {m} vs {mean} (se {se_mean})"
    );
    assert!(
        (s2 - sigma * sigma).abs() <= 4.0 * se_var,
        "variance {s2} vs {} (se {se_var})",
        sigma * sigma
    );
    for lag in 1..=8 {
        let tau = lag as f64 * dt;
        let measured = cov(lag) / s2;
        let expected = rho(tau, h);
        assert!(
            (measured - expected).abs() <= 4.0 * se_rho,
            "rho({tau:.3}) = {measured} vs {expected} (se {se_rho})"
        );
    }
}

/// The same seed gives the same bits at every time, in any order of evaluation; another seed
/// gives another drive; f32 is the f64 drive rounded once.
#[test]
fn drive_is_a_pure_function_of_seed_and_time() {
    let a = Fluctuating::<f64>::new(RandomDrive {
        mean: 1.6,
        sigma: 0.2,
        correlation_time: 3.0,
        seed: 42,
    })
    .unwrap();
    let b = Fluctuating::<f64>::new(RandomDrive {
        mean: 1.6,
        sigma: 0.2,
        correlation_time: 3.0,
        seed: 42,
    })
    .unwrap();
    let other = Fluctuating::<f64>::new(RandomDrive {
        mean: 1.6,
        sigma: 0.2,
        correlation_time: 3.0,
        seed: 43,
    })
    .unwrap();
    let times: Vec<f64> = (0..2000).map(|i| i as f64 * 0.37).collect();
    let forwards: Vec<u64> = times.iter().map(|&t| a.at(t).to_bits()).collect();
    let backwards: Vec<u64> = times.iter().rev().map(|&t| b.at(t).to_bits()).collect();
    assert!(forwards.iter().eq(backwards.iter().rev()));
    let differ = times.iter().filter(|&&t| a.at(t) != other.at(t)).count();
    assert!(
        differ > 1990,
        "seeds 42 and 43 agree at {} times",
        2000 - differ
    );
    let single = Fluctuating::<f32>::new(RandomDrive {
        mean: 1.6f32,
        sigma: 0.2,
        correlation_time: 3.0,
        seed: 42,
    })
    .unwrap();
    let wide = Fluctuating::<f64>::new(RandomDrive {
        mean: 1.6f32 as f64,
        sigma: 0.2f32 as f64,
        correlation_time: 3.0,
        seed: 42,
    })
    .unwrap();
    for i in 0..2000 {
        let t = i as f32 * 0.37;
        assert_eq!(single.at(t), wide.at(t as f64) as f32, "t' = {t}");
    }
}

/// The drive passes through its knots and is linear between them; the step mean is the exact
/// integral (trapezoids over the pieces between knots, each exact for a linear piece) for
/// steps inside one piece and across many, and over a step of zero length the value itself.
/// Round-off: a few operations on values of size `mean + 4 sigma_k`.
#[test]
fn drive_interpolates_its_knots_and_its_mean_is_exact() {
    let c = Fluctuating::<f64>::new(RandomDrive {
        mean: 1.6,
        sigma: 0.2,
        correlation_time: 3.0,
        seed: 9,
    })
    .unwrap();
    let scale = 1.6 + 4.0 * 0.2 * 1.5f64.sqrt();
    for k in 0..50 {
        let (t0, t1) = (c.knot_time(k), c.knot_time(k + 1));
        assert!((c.at(t0) - c.knot(k)).abs() <= tolerance::short_sum(scale));
        let mid = 0.5 * (c.knot(k) + c.knot(k + 1));
        assert!((c.at(0.5 * (t0 + t1)) - mid).abs() <= tolerance::short_sum(scale));
    }
    // [t0, t1] over many knots: the pieces' trapezoids, from the knots themselves
    let (t0, t1) = (0.3, 40.0);
    let mut edges = vec![t0];
    edges.extend(
        (0..40)
            .map(|k| c.knot_time(k))
            .filter(|&t| t > t0 && t < t1),
    );
    edges.push(t1);
    let integral: f64 = edges
        .windows(2)
        .map(|w| 0.5 * (c.at(w[0]) + c.at(w[1])) * (w[1] - w[0]))
        .sum();
    let mean = c.mean_over(t0, t1);
    let tol = tolerance::steps(edges.len() as u64, 1, f64::EPSILON) * scale;
    assert!((mean - integral / (t1 - t0)).abs() <= tol, "{mean}");
    // inside one piece the mean is the midpoint value
    let (a, b) = (c.knot_time(3) + 0.1, c.knot_time(3) + 0.5);
    assert!((c.mean_over(a, b) - c.at(0.5 * (a + b))).abs() <= tolerance::short_sum(scale));
    // over no time at all (a step of zero length) the mean is the value there, exactly
    for t in [a, c.knot_time(5), 12.25] {
        assert_eq!(c.mean_over(t, t), c.at(t), "t' = {t}");
    }
}

/// `integral_{t0}^{t1} C` from the drive's values at the knots and the ends (trapezoids over
/// the pieces between knots, exact for a linear piece), and the number of pieces: independent
/// of the drive's own `mean_over`.
fn integral_from_knots(c: &Fluctuating<f64>, t0: f64, t1: f64) -> (f64, u64) {
    let mut edges = vec![t0];
    let first = ((t0 - c.knot_time(0)) / c.knot_spacing()).floor() as i64;
    edges.extend(
        (first..)
            .map(|k| c.knot_time(k))
            .skip_while(|&t| t <= t0)
            .take_while(|&t| t < t1),
    );
    edges.push(t1);
    let sum = edges
        .windows(2)
        .map(|w| 0.5 * (c.at(w[0]) + c.at(w[1])) * (w[1] - w[0]))
        .sum();
    (sum, edges.len() as u64 - 1)
}

/// Bad parameters are typed errors naming the parameter.
#[test]
fn fluctuating_parameters_are_checked() {
    let e = Fluctuating::<f64>::new(RandomDrive {
        mean: 1.0,
        sigma: -0.1,
        correlation_time: 3.0,
        seed: 0,
    })
    .unwrap_err();
    assert_eq!(e.name, "sigma");
    let e = Fluctuating::<f64>::new(RandomDrive {
        mean: 1.0,
        sigma: 0.1,
        correlation_time: 0.0,
        seed: 0,
    })
    .unwrap_err();
    assert_eq!(e.name, "correlation_time");
    let e = Fluctuating::<f64>::new(RandomDrive {
        mean: 1.0,
        sigma: 0.1,
        correlation_time: f64::MAX,
        seed: 0,
    })
    .unwrap_err();
    assert_eq!((e.name, e.value), ("correlation_time", f64::MAX));
    let e = Fluctuating::<f64>::new(RandomDrive {
        mean: f64::NAN,
        sigma: 0.1,
        correlation_time: 1.0,
        seed: 0,
    })
    .unwrap_err();
    assert_eq!(e.name, "compression");
}

/// The drive gives back the parameters it was built from (the mean, spread, correlation time
/// and seed that the host programs print and a fit would read), for two seeds, since a seed's
/// accessor that returned a constant would pass for one.
#[test]
fn fluctuating_parameters_are_given_back() {
    for (mean, sigma, correlation_time, seed) in [(1.6, 0.1, 5.0, 7), (0.9, 0.25, 0.5, 12345)] {
        let c = Fluctuating::<f64>::new(RandomDrive {
            mean,
            sigma,
            correlation_time,
            seed,
        })
        .unwrap();
        assert_eq!(
            (c.mean(), c.sigma(), c.correlation_time(), c.seed()),
            (mean, sigma, correlation_time, seed)
        );
    }
}

/// One cylinder between rough walls, rotating backwards under the random total: while its
/// contacts slide, `d omega'/d t' = a(C) = 2 mu' / (1 + mu' mu'') + 2 mu'' C(t')` (the
/// oracle's closed form, affine in `C`), so `omega'(t') = omega'_0 + a(0) t' + (a(1) - a(0))
/// integral_0^t' C`, with the integral from the drive's knots. The event-driven solution
/// follows it to round-off, and so does the implicit stepper at a step of 0.1 over knots
/// 0.67 apart (it takes the drive's exact step mean: exact between changes of contact state);
/// the sign stepper, which samples `C(t'_n)`, is off by first order (measured 3.2e-3 at
/// `t' = 4`, held above a tenth of that).
#[test]
fn one_cylinder_under_the_random_drive_is_exact_between_events() {
    use rollchain_host::run::{build, Drive, Scene, StepperChoice};
    let (mu_plane, mu_wall, omega0) = (0.3, 0.2, -5.0);
    let mut s = Scene::new(
        1,
        Friction { mu: 0.4, mu_plane },
        Drive::Constant { mean: 1.0 },
        0.1,
        40,
    );
    s.mu_wall = mu_wall;
    s.omega0 = vec![omega0];
    let (sigma, correlation_time) = (0.1, 0.5);
    s.drive = Drive::Random {
        mean: 1.0,
        sigma,
        correlation_time,
        seed: 5,
    };
    let drive = Fluctuating::<f64>::new(RandomDrive {
        mean: 1.0,
        sigma,
        correlation_time,
        seed: 5,
    })
    .unwrap();
    let a =
        |c: f64| rollchain_host::reference::oracle::one_cylinder_accel(mu_plane, mu_wall, c, -1.0);
    let exact =
        |t: f64| omega0 + a(0.0) * t + (a(1.0) - a(0.0)) * integral_from_knots(&drive, 0.0, t).0;
    let reference = rollchain_host::reference::event_driven::integrate(&s, 4.0);
    assert!(reference.outcome.is_ok());
    let mut implicit = build(&s.clone().with_stepper(StepperChoice::Implicit)).unwrap();
    let mut sign = build(&s).unwrap();
    for n in 1..=40u64 {
        let t = n as f64 * 0.1;
        implicit.step(None).unwrap();
        sign.step(None).unwrap();
        let tol = tolerance::steps(n, 1, f64::EPSILON) * (1.0 + omega0.abs());
        let w = exact(t);
        assert!(
            (reference.omega_at(t)[0] - w).abs() <= tol,
            "reference at {t}"
        );
        assert!(
            (implicit.omega()[0] - w).abs() <= tol,
            "implicit at {t}: {}",
            implicit.omega()[0] - w
        );
        assert!(w < 0.0, "still sliding backwards at {t}");
    }
    let sign_error = (sign.omega()[0] - exact(4.0)).abs();
    assert!(sign_error > 3e-4, "{sign_error}");
}

/// SplitMix64 from its published definition (Steele, Lea and Flood 2014; Vigna's reference C):
/// the state advances by the golden-ratio increment, the output is the state mixed.
fn splitmix64_next(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The knots as the module documents them, computed here from the generator's definition:
/// the seed's stream starts at `base`, its first output from the seed; knot `k` takes the
/// outputs at positions `2 k` and `2 k + 1` of the stream from `base`, `u1 = (b1 / 2^11 + 1)
/// 2^-53` in `(0, 1]` and `u2 = (b2 / 2^11) 2^-53` in `[0, 1)`, and is `mean + sigma
/// sqrt(3/2) sqrt(-2 ln u1) cos(2 pi u2)` (libm's functions); the phase is `h` times the
/// first output of the stream from `!base`, as a 53-bit fraction; knot `k` sits at `phi + k h`.
/// The drive's knots and their times are these, bit for bit (a sign of the deviation, an
/// offset of the uniform numbers or a shifted stream is invisible to the sample statistics
/// above, whose distribution it leaves as it is).
#[test]
fn knots_are_the_documented_generator_bit_for_bit() {
    let unit = 1.0 / 9_007_199_254_740_992.0;
    for (seed, mean, sigma, t_corr) in [(42u64, 1.6, 0.2, 3.0), (7, 0.9, 0.05, 0.5)] {
        let c = Fluctuating::<f64>::new(RandomDrive {
            mean,
            sigma,
            correlation_time: t_corr,
            seed,
        })
        .unwrap();
        let mut s = seed;
        let base = splitmix64_next(&mut s);
        let mut p = !base;
        let h = 4.0 * t_corr / 3.0;
        let phase = h * ((splitmix64_next(&mut p) >> 11) as f64 * unit);
        assert_eq!(c.knot_spacing(), h);
        for k in [-3i64, 0, 1, 2, 17, 1000] {
            let mut st = base.wrapping_add(
                (k as u64)
                    .wrapping_mul(2)
                    .wrapping_mul(0x9e37_79b9_7f4a_7c15),
            );
            let u1 = ((splitmix64_next(&mut st) >> 11) + 1) as f64 * unit;
            let u2 = (splitmix64_next(&mut st) >> 11) as f64 * unit;
            let z = libm::sqrt(-2.0 * libm::log(u1)) * libm::cos(std::f64::consts::TAU * u2);
            assert_eq!(
                c.knot(k),
                mean + sigma * libm::sqrt(1.5) * z,
                "seed {seed}, knot {k}"
            );
            assert_eq!(
                c.knot_time(k),
                phase + k as f64 * h,
                "seed {seed}, knot {k}"
            );
        }
    }
}

/// Where the drive is linear: from any `t'` to the first knot after it. Inside piece `k` and at
/// knot `k` itself that is knot `k + 1`; in f32, where a knot's time rounds to either side of
/// the f64 knot, still the first knot strictly after `t'` (so a step never ends where it
/// starts), rounded once; beyond the knot index range or for NaN, `F::MAX` (no knot).
#[test]
fn the_drive_is_linear_up_to_its_next_knot() {
    let p = RandomDrive {
        mean: 1.6,
        sigma: 0.2,
        correlation_time: 0.37,
        seed: 5,
    };
    let c = Fluctuating::<f64>::new(p).unwrap();
    for k in [-2i64, 0, 3, 40] {
        let (tk, next) = (c.knot_time(k), c.knot_time(k + 1));
        assert_eq!(
            c.linear_until(0.5 * (tk + next)),
            Some(next),
            "inside piece {k}"
        );
        assert_eq!(c.linear_until(tk), Some(next), "at knot {k}");
    }
    assert_eq!(c.linear_until(f64::NAN), Some(f64::MAX));
    assert_eq!(c.linear_until(1e300), Some(f64::MAX));
    let c32 = Fluctuating::<f32>::new(RandomDrive {
        mean: 1.6f32,
        sigma: 0.2,
        correlation_time: 0.37,
        seed: 5,
    })
    .unwrap();
    let (mut below, mut above) = (0, 0);
    for k in 0..400i64 {
        let exact = c32.knot_time(k);
        let t = exact as f32;
        let next = c32.linear_until(t).unwrap();
        assert!(next > t, "knot {k}: {next} after {t}");
        assert_eq!(next, c32.knot_time(k + 1) as f32, "knot {k}");
        if (t as f64) < exact {
            below += 1;
        } else if (t as f64) > exact {
            above += 1;
        }
    }
    // both roundings occur, so both branches ran
    assert!(below > 0 && above > 0, "{below} below, {above} above");
}
