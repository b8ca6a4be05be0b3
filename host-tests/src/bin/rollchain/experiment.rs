//! `rollchain experiment NAME`: one of the paper's experiments simulated, filmed, analysed.

use crate::failure::Failure;
use clap::Args;
use std::path::PathBuf;
#[derive(Args, Debug)]
pub(crate) struct ExperimentArgs {
    /// The set-up.
    #[arg(value_enum)]
    name: rollchain_host::experiment::setups::Name,
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
}

pub(crate) fn run(a: ExperimentArgs) -> Result<(), Failure> {
    use rollchain_host::experiment::setups;
    let setup = setups::Setup::of(a.name);
    let outcome = setups::simulate(&setup).map_err(|e| Failure::Run(e.into()))?;
    let report = setups::analyse(&setup, &outcome).map_err(|e| Failure::Run(e.into()))?;
    let transitions = setups::transitions(&setup).map_err(|e| Failure::Run(e.into()))?;
    let table =
        rollchain_host::experiment::report::write(&a.out, &setup, &outcome, &report, &transitions)
            .map_err(|e| Failure::Run(e.into()))?;
    println!("{table}");
    Ok(())
}
