//! `rollchain precision`: error against run time of every stepper against the exact
//! reference.

use crate::args::positive_arg;
use crate::args::progress_bar;
use crate::failure::Failure;
use clap::Args;
use std::path::PathBuf;
#[derive(Args, Debug)]
pub(crate) struct PrecisionArgs {
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
    /// Five time steps (0.3 .. 0.003) instead of nine (1 .. 1e-4), one repeat budget of 0.2 s.
    #[arg(long)]
    quick: bool,
    /// Regularisation velocity of the regularised steppers (units of v_p, > 0).
    #[arg(long, default_value_t = 1e-3, allow_negative_numbers = true, value_parser = positive_arg)]
    epsilon: f64,
}

pub(crate) fn run(a: PrecisionArgs) -> Result<(), Failure> {
    let total = rollchain_host::studies::precision::run_count(a.quick, a.epsilon);
    let bar = progress_bar(total as u64, "runs");
    let ms = rollchain_host::studies::precision::report(a.quick, a.epsilon, |line| {
        bar.set_message(line.to_string());
        if line.starts_with("  ") {
            bar.inc(1);
        }
    });
    bar.finish_and_clear();
    let md = rollchain_host::studies::precision::write(&a.out, &ms, a.epsilon)?;
    println!("{md}");
    Ok(())
}
