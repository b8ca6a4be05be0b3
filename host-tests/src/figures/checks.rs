//! The closed forms off the paper's figures (the `checks` rows): Eq. (14) against its
//! numerical root, the one-cylinder accelerations, the counter-rotating array of Eq. (17), the
//! growth and length of phase I (Eqs. (18)-(19)).

use super::record::record;
use super::table::{num_row, text_row, FigureError, Row};
use crate::reference::oracle;
use crate::run::record::Sample;
use crate::run::Drive;
use crate::run::Scene;
use rollchain::Friction;

/// Mean of each force over the samples (every sample must carry forces).
pub(super) fn mean_forces(
    samples: &[Sample],
    pick: impl Fn(&crate::run::DynForces) -> &Vec<f64>,
) -> Vec<f64> {
    let n = samples.len() as f64;
    let mut acc: Vec<f64> = Vec::new();
    for f in samples.iter().filter_map(|s| s.forces.as_ref()) {
        let v = pick(f);
        acc.resize(v.len(), 0.0);
        for (a, x) in acc.iter_mut().zip(v) {
            *a += x / n;
        }
    }
    acc
}

/// Largest `|measured - exact|` over pairs.
pub(super) fn max_error(
    mut pairs: impl Iterator<Item = Result<(f64, f64), oracle::OracleError>>,
) -> Result<f64, FigureError> {
    let max = pairs.try_fold(0.0, |m, p| p.map(|(a, b)| f64::max(m, (a - b).abs())))?;
    Ok(max)
}

/// The oracle's closed forms against the kernel, off the paper's figures: Eq. (14), the
/// one-cylinder rate with wall friction, Eqs. (17)-(18) on a counter-rotating array, the
/// phase-I force growth and the phase-I length.
pub(super) fn all(rows: &mut Vec<Row>) -> Result<(), FigureError> {
    check_eq14(rows)?;
    check_one_cylinder(rows)?;
    check_counter_rotating(rows)?;
    check_phase1_growth(rows)?;
    check_phase1_length(rows)
}

/// Eq. (14): all contacts sliding forward, every interior cylinder at `4 (T_{i-1} - T*)`.
pub(super) fn check_eq14(rows: &mut Vec<Row>) -> Result<(), FigureError> {
    let mut s = Scene::new(
        8,
        Friction {
            mu: 0.2,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 2.6 },
        0.01,
        0,
    );
    s.omega0 = vec![0.5; 8];
    let f = crate::run::build(&s)?.forces()?;
    rows.push(num_row(
        "checks",
        "Eq. (14): max abs(a_i - 4 (T_{i-1} - T*)), L = 8, mu = 0.2, mu' = 0.3, all sliding",
        oracle::eq14_residual(s.mu, s.mu_plane, &f.tangential, &f.accel),
        0.0,
    ));
    Ok(())
}

/// One cylinder between rough walls, rotating backwards.
pub(super) fn check_one_cylinder(rows: &mut Vec<Row>) -> Result<(), FigureError> {
    let mut s = Scene::new(
        1,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 1.0 },
        0.001,
        400,
    );
    s.mu_wall = 0.2;
    s.omega0 = vec![-0.5];
    let r = record(s, 400)?;
    let no_samples = FigureError::Unexpected {
        scene: "checks",
        what: "no samples",
    };
    let &(t1, w1) = r.omega_series(0).last().ok_or(no_samples)?;
    rows.push(num_row(
        "checks",
        "one cylinder, mu'' = 0.2, C = 1: d omega'/dt' for omega' < 0",
        (w1 + 0.5) / t1,
        oracle::one_cylinder_accel(0.3, 0.2, 1.0, -1.0),
    ));
    Ok(())
}

/// A counter-rotating array from the left wall to the right wall: Eqs. (17), (18).
pub(super) fn check_counter_rotating(rows: &mut Vec<Row>) -> Result<(), FigureError> {
    let l = 5;
    let mut s = Scene::new(
        l,
        Friction {
            mu: 0.4,
            mu_plane: 0.2,
        },
        Drive::Constant { mean: 1.5 },
        0.002,
        0,
    );
    let tr = oracle::two_phase(l, &s.coefficients(), s.control, 1.5, 0)?;
    if !(tr.array_sticks && tr.admissible) {
        return Err(FigureError::Unexpected {
            scene: "checks",
            what: "the array scene does not stick",
        });
    }
    let accel = oracle::counter_rotating_accel(s.mu_plane, l, 0.0, 0.0)?;
    s.steps = (0.4 / accel.abs() / s.dt) as u64;
    s.omega0 = (0..l)
        .map(|i| if i % 2 == 0 { 0.3 } else { -0.3 })
        .collect();
    let mut samples = Vec::new();
    crate::run::record::run(&s, 1, true, |x| samples.push(x.clone()))?;
    let (ta, wa) = (samples[0].t, samples[0].omega[0]);
    let last = samples.last().ok_or(FigureError::Unexpected {
        scene: "checks",
        what: "no samples",
    })?;
    rows.push(num_row(
        "checks",
        "Eq. (17): array of 5, mu = 0.4, mu' = 0.2, C = 1.5, d omega'_1/dt'",
        (last.omega[0] - wa) / (last.t - ta),
        accel,
    ));
    let mean_t = mean_forces(&samples, |f| &f.tangential);
    let err = max_error((1..l).map(|k| {
        oracle::counter_rotating_tangential(s.mu_plane, l, 0.0, 0.0, k)
            .map(|exact| (mean_t[k], exact))
    }))?;
    rows.push(num_row(
        "checks",
        "Eq. (18): same array, max abs(<T_k> - T_k), time-averaged",
        err,
        0.0,
    ));
    Ok(())
}

/// Phase-I growth in a steady state: L = 8, mu = mu' = 0.2, C = 1.7 (pattern ++++-+-+).
pub(super) fn check_phase1_growth(rows: &mut Vec<Row>) -> Result<(), FigureError> {
    let s = Scene::new(
        8,
        Friction {
            mu: 0.2,
            mu_plane: 0.2,
        },
        Drive::Constant { mean: 1.7 },
        0.005,
        200_000,
    );
    let mut samples = Vec::new();
    let summary = crate::run::record::run(&s, s.steps, false, |_| {})?;
    let mut tail = s.clone();
    tail.omega0 = summary.omega.clone();
    tail.steps = 40_000;
    crate::run::record::run(&tail, 1, true, |x| samples.push(x.clone()))?;
    let mean_t = mean_forces(&samples, |f| &f.tangential);
    let mean_n = mean_forces(&samples, |f| &f.normal);
    let err = max_error((1..=3).map(|i| {
        oracle::phase1_tangential(s.mu, 0.0, mean_n[0], i).map(|exact| (mean_t[i], exact))
    }))?;
    rows.push(num_row(
        "checks",
        "phase-I growth: L = 8, C = 1.7, max over i <= 3 of abs(<T_i> - q^(i-1) T_1)",
        err,
        0.0,
    ));
    let predicted = oracle::rolling_pattern(8, &s.coefficients(), s.control, 1.7)?;
    rows.push(text_row(
        "checks",
        "phase-I growth: steady pattern (longest self-consistent phase I)",
        &summary.pattern,
        &predicted.map(|p| p.pattern).unwrap_or_default(),
    ));
    Ok(())
}

/// Phase-I length: Fig. 7 at 1.4, the transient phase I measured at t' = 15 (stick-capturing
/// stepper: a cylinder in phase I rolls with the plane exactly, omega' = 1).
pub(super) fn check_phase1_length(rows: &mut Vec<Row>) -> Result<(), FigureError> {
    let transient = Scene::new(
        4,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 1.4 },
        0.01,
        1500,
    )
    .with_stepper(crate::run::StepperChoice::Implicit);
    let mut chain = crate::run::build(&transient)?;
    for _ in 0..transient.steps {
        chain.step(None)?;
    }
    let l1 = chain.omega().iter().take_while(|&&w| w == 1.0).count();
    let c = transient.coefficients();
    let tr = oracle::two_phase(4, &c, rollchain::Control::Total, 1.4, 1)?;
    let x = oracle::phase1_bound(&c, tr.normal[0])?;
    let predicted = oracle::phase1_length(&c, tr.normal[0], 4)?;
    rows.push(text_row(
        "checks",
        "phase-I length, Fig. 7 at 1.4: X < L1 <= X + 1 (printed: L1 <= X)",
        &format!("L1 = {l1} (at t' = 15)"),
        &format!("X = {x:.4}, floor(X) + 1 = {predicted}"),
    ));
    Ok(())
}
