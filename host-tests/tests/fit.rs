//! The fit of the push (`experiment::fit`): its estimator on a problem whose posterior is
//! known, its synthetic likelihood on replicas whose moments are known, and the whole fit on
//! records simulated at known parameters, with seeds the fit's draws never use.

use rollchain_host::experiment::fit::abc::{posterior, quantile, Draws};
use rollchain_host::experiment::fit::goodness::compare;
use rollchain_host::experiment::fit::prior::{mix, replica_seed, Model, Purpose};
use rollchain_host::experiment::fit::{self, Fit, Options};
use rollchain_host::experiment::push::PushModel;
use rollchain_host::experiment::quasi_static::{self, Patterns};
use rollchain_host::experiment::setups::{analyse, Confinement, Name, Setup};
use rollchain_host::experiment::statistics::Statistics;

/// Uniform numbers in (0, 1) from a SplitMix64 stream.
fn uniform(seed: u64, k: u64) -> f64 {
    ((mix(seed ^ mix(k)) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
}

/// Standard normal numbers from a SplitMix64 stream (Box-Muller).
fn normals(seed: u64, n: usize) -> Vec<f64> {
    let u = |k: u64| uniform(seed, k);
    (0..n as u64)
        .map(|k| (-2.0 * u(2 * k).ln()).sqrt() * (std::f64::consts::TAU * u(2 * k + 1)).cos())
        .collect()
}

/// A linear-Gaussian problem with a known posterior: `u ~ U[-5, 5]`, two statistics
/// `S = (u + e_1, 2 u + e_2)`, `e ~ N(0, 0.1^2)`, and a statistic of pure noise; observed
/// `S = (1, 2, 0)`. The posterior is `N(1, sigma^2)`, `sigma = 0.1 / sqrt(5)` (the two
/// statistics' information, 1/0.01 + 4/0.01), truncation negligible. With 20000 draws, half
/// the pilot, 10 % of the other half accepted (1000 draws, Epanechnikov weights: effective size
/// about 800) and the regression adjustment exact for a linear model, the median is within 5
/// standard errors (`1.25 sigma / sqrt(800)`) of 1 and the 90 % interval's width within 10 % of
/// `2 * 1.645 sigma` (the width's sampling error is some 3 %; the summary's ridge and the
/// acceptance's half-width add less).
#[test]
fn abc_gives_the_posterior_of_a_linear_gaussian_problem() {
    let n = 20000;
    let v = normals(7, 4 * n);
    let mut draws = [Draws::default(), Draws::default()];
    for j in 0..n {
        let u = -5.0 + 10.0 * uniform(8, j as u64);
        let s = vec![
            u + 0.1 * v[4 * j + 1],
            2.0 * u + 0.1 * v[4 * j + 2],
            v[4 * j + 3],
        ];
        draws[j % 2].u.push(vec![u]);
        draws[j % 2].stats.push(s);
    }
    let post = posterior(&draws[0], &draws[1], &[1.0, 2.0, 0.0], 0.1, &[(-5.0, 5.0)]).unwrap();
    let x: Vec<f64> = post.samples.iter().map(|s| s[0]).collect();
    let sigma = 0.1 / 5f64.sqrt();
    let median = quantile(&x, &post.weights, 0.5);
    let width = quantile(&x, &post.weights, 0.95) - quantile(&x, &post.weights, 0.05);
    let se = 1.25 * sigma / 800f64.sqrt();
    assert!((median - 1.0).abs() <= 5.0 * se, "median {median}");
    let expected = 2.0 * 1.645 * sigma;
    assert!(
        (width / expected - 1.0).abs() <= 0.1,
        "width {width} vs {expected}"
    );
    assert!(post.r_squared[0] > 0.99, "R^2 {}", post.r_squared[0]);
}

/// The synthetic likelihood of one statistic over replicas `-1, +1` (mean 0, sd 1, correlation
/// 1: `K = 1`) is the standard normal density's log at the measured value, to round-off.
#[test]
fn the_synthetic_likelihood_of_known_replicas() {
    let replicas: Vec<Vec<f64>> = (0..100)
        .map(|j| vec![if j % 2 == 0 { -1.0 } else { 1.0 }])
        .collect();
    for m in [0.0, 0.5, -2.0] {
        let (checks, l) = compare(&["x".into()], &[m], &replicas, &[1e-3]);
        let exact = -0.5 * m * m - 0.5 * (std::f64::consts::TAU).ln();
        assert!((l - exact).abs() <= 1e-14, "{l} vs {exact}");
        assert_eq!(checks[0].z, m);
        assert_eq!((checks[0].lo, checks[0].hi), (-1.0, 1.0));
    }
    // two independent statistics: the sum of their log densities (correlation 0: K = I / 2 +
    // I / 2 = I), one with spread below its floor judged at the floor
    let two: Vec<Vec<f64>> = (0..100)
        .map(|j| {
            vec![
                if j % 2 == 0 { -1.0 } else { 1.0 },
                if j % 4 < 2 { -1.0 } else { 1.0 },
            ]
        })
        .collect();
    let (_, l) = compare(&["a".into(), "b".into()], &[0.5, 1.0], &two, &[1e-3, 2.0]);
    // b: sd 1 floored to 2; its correlation with itself var/sd'^2 = 1/4 -> K_bb = 5/8
    let exact = -0.5 * 0.25
        - 0.5 * (0.5f64.powi(2) / 0.625)
        - 0.5 * 0.625f64.ln()
        - 2f64.ln()
        - (std::f64::consts::TAU).ln();
    assert!((l - exact).abs() <= 1e-14, "{l} vs {exact}");
}

/// Seeds: the fit's draws and replicas have their top bit set, so no record simulated with a
/// seed below `2^63` (the recovery's) shares its push; and no two of 4 models x 2 purposes x
/// 10^5 draws share one.
#[test]
fn the_fits_seeds_are_distinct_and_apart_from_the_records() {
    let mut all = std::collections::HashSet::new();
    for model in Model::ALL {
        for purpose in [Purpose::Prior, Purpose::Replica] {
            for j in 0..100_000 {
                let s = replica_seed(1, model, purpose, j);
                assert!(s >= 1 << 63);
                assert!(all.insert(s), "{model:?} {purpose:?} {j}");
            }
        }
    }
}

/// Fig. 2's set-up over 3000 s with a push of known parameters (set here, not through the
/// fit's own `Model::setup_at`), recorded by the quasi-static chain with a seed below `2^63`.
fn record(model: Model, truth: &[f64], seed: u64) -> (Setup, Statistics) {
    let mut base = Setup::of(Name::Fig2);
    base.duration = 3000.0;
    let mut s = base.clone();
    s.confinement = Confinement::Push { mean: truth[0] };
    s.push_model = match model {
        Model::LogNormal => PushModel::LogNormal {
            log_deviation: truth[1],
            correlation_time: truth[2],
            seed,
        },
        Model::Telegraph => PushModel::Telegraph {
            contrast: truth[1],
            switching_rate: truth[2],
            seed,
        },
        _ => unreachable!("the recovery's records"),
    };
    let out = quasi_static::simulate(&s, &Patterns::of(&s).unwrap()).unwrap();
    let stats = Statistics::of(&analyse(&s, &out).unwrap(), s.cylinder);
    (base, stats)
}

fn run(setup: &Setup, stats: &Statistics, models: &[Model], seed: u64) -> Fit {
    let opt = Options {
        simulations: 2000,
        replicas: 100,
        seed,
        models: models.to_vec(),
        ..Options::default()
    };
    fit::fit(setup, stats, &opt, &|| {}).unwrap()
}

/// Records at known parameters are fitted back: the truth inside every parameter's 90 %
/// interval, the true model the best by AIC_SL, and the replicas at its estimate spread (each
/// simulated with its own seed). Fixed seeds, so the test is deterministic; over many records
/// the intervals cover the truth 90 % of the time (docs/fit.md, coverage), so a single record's
/// three intervals all cover it with probability ~0.73: these seeds are two such records, and a
/// bias of the fit's replicas, a misaligned statistic or a shared seed moves the truth out.
#[test]
fn a_fit_recovers_the_push_of_a_known_record() {
    for (model, truth, other) in [
        (Model::LogNormal, vec![0.06, 0.6, 3.0], Model::Telegraph),
        (Model::Telegraph, vec![0.05, 0.5, 0.05], Model::LogNormal),
    ] {
        let (setup, stats) = record(model, &truth, 12345);
        let fit = run(&setup, &stats, &[model, other], 3);
        let m = &fit.models[0];
        for (e, t) in m.estimates.as_ref().unwrap().iter().zip(&truth) {
            assert!(
                e.lo <= *t && *t <= e.hi,
                "{model:?} {}: truth {t} outside [{}, {}] (estimate {})",
                e.parameter.name,
                e.lo,
                e.hi,
                e.estimate
            );
        }
        assert_eq!(fit.best, Some(model), "{model:?}");
        let spread = m.checks.iter().filter(|c| c.lo < c.hi).count();
        assert!(spread * 2 > m.checks.len(), "{model:?}: replicas alike");
    }
}

/// A fit is a function of its seed: the same on one thread as on two, another with another
/// seed.
#[test]
fn a_fit_is_the_same_on_any_number_of_threads() {
    let (setup, stats) = record(Model::LogNormal, &[0.06, 0.6, 3.0], 99);
    let on = |threads: usize, seed: u64| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                let opt = Options {
                    simulations: 200,
                    replicas: 20,
                    seed,
                    models: vec![Model::LogNormal],
                    ..Options::default()
                };
                fit::fit(&setup, &stats, &opt, &|| {}).unwrap()
            })
    };
    let one = on(1, 5);
    assert_eq!(one, on(2, 5));
    assert_ne!(one, on(2, 6));
}

fn rollchain(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_rollchain"))
        .args(args)
        .output()
        .unwrap()
}

/// `rollchain fit`: a record of `experiment` fitted (a short fit: 200 draws, 20 replicas), the
/// same fit as JSON and as files, and refusals that name the option or the mismatch and leave
/// no directory.
#[test]
fn the_fit_command_reads_a_record_and_refuses_bad_input() {
    let dir = std::env::temp_dir().join(format!("rollchain-fit-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let exp = dir.join("exp");
    assert!(
        rollchain(&["experiment", "fig2", "--out", exp.to_str().unwrap()])
            .status
            .success()
    );
    let angles = exp.join("angles.csv");
    let setup = concat!(env!("CARGO_MANIFEST_DIR"), "/setups/fig2.toml");
    let short = [
        "--setup",
        setup,
        "--simulations",
        "200",
        "--replicas",
        "20",
        "--models",
        "log-normal",
    ];
    let mut args = vec!["fit", angles.to_str().unwrap()];
    args.extend(short);
    let json = rollchain(&[args.as_slice(), &["--json"]].concat());
    assert!(
        json.status.success(),
        "{}",
        String::from_utf8_lossy(&json.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(v["models"][0]["estimates"].as_array().unwrap().len(), 3);
    let out = dir.join("fit");
    let files = rollchain(&[args.as_slice(), &["--out", out.to_str().unwrap()]].concat());
    assert!(files.status.success());
    for f in [
        "fit.md",
        "fit.json",
        "fit_cross_correlation.svg",
        "fit_two_d.svg",
        "fit_p_L1.svg",
        "fit_temporal.svg",
    ] {
        assert!(out.join(f).metadata().unwrap().len() > 0, "{f}");
    }
    let written: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("fit.json")).unwrap()).unwrap();
    assert_eq!(written, v);
    let fig12 = concat!(env!("CARGO_MANIFEST_DIR"), "/setups/fig12.toml");
    let refused = dir.join("refused");
    for (extra, named) in [
        (vec!["--setup", setup, "--accept", "2"], "accept = 2"),
        (vec!["--setup", fig12], "cylinders"),
    ] {
        let mut a = vec![
            "fit",
            angles.to_str().unwrap(),
            "--out",
            refused.to_str().unwrap(),
        ];
        a.extend(extra);
        let o = rollchain(&a);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(named), "{err}");
        assert!(!refused.exists());
    }
    let _ = std::fs::remove_dir_all(&dir);
}
