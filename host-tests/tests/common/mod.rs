#![allow(dead_code)]
//! Shared helpers: a recorded run; the tolerances are in [`tolerance`].

pub mod tolerance;

use rollchain_host::run::Scene;

#[allow(unused_imports)]
pub use tolerance::{accel_bound, chatter, release_allowance};

pub use rollchain_host::figures::Recorded;

/// Runs with forces recorded at every step; panics on a step error.
pub fn record(scene: &Scene) -> Recorded {
    try_record(scene).expect("scene must run")
}

/// Runs with forces recorded at every step.
pub fn try_record(scene: &Scene) -> Result<Recorded, rollchain_host::run::record::RunError> {
    rollchain_host::figures::record_every(scene.clone(), 1, true)
}

/// Endpoint slope over the first and last points of `window`, with its chatter error bound
/// `2 chatter / (t_b - t_a)`.
pub fn endpoint_slope(window: &[(f64, f64)], chatter: f64) -> (f64, f64) {
    let (ta, wa) = window[0];
    let (tb, wb) = window[window.len() - 1];
    ((wb - wa) / (tb - ta), 2.0 * chatter / (tb - ta))
}

/// Time averages over a steady window.
pub struct Steady {
    /// Mean `omega'_i` over the window.
    pub omega_mean: Vec<f64>,
    /// Mean `N_0..N_L`.
    pub normal_mean: Vec<f64>,
    /// Mean `T_0..T_L`.
    pub tangential_mean: Vec<f64>,
    /// `max_i |omega'_i(end) - omega'_i(start)| / T_w`: the residual mean acceleration.
    pub residual: f64,
    /// Window length `T_w`.
    pub window: f64,
    /// Time at the end.
    pub t_end: f64,
}

/// Steps `scene`'s chain in windows of `window_steps` until a window whose mean acceleration
/// is within the chatter bound, `max_i |omega'_i(end) - omega'_i(start)| <= 2 band` (each end
/// is within `band` of the fixed point), or until `max_time`. `Err` carries a step error.
pub fn run_to_steady(
    scene: &Scene,
    band: f64,
    window_steps: u64,
    max_time: f64,
) -> Result<Option<Steady>, rollchain::StepError> {
    let mut chain = rollchain_host::run::build(scene).expect("valid scene");
    let l = scene.cylinders;
    let mut f = rollchain_host::run::DynForces::default();
    loop {
        let start = chain.omega().to_vec();
        let (mut w, mut n, mut t) = (vec![0.0; l], vec![0.0; l + 1], vec![0.0; l + 1]);
        for _ in 0..window_steps {
            chain.step(Some(&mut f))?;
            for (acc, x) in w.iter_mut().zip(chain.omega()) {
                *acc += x;
            }
            for k in 0..=l {
                n[k] += f.normal[k];
                t[k] += f.tangential[k];
            }
        }
        let change = chain
            .omega()
            .iter()
            .zip(&start)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let tw = window_steps as f64 * scene.dt;
        if change <= 2.0 * band {
            let k = window_steps as f64;
            return Ok(Some(Steady {
                omega_mean: w.iter().map(|x| x / k).collect(),
                normal_mean: n.iter().map(|x| x / k).collect(),
                tangential_mean: t.iter().map(|x| x / k).collect(),
                residual: change / tw,
                window: tw,
                t_end: chain.time(),
            }));
        }
        if chain.time() > max_time {
            return Ok(None);
        }
    }
}

/// Property-test configuration: `cases` cases (override with `PROPTEST_CASES`), from a fixed
/// seed so that CI is reproducible (set `PROPTEST_RNG_SEED` to explore other draws).
pub fn config(cases: u32) -> proptest::test_runner::Config {
    use proptest::test_runner::{Config, RngSeed};
    let base = Config::default(); // reads the PROPTEST_* variables
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(cases);
    let rng_seed = if std::env::var("PROPTEST_RNG_SEED").is_ok() {
        base.rng_seed
    } else {
        RngSeed::Fixed(2000)
    };
    Config {
        cases,
        max_global_rejects: 16 * cases.max(256),
        rng_seed,
        failure_persistence: None,
        ..base
    }
}

/// [`run_to_steady`] for property tests (window 20 000 steps, at most 5000 time units): a
/// step error rejects the case (a chatter-induced lift-off of the sign ansatz says nothing about
/// the steady state; the stick-capturing stepper handles such scenes), no steady state fails it.
pub fn steady_state(
    scene: &Scene,
    band: f64,
) -> Result<Steady, proptest::test_runner::TestCaseError> {
    use proptest::test_runner::TestCaseError;
    match run_to_steady(scene, band, 20_000, 5_000.0) {
        Err(e) => Err(TestCaseError::reject(format!("sign ansatz: {e}"))),
        Ok(None) => Err(TestCaseError::fail(
            "no steady state within 5000 time units",
        )),
        Ok(Some(steady)) => Ok(steady),
    }
}
