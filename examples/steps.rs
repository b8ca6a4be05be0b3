//! Runs a fixed number of sign-ansatz steps, for instruction counts:
//! `valgrind --tool=callgrind target/release/examples/steps 4 100000` (instructions per step =
//! total / steps, minus the start-up measured with 0 steps).
use rollchain::{Chain, Constant, Control, Params};

fn run<const L: usize>(steps: u64) -> f64 {
    let p = Params::new(0.05, 0.02).unwrap();
    let c = Constant::new(L as f64 * 0.02 + 0.5).unwrap();
    let mut chain = Chain::<f64, L>::new(p, Control::Total, c, 0.01).unwrap();
    for _ in 0..steps {
        chain.step().unwrap();
    }
    chain.omega().iter().sum()
}

fn main() {
    let mut args = std::env::args().skip(1);
    let l: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(4);
    let steps: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(100_000);
    let s = match l {
        1 => run::<1>(steps),
        4 => run::<4>(steps),
        16 => run::<16>(steps),
        64 => run::<64>(steps),
        256 => run::<256>(steps),
        _ => {
            eprintln!("L must be one of 1, 4, 16, 64, 256");
            std::process::exit(2);
        }
    };
    println!("{s}");
}
