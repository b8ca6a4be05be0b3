//! The speed target of `rollchain experiment fig2`: the whole simulated experiment (6870 s,
//! 764 snapshots, 6867 implicit steps of 1 s = 1.3e5 reduced time units each), its analysis and
//! the phase-transition measurements, without the file output. Target: under 5 s.
//! `cargo bench -p rollchain-host --bench experiment`; the floor in the same run is the
//! analysis alone.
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

criterion_group!(benches, experiment);
criterion_main!(benches);
