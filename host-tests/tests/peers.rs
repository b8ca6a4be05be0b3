//! The peers' comparison (`studies::peers`): the event classes of its cases against closed
//! forms and against the exact trajectory itself, its error figures against constructed
//! runs, and rollchain's stick-capturing stepper on every case against the exact reference.

mod common;
use common::tolerance;
use rollchain_host::reference::event_driven;
use rollchain_host::studies::peers::cases::{self, events};
use rollchain_host::studies::peers::rows::row;
use rollchain_host::studies::peers::runs::Run;

/// Fig. 5's cylinder (`L = 1`, `mu' = 0.3`, frictionless walls, from `omega' = -1`): its plane
/// contact slides with `S = mu' R_1 = 0.3`, so `d omega' / d t' = 2 mu' = 0.6` and it is
/// captured once, at `t' = 2 / 0.6 = 10 / 3`; nothing releases or reverses (a frictionless
/// wall contact has no friction to reverse). The capture time is the root of a linear function
/// solved exactly: 8 ulps of `t'`.
#[test]
fn fig5_has_one_capture_at_its_closed_form_time() {
    let c = &cases::cases(true)[0];
    assert_eq!(c.name, "fig5");
    let tr = event_driven::integrate(&c.scene, c.t_end);
    let ev = events(&tr, 4.0);
    assert_eq!(ev.captures.len(), 1, "{ev:?}");
    assert!(
        (ev.captures[0] - 10.0 / 3.0).abs() <= tolerance::short_sum(10.0 / 3.0),
        "{ev:?}"
    );
    assert!(ev.releases.is_empty() && ev.reversals.is_empty(), "{ev:?}");
}

/// Relative velocity of contact `k` (0 and L the walls) or of the plane contact of cylinder
/// `i` (`None`), from `omega'`.
fn velocity(w: &[f64], contact: Option<usize>, i: usize) -> f64 {
    let l = w.len();
    match contact {
        None => 1.0 - w[i],
        Some(0) => w[0],
        Some(k) if k == l => w[l - 1],
        Some(k) => w[k - 1] + w[k],
    }
}

/// Every contact's velocity just before and just after `t` (`delta` away).
fn around(tr: &event_driven::Trajectory, t: f64, delta: f64) -> Vec<(f64, f64)> {
    let (a, b) = (tr.omega_at(t - delta), tr.omega_at(t + delta));
    let l = a.len();
    let ids: Vec<(Option<usize>, usize)> = (0..l)
        .map(|i| (None, i))
        .chain((0..=l).map(|k| (Some(k), 0)))
        .collect();
    ids.iter()
        .map(|&(k, i)| (velocity(&a, k, i), velocity(&b, k, i)))
        .collect()
}

/// The event cases hold what their notes claim: at least one release and one reversal after
/// `t' = 0`, each off every time-step grid of the comparison (farther than 1e-6 from a multiple
/// of 0.001), and each what its class says when the exact trajectory is looked at `1e-4` on
/// either side (the events are farther apart): at a release some contact is at rest before
/// (`|v| <= 1e-9`, the reference's snap is 1e-12) and moving after (`|v| > 1e-7`, its rate
/// times 1e-4 being above 1e-3 here); at a reversal some contact changes the sign of its
/// velocity, moving on both sides.
#[test]
fn the_event_cases_release_and_reverse_inside_every_step() {
    let all = cases::cases(true);
    let picked: Vec<_> = all
        .iter()
        .filter(|c| c.name.starts_with("events"))
        .collect();
    assert_eq!(picked.len(), 4);
    let (d, still) = (1e-4, 1e-9);
    for c in picked {
        let tr = event_driven::integrate(&c.scene, c.t_end);
        assert!(tr.outcome.is_ok(), "{}: {:?}", c.name, tr.outcome);
        let mean = match c.scene.drive {
            rollchain_host::run::Drive::Constant { mean } => mean,
            _ => unreachable!("the cases are at constant compression"),
        };
        let ev = events(&tr, mean);
        assert!(
            !ev.releases.is_empty() && !ev.reversals.is_empty(),
            "{}: {ev:?}",
            c.name
        );
        for &t in ev.releases.iter().chain(&ev.reversals) {
            let off = (t / 1e-3 - (t / 1e-3).round()).abs() * 1e-3;
            assert!(off > 1e-6, "{}: event at {t} on the grid", c.name);
        }
        for &t in &ev.releases {
            let v = around(&tr, t, d);
            assert!(
                v.iter()
                    .any(|(a, b)| a.abs() <= still && b.abs() > 100.0 * still),
                "{}: no contact starts to slip at {t}: {v:?}",
                c.name
            );
        }
        for &t in &ev.reversals {
            let v = around(&tr, t, d);
            assert!(
                v.iter()
                    .any(|(a, b)| a * b < 0.0 && a.abs() > still && b.abs() > still),
                "{}: no contact reverses at {t}: {v:?}",
                c.name
            );
        }
    }
}

/// A run of `omega` (one row per sample) for the report's figures.
fn run_of(omega: Vec<Vec<f64>>, n0: f64, nl: f64) -> Run {
    Run {
        case: "fig7_1.4".into(),
        setting: "test".into(),
        dt: 0.1,
        steps: 600,
        status: "ok".into(),
        omega,
        n0: Some(n0),
        nl: Some(nl),
        seconds_per_step: Some(1e-6),
        forces: Vec::new(),
    }
}

/// The report's figures of constructed runs: the exact samples give zero error; an offset
/// `delta` on cylinder 2 over the last `m` samples gives `err_max = err_end = delta`,
/// `err_mean = m delta / n`, a drift of `delta` where the offset starts inside the last
/// quarter (0 where it covers it); the control's residual is `|N_0 + N_L - C|` (total
/// control). Sums of `n` equal terms: `n` ulps.
#[test]
fn the_report_measures_constructed_errors() {
    let file = cases::CaseFile {
        cases: vec![cases::record(&cases::cases(false)[2])],
        speed: cases::speed_scene(true),
    };
    let case = &file.cases[0];
    let n = case.omega.len();
    let exact = row("x", &run_of(case.omega.clone(), 0.5, 0.9), case);
    assert_eq!(
        (exact.err_max, exact.err_mean, exact.err_end, exact.drift),
        (0.0, 0.0, 0.0, 0.0)
    );
    assert!((exact.control_err - 0.0).abs() <= tolerance::one_operation(1.4));
    let delta = 1e-3;
    for m in [10, n] {
        let mut w = case.omega.clone();
        for row in w.iter_mut().skip(n - m) {
            row[1] += delta;
        }
        let r = row("x", &run_of(w, 0.5, 1.0), case);
        let tol = tolerance::short_sum(1.0) * n as f64;
        assert!(
            (r.err_max - delta).abs() <= tol && (r.err_end - delta).abs() <= tol,
            "{r:?}"
        );
        assert!(
            (r.err_mean - m as f64 * delta / n as f64).abs() <= tol,
            "{r:?}"
        );
        let drift = if m < n / 4 { delta } else { 0.0 };
        assert!((r.drift - drift).abs() <= tol, "m = {m}: {r:?}");
        assert!(
            (r.control_err - 0.1).abs() <= tolerance::one_operation(1.4),
            "{r:?}"
        );
    }
}

/// rollchain's stick-capturing stepper on every case of the comparison at `dt' = 0.1`: exact
/// but for the reference's snaps to rest (`tolerance::rest_snap`, with the acceleration bound
/// `2 (2 mu N + mu' (1 + 2 mu N))` at `N <= 2 C`) and one rounding per step of `omega'`
/// (`short_sum(1)` a step).
#[test]
fn the_stick_capturing_stepper_is_exact_on_every_case() {
    for case in cases::cases(false) {
        let run = rollchain_host::studies::peers::runs::run_case(
            &case,
            rollchain_host::run::StepperChoice::Implicit,
            0.1,
        );
        let c = &cases::record(&case);
        let r = row("rollchain", &run, c);
        let ch = &c.chain;
        let mu = ch.mu.max(ch.mu_wall);
        let n_max = 2.0 * ch.compression + 2.0;
        let a_max = 2.0 * (2.0 * mu * n_max + ch.mu_plane * (1.0 + 2.0 * mu * n_max));
        let tol = tolerance::rest_snap(ch.cylinders, c.t_end, a_max)
            + run.steps as f64 * tolerance::short_sum(1.0);
        assert!(
            r.status == "ok" && r.err_max <= tol,
            "{}: {r:?} > {tol:e}",
            c.name
        );
    }
}

/// The balance read-back against the kernel's own forces: at every sample of every case (the
/// stick-capturing stepper's state at `dt' = 0.01`), the sign ansatz's forces and
/// accelerations at that state (`DynChain::forces`, which computes `d omega' / d t'` from the
/// forces by Eq. (10) and the forces by Eqs. (8), (9) and the Coulomb law) give residuals of
/// a few roundings of forces of size `N <= C + 2` (`tolerance::closed_form`, twice for
/// (10)'s doubled sum), and no force outside its cone beyond that; the same in the equations
/// of translation of cylinders that do not move. The cases have
/// `mu'' != mu` (L8_wall, the events), sliding and stuck contacts, nonzero `S_i` and `T_k`.
#[test]
fn the_kernels_forces_satisfy_the_balance_read_back() {
    use rollchain_host::studies::peers::balance::{balance, momentum, Cones};
    for case in cases::cases(false) {
        let mut scene = case
            .scene
            .clone()
            .with_stepper(rollchain_host::run::StepperChoice::Implicit);
        scene.dt = 0.01;
        let c = cases::record(&case);
        let ch = &c.chain;
        let cones = Cones {
            mu: ch.mu,
            mu_plane: ch.mu_plane,
            mu_wall: ch.mu_wall,
        };
        let tol = 2.0 * tolerance::closed_form(ch.compression + 2.0);
        let mut chain = rollchain_host::run::build(&scene).unwrap();
        let stride = (case.sample_every / scene.dt).round() as u64;
        let (mut worst, mut sliding) = (0.0f64, 0.0f64);
        for n in 1..=(case.t_end / scene.dt).round() as u64 {
            chain.step(None).unwrap();
            if n % stride == 0 {
                let f = chain.forces().unwrap();
                let b = balance(&f, ch.cylinders, cones).unwrap();
                assert!(
                    b.equations() <= tol && b.cone <= tol,
                    "{}: {b:?} > {tol:e}",
                    c.name
                );
                let still = vec![[0.0; 2]; ch.cylinders];
                let m = momentum(&f, &still, ch.cylinders).unwrap();
                assert!(m <= tol, "{}: own translation {m:e} > {tol:e}", c.name);
                worst = worst.max(b.equations());
                sliding = sliding.max(
                    f.plane
                        .iter()
                        .chain(&f.tangential)
                        .fold(0.0, |m, x| m.max(x.abs())),
                );
            }
        }
        assert!(sliding > 0.01, "{}: no friction force to check", c.name);
        eprintln!("{}: worst residual {worst:e} (tolerance {tol:e})", c.name);
    }
}

/// The balance of constructed forces: one cylinder sliding on the plane between frictionless
/// contacts (`L = 1`, `mu' = 0.25`: `T = 0`, `R = 1`, `S = mu' R = 0.25`, so `N_1 = N_0 + S`
/// by (8) and `d omega' / d t' = 2 S = 0.5` by (10); every number exact in binary) balances
/// exactly; a change `delta` of one quantity shows in exactly the equations it
/// enters, with its coefficient there (`S` in (8) and (10); `T_1` in (9) and (10); the
/// acceleration in (10) with 1/2); a tangential force `delta` past its cone shows as that
/// excess; the residual in the engine's own equations of translation is (8)'s and (9)'s less
/// the cylinder's acceleration (zero for the acceleration those forces give); forces of the
/// wrong length are refused, naming the lengths.
#[test]
fn the_balance_of_constructed_forces() {
    use rollchain_host::run::DynForces;
    use rollchain_host::studies::peers::balance::{balance, momentum, BalanceError, Cones};
    let cones = Cones {
        mu: 0.5,
        mu_plane: 0.25,
        mu_wall: 0.1,
    };
    let sliding = DynForces {
        compression: 2.25,
        normal: vec![1.0, 1.25],
        tangential: vec![0.0, 0.0],
        reaction: vec![1.0],
        plane: vec![0.25],
        accel: vec![0.5],
    };
    let b = balance(&sliding, 1, cones).unwrap();
    assert_eq!((b.equations(), b.cone), (0.0, 0.0), "{b:?}");
    let tol = tolerance::one_operation(1.0);
    let delta = 0.25; // exact in binary: the residuals are exact
    let mut f = sliding.clone();
    f.plane[0] -= delta;
    let b = balance(&f, 1, cones).unwrap();
    assert_eq!(
        (b.horizontal, b.vertical, b.torque, b.cone),
        (delta, 0.0, delta, 0.0)
    );
    let mut f = sliding.clone();
    f.tangential[1] = delta;
    let b = balance(&f, 1, cones).unwrap();
    assert_eq!(
        (b.horizontal, b.vertical, b.torque),
        (0.0, delta, delta),
        "{b:?}"
    );
    assert!(
        (b.cone - (delta - 0.125)).abs() <= tol,
        "right wall, mu'' N_1 = 0.125: {b:?}"
    );
    let mut f = sliding.clone();
    f.tangential[0] = delta;
    let b = balance(&f, 1, cones).unwrap();
    assert_eq!(
        (b.horizontal, b.vertical, b.torque),
        (0.0, delta, delta),
        "{b:?}"
    );
    assert!(
        (b.cone - (delta - 0.1)).abs() <= tol,
        "left wall, mu'' N_0 = 0.1: {b:?}"
    );
    let mut f = sliding.clone();
    f.accel[0] += delta;
    let b = balance(&f, 1, cones).unwrap();
    assert_eq!(
        (b.horizontal, b.vertical, b.torque, b.cone),
        (0.0, 0.0, delta / 2.0, 0.0)
    );
    let mut f = sliding.clone();
    f.reaction[0] = 0.5;
    let b = balance(&f, 1, cones).unwrap();
    assert!(
        (b.vertical - 0.5).abs() <= tol && (b.cone - 0.125).abs() <= tol,
        "{b:?}"
    );
    // the engine's own translation: (8)'s residual is the cylinder's acceleration
    let mut f = sliding.clone();
    f.plane[0] -= delta;
    assert_eq!(momentum(&f, &[[-delta, 0.0]], 1), Ok(0.0));
    assert_eq!(momentum(&f, &[[0.0, 0.0]], 1), Ok(delta));
    assert_eq!(momentum(&f, &[[0.0, delta]], 1), Ok(delta));
    let mut f = sliding.clone();
    f.tangential[1] = delta;
    assert_eq!(momentum(&f, &[[0.0, delta]], 1), Ok(0.0));
    assert_eq!(momentum(&f, &[[0.0, -delta]], 1), Ok(2.0 * delta));
    assert!(momentum(&f, &[[f64::NAN, 0.0]], 1).unwrap().is_nan());
    assert_eq!(
        momentum(&f, &[], 1),
        Err(BalanceError::Translation {
            cylinders: 1,
            got: 0
        })
    );
    let mut f = sliding;
    f.normal.pop();
    let e = balance(&f, 1, cones).unwrap_err();
    assert!(
        matches!(
            e,
            BalanceError::Shape {
                cylinders: 1,
                normal: 1,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("normal 1"), "{e}");
}
