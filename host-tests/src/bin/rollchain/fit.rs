//! `rollchain fit ANGLES.csv --setup FILE`: the push's parameters that a measured angle record
//! implies, for each push model, with intervals, the fit's goodness and the models compared.

use crate::failure::Failure;
use clap::Args;
use rollchain_host::experiment::fit::{self, prior::Model};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub(crate) struct FitArgs {
    /// The record: columns t (s) and theta1..thetaL (deg), equidistant (the angles.csv of
    /// `experiment`, or measured angles).
    file: PathBuf,
    /// The set-up of the record (TOML, docs/cli.md); its camera's interval and duration are
    /// taken from the record.
    #[arg(long)]
    setup: PathBuf,
    /// The push models fitted (comma-separated).
    #[arg(
        long,
        value_enum,
        value_delimiter = ',',
        default_value = "constant,log-normal,gaussian,telegraph"
    )]
    models: Vec<Model>,
    /// Draws from the prior per model (the constant push takes a quarter); >= 100.
    #[arg(long, default_value_t = 4000)]
    simulations: usize,
    /// Fraction of the ABC half accepted, in (0, 1].
    #[arg(long, default_value_t = 0.1)]
    accept: f64,
    /// Replicas at each estimate; >= 10.
    #[arg(long, default_value_t = 200)]
    replicas: usize,
    /// Seed of the draws and replicas (the result is the same on any number of threads).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output directory: fit.md, fit.json, the figures.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the fit as one JSON object instead of the table.
    #[arg(long)]
    json: bool,
}

pub(crate) fn run(a: FitArgs) -> Result<(), Failure> {
    use rollchain_host::experiment::{angle_files, setups::Setup};
    let setup = Setup::read(&a.setup).map_err(|e| Failure::Usage(format!("--setup: {e}")))?;
    let record = angle_files::read_series(&a.file).map_err(|e| Failure::Usage(e.to_string()))?;
    let (setup, measured) = fit::measure(&setup, &record)
        .map_err(|e| Failure::Usage(format!("{}: {e}", a.file.display())))?;
    let opt = fit::Options {
        simulations: a.simulations,
        accept: a.accept,
        replicas: a.replicas,
        seed: a.seed,
        models: a.models.clone(),
    };
    let total: usize = opt
        .models
        .iter()
        .map(|&m| fit::draws_of(m, opt.simulations) + opt.replicas)
        .sum();
    let bar = crate::args::progress_bar(total as u64, "simulations");
    bar.set_message("fit");
    let result = fit::fit(&setup, &measured, &opt, &|| bar.inc(1));
    bar.finish_and_clear();
    let result = result.map_err(|e| match e {
        fit::FitError::Option { .. } => Failure::Usage(format!("--{e}")),
        e => Failure::Run(e.into()),
    })?;
    let md = match &a.out {
        Some(out) => {
            fit::report::write(out, &setup, &result).map_err(|e| Failure::Run(e.into()))?
        }
        None => fit::report::markdown(&setup, &result),
    };
    if a.json {
        let text = serde_json::to_string(&result).map_err(|e| Failure::Run(e.into()))?;
        println!("{text}");
    } else {
        println!("{md}");
    }
    Ok(())
}
