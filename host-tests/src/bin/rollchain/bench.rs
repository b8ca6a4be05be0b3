//! `rollchain bench`: the step's cost beside the solve's latency floors, in one process.

use crate::failure::Failure;
use clap::Args;
#[derive(Args, Debug)]
pub(crate) struct BenchArgs {
    /// Print one JSON object (each figure keyed by L) instead of the table.
    #[arg(long)]
    json: bool,
    /// Timed batches per figure (about 2 ms each); the median is reported.
    #[arg(long, default_value_t = 15, value_parser = clap::value_parser!(u32).range(1..=1000))]
    repeats: u32,
}

pub(crate) fn run(a: BenchArgs) -> Result<(), Failure> {
    use rollchain_host::studies::speed;
    let repeats = a.repeats as usize;
    let rows = speed::run(repeats);
    if a.json {
        println!("{}", speed::json(&rows, repeats));
    } else {
        print!("{}", speed::table(&rows));
    }
    Ok(())
}
