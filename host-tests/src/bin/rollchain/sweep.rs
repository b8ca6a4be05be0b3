//! `rollchain sweep`: a grid of at most two parameters run from rest to the steady state, in
//! parallel, resumable and shardable; `sweep merge` joins shards.

use crate::args::progress_bar;
use crate::args::{cylinders_arg, positive_arg};
use crate::failure::Failure;
use clap::{Args, Subcommand};
use rollchain_host::run::StepperKind;
use rollchain_host::studies::sweep::{Param, Shard, Spec, Values};
use std::path::PathBuf;
pub(crate) const SWEEP_HELP: &str = "An axis A:B:N is N >= 2 values from A to B (both included); at most two flags may be \
axes. A run stopped at any moment resumes where it stopped when given the same flags (a point is never run twice). \
--shard I/N runs every N-th point from the I-th (I = 1..N), e.g. a Slurm job array with \
--shard $((SLURM_ARRAY_TASK_ID + 1))/N --out part-$SLURM_ARRAY_TASK_ID; `rollchain sweep merge part-* --out DIR` \
joins the parts into the table an unsharded run writes. Threads: all cores (RAYON_NUM_THREADS to change). \
Exit status: 0 success (points whose run failed are rows with an error); 2 a rejected argument; 1 I/O, or a \
directory that holds another sweep; 128 + signal when interrupted (the rows written so far stay).";

#[derive(Args, Debug)]
pub(crate) struct SweepArgs {
    #[command(subcommand)]
    merge: Option<SweepCommand>,
    #[command(flatten)]
    run: SweepRunArgs,
}

#[derive(Subcommand, Debug)]
pub(crate) enum SweepCommand {
    /// Join the shard directories of one sweep into --out: the sweep.json, points.csv and
    /// figures that an unsharded run writes.
    Merge {
        /// The shard directories (every shard once).
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
    },
}

/// A value-or-axis parser per sweepable flag.
macro_rules! values_arg {
    ($($name:ident => $param:ident),*) => {$(
        fn $name(s: &str) -> Result<Values, String> {
            Values::parse(Param::$param, s)
        }
    )*};
}

values_arg!(
    mu_values => Mu,
    mu_plane_values => MuPlane,
    mu_wall_values => MuWall,
    total_values => Total,
    left_values => Left,
    noise_values => Noise,
    correlation_values => CorrelationTime
);

pub(crate) fn shard_arg(s: &str) -> Result<Shard, String> {
    Shard::parse(s)
}

#[derive(Args, Debug)]
pub(crate) struct SweepRunArgs {
    /// Number of cylinders L (1..=256).
    #[arg(long, allow_negative_numbers = true, value_parser = cylinders_arg, required = true)]
    cylinders: Option<usize>,
    /// Cylinder-cylinder friction mu: X or A:B:N (>= 0).
    #[arg(long, allow_hyphen_values = true, value_parser = mu_values, required = true)]
    mu: Option<Values>,
    /// Cylinder-plane friction mu': X or A:B:N (>= 0).
    #[arg(long, allow_hyphen_values = true, value_parser = mu_plane_values, required = true)]
    mu_plane: Option<Values>,
    /// Cylinder-wall friction mu'': X or A:B:N (>= 0; default 0).
    #[arg(long, allow_hyphen_values = true, value_parser = mu_wall_values)]
    mu_wall: Option<Values>,
    /// Total confinement N_0 + N_L (m g): X or A:B:N.
    #[arg(long, allow_hyphen_values = true, value_parser = total_values, conflicts_with = "left", required_unless_present = "left")]
    total: Option<Values>,
    /// Left confinement N_0 (m g): X or A:B:N.
    #[arg(long, allow_hyphen_values = true, value_parser = left_values)]
    left: Option<Values>,
    /// Random drive: standard deviation sigma about the confinement (m g, >= 0): X or A:B:N
    /// (needs --correlation-time).
    #[arg(long, allow_hyphen_values = true, value_parser = noise_values, requires = "correlation_time")]
    noise: Option<Values>,
    /// Correlation time T of the random drive (v_p / g, > 0): X or A:B:N (needs --noise).
    #[arg(long, allow_hyphen_values = true, value_parser = correlation_values, requires = "noise")]
    correlation_time: Option<Values>,
    /// Realisations of the random drive per point, seeds 0..R-1 at every point (default 1;
    /// needs --noise).
    #[arg(long, requires = "noise", value_parser = clap::value_parser!(u32).range(1..=100_000))]
    realisations: Option<u32>,
    /// Stepper: only the stick-capturing implicit step, whose exact rolling (omega' = +-1)
    /// marks the steady state.
    #[arg(long, value_enum, default_value_t = StepperKind::Implicit)]
    stepper: StepperKind,
    /// Reduced time step dt' (> 0).
    #[arg(long, default_value_t = 0.01, allow_negative_numbers = true, value_parser = positive_arg)]
    dt: f64,
    /// Largest reduced time t'_end of a run (a point not steady by then is recorded so).
    #[arg(long, allow_negative_numbers = true, value_parser = positive_arg, required = true)]
    t_end: Option<f64>,
    /// Output directory (created; a directory of the same sweep is resumed).
    #[arg(long, required = true)]
    out: Option<PathBuf>,
    /// Run only part I of N of the grid (points p with p mod N = I - 1).
    #[arg(long, value_parser = shard_arg)]
    shard: Option<Shard>,
}

/// The sweep that `sweep`'s flags describe.
pub(crate) fn sweep_spec(a: &SweepRunArgs) -> Result<Spec, Failure> {
    if a.stepper != StepperKind::Implicit {
        return Err(Failure::Usage(format!(
            "--stepper {}: a sweep runs the stick-capturing stepper (--stepper implicit), whose exact rolling marks the steady state",
            a.stepper.name()
        )));
    }
    let mut values = std::collections::BTreeMap::new();
    let given = [
        (Param::Mu, a.mu),
        (Param::MuPlane, a.mu_plane),
        (Param::MuWall, Some(a.mu_wall.unwrap_or(Values::Fixed(0.0)))),
        (Param::Total, a.total),
        (Param::Left, a.left),
        (Param::Noise, a.noise),
        (Param::CorrelationTime, a.correlation_time),
    ];
    for (p, v) in given {
        if let Some(v) = v {
            values.insert(p, v);
        }
    }
    let spec = Spec {
        cylinders: a.cylinders.unwrap_or(1),
        values,
        realisations: a.realisations.unwrap_or(1),
        dt: a.dt,
        t_end: a.t_end.unwrap_or(1.0),
        shard: a.shard.unwrap_or(Shard::WHOLE),
    };
    spec.check().map_err(|e| Failure::Usage(e.to_string()))?;
    Ok(spec)
}

pub(crate) fn run(a: SweepArgs) -> Result<(), Failure> {
    use rollchain_host::studies::sweep;
    let (dir, report) = match a.merge {
        Some(SweepCommand::Merge { dirs, out }) => {
            let (spec, rows) = sweep::table::merge(&dirs, &out)?;
            let figures = sweep::phase_map::write(&out, &spec, &rows)?;
            let report = sweep::Report {
                points: spec.points(),
                ran: 0,
                resumed: rows.len(),
                failed: rows.values().filter(|r| r.failed).count(),
                seconds: 0.0,
                figures,
            };
            (out, report)
        }
        None => {
            let spec = sweep_spec(&a.run)?;
            let dir = a.run.out.clone().unwrap_or_default();
            let pending = (0..spec.points()).filter(|&p| spec.shard.holds(p)).count();
            let bar = progress_bar(pending as u64, "points");
            bar.set_message("sweep");
            let report = sweep::run(&spec, &dir, || bar.inc(1))?;
            bar.finish_and_clear();
            (dir, report)
        }
    };
    println!(
        "{} points in {}: {} run now, {} from an earlier run or shard, {} failed (see the error column)",
        report.points,
        sweep::table::points_file(&dir).display(),
        report.ran,
        report.resumed,
        report.failed
    );
    if report.ran > 0 {
        println!(
            "{:.1} s, {:.1} points/s on {} threads",
            report.seconds,
            report.ran as f64 / report.seconds,
            rayon::current_num_threads()
        );
    }
    for f in &report.figures {
        println!("{}", f.display());
    }
    Ok(())
}
