//! `rollchain sweep`: every point against the closed forms (`T'_trans` of one and two
//! cylinders, Eq. (17)), the oracle's steady pattern and its boundaries; resume, shards and
//! merge give the table of one uninterrupted run, byte for byte; bad sweeps are refused.

use rollchain_host::studies::sweep::{self, boundaries, point, table, Param, Shard, Spec, Values};
use std::collections::BTreeMap;
use std::process::Command;

fn spec(cylinders: usize, values: &[(Param, Values)], t_end: f64) -> Spec {
    let mut map: BTreeMap<Param, Values> = BTreeMap::new();
    map.insert(Param::MuWall, Values::Fixed(0.0));
    map.extend(values.iter().copied());
    Spec {
        cylinders,
        values: map,
        realisations: 1,
        dt: 0.01,
        t_end,
        shard: Shard::WHOLE,
    }
}

fn axis(from: f64, to: f64, count: usize) -> Values {
    Values::Axis { from, to, count }
}

fn rollchain(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rollchain"))
        .args(args)
        .output()
        .expect("runs")
}

fn tmpdir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("rollchain-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// From rest, one cylinder between frictionless walls spins up at `2 mu'` and two
/// counter-rotating cylinders at `2 mu'^2` (Eq. (17)), both constant until the plane contact
/// sticks; the stick-capturing stepper captures it at the first step that would reach
/// `omega' = 1`. So `T'_trans = ceil(1 / (a dt')) dt'`, in `[1/a, 1/a + dt']` to round-off
/// (`1e-9`; where `1 / (a dt')` is a whole number, the summed increments may fall short of 1
/// by an ulp and take one more step). A `T'_trans` one step early falls outside everywhere,
/// one step late wherever `1 / (a dt')` is not whole.
#[test]
fn transition_time_is_the_closed_form_for_one_and_two_cylinders() {
    for (l, accel) in [(1usize, 1u32), (2, 2)] {
        let s = spec(
            l,
            &[
                (Param::Mu, Values::Fixed(0.4)),
                (Param::MuPlane, axis(0.1, 0.5, 9)),
                (Param::Total, Values::Fixed(4.0)),
            ],
            200.0,
        );
        for p in 0..s.points() {
            let at = s.values_at(p);
            let mu_p = at[&Param::MuPlane];
            let a = 2.0 * mu_p.powi(accel as i32);
            let o = point::run(&s, &at).unwrap();
            let t = o.t_trans.expect("settles");
            assert!(
                t >= 1.0 / a - 1e-9 && t <= 1.0 / a + s.dt + 1e-9,
                "L = {l}, mu' = {mu_p}: T'_trans = {t}, closed form {}",
                1.0 / a
            );
            let expected = if l == 1 { "+" } else { "+-" };
            assert_eq!(o.pattern, expected);
            assert_eq!(o.l1, Some(1));
        }
    }
}

/// Fig. 7's chain over mu and the total compression: wherever the oracle predicts a steady
/// pattern from rest and the run settles, the simulated `L_1` is the oracle's, with no
/// tolerance (whole numbers); the comparison covers most of the grid, and both patterns of
/// Fig. 7 (`L_1 = 1, 2`) and phase I over the whole chain (`L_1 = 4`) occur.
#[test]
fn steady_l1_is_the_oracles_wherever_it_predicts_one() {
    let s = spec(
        4,
        &[
            (Param::Mu, axis(0.05, 0.8, 16)),
            (Param::MuPlane, Values::Fixed(0.3)),
            (Param::Total, axis(1.2, 4.0, 15)),
        ],
        400.0,
    );
    let mut compared = 0;
    let mut seen = std::collections::BTreeSet::new();
    let mut sim_l1 = Vec::new();
    for p in 0..s.points() {
        let at = s.values_at(p);
        let o = point::run(&s, &at).unwrap();
        sim_l1.push(o.l1);
        if let (Some(sim), Some(oracle)) = (o.l1, boundaries::oracle_l1(&s, &at)) {
            assert_eq!(sim, oracle, "{}: pattern {}", s.describe(&at), o.pattern);
            compared += 1;
            seen.insert(sim);
        }
    }
    assert!(
        compared * 10 >= s.points() * 8,
        "compared {compared} of {}",
        s.points()
    );
    assert!([1, 2, 4].iter().all(|k| seen.contains(k)), "{seen:?}");
    // every boundary segment of the phase map crosses a grid cell whose corners' simulated
    // L_1 are not all the same (16 x 15 points: cell (i, j) has corners p = 15 i + j, ...)
    let axes = s.axes();
    let ((x0, x1), (y0, y1)) = (axes[0].1.range(), axes[1].1.range());
    let lines = boundaries::boundaries(&s);
    assert!(lines.len() > 20, "{} segments", lines.len());
    for seg in &lines {
        let (x, y) = ((seg[0].0 + seg[1].0) / 2.0, (seg[0].1 + seg[1].1) / 2.0);
        let i = (((x - x0) / (x1 - x0) * 15.0).floor() as usize).min(14);
        let j = (((y - y0) / (y1 - y0) * 14.0).floor() as usize).min(13);
        let corners: Vec<Option<usize>> = [(i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1)]
            .map(|(a, b)| sim_l1[15 * a + b])
            .to_vec();
        assert!(
            corners.iter().any(|c| *c != corners[0]),
            "segment at ({x}, {y}) inside a cell of one L_1 {corners:?}"
        );
    }
}

/// Along the total compression of Fig. 7's chain, each oracle boundary lies between two
/// neighbouring grid points whose simulated `L_1` differ (on the side of each that the
/// oracle gives), and every change of the simulated `L_1` between points the oracle predicts
/// has a boundary between them.
#[test]
fn oracle_boundaries_separate_the_simulated_patterns() {
    let s = spec(
        4,
        &[
            (Param::Mu, Values::Fixed(0.4)),
            (Param::MuPlane, Values::Fixed(0.3)),
            (Param::Total, axis(1.2, 3.0, 37)),
        ],
        400.0,
    );
    let totals: Vec<f64> = (0..s.points())
        .map(|p| s.values_at(p)[&Param::Total])
        .collect();
    let l1: Vec<Option<usize>> = (0..s.points())
        .map(|p| point::run(&s, &s.values_at(p)).unwrap().l1)
        .collect();
    let lines = boundaries::boundaries(&s);
    assert!(!lines.is_empty());
    let xs: Vec<f64> = lines.iter().map(|seg| seg[0].0).collect();
    // bisected to 2^-24 of a fine-grid edge: the oracle differs 1e-7 m g either side
    let side = |x: f64| {
        let mut at = s.values_at(0);
        at.insert(Param::Total, x);
        boundaries::oracle_l1(&s, &at)
    };
    for &x in &xs {
        assert_ne!(side(x - 1e-7), side(x + 1e-7), "boundary at {x}");
        let k = totals.iter().position(|&t| t > x).expect("inside the grid");
        assert!(k > 0);
        assert_ne!(l1[k - 1], l1[k], "boundary at {x} between equal L_1");
    }
    for k in 1..totals.len() {
        let both = (0..2).all(|d| boundaries::oracle_l1(&s, &s.values_at(k - d)).is_some());
        if both && l1[k - 1] != l1[k] {
            assert!(
                xs.iter().any(|&x| totals[k - 1] < x && x < totals[k]),
                "no boundary between {} and {}",
                totals[k - 1],
                totals[k]
            );
        }
    }
}

/// A random drive of zero amplitude is the constant drive: every counted step is in the
/// steady pattern (its transient, `T'_trans = 21.9` for Fig. 7 at 1.4, ends before the count
/// starts at `t'_end / 10 = 30`), so `p(L_1)` is 1 at the constant drive's `L_1`, exactly.
/// With noise the fractions are still a distribution: they sum to 1 (to round-off).
#[test]
fn random_drive_fractions() {
    let base = [
        (Param::Mu, Values::Fixed(0.4)),
        (Param::MuPlane, Values::Fixed(0.3)),
        (Param::Total, Values::Fixed(1.4)),
        (Param::CorrelationTime, Values::Fixed(20.0)),
    ];
    let mut quiet = spec(4, &base, 300.0);
    quiet.values.insert(Param::Noise, Values::Fixed(0.0));
    quiet.realisations = 2;
    let o = point::run(&quiet, &quiet.values_at(0)).unwrap();
    let p = o.fractions.expect("a random drive");
    assert_eq!(p, vec![0.0, 0.0, 1.0, 0.0, 0.0]);
    assert_eq!((o.l1, o.pattern.as_str()), (Some(2), "++-+"));
    let mut noisy = quiet.clone();
    noisy.values.insert(Param::Noise, Values::Fixed(0.1));
    let p = point::run(&noisy, &noisy.values_at(0))
        .unwrap()
        .fractions
        .unwrap();
    assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-12, "{p:?}");
    assert!(
        p.iter().filter(|&&x| x > 0.0).count() >= 2,
        "the noise switches patterns: {p:?}"
    );
}

/// The flags of a small sweep of Fig. 7's chain into `dir`.
fn sweep_args<'a>(dir: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = vec![
        "sweep",
        "--cylinders",
        "4",
        "--mu",
        "0.2:0.6:5",
        "--mu-plane",
        "0.3",
        "--total",
        "1.2:2.4:7",
        "--t-end",
        "300",
        "--out",
        dir,
    ];
    v.extend_from_slice(extra);
    v
}

fn run_ok(args: &[&str]) -> String {
    let out = rollchain(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// A sweep resumed after losing rows (and with its last row cut, as a kill leaves it) runs
/// only the missing points and ends with the same table; a rerun of a finished sweep runs
/// none. The table has the flags' columns and one row per point in grid order.
#[test]
fn resume_runs_only_the_missing_points() {
    let d = tmpdir("resume");
    let dir = d.to_str().unwrap();
    let first = run_ok(&sweep_args(dir, &[]));
    assert!(first.starts_with("35 points"), "{first}");
    assert!(
        first.contains("35 run now, 0 from an earlier run"),
        "{first}"
    );
    let whole = std::fs::read_to_string(d.join("points.csv")).unwrap();
    let lines: Vec<&str> = whole.lines().collect();
    assert_eq!(lines.len(), 36);
    assert!(lines[0].starts_with("mu,total,pattern,l1,t_trans,n_left,t_end,oracle_l1,error"));
    assert!(lines[1].starts_with("0.2,1.2,"), "{}", lines[1]);
    assert!(d.join("l1.svg").exists() && d.join("t_trans.svg").exists());
    // keep 20 rows, out of order, and half of the 21st
    let mut kept: String = [&lines[..1], &lines[16..36]].concat().join("\n");
    kept.push('\n');
    kept.push_str(&lines[5][..lines[5].len() / 2]);
    std::fs::write(d.join("points.csv"), kept).unwrap();
    let second = run_ok(&sweep_args(dir, &[]));
    assert!(
        second.contains("15 run now, 20 from an earlier run"),
        "{second}"
    );
    assert_eq!(
        std::fs::read_to_string(d.join("points.csv")).unwrap(),
        whole
    );
    let third = run_ok(&sweep_args(dir, &[]));
    assert!(
        third.contains("0 run now, 35 from an earlier run"),
        "{third}"
    );
}

/// SIGINT stops a sweep with status 130 and leaves whole rows; the resumed sweep's table is
/// the uninterrupted one's.
#[test]
fn interrupted_sweep_resumes_to_the_same_table() {
    let (d_full, d_cut) = (tmpdir("full"), tmpdir("cut"));
    let args = |dir: &std::path::Path| -> Vec<String> {
        [
            "sweep",
            "--cylinders",
            "8",
            "--mu",
            "0.05:0.5:12",
            "--mu-plane",
            "0.2",
            "--total",
            "1.5:4:12",
            "--dt",
            "0.002",
            "--t-end",
            "600",
            "--out",
        ]
        .iter()
        .map(|s| s.to_string())
        .chain([dir.to_str().unwrap().to_string()])
        .collect()
    };
    let mut child = Command::new(env!("CARGO_BIN_EXE_rollchain"))
        .args(args(&d_cut))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let points = d_cut.join("points.csv");
    let t0 = std::time::Instant::now();
    let rows = || std::fs::read_to_string(&points).map_or(0, |t| t.lines().count());
    while rows() < 6 && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let killed = Command::new("kill")
        .args(["-INT".to_string(), child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    assert_eq!(child.wait().unwrap().code(), Some(130));
    let done = rows() - 1;
    assert!((5..144).contains(&done), "{done} rows before the signal");
    let a: Vec<String> = args(&d_cut);
    let resumed = run_ok(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(
        resumed.contains(&format!("{} run now, {done} from", 144 - done)),
        "{resumed}"
    );
    let b: Vec<String> = args(&d_full);
    run_ok(&b.iter().map(String::as_str).collect::<Vec<_>>());
    let read = |d: &std::path::Path| std::fs::read_to_string(d.join("points.csv")).unwrap();
    assert_eq!(read(&d_cut), read(&d_full));
}

/// Three shards, each in its own directory, merge into the unsharded table and sweep file,
/// byte for byte; an incomplete or missing shard is refused.
#[test]
fn shards_merge_into_the_unsharded_table() {
    let whole = tmpdir("whole");
    run_ok(&sweep_args(whole.to_str().unwrap(), &[]));
    let parts: Vec<std::path::PathBuf> = (1..=3).map(|i| tmpdir(&format!("part{i}"))).collect();
    for (i, p) in parts.iter().enumerate() {
        let shard = format!("{}/3", i + 1);
        let out = run_ok(&sweep_args(p.to_str().unwrap(), &["--shard", &shard]));
        let expected = (0..35).filter(|k| k % 3 == i).count();
        assert!(out.starts_with(&format!("{expected} points")), "{out}");
        assert!(!p.join("l1.svg").exists(), "a shard draws no phase map");
    }
    let merged = tmpdir("merged");
    let names: Vec<&str> = parts.iter().map(|p| p.to_str().unwrap()).collect();
    let mut args = vec!["sweep", "merge"];
    args.extend(&names);
    args.extend(["--out", merged.to_str().unwrap()]);
    run_ok(&args);
    for f in ["points.csv", "sweep.json"] {
        assert_eq!(
            std::fs::read(merged.join(f)).unwrap(),
            std::fs::read(whole.join(f)).unwrap(),
            "{f}"
        );
    }
    assert!(merged.join("l1.svg").exists());
    // two of three shards
    let out = rollchain(&["sweep", "merge", names[0], names[2], "--out", "/tmp/never"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("3 shards, but 2 directories"), "{err}");
    // a shard that lost a row
    let csv = parts[1].join("points.csv");
    let text = std::fs::read_to_string(&csv).unwrap();
    let cut: Vec<&str> = text.lines().collect();
    std::fs::write(&csv, cut[..cut.len() - 1].join("\n") + "\n").unwrap();
    let out = rollchain(&args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("shard 2/3 holds 11 of its 12 points"), "{err}");
}

/// Bad sweeps are refused before anything runs (exit status 2, one line naming the flag),
/// and a directory of another sweep is not overwritten (exit status 1).
#[test]
fn bad_sweeps_are_refused() {
    let d = tmpdir("bad");
    let dir = d.to_str().unwrap();
    let refuse = |args: &[&str], code: i32, needle: &str| {
        let out = rollchain(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
    };
    let three = [
        "sweep",
        "--cylinders",
        "4",
        "--mu",
        "0.1:0.2:2",
        "--mu-plane",
        "0.1:0.3:2",
        "--total",
        "1:2:2",
        "--t-end",
        "10",
        "--out",
        dir,
    ];
    refuse(&three, 2, "at most two axes");
    let one_point = sweep_args(dir, &[])
        .iter()
        .map(|s| if *s == "0.2:0.6:5" { "0.2:0.6:1" } else { s })
        .collect::<Vec<_>>();
    refuse(&one_point, 2, "N >= 2");
    refuse(
        &sweep_args(dir, &["--stepper", "sign"]),
        2,
        "--stepper sign",
    );
    refuse(&sweep_args(dir, &["--shard", "4/3"]), 2, "1 <= I <= N");
    // mu mu' < 1 fails first at mu = 0.4
    let coupled = sweep_args(dir, &[])
        .iter()
        .map(|s| if *s == "0.3" { "3" } else { s })
        .collect::<Vec<_>>();
    refuse(&coupled, 2, "at mu = 0.4, total = 1.2");
    assert!(!d.exists(), "a refused sweep created its directory");
    run_ok(&sweep_args(dir, &["--shard", "1/2"]));
    refuse(&sweep_args(dir, &[]), 1, "holds another sweep");
}

/// The library's run reports what it ran, and a grid in point order has its first axis
/// slowest (the layout the table and the figures rely on).
#[test]
fn grid_order_and_report() {
    let s = spec(
        1,
        &[
            (Param::Mu, axis(0.0, 0.2, 3)),
            (Param::MuPlane, Values::Fixed(0.3)),
            (Param::Total, axis(1.0, 2.0, 2)),
        ],
        10.0,
    );
    let order: Vec<(f64, f64)> = (0..6)
        .map(|p| {
            let at = s.values_at(p);
            (at[&Param::Mu], at[&Param::Total])
        })
        .collect();
    assert_eq!(
        order,
        [
            (0.0, 1.0),
            (0.0, 2.0),
            (0.1, 1.0),
            (0.1, 2.0),
            (0.2, 1.0),
            (0.2, 2.0)
        ]
    );
    let mut incomplete = s.clone();
    incomplete.values.remove(&Param::Total);
    assert!(incomplete
        .check()
        .unwrap_err()
        .0
        .contains("--total, --left"));
    incomplete.values.insert(Param::Left, Values::Fixed(0.5));
    incomplete.values.remove(&Param::MuPlane);
    assert_eq!(incomplete.check().unwrap_err().0, "--mu-plane is required");
    assert_eq!(s.check(), Ok(()));
    let d = tmpdir("report");
    let r = sweep::run(&s, &d, || {}).unwrap();
    assert_eq!((r.points, r.ran, r.resumed, r.failed), (6, 6, 0, 0));
    assert_eq!(table::read(&d, &s).unwrap().len(), 6);
}
