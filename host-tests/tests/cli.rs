//! The `rollchain` program: JSON output at full precision, bad input as one-line errors with
//! a non-zero exit and no partial file.

use std::process::Command;

fn rollchain(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rollchain"))
        .args(args)
        .output()
        .expect("runs")
}

fn tmpdir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("rollchain-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const FIG7: [&str; 14] = [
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
    "--steps",
    "6000",
    "--json",
];

/// `--json` reports the kernel's final omega' bit for bit (shortest round-trip decimal), the
/// paper's pattern and the oracle's prediction.
#[test]
fn simulate_json_matches_the_kernel_bitwise() {
    let out = rollchain(&FIG7);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["pattern"], "++-+");
    assert_eq!(v["phase1_length"], 2);
    assert_eq!(v["oracle"]["steady_pattern"], "++-+");
    assert_eq!(v["t_end"], 60.0);
    let mut chain = rollchain_host::sim::build(&rollchain_host::sim::Scene::new(
        4, 0.4, 0.3, 1.4, 0.01, 6000,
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

#[test]
fn bad_input_is_one_line_with_nonzero_exit_and_no_file() {
    let d = tmpdir("bad");
    let csv = d.join("never.csv");
    let c = csv.to_str().unwrap();
    let base = [
        "simulate",
        "--mu",
        "0.4",
        "--mu-plane",
        "0.3",
        "--dt",
        "0.01",
        "--steps",
        "100",
        "--csv",
        c,
    ];
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            [
                &base[..],
                &["--cylinders", "4", "--total", "1.4", "--bogus"],
            ]
            .concat(),
            "--bogus",
        ),
        (
            [&base[..], &["--cylinders", "0", "--total", "1.4"]].concat(),
            "--cylinders 0",
        ),
        (
            [&base[..], &["--cylinders", "257", "--total", "1.4"]].concat(),
            "--cylinders 257",
        ),
        (
            [&base[..], &["--cylinders", "four", "--total", "1.4"]].concat(),
            "four",
        ),
        (
            [&base[..], &["--cylinders", "4", "--total", "abc"]].concat(),
            "abc",
        ),
        (
            [&base[..], &["--cylinders", "4", "--total", "0.5"]].concat(),
            "N_0",
        ),
        (
            [
                &base[..],
                &["--cylinders", "4", "--total", "1.4", "--left", "1"],
            ]
            .concat(),
            "--left",
        ),
        ([&base[..], &["--cylinders", "4"]].concat(), "--total"),
        (
            [
                &base[..],
                &["--cylinders", "4", "--total", "1.4", "--omega0", "1,2"],
            ]
            .concat(),
            "--omega0",
        ),
        (
            [
                &base[..],
                &["--cylinders", "4", "--total", "1.4", "--mu-wall", "-1"],
            ]
            .concat(),
            "mu_wall",
        ),
        (
            vec![
                "simulate",
                "--cylinders",
                "2",
                "--mu",
                "3",
                "--mu-plane",
                "0.5",
                "--total",
                "4",
                "--dt",
                "0.01",
                "--steps",
                "1",
            ],
            "mu * mu_plane",
        ),
        (
            vec![
                "simulate",
                "--cylinders",
                "2",
                "--mu",
                "0.3",
                "--mu-plane",
                "0.5",
                "--total",
                "4",
                "--dt",
                "0",
                "--steps",
                "1",
            ],
            "dt",
        ),
        // fails after some steps, with rows already streamed: the partial CSV is removed
        (
            vec![
                "simulate",
                "--cylinders",
                "1",
                "--mu",
                "0.4",
                "--mu-plane",
                "0.3",
                "--left",
                "0.2",
                "--omega0",
                "0.95",
                "--dt",
                "0.01",
                "--steps",
                "100",
                "--csv",
                c,
            ],
            "N_1",
        ),
        (
            vec!["scene", "fig99", "--out", d.to_str().unwrap()],
            "fig99",
        ),
        (vec!["oracle", "--mu", "nan", "--mu-plane", "0.3"], "mu"),
        (vec!["frobnicate"], "frobnicate"),
    ];
    for (args, needle) in cases {
        let out = rollchain(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: `{err}` lacks `{needle}`");
        assert!(out.stdout.is_empty(), "{args:?} printed to stdout");
        assert!(!csv.exists(), "{args:?} left a file");
        assert!(!d.join("never.csv.partial").exists());
    }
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
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["steady_pattern"], "+-+-");
    let ts = v["t_star"].as_f64().unwrap();
    assert_eq!(ts, rollchain_host::oracle::t_star(0.4, 0.3));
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
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["phase1_bound"].is_number() && v["phase1_length"].is_number());
}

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
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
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
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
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
    // A bad epsilon names the parameter; an unknown stepper is an argument error (exit 2).
    let out = run(&[
        "--dt",
        "0.01",
        "--steps",
        "10",
        "--stepper",
        "regularized-implicit",
        "--epsilon",
        "-1",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("epsilon"));
    let out = run(&["--dt", "0.01", "--steps", "10", "--stepper", "euler"]);
    assert_eq!(out.status.code(), Some(2));
}
