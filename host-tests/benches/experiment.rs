//! The speed target of `rollchain experiment fig2`: the whole simulated experiment (6870 s,
//! 764 snapshots, 6867 implicit steps of 1 s = 1.3e5 reduced time units each), its analysis and
//! the phase-transition measurements, without the file output. Target: under 5 s.
//! `cargo bench -p rollchain-host --bench experiment`; the floor in the same run is the
//! analysis alone. And the target of `rollchain fit` (see `fit`).
#![allow(missing_docs)] // `criterion_main!` defines an undocumented `main`

use criterion::{criterion_group, criterion_main, Criterion};
use rollchain_host::experiment::setups::{analyse, simulate, transitions, Name, Setup};
use std::hint::black_box;

fn experiment(c: &mut Criterion) {
    let setup = Setup::of(Name::Fig2);
    let mut g = c.benchmark_group("experiment");
    g.sample_size(10);
    g.bench_function("fig2", |b| {
        b.iter(|| {
            let out = simulate(black_box(&setup)).unwrap();
            let report = analyse(&setup, &out).unwrap();
            let tr = transitions(&setup).unwrap();
            (report.samples, tr.len())
        })
    });
    let out = simulate(&setup).unwrap();
    g.bench_function("fig2_analysis_only", |b| {
        b.iter(|| analyse(&setup, black_box(&out)).unwrap().samples)
    });
    g.finish();
}

/// The speed target of `rollchain fit`: Fig. 2's record (6870 s, L = 10) fitted with every
/// push model at the defaults (4000 draws per model, a quarter for the constant push, 200
/// replicas at each estimate), on every core. Target: under a minute. The floor in the same
/// run: one replica (the quasi-static chain filmed and analysed).
fn fit(c: &mut Criterion) {
    use rollchain_host::experiment::fit::{self, Options};
    use rollchain_host::experiment::quasi_static::{self, Patterns};
    use rollchain_host::experiment::statistics::Statistics;
    let setup = Setup::of(Name::Fig2);
    let record = simulate(&setup).unwrap();
    let measured = Statistics::of(&analyse(&setup, &record).unwrap(), setup.cylinder);
    let patterns = Patterns::of(&setup).unwrap();
    let mut g = c.benchmark_group("fit");
    g.sample_size(10);
    g.bench_function("one_replica", |b| {
        b.iter(|| {
            let out = quasi_static::simulate(black_box(&setup), &patterns).unwrap();
            analyse(&setup, &out).unwrap().samples
        })
    });
    g.bench_function("fig2_every_model", |b| {
        b.iter(|| {
            let f = fit::fit(black_box(&setup), &measured, &Options::default(), &|| {}).unwrap();
            f.models.len()
        })
    });
    g.finish();
}

criterion_group!(benches, experiment, fit);
criterion_main!(benches);
