//! `rollchain peers`: the comparison with Siconos, rapier and MuJoCo (`peers/run.sh` runs
//! it): `peers cases` writes the cases the engines run, `peers report` runs rollchain's
//! steppers on them and writes the table and the figure from every engine's results.

use crate::failure::Failure;
use clap::{Args, Subcommand};
use rollchain_host::run::files::write_atomic;
use rollchain_host::studies::peers::{cases, report, runs};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub(crate) struct PeersArgs {
    #[command(subcommand)]
    command: PeersCommand,
}

#[derive(Subcommand, Debug)]
enum PeersCommand {
    /// Write the cases (with the exact reference's samples) as JSON.
    Cases {
        /// The file to write.
        #[arg(long)]
        out: PathBuf,
        /// The short cases at Δt′ = 0.1 and 0.01, 100 timed steps.
        #[arg(long)]
        quick: bool,
    },
    /// Run rollchain's steppers on the cases and write peers.md, peers.csv, peers.svg from
    /// the engines' results.
    Report {
        /// The case file (`peers cases`).
        #[arg(long)]
        cases: PathBuf,
        /// The engines' result files (siconos.json, ...).
        #[arg(long, num_args = 1.., required = true)]
        results: Vec<PathBuf>,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
    },
}

pub(crate) fn run(a: PeersArgs) -> Result<(), Failure> {
    match a.command {
        PeersCommand::Cases { out, quick } => {
            let file = cases::case_file(quick, |line| eprintln!("{line}"));
            let json = serde_json::to_vec(&file)?;
            write_atomic(&out, &json)?;
        }
        PeersCommand::Report {
            cases,
            results,
            out,
        } => {
            let file: cases::CaseFile = report::read_json(&cases)?;
            let mut engines = vec![runs::rollchain_runs(&file, |line| eprintln!("{line}"))];
            for r in &results {
                engines.push(report::read_json(r)?);
            }
            let md = report::write(&out, &file, &engines)?;
            println!("{md}");
        }
    }
    Ok(())
}
