//! `rollchain bench`: the step's cost on this machine, in one process, beside the latency
//! floors of the solve measured in the same run (`rollchain::floors`), so that the ratios can
//! be compared between machines.
//!
//! The ensemble figure steps [`LANES`] chains together ([`Ensemble`]) and reports their
//! cylinder-steps per second beside one chain's.
//!
//! Scene (`rollchain::floors::bench`, as the kernel's `benches/step.rs`): f64, `mu = 0.05`, `mu' = 0.02`, frictionless walls,
//! total compression `0.02 L + 0.5` (m g), `dt' = 0.01`, steady (2000 steps from rest first),
//! angles not kept. Each figure is the median over `repeats` timed batches of about
//! [`BATCH_NS`] of ns per step (per call for the floors).
//!
//! Beside `Chain<f64, L>`: the same chain in the storage of 256 (a run-time length, what the
//! harness, the C interface and the browser step), and the same chain under the random drive
//! of the experiments ([`Fluctuating`]: `sigma = 0.05` m g about the same mean, correlation
//! time `T = 50`, seed 0).

use rollchain::floors::bench;
use rollchain::RandomDrive;
use rollchain::{
    floors, Chain, Compression, Constant, Control, Ensemble, Fluctuating, Implicit, Params, Sign,
    StepError, Stepper,
};
use std::hint::black_box;
use std::time::Instant;

/// The chain lengths of the report.
pub const LENGTHS: [usize; 4] = [4, 16, 64, 256];

/// Lanes of the ensemble figure.
pub const LANES: usize = 8;

/// Target duration of one timed batch (ns).
pub const BATCH_NS: f64 = 2e6;

/// One chain length's figures: medians, ns per step or per floor call.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Row {
    /// The chain's length `L`.
    pub cylinders: usize,
    /// The sign step of `Chain<f64, L>`.
    pub sign_ns: f64,
    /// The stick-capturing step of `Chain<f64, L>`.
    pub implicit_ns: f64,
    /// The serial floor ([`floors::serial`]) of `L`, per call.
    pub floor_serial_ns: f64,
    /// The critical-path floor ([`floors::critical`]) of `L`, per call.
    pub floor_critical_ns: f64,
    /// ns per step of an [`Ensemble`] of [`LANES`] chains (lane `k`'s compression raised by
    /// `0.01 k`).
    pub ensemble_ns: f64,
    /// The sign step of the same chain in the storage of 256.
    pub sign_runtime_ns: f64,
    /// The stick-capturing step of the same chain in the storage of 256.
    pub implicit_runtime_ns: f64,
    /// The sign step under the random drive.
    pub sign_random_ns: f64,
    /// The stick-capturing step under the random drive.
    pub implicit_random_ns: f64,
    /// The fraction of the stick-capturing step's linear solves that reused the forms of the
    /// solve before (`rollchain::ImplicitWork::solves`), at constant compression and under the
    /// random drive.
    pub implicit_reused: f64,
    /// The same fraction under the random drive.
    pub implicit_random_reused: f64,
}

impl Row {
    /// The sign step over the critical-path floor (target: 3 at L >= 64).
    pub fn sign_over_critical(&self) -> f64 {
        self.sign_ns / self.floor_critical_ns
    }
    /// The stick-capturing step over the sign step (target: 3).
    pub fn implicit_over_sign(&self) -> f64 {
        self.implicit_ns / self.sign_ns
    }
    /// Cylinder-steps per second of one chain (sign stepper).
    pub fn chain_cylinder_steps_per_s(&self) -> f64 {
        self.cylinders as f64 / self.sign_ns * 1e9
    }
    /// Cylinder-steps per second of the ensemble, all lanes.
    pub fn ensemble_cylinder_steps_per_s(&self) -> f64 {
        (LANES * self.cylinders) as f64 / self.ensemble_ns * 1e9
    }
    /// The ensemble's throughput over one chain's (target: 3 at L = 16 and 64).
    pub fn ensemble_over_chain(&self) -> f64 {
        self.ensemble_cylinder_steps_per_s() / self.chain_cylinder_steps_per_s()
    }
    /// The sign step in the storage of 256 over `Chain<f64, L>`'s (target: 1.15).
    pub fn sign_runtime_over_fixed(&self) -> f64 {
        self.sign_runtime_ns / self.sign_ns
    }
    /// The stick-capturing step in the storage of 256 over `Chain<f64, L>`'s (target: 1.15).
    pub fn implicit_runtime_over_fixed(&self) -> f64 {
        self.implicit_runtime_ns / self.implicit_ns
    }
    /// The stick-capturing step over the sign step under the random drive (target: 4).
    pub fn implicit_over_sign_random(&self) -> f64 {
        self.implicit_random_ns / self.sign_random_ns
    }
}

/// The median of `repeats` batches of `f` (ns per call), each batch sized from a first
/// calibration run to last about [`BATCH_NS`].
pub fn median_ns(repeats: usize, mut f: impl FnMut()) -> f64 {
    let mut calls = 1u64;
    loop {
        let t = Instant::now();
        for _ in 0..calls {
            f();
        }
        let ns = t.elapsed().as_nanos() as f64;
        if ns >= BATCH_NS / 4.0 || calls >= 1 << 30 {
            calls = ((calls as f64) * BATCH_NS / ns.max(1.0)).ceil().max(1.0) as u64;
            break;
        }
        calls *= 4;
    }
    let mut per_call: Vec<f64> = (0..repeats.max(1))
        .map(|_| {
            let t = Instant::now();
            for _ in 0..calls {
                f();
            }
            t.elapsed().as_nanos() as f64 / calls as f64
        })
        .collect();
    per_call.sort_by(f64::total_cmp);
    per_call[per_call.len() / 2]
}

/// ns per step of `step` (a chain's), after 2000 steps to the steady state; NaN if a step is
/// refused (a refused step is no step: not a figure that only looks fast).
fn steady_ns(repeats: usize, mut step: impl FnMut() -> Result<(), StepError>) -> f64 {
    if (0..2000).any(|_| step().is_err()) {
        return f64::NAN;
    }
    let mut failed = false;
    let ns = median_ns(repeats, || failed |= step().is_err());
    if failed {
        f64::NAN
    } else {
        ns
    }
}

/// The bench scene's coefficients and mean compression for `l` cylinders
/// (`rollchain::floors::bench`).
fn scene(l: usize) -> (Params<f64>, f64) {
    let p = bench::params().expect("fixed coefficients");
    (p, bench::compression(l))
}

/// The random drive about `mean`.
fn random(mean: f64) -> Fluctuating<f64> {
    Fluctuating::new(RandomDrive {
        mean,
        sigma: 0.05,
        correlation_time: 50.0,
        seed: 0,
    })
    .expect("fixed drive")
}

/// ns per step of stepper `m` on the bench scene of `L` cylinders under `drive`.
fn step_ns<M: Stepper<f64, L>, S: Compression<f64>, const L: usize>(
    m: M,
    drive: S,
    repeats: usize,
) -> f64 {
    let (p, _) = scene(L);
    let mut chain = Chain::<f64, L, S>::new(p, Control::Total, drive, bench::DT)
        .expect("fixed scene")
        .with_stepper(m);
    steady_ns(repeats, || black_box(&mut chain).step())
}

/// ns per step of the stick-capturing stepper on the bench scene of `L` cylinders under
/// `drive`, and the fraction of its solves that reused the forms of the solve before.
fn implicit_step_ns<S: Compression<f64>, const L: usize>(drive: S, repeats: usize) -> (f64, f64) {
    let (p, _) = scene(L);
    let mut chain = Chain::<f64, L, S>::new(p, Control::Total, drive, bench::DT)
        .expect("fixed scene")
        .with_stepper(Implicit::<L>::default());
    let ns = steady_ns(repeats, || black_box(&mut chain).step());
    let (solves, reused) = chain.work().solves();
    (ns, reused as f64 / solves.max(1) as f64)
}

/// ns per step of stepper `m` on the bench scene of `l` cylinders in the storage of 256.
fn runtime_ns<M: Stepper<f64, 256>>(m: M, l: usize, repeats: usize) -> f64 {
    let (p, c) = scene(l);
    let c = Constant::new(c).expect("fixed compression");
    let mut chain = Chain::<f64, 256>::new(p, Control::Total, c, bench::DT)
        .and_then(|ch| ch.with_length(l))
        .expect("fixed scene")
        .with_stepper(m);
    steady_ns(repeats, || black_box(&mut chain).step())
}

/// ns per step of an ensemble of [`LANES`] bench-scene chains of `L` cylinders.
fn ensemble_ns<const L: usize>(repeats: usize) -> f64 {
    let p = [bench::params().expect("fixed coefficients"); LANES];
    let c: [Constant<f64>; LANES] = core::array::from_fn(|k| {
        Constant::new(bench::compression(L) + 0.01 * k as f64).expect("fixed compression")
    });
    let mut e =
        Ensemble::<f64, L, LANES>::new(p, Control::Total, c, bench::DT).expect("fixed scene");
    e.run(2000).expect("the bench scene is admissible");
    let mut failed = false;
    let ns = median_ns(repeats, || {
        failed |= black_box(&mut e).step().is_err();
    });
    if failed {
        f64::NAN
    } else {
        ns
    }
}

/// Both floors for `L` (ns per call).
fn floors_ns<const L: usize>(repeats: usize) -> (f64, f64) {
    let [a, b, c, d] = floors::inputs::<f64, L>();
    let serial = median_ns(repeats, || {
        black_box(floors::serial(
            black_box(1.0),
            black_box(&a),
            black_box(&b),
            black_box(&c),
            black_box(&d),
        ));
    });
    let critical = median_ns(repeats, || {
        black_box(floors::critical(
            black_box(1.0),
            black_box(&a),
            black_box(&b),
            black_box(&c),
            black_box(&d),
        ));
    });
    (serial, critical)
}

fn row<const L: usize>(repeats: usize) -> Row {
    let (floor_serial_ns, floor_critical_ns) = floors_ns::<L>(repeats);
    let (_, c) = scene(L);
    let constant = Constant::new(c).expect("fixed compression");
    // the default budget of length L, 8 + 4 L, in the storage of 256 too
    let budget = Implicit::<256>::new(8 + 4 * L as u16);
    let (implicit_ns, implicit_reused) = implicit_step_ns::<_, L>(constant, repeats);
    let (implicit_random_ns, implicit_random_reused) = implicit_step_ns::<_, L>(random(c), repeats);
    Row {
        cylinders: L,
        sign_ns: step_ns::<_, _, L>(Sign, constant, repeats),
        implicit_ns,
        floor_serial_ns,
        floor_critical_ns,
        ensemble_ns: ensemble_ns::<L>(repeats),
        sign_runtime_ns: runtime_ns(Sign, L, repeats),
        implicit_runtime_ns: runtime_ns(budget, L, repeats),
        sign_random_ns: step_ns::<_, _, L>(Sign, random(c), repeats),
        implicit_random_ns,
        implicit_reused,
        implicit_random_reused,
    }
}

/// The whole report, one row per length of [`LENGTHS`], `repeats` batches per figure.
pub fn run(repeats: usize) -> Vec<Row> {
    vec![
        row::<4>(repeats),
        row::<16>(repeats),
        row::<64>(repeats),
        row::<256>(repeats),
    ]
}

/// The report as one JSON object: each figure keyed by L (`{"sign_ns": {"4": ...}, ...}`), and
/// the ratios.
pub fn json(rows: &[Row], repeats: usize) -> serde_json::Value {
    let by_l = |f: &dyn Fn(&Row) -> f64| {
        serde_json::Value::Object(
            rows.iter()
                .map(|r| (r.cylinders.to_string(), f(r).into()))
                .collect(),
        )
    };
    serde_json::json!({
        "scene": "f64, mu = 0.05, mu' = 0.02, total 0.02 L + 0.5, dt' = 0.01, steady",
        "repeats": repeats,
        "sign_ns": by_l(&|r| r.sign_ns),
        "implicit_ns": by_l(&|r| r.implicit_ns),
        "floor_serial_ns": by_l(&|r| r.floor_serial_ns),
        "floor_critical_ns": by_l(&|r| r.floor_critical_ns),
        "sign_over_critical": by_l(&|r| r.sign_over_critical()),
        "implicit_over_sign": by_l(&|r| r.implicit_over_sign()),
        "lanes": LANES,
        "ensemble_ns": by_l(&|r| r.ensemble_ns),
        "chain_cylinder_steps_per_s": by_l(&|r| r.chain_cylinder_steps_per_s()),
        "ensemble_cylinder_steps_per_s": by_l(&|r| r.ensemble_cylinder_steps_per_s()),
        "ensemble_over_chain": by_l(&|r| r.ensemble_over_chain()),
        "sign_runtime256_ns": by_l(&|r| r.sign_runtime_ns),
        "implicit_runtime256_ns": by_l(&|r| r.implicit_runtime_ns),
        "sign_runtime256_over_fixed": by_l(&|r| r.sign_runtime_over_fixed()),
        "implicit_runtime256_over_fixed": by_l(&|r| r.implicit_runtime_over_fixed()),
        "random_drive": "sigma = 0.05 about the same mean, T = 50, seed 0",
        "sign_random_ns": by_l(&|r| r.sign_random_ns),
        "implicit_random_ns": by_l(&|r| r.implicit_random_ns),
        "implicit_over_sign_random": by_l(&|r| r.implicit_over_sign_random()),
        "implicit_reused": by_l(&|r| r.implicit_reused),
        "implicit_random_reused": by_l(&|r| r.implicit_random_reused),
    })
}

/// The report as a markdown table.
pub fn table(rows: &[Row]) -> String {
    let mut s = String::from(
        "| L | sign (ns) | implicit (ns) | floor serial (ns) | floor critical (ns) | sign / critical | implicit / sign | ensemble of 8 (ns) | ensemble / chain throughput |\n\
         |---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for r in rows {
        s += &format!(
            "| {} | {:.1} | {:.1} | {:.1} | {:.1} | {:.2} | {:.2} | {:.1} | {:.2} |\n",
            r.cylinders,
            r.sign_ns,
            r.implicit_ns,
            r.floor_serial_ns,
            r.floor_critical_ns,
            r.sign_over_critical(),
            r.implicit_over_sign(),
            r.ensemble_ns,
            r.ensemble_over_chain()
        );
    }
    s += "\n| L | sign, storage 256 (ns) | / fixed | implicit, storage 256 (ns) | / fixed | sign, random drive (ns) | implicit, random drive (ns) | implicit / sign, random | solves reused: constant, random |\n\
          |---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for r in rows {
        s += &format!(
            "| {} | {:.1} | {:.2} | {:.1} | {:.2} | {:.1} | {:.1} | {:.2} | {:.3}, {:.3} |\n",
            r.cylinders,
            r.sign_runtime_ns,
            r.sign_runtime_over_fixed(),
            r.implicit_runtime_ns,
            r.implicit_runtime_over_fixed(),
            r.sign_random_ns,
            r.implicit_random_ns,
            r.implicit_over_sign_random(),
            r.implicit_reused,
            r.implicit_random_reused
        );
    }
    s
}
