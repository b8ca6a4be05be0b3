//! Runs a fixed number of sign-ansatz steps, for instruction counts:
//! `valgrind --tool=callgrind target/release/examples/steps 256 5000 [f32 | implicit | ensemble8]`
//! (`ensemble8`: eight lanes in an `Ensemble`, L = 16 or 64; instructions per
//! step = (total - total at 0 steps) / steps; per cylinder: divide by L). The bench scene:
//! `mu = 0.05`, `mu' = 0.02`, total `0.02 L + 0.5`, `dt' = 0.01`, from rest.
use rollchain::{Chain, Constant, Control, Float, Params};

fn run<F: Float, const L: usize>(steps: u64) -> f64 {
    let f = F::from_f64;
    let p = Params::new(f(0.05), f(0.02)).unwrap();
    let c = Constant::new(f(L as f64 * 0.02 + 0.5)).unwrap();
    let mut chain = Chain::<F, L>::new(p, Control::Total, c, f(0.01)).unwrap();
    for _ in 0..steps {
        chain.step().unwrap();
    }
    chain.omega().iter().map(|w| w.to_f64()).sum()
}

/// The stick-capturing step on the scene.
fn implicit<const L: usize>(steps: u64) -> f64 {
    let p = Params::new(0.05, 0.02).unwrap();
    let c = Constant::new(L as f64 * 0.02 + 0.5).unwrap();
    let mut chain = Chain::<f64, L>::new(p, Control::Total, c, 0.01)
        .unwrap()
        .with_stepper(rollchain::Implicit::<L>::default());
    chain.run(steps).unwrap();
    chain.omega().iter().sum()
}

/// Eight lanes of the scene in an `Ensemble` (lane k's compression raised by 0.01 k).
fn ensemble<const L: usize>(steps: u64) -> f64 {
    let p = [Params::new(0.05, 0.02).unwrap(); 8];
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
