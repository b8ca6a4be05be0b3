//! The `rollchain` program keeps the README's promises: JSON output at full precision; every
//! rejected argument is one line on stderr with exit status 2, every failed run one line with
//! exit status 1, and neither leaves a file; an interrupted run leaves no file either; CSV
//! goes through symbolic links or to standard output; options that would do nothing are
//! refused.

use rollchain::Friction;
use rollchain::RandomDrive;
use rollchain_host::run::Drive;
mod common;
use common::tolerance;
use std::process::Command;

fn rollchain(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rollchain"))
        .args(args)
        .output()
        .expect("runs")
}

/// The JSON a successful run printed (fails the test, with the run's stderr, otherwise).
fn json_of(out: &std::process::Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn tmpdir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("rollchain-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `simulate` on Fig. 7's chain at total 1.4, `dt = 0.01`, followed by `tail`.
fn fig7<'a>(tail: &[&'a str]) -> Vec<&'a str> {
    let mut v = vec![
        "simulate",
        "--cylinders",
        "4",
        "--mu",
        "0.4",
        "--mu-plane",
        "0.3",
        "--total",
        "1.4",
        "--dt",
        "0.01",
    ];
    v.extend_from_slice(tail);
    v
}

/// Fig. 7 at 1.4 for 6000 steps, JSON.
const FIG7_TAIL: [&str; 3] = ["--steps", "6000", "--json"];

/// `--json` reports the kernel's final omega' bit for bit (shortest round-trip decimal), the
/// paper's pattern and the oracle's prediction.
#[test]
fn simulate_json_matches_the_kernel_bitwise() {
    let out = rollchain(&fig7(&FIG7_TAIL));
    let v = json_of(&out);
    assert_eq!(v["pattern"], "++-+");
    // two leading cylinders roll in the end, but the paper's phase I (the transient) is one
    assert_eq!(v["leading_rolling"], 2);
    assert_eq!(v["oracle"]["transient_phase1_length"], 1);
    assert!(v.get("phase1_length").is_none());
    assert_eq!(v["oracle"]["steady_pattern"], "++-+");
    assert_eq!(v["t_end"], 60.0);
    let mut chain = rollchain_host::run::build(&rollchain_host::run::Scene::new(
        4,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 1.4 },
        0.01,
        6000,
    ))
    .unwrap();
    for _ in 0..6000 {
        chain.step(None).unwrap();
    }
    for (i, w) in chain.omega().iter().enumerate() {
        assert_eq!(v["omega"][i].as_f64().unwrap().to_bits(), w.to_bits());
        assert_eq!(
            v["theta"][i].as_f64().unwrap().to_bits(),
            chain.theta()[i].to_bits()
        );
    }
    assert_eq!(v["omega_mean"].as_array().unwrap().len(), 4);
}

#[test]
fn simulate_writes_csv_with_forces_and_drive() {
    let d = tmpdir("csv");
    let csv = d.join("run.csv");
    let out = rollchain(&[
        "simulate",
        "--cylinders",
        "3",
        "--mu",
        "0.4",
        "--mu-plane",
        "0.3",
        "--mu-wall",
        "0.1",
        "--total",
        "2",
        "--amplitude",
        "0.1",
        "--angular-frequency",
        "0.5",
        "--dt",
        "0.01",
        "--steps",
        "100",
        "--every",
        "10",
        "--forces",
        "--omega0",
        "0.1,-0.2,0.3",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "t");
    assert!(header.contains(&"N0") && header.contains(&"S3") && header.contains(&"compression"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 11);
    assert_eq!(&rows[0][1..4], &[0.1, -0.2, 0.3]);
    // every row closes the chain: N_0 + N_L = C(t') = 2 + 0.1 cos(0.5 t') to round-off
    let ci = header.iter().position(|h| *h == "compression").unwrap();
    let (n0, nl) = (
        header.iter().position(|h| *h == "N0").unwrap(),
        header.iter().position(|h| *h == "N3").unwrap(),
    );
    for r in &rows {
        assert!((r[ci] - (2.0 + 0.1 * (0.5 * r[0]).cos())).abs() < 1e-14);
        assert!((r[n0] + r[nl] - r[ci]).abs() < 1e-14);
    }
}

/// The random drive: `--json` reports it, the CSV's compression column is the kernel's
/// `Fluctuating` drive at each sample time bit for bit (the sign stepper's forces at `t'` are
/// those of `C(t')`), the chain closes on it, and `--noise` with `--amplitude` is refused.
#[test]
fn simulate_with_the_random_drive() {
    let d = tmpdir("noise");
    let csv = d.join("run.csv");
    let csv_arg = csv.to_str().unwrap();
    let drive = ["--noise", "0.05", "--correlation-time", "2", "--seed", "11"];
    let mut args = fig7(&drive);
    args.extend([
        "--steps", "400", "--every", "10", "--forces", "--json", "--csv", csv_arg,
    ]);
    let v = json_of(&rollchain(&args));
    let expected = serde_json::json!({
        "kind": "random", "mean": 1.4, "sigma": 0.05, "correlation_time": 2.0, "seed": 11
    });
    assert_eq!(v["drive"], expected);
    let kernel = rollchain::Fluctuating::<f64>::new(RandomDrive {
        mean: 1.4,
        sigma: 0.05,
        correlation_time: 2.0,
        seed: 11,
    })
    .unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (ci, n0, nl) = (col("compression"), col("N0"), col("N4"));
    let mut varying = 0;
    for l in lines {
        let r: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        let c = rollchain::Compression::at(&kernel, r[0]);
        assert_eq!(r[ci], c, "t' = {}", r[0]);
        assert!((r[n0] + r[nl] - c).abs() <= tolerance::short_sum(1.0 + c));
        varying += usize::from(c != 1.4);
    }
    assert_eq!(varying, 41);
    let mut both = fig7(&drive);
    both.extend([
        "--amplitude",
        "0.1",
        "--angular-frequency",
        "1",
        "--steps",
        "10",
    ]);
    assert_refused(&both, 2, "--amplitude", &d.join("none.csv"));
}

/// `args` must fail with exit status `code`, one line on stderr containing `needle`, nothing
/// on stdout, and no output file (`csv` nor its partial file).
fn assert_refused(args: &[&str], code: i32, needle: &str, csv: &std::path::Path) {
    let out = rollchain(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: `{err}` lacks `{needle}`");
    assert!(out.stdout.is_empty(), "{args:?} printed to stdout");
    assert!(!csv.exists(), "{args:?} left a file");
    let mut partial = csv.as_os_str().to_owned();
    partial.push(".partial");
    assert!(
        !std::path::Path::new(&partial).exists(),
        "{args:?} left a partial file"
    );
}

/// `simulate` with `mu = 0.4`, `mu' = 0.3`, 100 steps of 0.01 into `csv`; `extra` may
/// override any of these.
fn simulate_args<'a>(csv: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = vec!["simulate", "--csv", csv];
    for (flag, value) in [
        ("--mu", "0.4"),
        ("--mu-plane", "0.3"),
        ("--dt", "0.01"),
        ("--steps", "100"),
    ] {
        if !extra.iter().any(|a| a.split('=').next() == Some(flag)) {
            v.extend([flag, value]);
        }
    }
    v.extend_from_slice(extra);
    v
}

/// Every rejected argument exits 2 and names the option and the value.
#[test]
fn rejected_arguments_exit_2() {
    let d = tmpdir("usage");
    let csv = d.join("never.csv");
    let c = csv.to_str().unwrap();
    let good = ["--cylinders", "4", "--total", "1.4"];
    let with = |extra: &[&'static str]| -> Vec<String> {
        let mut v: Vec<String> = good.iter().map(|s| s.to_string()).collect();
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    };
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![
                "--cylinders".into(),
                "0".into(),
                "--total".into(),
                "1.4".into(),
            ],
            "'0' for '--cylinders",
        ),
        (
            vec![
                "--cylinders".into(),
                "257".into(),
                "--total".into(),
                "1.4".into(),
            ],
            "'257' for '--cylinders",
        ),
        (
            vec![
                "--cylinders".into(),
                "100000".into(),
                "--total".into(),
                "1.4".into(),
            ],
            "100000 is out of range 1..=256",
        ),
        (
            vec![
                "--cylinders".into(),
                "-3".into(),
                "--total".into(),
                "1.4".into(),
            ],
            "-3 is out of range 1..=256",
        ),
        (
            vec![
                "--cylinders".into(),
                "four".into(),
                "--total".into(),
                "1.4".into(),
            ],
            "'four' for '--cylinders",
        ),
        (with(&["--bogus"]), "--bogus"),
        (with(&["--every", "0"]), "'0' for '--every"),
        (with(&["--dt", "0"]), "'0' for '--dt"),
        (with(&["--mu=-0.4"]), "'-0.4' for '--mu"),
        (with(&["--mu", "NaN"]), "'NaN' for '--mu"),
        (with(&["--mu-wall", "-1"]), "'-1' for '--mu-wall"),
        (
            with(&["--stepper", "regularized", "--epsilon", "0"]),
            "'0' for '--epsilon",
        ),
        (
            with(&["--stepper", "regularized-implicit", "--epsilon", "-1"]),
            "'-1' for '--epsilon",
        ),
        (
            with(&["--omega0", "1,2"]),
            "--omega0: the initial omega' has 2 values, expected 4",
        ),
        (with(&["--omega0", "1,inf,0,0"]), "'inf' for '--omega0"),
        (with(&["--left", "1"]), "--left"),
        (with(&["--mu", "4"]), "mu * mu_plane"),
        // options that would do nothing
        (
            with(&["--epsilon", "1e-2"]),
            "--epsilon applies only to --stepper regularized",
        ),
        (
            with(&["--stepper", "implicit", "--law", "tanh"]),
            "--law applies only to --stepper regularized",
        ),
        (with(&["--amplitude", "0.1"]), "--angular-frequency"),
        (with(&["--angular-frequency", "0.1"]), "--amplitude"),
    ];
    for (extra, needle) in &cases {
        let extra: Vec<&str> = extra.iter().map(String::as_str).collect();
        assert_refused(&simulate_args(c, &extra), 2, needle, &csv);
    }
    // --total is required (one of --total/--left)
    assert_refused(&simulate_args(c, &["--cylinders", "4"]), 2, "--total", &csv);
    // --every without --csv would do nothing; --csv - and --json both want stdout
    let plain = [
        "simulate",
        "--mu",
        "0.4",
        "--mu-plane",
        "0.3",
        "--dt",
        "0.01",
        "--steps",
        "10",
        "--cylinders",
        "4",
        "--total",
        "1.4",
    ];
    assert_refused(&[&plain[..], &["--every", "3"]].concat(), 2, "--csv", &csv);
    assert_refused(
        &[&plain[..], &["--csv", "-", "--json"]].concat(),
        2,
        "standard output",
        &csv,
    );
    let out_dir = d.to_str().unwrap();
    for (args, needle) in [
        (vec!["figure", "fig12", "--out", out_dir], "'fig12'"),
        (
            vec!["oracle", "--mu", "nan", "--mu-plane", "0.3"],
            "'nan' for '--mu",
        ),
        (
            vec![
                "oracle",
                "--mu",
                "0.4",
                "--mu-plane",
                "0.3",
                "--total",
                "1.5",
            ],
            "--cylinders",
        ),
        (
            vec![
                "oracle",
                "--mu",
                "0.4",
                "--mu-plane",
                "0.3",
                "--cylinders",
                "0",
            ],
            "'0' for '--cylinders",
        ),
        (
            vec!["oracle", "--mu", "0.4", "--mu-plane", "3"],
            "mu * mu_plane",
        ),
        (
            vec!["precision", "--out", out_dir, "--epsilon", "0"],
            "'0' for '--epsilon",
        ),
        (vec!["frobnicate"], "frobnicate"),
    ] {
        assert_refused(&args, 2, needle, &csv);
    }
}

/// Every failed run exits 1 with one line naming what failed, and leaves no file, also when
/// rows were already streamed.
#[test]
fn failed_runs_exit_1() {
    let d = tmpdir("physics");
    let csv = d.join("never.csv");
    let c = csv.to_str().unwrap();
    for (extra, needle) in [
        (vec!["--cylinders", "4", "--total", "0.5"], "N_0 = -0.35"),
        (vec!["--cylinders", "4", "--total=-5"], "N_0 = -3.1"),
        // fails after some steps, with rows already streamed
        (
            vec!["--cylinders", "1", "--left", "0.2", "--omega0", "0.95"],
            "N_1",
        ),
        // the time step overflows the angles: the run is refused, not reported as inf
        (
            vec!["--cylinders", "4", "--total", "1.4", "--dt", "1e200"],
            "non-finite angle theta' of cylinder 1",
        ),
        // mu' = 1 makes the stuck-contact solve singular; the message names mu'
        (
            vec![
                "--cylinders",
                "4",
                "--total",
                "1.4",
                "--mu-plane",
                "1",
                "--stepper",
                "implicit",
            ],
            "mu' = 1",
        ),
    ] {
        assert_refused(&simulate_args(c, &extra), 1, needle, &csv);
    }
}

/// The oracle refuses what `simulate` refuses, with the same message and status.
#[test]
fn oracle_refuses_what_simulate_refuses() {
    let d = tmpdir("oracle-refuses");
    let csv = d.join("never.csv");
    for total in ["0.5", "-5"] {
        let sim = rollchain(&[
            "simulate",
            "--cylinders",
            "4",
            "--mu",
            "0.4",
            "--mu-plane",
            "0.3",
            "--total",
            total,
            "--dt",
            "0.01",
            "--steps",
            "10",
        ]);
        assert_eq!(sim.status.code(), Some(1));
        let flag = format!("--total={total}");
        let args = [
            "oracle",
            "--mu",
            "0.4",
            "--mu-plane",
            "0.3",
            &flag,
            "--cylinders",
            "4",
        ];
        assert_refused(
            &args,
            1,
            &String::from_utf8_lossy(&sim.stderr).trim_end()[7..],
            &csv,
        );
    }
    // left control without a length: N_0 itself must be >= 0
    assert_refused(
        &["oracle", "--mu", "0.4", "--mu-plane", "0.3", "--left=-0.1"],
        1,
        "N_0 = -0.1",
        &csv,
    );
}

/// `--help` states the exit statuses, `figure --help` lists every figure name.
#[test]
fn help_states_exit_codes_and_scene_names() {
    for args in [
        vec!["--help"],
        vec!["simulate", "--help"],
        vec!["figure", "--help"],
    ] {
        let out = rollchain(&args);
        assert!(out.status.success());
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(
            text.contains("2 a rejected argument") && text.contains("1 the run failed"),
            "{text}"
        );
    }
    let text = String::from_utf8_lossy(&rollchain(&["figure", "--help"]).stdout).to_string();
    for name in ["fig5", "fig9", "fig11", "checks", "all"] {
        assert!(text.contains(name), "{name} missing from figure --help");
    }
}

fn spawn_endless(csv: &std::path::Path) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_rollchain"))
        .args(fig7(&["--steps", "18446744073709551615", "--csv"]))
        .arg(csv)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("spawns")
}

/// SIGTERM and SIGINT stop a run that is streaming its CSV, exit with 128 + signal, and
/// leave neither the file nor its partial file.
#[test]
fn interrupted_run_leaves_no_file() {
    let d = tmpdir("interrupt");
    for (signal, code) in [("TERM", 143), ("INT", 130)] {
        let csv = d.join("huge.csv");
        let partial = d.join("huge.csv.partial");
        let mut child = spawn_endless(&csv);
        let t0 = std::time::Instant::now();
        while !partial.exists() && t0.elapsed().as_secs() < 20 {
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        assert!(partial.exists(), "the run never started streaming");
        std::thread::sleep(std::time::Duration::from_millis(200));
        let killed = Command::new("kill")
            .args([format!("-{signal}"), child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(code), "SIG{signal}");
        assert!(
            !csv.exists() && !partial.exists(),
            "SIG{signal} left a file"
        );
    }
}

/// `--csv` through a symbolic link writes the link's target and keeps the link; `--csv -`
/// streams to standard output (the summary then goes to standard error).
#[test]
fn csv_through_a_link_and_to_stdout() {
    let d = tmpdir("link");
    std::fs::create_dir_all(d.join("data")).unwrap();
    let link = d.join("run.csv");
    std::os::unix::fs::symlink("data/target.csv", &link).unwrap();
    let args = [
        "simulate",
        "--cylinders",
        "2",
        "--mu",
        "0.4",
        "--mu-plane",
        "0.3",
        "--total",
        "4",
        "--dt",
        "0.01",
        "--steps",
        "20",
        "--csv",
    ];
    let out = rollchain(&[&args[..], &[link.to_str().unwrap()]].concat());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    let through_link = std::fs::read_to_string(d.join("data/target.csv")).unwrap();
    assert_eq!(through_link.lines().count(), 22);
    assert!(!d.join("data/target.csv.partial").exists());
    let out = rollchain(&[&args[..], &["-"]].concat());
    assert!(out.status.success());
    assert_eq!(String::from_utf8_lossy(&out.stdout), through_link);
    assert!(String::from_utf8_lossy(&out.stderr).contains("pattern"));
}

/// With no steps, the means of the "last 10 %" are those of the initial state: `omega0`
/// itself and `N_0` of the solve at rest (total 1.4 on Fig. 7's chain: the kernel's value).
#[test]
fn zero_steps_report_the_initial_state() {
    let out = rollchain(&fig7(&["--steps", "0", "--omega0", "0.5,0,0,0", "--json"]));
    let v = json_of(&out);
    assert_eq!(v["omega_mean"], serde_json::json!([0.5, 0.0, 0.0, 0.0]));
    let mut scene = rollchain_host::run::Scene::new(
        4,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 1.4 },
        0.01,
        0,
    );
    scene.omega0 = vec![0.5, 0.0, 0.0, 0.0];
    let n0 = rollchain_host::run::build(&scene)
        .unwrap()
        .forces()
        .unwrap()
        .normal[0];
    assert_eq!(v["n_left_mean"].as_f64().unwrap().to_bits(), n0.to_bits());
}

/// Values that start with a minus sign are values, with or without `=`: `--omega0
/// -0.37,-0.24,0.1,0.2` starts the chain there (the zero-step report is the start itself, bit
/// for bit) and a negative `--total` reaches the physics' refusal (exit 1), not the parser's.
#[test]
fn negative_values_with_or_without_equals() {
    let split: &[&str] = &["--omega0", "-0.37,-0.24,0.1,0.2"];
    for args in [split, &["--omega0=-0.37,-0.24,0.1,0.2"]] {
        let mut tail = vec!["--steps", "0", "--json"];
        tail.extend_from_slice(args);
        let out = rollchain(&fig7(&tail));
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v = json_of(&out);
        assert_eq!(v["omega_mean"], serde_json::json!([-0.37, -0.24, 0.1, 0.2]));
    }
    let out = rollchain(&[
        "simulate",
        "--cylinders",
        "1",
        "--mu",
        "0.4",
        "--mu-plane",
        "0.3",
        "--total",
        "-0.5",
        "--dt",
        "0.01",
        "--steps",
        "1",
    ]);
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Plain-text output is `name = value` lines, not JSON; `oracle --json` is JSON; stderr stays
/// empty when it is not a terminal (no progress bar).
#[test]
fn plain_text_and_json_output() {
    let sim = rollchain(&fig7(&FIG7_TAIL[..2]));
    assert!(sim.status.success());
    let text = String::from_utf8_lossy(&sim.stdout);
    assert!(!text.contains('{'), "{text}");
    assert!(text.contains("  steady_pattern = ++-+"), "{text}");
    assert!(sim.stderr.is_empty());
    let args = [
        "oracle",
        "--mu",
        "0.4",
        "--mu-plane",
        "0.3",
        "--total",
        "1.6",
        "--cylinders",
        "4",
    ];
    let plain = rollchain(&args);
    let text = String::from_utf8_lossy(&plain.stdout);
    assert!(serde_json::from_str::<serde_json::Value>(&text).is_err());
    assert!(text.lines().all(|l| l.contains(" = ")), "{text}");
    assert!(text.contains("steady_pattern = +-+-"));
}

#[test]
fn oracle_json() {
    let out = rollchain(&[
        "oracle",
        "--mu",
        "0.4",
        "--mu-plane",
        "0.3",
        "--total",
        "1.6",
        "--cylinders",
        "4",
        "--json",
    ]);
    let v = json_of(&out);
    assert_eq!(v["steady_pattern"], "+-+-");
    let ts = v["t_star"].as_f64().unwrap();
    assert_eq!(ts, rollchain_host::reference::oracle::t_star(0.4, 0.3));
    let out = rollchain(&[
        "oracle",
        "--mu",
        "0.4",
        "--mu-plane",
        "0.3",
        "--left",
        "0.1",
        "--cylinders",
        "6",
        "--json",
    ]);
    let v = json_of(&out);
    assert!(v["phase1_bound"].is_number() && v["phase1_length"].is_number());
    // One cylinder: no counter-rotating array, so no Eq. (17) acceleration (and no
    // two-cylinder rate); the one-cylinder rates instead.
    let out = rollchain(&[
        "oracle",
        "--mu",
        "0.4",
        "--mu-plane",
        "0.3",
        "--total",
        "1.6",
        "--cylinders",
        "1",
        "--json",
    ]);
    let v = json_of(&out);
    assert!(v.get("counter_rotating_accel").is_none() && v.get("two_cylinder_accel").is_none());
    assert_eq!(v["one_cylinder_accel_positive"], 2.0 * 0.3);
}

/// `figure checks` writes only its table (and says so, on stderr); the table on stdout is the
/// whole of stdout.
#[test]
fn scene_checks_writes_only_the_table() {
    let d = tmpdir("checks");
    let out = rollchain(&["figure", "checks", "--out", d.to_str().unwrap()]);
    assert!(out.status.success());
    let files: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(files, vec![std::ffi::OsString::from("table_checks.md")]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.lines().all(|l| l.starts_with('|')), "{stdout}");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("wrote table_checks.md") && !stderr.contains("CSV"),
        "{stderr}"
    );
}

/// `figure fig7`, called by its other name `scene`, writes both compressions' CSV and SVG and
/// the table with both final patterns.
#[test]
fn scene_writes_csv_svg_and_table() {
    let d = tmpdir("scene");
    let out = rollchain(&["scene", "fig7", "--out", d.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(table.contains("++-+ / ++-+") && table.contains("+-+- / +-+-"));
    for f in [
        "fig7_1.4.csv",
        "fig7_1.4.svg",
        "fig7_1.6.csv",
        "fig7_1.6.svg",
        "table_fig7.md",
    ] {
        assert!(d.join(f).exists(), "{f}");
    }
    assert!(std::fs::read_to_string(d.join("fig7_1.4.svg"))
        .unwrap()
        .starts_with("<svg"));
}

/// `--stepper implicit` reaches Fig. 7's steady state exactly at dt = 0.1 (JSON at full
/// precision, so `1.0` and `-1.0` bit for bit), the regularised steppers take `--law` and
/// `--epsilon`, and stepper errors are one-line failures.
#[test]
fn simulate_with_each_stepper() {
    let base = [
        "simulate",
        "--cylinders",
        "4",
        "--mu",
        "0.4",
        "--mu-plane",
        "0.3",
        "--total",
        "1.6",
        "--json",
    ];
    let run = |extra: &[&str]| {
        let mut args: Vec<&str> = base.to_vec();
        args.extend_from_slice(extra);
        rollchain(&args)
    };
    let out = run(&["--dt", "0.1", "--steps", "600", "--stepper", "implicit"]);
    let v = json_of(&out);
    let omega: Vec<f64> = serde_json::from_value(v["omega"].clone()).unwrap();
    assert_eq!(omega, vec![1.0, -1.0, 1.0, -1.0]);
    assert_eq!(v["stepper"]["kind"], "implicit");

    for law in ["ramp", "tanh"] {
        let out = run(&[
            "--dt",
            "0.01",
            "--steps",
            "500",
            "--stepper",
            "regularized-implicit",
            "--law",
            law,
            "--epsilon",
            "1e-3",
        ]);
        let v = json_of(&out);
        assert_eq!(v["stepper"]["law"], law);
        assert_eq!(v["stepper"]["epsilon"], 1e-3);
    }
    // Explicit regularised at a dt above its stability bound: a physics error, exit 1.
    let out = run(&[
        "--dt",
        "0.01",
        "--steps",
        "10",
        "--stepper",
        "regularized",
        "--epsilon",
        "1e-3",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("stability bound"), "{err}");
    // An unknown stepper is an argument error (exit 2).
    let out = run(&["--dt", "0.01", "--steps", "10", "--stepper", "euler"]);
    assert_eq!(out.status.code(), Some(2));
}

/// The figure names the program prints are the ones it parses.
#[test]
fn scene_names_round_trip() {
    use clap::ValueEnum;
    for name in rollchain_host::figures::Figure::value_variants() {
        let parsed = rollchain_host::figures::Figure::from_str(name.as_str(), false).unwrap();
        assert_eq!(&parsed, name);
    }
}

/// `--forces` reports each stepper's own forces: two cylinders counter-rotating at
/// `omega' = (-0.1, 0.1)` hold their shared contact stuck, and the stuck force is
/// `T_1 = -mu' (R_1 + R_2) / 2 = -mu'` (Eqs. (9), (10) with frictionless walls); the sign
/// ansatz's `sgn(0) = 0` would give `T_1 = 0` (what `--forces` reported before). The
/// implicit step within round-off of forces of size 1.
#[test]
fn forces_are_the_stepper_s_own() {
    for stepper in ["implicit", "regularized-implicit"] {
        let out = rollchain(&[
            "simulate",
            "--cylinders",
            "2",
            "--mu",
            "0.3",
            "--mu-plane",
            "0.05",
            "--total",
            "1.1",
            "--omega0=-0.1,0.1",
            "--dt",
            "0.002",
            "--steps",
            "10",
            "--stepper",
            stepper,
            "--forces",
            "--json",
        ]);
        let v = json_of(&out);
        let t1 = v["forces"]["tangential"][1].as_f64().unwrap();
        // The regularised contact creeps inside its band: its force relaxes towards the one
        // that holds it at the rate `4 mu N_1 / eps ~ 660` per time unit and lags it by the
        // array's acceleration over that time; measured 1.06e-5 after t' = 0.02.
        let tol = if stepper == "implicit" { 1e-15 } else { 1e-4 };
        assert!((t1 + 0.05).abs() <= tol, "{stepper}: T_1 = {t1}");
    }
}

/// The exact keys of `analyze --json`, its top level, one cylinder and the phase.
fn assert_analysis_keys(v: &serde_json::Value) {
    let keys = |v: &serde_json::Value| -> Vec<String> {
        let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(
        keys(v),
        [
            "cross_correlation",
            "cylinder",
            "cylinders",
            "interval",
            "phase",
            "samples"
        ]
    );
    assert_eq!(
        keys(&v["cylinder"][0]),
        [
            "autocorrelation",
            "bartlett",
            "spectrum_slope",
            "tau_bar_lower_bound",
            "two_d",
            "variance"
        ]
    );
    assert_eq!(
        keys(&v["phase"]),
        ["p_L1", "t_I", "t_III_minus", "t_III_plus", "theta_max"]
    );
}

/// `analyze` reads `simulate`'s CSV as it is and a table of measured angles (other columns,
/// seconds and degrees) it has never seen: the stated JSON, with the sizes of the issue
/// (`L - 1` cross-correlations, `max_lag + 1` lags, `L + 1` values of `p(L_1)` summing to 1);
/// on the table, a steady pattern `+ - +` held throughout, `C = -1, -1` and `p(1) = 1` to
/// round-off (1e-12: sums of 200 products of size one); `--out` writes the CSV files and the
/// five figures.
#[test]
fn analyze_simulated_and_measured_angles() {
    let dir = tmpdir("analyze");
    let csv = dir.join("sim.csv");
    let out = rollchain(&fig7(&[
        "--steps",
        "4000",
        "--stepper",
        "implicit",
        "--every",
        "10",
        "--csv",
        csv.to_str().unwrap(),
    ]));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = json_of(&rollchain(&[
        "analyze",
        csv.to_str().unwrap(),
        "--max-lag",
        "7",
        "--json",
    ]));
    assert_analysis_keys(&v);
    assert_eq!(v["samples"], 401);
    assert_eq!(v["cylinders"], 4);
    assert_eq!(v["cross_correlation"].as_array().unwrap().len(), 3);
    assert_eq!(
        v["cylinder"][2]["autocorrelation"]
            .as_array()
            .unwrap()
            .len(),
        8
    );
    let p: Vec<f64> = serde_json::from_value(v["phase"]["p_L1"].clone()).unwrap();
    assert_eq!(p.len(), 5);
    assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-12, "{p:?}");
    // A measured table: frame number, time in s every 9 s, angles in degrees, a comment.
    let table = dir.join("measured.csv");
    let omega_p = 0.34;
    let mut text = String::from("frame,t,theta1,theta2,theta3,comment\n");
    for j in 0..200 {
        let th = omega_p * 9.0 * j as f64;
        text.push_str(&format!("{j},{},{th},{},{th},ok\n", 9.0 * j as f64, -th));
    }
    std::fs::write(&table, text).unwrap();
    let figs = dir.join("figs");
    let v = json_of(&rollchain(&[
        "analyze",
        table.to_str().unwrap(),
        "--time-unit",
        "s",
        "--angle-unit",
        "deg",
        "--omega-p",
        "0.34",
        "--out",
        figs.to_str().unwrap(),
        "--json",
    ]));
    assert_analysis_keys(&v);
    assert_eq!(v["interval"], 9.0);
    let c: Vec<f64> = serde_json::from_value(v["cross_correlation"].clone()).unwrap();
    assert!(c.iter().all(|x| (x + 1.0).abs() < 1e-12), "{c:?}");
    let p: Vec<f64> = serde_json::from_value(v["phase"]["p_L1"].clone()).unwrap();
    let want = [0.0, 1.0, 0.0, 0.0];
    assert!(
        p.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-12),
        "{p:?}"
    );
    for f in [
        "cross_correlation.csv",
        "autocorrelation.csv",
        "variance.csv",
        "phase.csv",
        "p_L1.csv",
        "fig3_cross_correlation.svg",
        "fig13_autocorrelation.svg",
        "fig14_spectrum.svg",
        "fig15_variance.svg",
        "fig17_p_L1.svg",
    ] {
        let text = std::fs::read_to_string(figs.join(f)).unwrap();
        if f.ends_with(".svg") {
            roxmltree::Document::parse(&text).unwrap();
        }
    }
}

/// `analyze` refuses, with exit status 2, one line naming what is wrong and no output file: a
/// time step off the grid (its row), a file without angle columns, a bad option.
#[test]
fn analyze_refuses_bad_input() {
    let dir = tmpdir("analyze-bad");
    let bad = dir.join("uneven.csv");
    let mut text = String::from("t,theta1\n");
    for j in 0..100 {
        let t = if j == 50 { 50.5 } else { j as f64 };
        text.push_str(&format!("{t},{}\n", j as f64));
    }
    std::fs::write(&bad, text).unwrap();
    let figs = dir.join("figs");
    let no_angles = dir.join("no_angles.csv");
    std::fs::write(&no_angles, "t,omega1\n0,1\n1,1\n").unwrap();
    let good = dir.join("good.csv");
    let mut text = String::from("t,theta1,theta2\n");
    for j in 0..100 {
        text.push_str(&format!("{j},{j},{}\n", -(j as f64)));
    }
    std::fs::write(&good, text).unwrap();
    let cases: [(&[&str], &str); 5] = [
        (&[bad.to_str().unwrap()], "row 51"),
        (&[no_angles.to_str().unwrap()], "theta1"),
        (&[good.to_str().unwrap(), "--omega-p", "-1"], "omega-p"),
        (&[good.to_str().unwrap(), "--cylinder", "3"], "--cylinder 3"),
        (&[good.to_str().unwrap(), "--lag", "0"], "lag = 0"),
    ];
    for (args, needle) in cases {
        let mut a = vec!["analyze"];
        a.extend_from_slice(args);
        a.extend_from_slice(&["--out", figs.to_str().unwrap()]);
        let out = rollchain(&a);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(needle) && err.lines().count() == 1,
            "{args:?}: {err}"
        );
        assert!(!figs.exists(), "{args:?} left {figs:?}");
    }
}

/// `experiment fig2 --out DIR` writes the measured angles in the columns `analyze` reads, the
/// figures of Figs. 2, 3, 12-17 and the table; `analyze` on its `angles.csv` (seconds, degrees,
/// `--omega-p` of the set-up) gives the same `p(L_1)` as the table's analysis, to the digits
/// printed.
#[test]
fn experiment_writes_angles_figures_and_table() {
    let dir = tmpdir("experiment");
    let out = rollchain(&["experiment", "fig2", "--out", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in [
        "angles.csv",
        "table.md",
        "fig2_polar.svg",
        "fig3_cross_correlation.svg",
        "fig12_angles.svg",
        "fig13_autocorrelation.svg",
        "fig14_spectrum.svg",
        "fig15_variance.svg",
        "fig16_total_angles.svg",
        "fig17_p_L1.svg",
        "fig17_inferred_and_true.svg",
    ] {
        let text = std::fs::read_to_string(dir.join(f)).unwrap();
        if f.ends_with(".svg") {
            roxmltree::Document::parse(&text).unwrap();
        }
    }
    let table = std::fs::read_to_string(dir.join("table.md")).unwrap();
    let omega_p = (75e-6f64 / 12.5e-3).to_degrees().to_string();
    let v = json_of(&rollchain(&[
        "analyze",
        dir.join("angles.csv").to_str().unwrap(),
        "--time-unit",
        "s",
        "--angle-unit",
        "deg",
        "--omega-p",
        &omega_p,
        "--json",
    ]));
    assert_eq!(v["cylinders"], 10);
    assert_eq!(v["samples"], 764);
    let p: Vec<f64> = serde_json::from_value(v["phase"]["p_L1"].clone()).unwrap();
    let printed: Vec<String> = p.iter().map(|x| format!("{x:.2}")).collect();
    assert!(
        table.contains(&printed.join(", ")),
        "{printed:?} not in\n{table}"
    );
}

/// `experiment --setup FILE` with the shipped file of `fig12` writes what `experiment fig12`
/// writes, byte for byte; a bad file (a snapshot interval longer than the run, an unknown
/// field) is refused with exit status 2 in one line naming the option, the file, the field
/// and the value, and leaves no directory; a name and a file together are refused.
#[test]
fn experiment_reads_a_set_up_file_and_refuses_a_bad_one() {
    let (a, b) = (tmpdir("setup-name"), tmpdir("setup-file"));
    let named = rollchain(&["experiment", "fig12", "--out", a.to_str().unwrap()]);
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/setups/fig12.toml");
    let filed = rollchain(&["experiment", "--setup", file, "--out", b.to_str().unwrap()]);
    assert!(named.status.success() && filed.status.success());
    assert_eq!(named.stdout, filed.stdout);
    for f in [
        "angles.csv",
        "table.md",
        "fig12_angles.svg",
        "fig17_p_L1.svg",
    ] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f}"
        );
    }
    let text = std::fs::read_to_string(file).unwrap();
    let dir = tmpdir("setup-bad");
    for (bad, named) in [
        (
            text.replace("snapshot = 9.0", "snapshot = 7000.0"),
            "camera.snapshot = 7000",
        ),
        (
            text.replace("mu = 0.4", "mu = 0.4\nmu_r = 0.1"),
            "unknown field `mu_r`",
        ),
    ] {
        let path = dir.join("bad.toml");
        std::fs::write(&path, bad).unwrap();
        let out_dir = dir.join("out");
        let out = rollchain(&[
            "experiment",
            "--setup",
            path.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(
            err.contains("--setup") && err.contains("bad.toml") && err.contains(named),
            "{err}"
        );
        assert!(!out_dir.exists());
    }
    let both = rollchain(&[
        "experiment",
        "fig2",
        "--setup",
        file,
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(both.status.code(), Some(2));
}

/// `rollchain bench --json`: one object with every figure keyed by each L of the report, each
/// a positive finite time, and the ratios that follow from them (to round-off); no timing is
/// asserted (speed is measured, not tested). `--repeats 0` is refused by name.
#[test]
fn bench_json_has_every_figure_by_length() {
    let out = rollchain(&["bench", "--json", "--repeats", "1"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = json_of(&out);
    let keys = [
        "sign_ns",
        "implicit_ns",
        "floor_serial_ns",
        "floor_critical_ns",
    ];
    for l in ["4", "16", "64", "256"] {
        let at = |k: &str| v[k][l].as_f64().unwrap_or(f64::NAN);
        for k in keys {
            assert!(at(k).is_finite() && at(k) > 0.0, "{k}[{l}] = {}", at(k));
        }
        let ratio = at("sign_ns") / at("floor_critical_ns");
        assert!(
            (at("sign_over_critical") - ratio).abs() <= 1e-12 * ratio,
            "L = {l}"
        );
        let ratio = at("implicit_ns") / at("sign_ns");
        assert!(
            (at("implicit_over_sign") - ratio).abs() <= 1e-12 * ratio,
            "L = {l}"
        );
    }
    let refused = rollchain(&["bench", "--repeats", "0"]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("--repeats"));
}
