//! `rollchain`: simulate the chain, reproduce the paper's figures, evaluate the oracle.
//!
//! Exit status: 0 on success; 2 for a rejected argument (out of range, not finite, an option
//! that does nothing in this combination, an unknown name); 1 when the run fails (the physics,
//! e.g. an inadmissible compression, or I/O); 128 + signal when interrupted (no partial file is
//! left). Errors are one line on standard error.

mod analyze;
mod args;
mod bench;
mod experiment;
mod failure;
mod figure;
mod fit;
mod inference;
mod oracle;
mod peers;
mod precision;
mod simulate;
mod sweep;

use clap::{Parser, Subcommand};
use failure::Failure;
use rollchain_host::run::files::remove_partial_files_on_signal;
use std::process::ExitCode;

pub(crate) const EXIT_CODES: &str = "Exit status: 0 success; 2 a rejected argument; 1 the run failed (physics, \
e.g. an inadmissible compression, or I/O); 128 + signal when interrupted (no partial file is left).";

#[derive(Parser, Debug)]
#[command(
    name = "rollchain",
    version,
    about = "A confined row of cylinders on a moving plane with Coulomb friction (Schliecker et al. 2000), in reduced units",
    after_help = EXIT_CODES
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Integrate one chain (sign-ansatz, implicit or regularised stepper).
    #[command(after_help = EXIT_CODES)]
    Simulate(simulate::SimulateArgs),
    /// Reproduce one of the paper's numerical figures (fig5 ... fig11, checks, or all): CSV,
    /// SVG, table. (`scene` is the same command.)
    #[command(after_help = EXIT_CODES, visible_alias = "scene")]
    Figure(figure::FigureArgs),
    /// Evaluate the closed forms of Sec. III B / III C.
    #[command(after_help = EXIT_CODES)]
    Oracle(oracle::OracleArgs),
    /// Error against run time of every stepper on a fixed scene set, against the exact
    /// event-driven reference: CSV, markdown table and log-log SVG in --out.
    #[command(after_help = EXIT_CODES)]
    Precision(precision::PrecisionArgs),
    /// The comparison with Siconos, rapier and MuJoCo (run by `peers/run.sh`): `peers cases`
    /// writes the cases with the exact reference's samples, `peers report` runs rollchain's
    /// steppers on them and writes peers.md, peers.csv and peers.svg from the engines' results.
    #[command(after_help = EXIT_CODES)]
    Peers(peers::PeersArgs),
    /// Analyse rotation angles (columns t, theta1..thetaL of a CSV, equidistant samples: the
    /// CSV of `simulate` or measured angles) as Secs. II and IV do: cross-correlation (Fig. 3),
    /// autocorrelation with Bartlett's error (Fig. 13), spectrum slope (Fig. 14), variance and
    /// 2D (Fig. 15), phase fractions and p(L_1) (Figs. 16-17).
    #[command(after_help = EXIT_CODES)]
    Analyze(analyze::AnalyzeArgs),
    /// Simulate one of the paper's experiments (fig2, fig12, fig16) in SI units over its whole
    /// duration, measure it like the camera, analyse it: angles.csv, the figures of Figs. 2-3
    /// and 12-17, and table.md (the paper's features beside the simulation's).
    #[command(after_help = EXIT_CODES)]
    Experiment(experiment::ExperimentArgs),
    /// Infer the confinement's push from a measured angle record (columns t in s, theta1..
    /// in deg) and its set-up file: each push model's parameters with 90 % intervals (ABC on
    /// simulated records), each statistic against the replicas at the estimate, the models
    /// compared (AIC of the synthetic likelihood); fit.md, fit.json and figures with --out.
    #[command(after_help = EXIT_CODES)]
    Fit(fit::FitArgs),
    /// The fit validated: recovery of known records (full simulation), coverage of its
    /// intervals, the paper's printed numbers as a worked example, Eqs. (22)-(23) against the
    /// simulation's sign changes; a markdown table (and coverage.svg) in DIR.
    #[command(after_help = EXIT_CODES)]
    Inference(inference::InferenceArgs),
    /// Time the sign and stick-capturing steps at L = 4, 16, 64, 256 beside the solve's latency
    /// floors, in one process (medians of repeated batches): ns per step and the ratios.
    #[command(after_help = EXIT_CODES)]
    Bench(bench::BenchArgs),
    /// Run a grid of at most two parameters (each given as A:B:N) from rest to the steady
    /// state with the stick-capturing stepper, in parallel: DIR/points.csv (resumable,
    /// shardable), DIR/l1.svg and DIR/t_trans.svg (the phase diagram). `sweep merge` joins
    /// shards.
    #[command(
        after_help = sweep::SWEEP_HELP,
        args_conflicts_with_subcommands = true,
        subcommand_negates_reqs = true
    )]
    Sweep(sweep::SweepArgs),
}

/// Prints a clap error as one line (the message and its detail lines, without usage and tips).
fn usage_error(e: clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    let shown = matches!(
        e.kind(),
        ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    );
    if shown {
        let _ = e.print();
        return if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
            ExitCode::from(2)
        } else {
            ExitCode::SUCCESS
        };
    }
    let text = e.render().to_string();
    let line: Vec<&str> = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.is_empty() && !l.starts_with("Usage:"))
        .collect();
    eprintln!("{}", line.join(" "));
    ExitCode::from(2)
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => return usage_error(e),
    };
    if let Err(e) = remove_partial_files_on_signal() {
        eprintln!("error: cannot install the signal handler: {e}");
        return ExitCode::FAILURE;
    }
    let result = match cli.command {
        Command::Simulate(a) => simulate::run(a),
        Command::Figure(a) => figure::run(a),
        Command::Oracle(a) => oracle::run(a),
        Command::Precision(a) => precision::run(a),
        Command::Peers(a) => peers::run(a),
        Command::Analyze(a) => analyze::run(a),
        Command::Experiment(a) => experiment::run(a),
        Command::Fit(a) => fit::run(a),
        Command::Inference(a) => inference::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Sweep(a) => sweep::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Usage(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
        Err(Failure::Run(e)) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
