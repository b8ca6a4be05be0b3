//! Set-up files and push models (`experiment::setup_file`, `experiment::push`): the shipped
//! files are the paper's set-ups, a bad file is refused naming the field and the value, each
//! push model against its definition (levels, clip, rates, exact step means), and a chain of
//! any length against the oracle's steady pattern.

mod common;
use common::tolerance;
use rollchain::Compression;
use rollchain_host::experiment::push::{KnotPush, Push, PushModel, TelegraphPush, RAMP};
use rollchain_host::experiment::setup_file::{parse, SetupError};
use rollchain_host::experiment::setups::{phase1_length, simulate, Confinement, Name, Setup};
use rollchain_host::reference::oracle::{self, Coefficients};

const FIG2: &str = include_str!("../setups/fig2.toml");

/// The shipped files hold the paper's set-ups (Sec. II and its figure captions): L = 10, 9, 14;
/// 12.5 mm, 56.1 g cylinders; 75 um/s (125 um/s for Fig. 16); blocks of 7.5 g and 23.8 g;
/// 6870 s filmed every 9 s to 1 deg (0.4 deg for Fig. 12, cylinder 7).
#[test]
fn the_shipped_files_are_the_papers_set_ups() {
    let (a, b, c) = (
        Setup::of(Name::Fig2),
        Setup::of(Name::Fig12),
        Setup::of(Name::Fig16),
    );
    assert_eq!((a.cylinders, b.cylinders, c.cylinders), (10, 9, 14));
    for s in [&a, &b, &c] {
        assert_eq!((s.scales.radius(), s.scales.mass()), (12.5e-3, 56.1e-3));
        assert_eq!(
            (s.duration, s.snapshot, s.mu, s.mu_plane, s.mu_wall),
            (6870.0, 9.0, 0.4, 0.3, 0.0)
        );
        assert!(
            matches!(s.push_model, PushModel::LogNormal { log_deviation, correlation_time, seed: 2000 }
            if log_deviation == 0.8 && correlation_time == 1.0)
        );
    }
    assert_eq!(
        (a.scales.plane_speed(), c.scales.plane_speed()),
        (75e-6, 125e-6)
    );
    assert_eq!(
        a.confinement,
        Confinement::Block {
            mass: 7.5e-3,
            friction: 0.3
        }
    );
    assert_eq!(
        b.confinement,
        Confinement::Block {
            mass: 23.8e-3,
            friction: 0.3
        }
    );
    assert_eq!(
        (a.resolution, b.resolution, b.cylinder, a.cylinder),
        (1.0, 0.4, 7, 10)
    );
    assert_eq!(
        (a.name.as_str(), b.name.as_str(), c.name.as_str()),
        ("fig2", "fig12", "fig16")
    );
}

/// `fig2` with one line changed.
fn edited(from: &str, to: &str) -> String {
    assert!(FIG2.contains(from), "{from}");
    FIG2.replacen(from, to, 1)
}

/// Each bad set-up is refused before anything runs, with the field and the value in the
/// message.
#[test]
fn bad_set_ups_name_the_field_and_the_value() {
    let cases = [
        ("mass = 0.0561", "mass = -0.0561", "chain.mass = -0.0561"),
        (
            "resolution = 1.0",
            "resolution = 0.0",
            "camera.resolution = 0",
        ),
        (
            "snapshot = 9.0",
            "snapshot = 7000.0",
            "camera.snapshot = 7000",
        ),
        ("cylinders = 10", "cylinders = 0", "chain.cylinders = 0"),
        ("cylinders = 10", "cylinders = 257", "chain.cylinders = 257"),
        ("cylinder = 10", "cylinder = 11", "camera.cylinder = 11"),
        ("mu = 0.4", "mu = -0.1", "chain.mu = -0.1"),
        (
            "block_mass = 0.0075",
            "block_mass = 0.0075\npush = 0.04",
            "confinement.push = 0.04",
        ),
        (
            "block_friction = 0.3",
            "",
            "confinement.block_mass = 0.0075",
        ),
        (
            "log_deviation = 0.8",
            "log_deviation = -1.0",
            "push.log_deviation = -1",
        ),
        (
            "correlation_time = 1.0",
            "correlation_time = 0.0",
            "push.correlation_time = 0",
        ),
        ("substeps = 9", "substeps = 0", "stepping.substeps = 0"),
        ("speed = 75e-6", "speed = inf", "plane.speed = inf"),
    ];
    for (from, to, named) in cases {
        let e = parse(&edited(from, to), "test.toml", "test").unwrap_err();
        assert!(matches!(e, SetupError::Value { .. }), "{to}: {e:?}");
        assert!(e.to_string().contains(named), "{to}: {e}");
    }
    let telegraph = constant_push(4, 0.1).replace(
        "model = \"constant\"",
        "model = \"telegraph\"\ncontrast = 1.5\nswitching_rate = 0.1\nseed = 1",
    );
    let e = parse(&telegraph, "t", "t").unwrap_err();
    assert!(e.to_string().contains("push.contrast = 1.5"), "{e}");
    // unknown and missing fields, a wrong type: the parser's message names the field
    for (from, to, named) in [
        ("mu = 0.4", "mu = 0.4\nmu_rolling = 0.1", "mu_rolling"),
        ("seed = 2000", "seed = 2000\nspread = 1", "spread"),
        ("duration = 6870.0", "", "duration"),
        ("cylinders = 10", "cylinders = \"ten\"", "cylinders"),
        ("model = \"log-normal\"", "model = \"poisson\"", "poisson"),
    ] {
        let e = parse(&edited(from, to), "test.toml", "test").unwrap_err();
        assert!(matches!(e, SetupError::Form { .. }), "{to}: {e:?}");
        assert!(e.to_string().contains(named), "{to}: {e}");
    }
}

/// The log-normal and the Gaussian push share their knots `z_k`: the log-normal's are `N
/// exp(s z - s^2 / 2)`, the Gaussian's `N max(0, 1 + r z)`, so `ln(N_k / N) + s^2 / 2 = s z_k`
/// and `N_k / N - 1 = r z_k` where unclipped, to a few roundings of `z` (`one_operation(4)`,
/// `|z| < 4` here); at `r = 1` some knots are clipped to exactly zero, none below.
#[test]
fn the_knot_pushes_map_the_same_normal_knots() {
    let (mean, s, r) = (0.04, 0.8, 0.3);
    let ln = KnotPush::log_normal(mean, s, 50.0, 7).unwrap();
    let ga = KnotPush::gaussian(mean, r, 50.0, 7).unwrap();
    let wide = KnotPush::gaussian(mean, 1.0, 50.0, 7).unwrap();
    let mut clipped = 0;
    for k in -200..200 {
        let z_ln = ((ln.knot(k) / mean).ln() + 0.5 * s * s) / s;
        let z_ga = (ga.knot(k) / mean - 1.0) / r;
        if ga.knot(k) > 0.0 {
            assert!(
                (z_ln - z_ga).abs() <= 4.0 * tolerance::one_operation(4.0) / r,
                "{k}: {z_ln} {z_ga}"
            );
        }
        assert!(wide.knot(k) >= 0.0);
        clipped += usize::from(wide.knot(k) == 0.0);
    }
    assert!(clipped > 0, "no knot of r = 1 below zero in 400");
}

/// The telegraph push: two levels `N (1 -+ a)` held between ramps of `RAMP` seconds; dwell
/// times `RAMP + Exp(lambda)` (reduced), so over `n` dwells the mean dwell is `1 / lambda +
/// RAMP` within 4 standard errors `4 / (lambda sqrt(n))`, and the time at the high level is
/// half within `4 / sqrt(n)` of a half (each dwell an independent exponential); the step mean
/// over many corners equals the trapezoids of the corners (sums of some 1e3 terms, 1e-12
/// relative); `linear_until` is the next corner.
#[test]
fn the_telegraph_push_switches_at_its_rate_between_its_levels() {
    let (mean, a, rate, ramp) = (0.1, 0.5, 0.01, 1e-3);
    let p = TelegraphPush::new(mean, a, rate, ramp, 2e5, 3);
    let corners: Vec<(f64, f64)> = p.corners().collect();
    let (lo, hi) = (mean * (1.0 - a), mean * (1.0 + a));
    assert!(corners.iter().all(|&(_, v)| v == lo || v == hi));
    // starts of the ramps: corners 1, 3, 5, ...; dwell = start of ramp j+1 - end of ramp j
    let starts: Vec<f64> = corners.iter().skip(1).step_by(2).map(|c| c.0).collect();
    let n = starts.len() - 1;
    assert!(n > 1000, "{n} switches");
    let dwell = (starts[n] - starts[0]) / n as f64;
    let se = 1.0 / rate / (n as f64).sqrt();
    assert!(
        (dwell - (1.0 / rate + 2.0 * ramp)).abs() <= 4.0 * se,
        "{dwell} vs {}",
        1.0 / rate
    );
    let (t0, t1) = (starts[0], starts[n]);
    let high = p.mean_over(t0, t1);
    let expected = 0.5 * (lo + hi);
    assert!(
        (high - expected).abs() <= 4.0 * (hi - lo) / (n as f64).sqrt(),
        "{high}"
    );
    let (u0, u1) = (corners[3].0 + 0.3 * ramp, corners[801].0 + 0.6 * ramp);
    let mut pts = vec![(u0, p.at(u0))];
    pts.extend(corners.iter().copied().filter(|&(t, _)| t > u0 && t < u1));
    pts.push((u1, p.at(u1)));
    let integral: f64 = pts
        .windows(2)
        .map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0))
        .sum();
    assert!((p.mean_over(u0, u1) * (u1 - u0) - integral).abs() <= 1e-12 * integral);
    assert_eq!(p.linear_until(corners[5].0), Some(corners[6].0));
    assert_eq!(
        p.linear_until(0.5 * (corners[5].0 + corners[6].0)),
        Some(corners[6].0)
    );
    // within a ramp the push is the line between the ramp's ends
    let mid = 0.5 * (corners[5].0 + corners[6].0);
    assert!(
        (p.at(mid) - 0.5 * (corners[5].1 + corners[6].1)).abs() <= tolerance::one_operation(hi)
    );
    // in SI through Push: the ramp is RAMP seconds
    let sec = 1.3e5;
    let q = Push::new(
        &PushModel::Telegraph {
            contrast: a,
            switching_rate: 0.5,
            seed: 1,
        },
        mean,
        sec,
        1e7,
    )
    .unwrap();
    let Push::Telegraph(q) = q else {
        panic!("a telegraph")
    };
    let c: Vec<(f64, f64)> = q.corners().collect();
    assert!((c[2].0 - c[1].0 - RAMP * sec).abs() <= tolerance::one_operation(c[2].0));
}

/// A set-up of `l` cylinders under a constant push `n0`, filmed for 0.1 s every 0.01 s.
fn constant_push(l: usize, n0: f64) -> String {
    format!(
        "[chain]\ncylinders = {l}\nradius = 0.0125\nmass = 0.0561\nmu = 0.4\nmu_plane = 0.3\n\
         [plane]\nspeed = 75e-6\ngravity = 9.81\n[confinement]\npush = {n0}\n\
         [push]\nmodel = \"constant\"\n\
         [camera]\nduration = 0.1\nsnapshot = 0.01\nresolution = 1.0\ncylinder = 1\n"
    )
}

/// A chain of any length steps with any storage: a constant push `N_0` on chains of 3, 20 and
/// 70 cylinders (storages 16, 64 and 256) settles into the oracle's steady pattern from rest
/// (`oracle::steady_pattern`: phase I of `L_1 = floor(X) + 1` cylinders, the first of the
/// counter-rotating array at the sign of its acceleration, `docs/errata.md` E1; pushes where
/// the oracle predicts a pattern: phase I of one or two cylinders), every
/// cylinder at `omega' = +-1` over the last snapshot to the round-off of the angles (1e-9).
#[test]
fn any_length_settles_into_the_oracles_pattern() {
    let coefficients = Coefficients {
        mu: 0.4,
        mu_plane: 0.3,
        mu_wall: 0.0,
    };
    for (l, n0) in [(3, 0.15), (20, 0.2), (20, 0.5), (70, 0.25)] {
        let setup = parse(&constant_push(l, n0), "t", "t").unwrap();
        assert_eq!(setup.push(), n0);
        let out = simulate(&setup).unwrap();
        let predicted = oracle::steady_pattern(l, &coefficients, rollchain::Control::Left, n0)
            .unwrap()
            .expect("a pattern for these chains");
        // omega' over the last snapshot, from the unrounded angles
        let per_snapshot = setup.omega_p() * setup.snapshot;
        let w: Vec<f64> = out
            .exact
            .iter()
            .map(|th| (th[th.len() - 1] - th[th.len() - 2]) / per_snapshot)
            .collect();
        let pattern: String = w.iter().map(|&x| if x > 0.0 { '+' } else { '-' }).collect();
        assert_eq!(pattern, predicted.pattern, "L = {l}, N_0 = {n0}");
        assert!(
            w.iter().all(|x| (x.abs() - 1.0).abs() <= 1e-9),
            "L = {l}: {w:?}"
        );
        assert_eq!(
            phase1_length(&w.iter().map(|x| x.signum()).collect::<Vec<_>>()),
            Some(predicted.leading_plus)
        );
    }
}
