//! ns per step of the sign-ansatz kernel, beside the latency floors of a serial recurrence
//! (`floor/...`, one chain over L) and of the two-ended solve (`floor_critical/...`); the
//! steppers; a run-time chain length against the fixed one (`length/...`).
//!
//! Run: `cargo bench -p rollchain --bench step` (criterion; medians are the middle of the
//! printed `time: [low median high]`).
//!
//! Scene: `rollchain::floors::bench` (`mu = 0.05`, `mu' = 0.02`, frictionless walls, total
//! compression `0.02 L + 0.5`, admissible for every L here, so no step takes the error path,
//! `dt' = 0.01`), from rest and then steady; oscillating adds `0.2 cos(0.1 t')`.
#![allow(missing_docs)] // `criterion_main!` defines an undocumented `main`

use core::hint::black_box;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use rollchain::floors::bench;
use rollchain::{
    Chain, Compression, Constant, Control, Ensemble, Float, Fluctuating, Forces, Implicit,
    Oscillating, Params, Ramp, Regularized, Stepper, WallFriction,
};
use rollchain::{CosineDrive, Friction, RandomDrive};
use std::time::Duration;

/// The benches' scene's compression (`rollchain::floors::bench`) in `F`.
fn compression<F: Float>(l: usize) -> F {
    F::from_f64(bench::compression(l))
}

fn bench_size<F: Float, const L: usize>(cr: &mut Criterion, ty: &str) {
    let p = bench::params::<F>().unwrap();
    let dt = F::from_f64(bench::DT);
    let c = compression::<F>(L);
    {
        let mut g = cr.benchmark_group(format!("step/{ty}/constant"));
        g.throughput(Throughput::Elements(L as u64));
        let mut chain =
            Chain::<F, L>::new(p, Control::Total, Constant::new(c).unwrap(), dt).unwrap();
        chain.run(2000).unwrap();
        g.bench_function(BenchmarkId::from_parameter(L), |bn| {
            bn.iter(|| {
                black_box(&mut chain).step().unwrap();
            })
        });
        g.finish();
    }
    {
        let mut g = cr.benchmark_group(format!("step/{ty}/oscillating"));
        g.throughput(Throughput::Elements(L as u64));
        let drive = Oscillating::new(CosineDrive {
            mean: c,
            amplitude: F::from_f64(0.2),
            angular_frequency: F::from_f64(0.1),
        })
        .unwrap();
        let mut chain = Chain::<F, L, _>::new(p, Control::Total, drive, dt).unwrap();
        chain.run(2000).unwrap();
        g.bench_function(BenchmarkId::from_parameter(L), |bn| {
            bn.iter(|| {
                black_box(&mut chain).step().unwrap();
            })
        });
        g.finish();
    }
    {
        let inputs = rollchain::floors::inputs::<F, L>();
        bench_floor(cr, "floor", ty, &inputs, rollchain::floors::serial::<F, L>);
        bench_floor(
            cr,
            "floor_critical",
            ty,
            &inputs,
            rollchain::floors::critical::<F, L>,
        );
    }
}

/// One `{name}/{ty}/L` group timing a floor of `rollchain::floors` (inlined: `floor` is a
/// function item, not a pointer).
fn bench_floor<F: Float, const L: usize>(
    cr: &mut Criterion,
    name: &str,
    ty: &str,
    [a, b, c, d]: &[[F; L]; 4],
    floor: impl Fn(F, &[F; L], &[F; L], &[F; L], &[F; L]) -> F,
) {
    let mut g = cr.benchmark_group(format!("{name}/{ty}"));
    g.throughput(Throughput::Elements(L as u64));
    g.bench_function(BenchmarkId::from_parameter(L), |bn| {
        bn.iter(|| {
            floor(
                black_box(F::ONE),
                black_box(a),
                black_box(b),
                black_box(c),
                black_box(d),
            )
        })
    });
    g.finish();
}

/// What the optional parts cost at L = 64: angles kept, forces observed, wall friction by
/// value, compression evaluated through a cosine.
fn bench_variants(cr: &mut Criterion) {
    const L: usize = 64;
    let p = bench::params::<f64>().unwrap();
    let pw = Params::<f64, WallFriction<f64>>::with_wall_friction(
        Friction {
            mu: bench::MU,
            mu_plane: bench::MU_PLANE,
        },
        0.0,
    )
    .unwrap();
    let c = Constant::new(compression::<f64>(L)).unwrap();
    let mut g = cr.benchmark_group("variants/f64/64");
    g.throughput(Throughput::Elements(L as u64));
    let mut plain = Chain::<f64, L>::new(p, Control::Total, c, bench::DT).unwrap();
    plain.run(2000).unwrap();
    g.bench_function("plain", |bn| {
        bn.iter(|| black_box(&mut plain).step().unwrap())
    });
    let mut angles = Chain::<f64, L>::new(p, Control::Total, c, bench::DT)
        .unwrap()
        .with_angles();
    angles.run(2000).unwrap();
    g.bench_function("angles", |bn| {
        bn.iter(|| black_box(&mut angles).step().unwrap())
    });
    let mut observed = Chain::<f64, L>::new(p, Control::Total, c, bench::DT).unwrap();
    observed.run(2000).unwrap();
    let mut f = Forces::default();
    g.bench_function("forces", |bn| {
        bn.iter(|| {
            black_box(&mut observed)
                .step_observed(black_box(&mut f))
                .unwrap()
        })
    });
    let mut wall =
        Chain::<f64, L, _, WallFriction<f64>>::new(pw, Control::Total, c, bench::DT).unwrap();
    wall.run(2000).unwrap();
    g.bench_function("wall_friction", |bn| {
        bn.iter(|| black_box(&mut wall).step().unwrap())
    });
    let osc = Oscillating::new(CosineDrive {
        mean: compression::<f64>(L),
        amplitude: 0.0,
        angular_frequency: 0.1,
    })
    .unwrap();
    let mut cosine = Chain::<f64, L, _>::new(p, Control::Total, osc, bench::DT).unwrap();
    cosine.run(2000).unwrap();
    g.bench_function("cosine_drive", |bn| {
        bn.iter(|| black_box(&mut cosine).step().unwrap())
    });
    let random = Fluctuating::new(RandomDrive {
        mean: compression::<f64>(L),
        sigma: 0.01,
        correlation_time: 10.0,
        seed: 1,
    })
    .unwrap();
    let mut noisy = Chain::<f64, L, _>::new(p, Control::Total, random, bench::DT).unwrap();
    noisy.run(2000).unwrap();
    g.bench_function("random_drive", |bn| {
        bn.iter(|| black_box(&mut noisy).step().unwrap())
    });
    g.finish();
    // the drives alone: one evaluation C(t') at a time that advances by dt
    let mut g = cr.benchmark_group("drive/f64");
    let drives: [(&str, &dyn Fn(f64) -> f64); 3] = [
        ("constant", &|t| c.at(t)),
        ("cosine", &|t| osc.at(t)),
        ("random", &|t| random.at(t)),
    ];
    for (name, at) in drives {
        let mut t = 0.0;
        g.bench_function(name, |bn| {
            bn.iter(|| {
                t += 0.01;
                at(black_box(t))
            })
        });
    }
    g.finish();
}

/// One stepper on a chain already run for `warm` steps, named by its `Stepper::NAME`.
fn bench_stepper<M: Stepper<f64, L>, const L: usize>(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    p: Params<f64>,
    c: f64,
    dt: f64,
    m: M,
    warm: u64,
) {
    let mut chain = Chain::<f64, L>::new(p, Control::Total, Constant::new(c).unwrap(), dt)
        .unwrap()
        .with_stepper(m);
    chain.run(warm).unwrap();
    g.bench_function(M::NAME, |bn| {
        bn.iter(|| black_box(&mut chain).step().unwrap())
    });
}

/// Per-step cost of the steppers: Fig. 7's chain (L = 4, total 1.6, dt = 0.1) in its steady
/// hyperstatic +-+- state, and the L = 64 scene of the other groups.
fn bench_steppers(cr: &mut Criterion) {
    let fig7 = Params::new(Friction {
        mu: 0.4,
        mu_plane: 0.3,
    })
    .unwrap();
    let mut g = cr.benchmark_group("steppers/f64/4");
    bench_stepper::<_, 4>(&mut g, fig7, 1.6, 0.01, rollchain::Sign, 4000);
    bench_stepper::<_, 4>(&mut g, fig7, 1.6, 0.1, Implicit::<4>::default(), 400);
    // The same chain under the random drive 1.6 +- 0.1 (T' = 5): steps split at the drive's
    // knots, with two more solves per piece (the drive's ends) for the exact event location.
    let random = Fluctuating::new(RandomDrive {
        mean: 1.6,
        sigma: 0.1,
        correlation_time: 5.0,
        seed: 3,
    })
    .unwrap();
    let mut noisy = Chain::<f64, 4, _>::new(fig7, Control::Total, random, 0.1)
        .unwrap()
        .with_stepper(Implicit::<4>::default());
    noisy.run(400).unwrap();
    // 600 steps (t' = 40 .. 100, nine knots) from the same state each time, so that the run
    // stays inside the stretch that the precision report checks against the exact reference.
    g.bench_function("implicit_random_drive_x600", |bn| {
        bn.iter_batched_ref(
            || noisy.clone(),
            |ch| ch.run(600).unwrap(),
            criterion::BatchSize::SmallInput,
        )
    });
    bench_stepper::<_, 4>(
        &mut g,
        fig7,
        1.6,
        0.1,
        Regularized::<f64, Ramp>::implicit(1e-3).unwrap(),
        400,
    );
    bench_stepper::<_, 4>(
        &mut g,
        fig7,
        1.6,
        2e-4,
        Regularized::<f64, Ramp>::explicit(1e-3).unwrap(),
        1000,
    );
    g.finish();
    let p = bench::params().unwrap();
    let c = compression::<f64>(64);
    let mut g = cr.benchmark_group("steppers/f64/64");
    bench_stepper::<_, 64>(&mut g, p, c, bench::DT, rollchain::Sign, 2000);
    bench_stepper::<_, 64>(&mut g, p, c, bench::DT, Implicit::<64>::default(), 2000);
    bench_stepper::<_, 64>(
        &mut g,
        p,
        c,
        bench::DT,
        Regularized::<f64, Ramp>::implicit(1e-3).unwrap(),
        2000,
    );
    g.finish();
}

/// A chain of `N` cylinders in the storage of 256 (a run-time length: what the C interface and
/// the browser step) against `Chain<f64, N>`, sign and implicit, on the scene above, steady,
/// angles kept as the C interface keeps them. Ids `fixed` and `runtime256` in one group per
/// stepper and `N`.
fn bench_length_pair<const N: usize>(cr: &mut Criterion) {
    length_group::<N, _, _>(cr, "sign", rollchain::Sign, rollchain::Sign);
    // the default budget of length N, 8 + 4 N, for both
    let budget = Implicit::<256>::new(8 + 4 * N as u16);
    length_group::<N, _, _>(cr, "implicit", Implicit::<N>::default(), budget);
}

/// One `length/{name}/{N}` group: `fixed` steps `Chain<f64, N>` with `m`, `runtime256` a chain
/// of N in the storage of 256 with `held_m`.
fn length_group<const N: usize, M: Stepper<f64, N>, H: Stepper<f64, 256>>(
    cr: &mut Criterion,
    name: &str,
    m: M,
    held_m: H,
) {
    let p = bench::params().unwrap();
    let c = Constant::new(compression::<f64>(N)).unwrap();
    let dt = bench::DT;
    let mut fixed = Chain::<f64, N>::new(p, Control::Total, c, dt)
        .unwrap()
        .with_stepper(m)
        .with_angles();
    let mut held = Chain::<f64, 256>::new(p, Control::Total, c, dt)
        .and_then(|ch| ch.with_length(N))
        .unwrap()
        .with_stepper(held_m)
        .with_angles();
    fixed.run(2000).unwrap();
    held.run(2000).unwrap();
    let mut g = cr.benchmark_group(format!("length/{name}/{N}"));
    g.bench_function("fixed", |bn| {
        bn.iter(|| black_box(&mut fixed).step().unwrap())
    });
    g.bench_function("runtime256", |bn| {
        bn.iter(|| black_box(&mut held).step().unwrap())
    });
    g.finish();
}

/// `K = 8` chains of `L` cylinders: an [`Ensemble`] (lanes side by side) against eight
/// [`Chain`]s stepped one after another, on the bench scene with lane `k`'s compression raised
/// by `0.01 k`; throughput in cylinder-steps (`8 L` per iteration).
fn bench_ensemble<const L: usize>(cr: &mut Criterion) {
    const K: usize = 8;
    let p = [bench::params::<f64>().unwrap(); K];
    let c: [Constant<f64>; K] =
        core::array::from_fn(|k| Constant::new(compression::<f64>(L) + 0.01 * k as f64).unwrap());
    let mut ensemble = Ensemble::<f64, L, K>::new(p, Control::Total, c, bench::DT).unwrap();
    ensemble.run(2000).unwrap();
    let mut chains: Vec<Chain<f64, L>> = (0..K)
        .map(|k| Chain::new(p[k], Control::Total, c[k], 0.01).unwrap())
        .collect();
    for chain in &mut chains {
        chain.run(2000).unwrap();
    }
    let mut g = cr.benchmark_group(format!("ensemble/sign/{L}"));
    g.throughput(Throughput::Elements((K * L) as u64));
    g.bench_function("ensemble8", |bn| {
        bn.iter(|| black_box(&mut ensemble).step().unwrap())
    });
    g.bench_function("chains8", |bn| {
        bn.iter(|| {
            for chain in black_box(&mut chains).iter_mut() {
                chain.step().unwrap();
            }
        })
    });
    g.finish();
}

fn benches(c: &mut Criterion) {
    bench_ensemble::<16>(c);
    bench_ensemble::<64>(c);
    bench_length_pair::<4>(c);
    bench_length_pair::<16>(c);
    bench_length_pair::<64>(c);
    bench_length_pair::<256>(c);
    bench_steppers(c);
    bench_size::<f64, 1>(c, "f64");
    bench_size::<f64, 4>(c, "f64");
    bench_size::<f64, 16>(c, "f64");
    bench_size::<f64, 64>(c, "f64");
    bench_size::<f64, 256>(c, "f64");
    bench_size::<f32, 1>(c, "f32");
    bench_size::<f32, 4>(c, "f32");
    bench_size::<f32, 16>(c, "f32");
    bench_size::<f32, 64>(c, "f32");
    bench_size::<f32, 256>(c, "f32");
    bench_variants(c);
}

criterion_group! {
    name = step;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_millis(1200))
        .sample_size(40);
    targets = benches
}
criterion_main!(step);
