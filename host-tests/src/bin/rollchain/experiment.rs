//! `rollchain experiment NAME | --setup FILE`: an experiment (one of the paper's, or any set-up
//! file) simulated, filmed, analysed.

use crate::failure::Failure;
use clap::Args;
use std::path::PathBuf;
#[derive(Args, Debug)]
pub(crate) struct ExperimentArgs {
    /// One of the paper's set-ups (the same as `--setup host-tests/setups/NAME.toml`).
    #[arg(
        value_enum,
        required_unless_present = "setup",
        conflicts_with = "setup"
    )]
    name: Option<rollchain_host::experiment::setups::Name>,
    /// A set-up file (TOML; fields and units: `docs/experiment.md`).
    #[arg(long)]
    setup: Option<PathBuf>,
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
}

pub(crate) fn run(a: ExperimentArgs) -> Result<(), Failure> {
    use rollchain_host::experiment::setups;
    let setup = match (&a.name, &a.setup) {
        (Some(name), _) => setups::Setup::of(*name),
        (None, Some(path)) => {
            setups::Setup::read(path).map_err(|e| Failure::Usage(format!("--setup: {e}")))?
        }
        (None, None) => unreachable!("clap requires NAME or --setup"),
    };
    let outcome = setups::simulate(&setup).map_err(|e| Failure::Run(e.into()))?;
    let report = setups::analyse(&setup, &outcome).map_err(|e| Failure::Run(e.into()))?;
    let transitions = setups::transitions(&setup).map_err(|e| Failure::Run(e.into()))?;
    let table =
        rollchain_host::experiment::report::write(&a.out, &setup, &outcome, &report, &transitions)
            .map_err(|e| Failure::Run(e.into()))?;
    println!("{table}");
    Ok(())
}
