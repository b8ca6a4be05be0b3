//! Runs a fixed number of sign-ansatz steps, for instruction counts:
//! `valgrind --tool=callgrind target/release/examples/steps 256 5000 [f32 | implicit | ensemble8
//! | sign256 | implicit256 | random | implicit-random]`
//! (`ensemble8`: eight lanes in an `Ensemble`, L = 16 or 64; `sign256`, `implicit256`: the
//! chain of L in the storage of 256; `random`, `implicit-random`: under the random drive,
//! `sigma = 0.05` about the same mean, `T = 50`, seed 0; instructions per
//! step = (total - total at 0 steps) / steps; per cylinder: divide by L). The bench scene:
//! `mu = 0.05`, `mu' = 0.02`, total `0.02 L + 0.5`, `dt' = 0.01`, from rest.
use rollchain::{Chain, Compression, Constant, Control, Float, Fluctuating, Implicit, Params};
use rollchain::{Friction, RandomDrive};

fn run<F: Float, const L: usize>(steps: u64) -> f64 {
    let f = F::from_f64;
    let p = Params::new(Friction {
        mu: f(0.05),
        mu_plane: f(0.02),
    })
    .unwrap();
    let c = Constant::new(f(L as f64 * 0.02 + 0.5)).unwrap();
    let mut chain = Chain::<F, L>::new(p, Control::Total, c, f(0.01)).unwrap();
    for _ in 0..steps {
        chain.step().unwrap();
    }
    chain.omega().iter().map(|w| w.to_f64()).sum()
}

/// The stick-capturing step on the scene.
fn implicit<const L: usize>(steps: u64) -> f64 {
    let p = Params::new(Friction {
        mu: 0.05,
        mu_plane: 0.02,
    })
    .unwrap();
    let c = Constant::new(L as f64 * 0.02 + 0.5).unwrap();
    let mut chain = Chain::<f64, L>::new(p, Control::Total, c, 0.01)
        .unwrap()
        .with_stepper(rollchain::Implicit::<L>::default());
    chain.run(steps).unwrap();
    chain.omega().iter().sum()
}

/// The scene of `l` cylinders in the storage of 256 (sign, or implicit with the budget of `l`).
fn runtime(l: usize, steps: u64, implicit: bool) -> Option<f64> {
    let p = Params::new(Friction {
        mu: 0.05,
        mu_plane: 0.02,
    })
    .unwrap();
    let c = Constant::new(l as f64 * 0.02 + 0.5).unwrap();
    let chain = Chain::<f64, 256>::new(p, Control::Total, c, 0.01)
        .unwrap()
        .with_length(l)
        .ok()?;
    let omega = if implicit {
        let mut chain = chain.with_stepper(Implicit::<256>::new(8 + 4 * l as u16));
        chain.run(steps).unwrap();
        *chain.omega()
    } else {
        let mut chain = chain;
        chain.run(steps).unwrap();
        *chain.omega()
    };
    Some(omega.iter().sum())
}

/// The scene under the random drive (sign, or implicit).
fn random<const L: usize>(steps: u64, implicit: bool) -> f64 {
    let p = Params::new(Friction {
        mu: 0.05,
        mu_plane: 0.02,
    })
    .unwrap();
    let c = Fluctuating::new(RandomDrive {
        mean: L as f64 * 0.02 + 0.5,
        sigma: 0.05,
        correlation_time: 50.0,
        seed: 0,
    })
    .unwrap();
    let chain = Chain::<f64, L, Fluctuating<f64>>::new(p, Control::Total, c, 0.01).unwrap();
    if implicit {
        let mut chain = chain.with_stepper(Implicit::<L>::default());
        chain.run(steps).unwrap();
        sum(chain.omega(), chain.schedule())
    } else {
        let mut chain = chain;
        chain.run(steps).unwrap();
        sum(chain.omega(), chain.schedule())
    }
}

/// What a run returns, so that it is not optimised away.
fn sum<S: Compression<f64>, const L: usize>(omega: &[f64; L], s: &S) -> f64 {
    omega.iter().sum::<f64>() + s.at(0.0)
}

/// Eight lanes of the scene in an `Ensemble` (lane k's compression raised by 0.01 k).
fn ensemble<const L: usize>(steps: u64) -> f64 {
    let p = [Params::new(Friction {
        mu: 0.05,
        mu_plane: 0.02,
    })
    .unwrap(); 8];
    let c: [Constant<f64>; 8] =
        core::array::from_fn(|k| Constant::new(L as f64 * 0.02 + 0.5 + 0.01 * k as f64).unwrap());
    let mut e = rollchain::Ensemble::<f64, L, 8>::new(p, Control::Total, c, 0.01).unwrap();
    e.run(steps).unwrap();
    e.lane(7).iter().sum()
}

fn sized<F: Float>(l: usize, steps: u64) -> Option<f64> {
    Some(match l {
        1 => run::<F, 1>(steps),
        4 => run::<F, 4>(steps),
        16 => run::<F, 16>(steps),
        64 => run::<F, 64>(steps),
        256 => run::<F, 256>(steps),
        _ => return None,
    })
}

fn main() {
    let mut args = std::env::args().skip(1);
    let l: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(4);
    let steps: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(100_000);
    let s = match args.next().as_deref() {
        Some("f32") => sized::<f32>(l, steps),
        Some("implicit") => match l {
            4 => Some(implicit::<4>(steps)),
            16 => Some(implicit::<16>(steps)),
            64 => Some(implicit::<64>(steps)),
            256 => Some(implicit::<256>(steps)),
            _ => None,
        },
        Some("sign256") => runtime(l, steps, false),
        Some("implicit256") => runtime(l, steps, true),
        Some(kind @ ("random" | "implicit-random")) => {
            let implicit = kind == "implicit-random";
            match l {
                4 => Some(random::<4>(steps, implicit)),
                16 => Some(random::<16>(steps, implicit)),
                64 => Some(random::<64>(steps, implicit)),
                256 => Some(random::<256>(steps, implicit)),
                _ => None,
            }
        }
        Some("ensemble8") => match l {
            16 => Some(ensemble::<16>(steps)),
            64 => Some(ensemble::<64>(steps)),
            _ => None,
        },
        _ => sized::<f64>(l, steps),
    };
    match s {
        Some(s) => println!("{s}"),
        None => {
            eprintln!("L must be one of 1, 4, 16, 64, 256");
            std::process::exit(2);
        }
    }
}
