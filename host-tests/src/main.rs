//! `rollchain`: simulate the chain, reproduce the paper's figures, evaluate the oracle.
//!
//! Exit status: 0 on success; 2 for a rejected argument (out of range, not finite, an option
//! that does nothing in this combination, an unknown name); 1 when the run fails (the physics,
//! e.g. an inadmissible compression, or I/O); 128 + signal when interrupted (no partial file is
//! left). Errors are one line on standard error.

use clap::{Args, Parser, Subcommand};
use rollchain::Control;
use rollchain_host::angle_files::{AngleUnit, TimeUnit};
use rollchain_host::files::remove_partial_files_on_signal;
use rollchain_host::oracle::Coefficients;
use rollchain_host::predictions;
use rollchain_host::run::{csv_header, csv_row, run_with_progress, AtomicCsv, RunError};
use rollchain_host::scenes::{self, SceneName};
use rollchain_host::sim::{
    cylinder_count, BuildError, LawChoice, Noise, Scene, StepperChoice, StepperKind,
};
use rollchain_host::sweep::{Param, Shard, Spec, Values};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Why a command failed, which sets the exit status.
#[derive(Debug)]
enum Failure {
    /// A rejected argument (in the command line's words): exit status 2.
    Usage(String),
    /// The run failed (physics or I/O): exit status 1.
    Run(Box<dyn std::error::Error>),
}

impl From<RunError> for Failure {
    fn from(e: RunError) -> Self {
        match e {
            RunError::Build(b) => b.into(),
            other => Failure::Run(other.into()),
        }
    }
}

/// A scene the arguments describe was refused: named by its option.
impl From<BuildError> for Failure {
    fn from(e: BuildError) -> Self {
        Failure::Usage(match e {
            BuildError::Cylinders(_) => format!("--cylinders: {e}"),
            BuildError::Omega0Length { .. } => format!("--omega0: {e}"),
            BuildError::Param(_) => e.to_string(),
        })
    }
}

/// Errors of the library's layers that end a run (exit status 1).
macro_rules! run_failure {
    ($($t:ty),*) => {$(
        impl From<$t> for Failure {
            fn from(e: $t) -> Self {
                Failure::Run(e.into())
            }
        }
    )*};
}
run_failure!(
    rollchain::StepError,
    rollchain_host::sweep::table::SweepError,
    rollchain_host::plot::PlotError,
    scenes::SceneError,
    rollchain_host::precision::ReportError,
    serde_json::Error
);

const EXIT_CODES: &str = "Exit status: 0 success; 2 a rejected argument; 1 the run failed (physics, \
e.g. an inadmissible compression, or I/O); 128 + signal when interrupted (no partial file is left).";

/// `--cylinders`: an integer in 1..=256 (negative numbers are parsed, then refused).
fn cylinders_arg(s: &str) -> Result<usize, String> {
    let l: i64 = s.parse().map_err(|_| "not an integer".to_string())?;
    cylinder_count(l).map_err(|e| e.to_string())
}

fn number(s: &str) -> Result<f64, String> {
    let x: f64 = s.parse().map_err(|_| "not a number".to_string())?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("{x} is not finite"))
    }
}

/// A finite number.
fn finite_arg(s: &str) -> Result<f64, String> {
    number(s)
}

/// A finite number `>= 0` (friction coefficients, a drive frequency or amplitude).
fn non_negative_arg(s: &str) -> Result<f64, String> {
    let x = number(s)?;
    if x >= 0.0 {
        Ok(x)
    } else {
        Err(format!("{x} is negative"))
    }
}

/// A finite number `> 0` (time step, regularisation velocity).
fn positive_arg(s: &str) -> Result<f64, String> {
    let x = number(s)?;
    if x > 0.0 {
        Ok(x)
    } else {
        Err(format!("{x} must be positive"))
    }
}

/// An integer `>= 1`.
fn at_least_one_arg(s: &str) -> Result<u64, String> {
    let n: i128 = s.parse().map_err(|_| "not an integer".to_string())?;
    if (1..=u64::MAX as i128).contains(&n) {
        Ok(n as u64)
    } else {
        Err(format!("{n} must be at least 1"))
    }
}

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
    Simulate(SimulateArgs),
    /// Reproduce one of the paper's numerical figures (fig5 ... fig11, checks, or all): CSV,
    /// SVG, table.
    #[command(after_help = EXIT_CODES)]
    Scene(SceneArgs),
    /// Evaluate the closed forms of Sec. III B / III C.
    #[command(after_help = EXIT_CODES)]
    Oracle(OracleArgs),
    /// Error against run time of every stepper on a fixed scene set, against the exact
    /// event-driven reference: CSV, markdown table and log-log SVG in --out.
    #[command(after_help = EXIT_CODES)]
    Precision(PrecisionArgs),
    /// Analyse rotation angles (columns t, theta1..thetaL of a CSV, equidistant samples: the
    /// CSV of `simulate` or measured angles) as Secs. II and IV do: cross-correlation (Fig. 3),
    /// autocorrelation with Bartlett's error (Fig. 13), spectrum slope (Fig. 14), variance and
    /// 2D (Fig. 15), phase fractions and p(L_1) (Figs. 16-17).
    #[command(after_help = EXIT_CODES)]
    Analyze(AnalyzeArgs),
    /// Simulate one of the paper's experiments (fig2, fig12, fig16) in SI units over its whole
    /// duration, measure it like the camera, analyse it: angles.csv, the figures of Figs. 2-3
    /// and 12-17, and table.md (the paper's features beside the simulation's).
    #[command(after_help = EXIT_CODES)]
    Experiment(ExperimentArgs),
    /// Time the sign and stick-capturing steps at L = 4, 16, 64, 256 beside the solve's latency
    /// floors, in one process (medians of repeated batches): ns per step and the ratios.
    #[command(after_help = EXIT_CODES)]
    Bench(BenchArgs),
    /// Run a grid of at most two parameters (each given as A:B:N) from rest to the steady
    /// state with the stick-capturing stepper, in parallel: DIR/points.csv (resumable,
    /// shardable), DIR/l1.svg and DIR/t_trans.svg (the phase diagram). `sweep merge` joins
    /// shards.
    #[command(
        after_help = SWEEP_HELP,
        args_conflicts_with_subcommands = true,
        subcommand_negates_reqs = true
    )]
    Sweep(SweepArgs),
}

const SWEEP_HELP: &str = "An axis A:B:N is N >= 2 values from A to B (both included); at most two flags may be \
axes. A run stopped at any moment resumes where it stopped when given the same flags (a point is never run twice). \
--shard I/N runs every N-th point from the I-th (I = 1..N), e.g. a Slurm job array with \
--shard $((SLURM_ARRAY_TASK_ID + 1))/N --out part-$SLURM_ARRAY_TASK_ID; `rollchain sweep merge part-* --out DIR` \
joins the parts into the table an unsharded run writes. Threads: all cores (RAYON_NUM_THREADS to change). \
Exit status: 0 success (points whose run failed are rows with an error); 2 a rejected argument; 1 I/O, or a \
directory that holds another sweep; 128 + signal when interrupted (the rows written so far stay).";

#[derive(Args, Debug)]
struct SweepArgs {
    #[command(subcommand)]
    merge: Option<SweepCommand>,
    #[command(flatten)]
    run: SweepRunArgs,
}

#[derive(Subcommand, Debug)]
enum SweepCommand {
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

fn shard_arg(s: &str) -> Result<Shard, String> {
    Shard::parse(s)
}

#[derive(Args, Debug)]
struct SweepRunArgs {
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
fn sweep_spec(a: &SweepRunArgs) -> Result<Spec, Failure> {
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

fn sweep(a: SweepArgs) -> Result<(), Failure> {
    use rollchain_host::sweep;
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

#[derive(Args, Debug)]
struct BenchArgs {
    /// Print one JSON object (each figure keyed by L) instead of the table.
    #[arg(long)]
    json: bool,
    /// Timed batches per figure (about 2 ms each); the median is reported.
    #[arg(long, default_value_t = 15, value_parser = clap::value_parser!(u32).range(1..=1000))]
    repeats: u32,
}

fn bench(a: BenchArgs) -> Result<(), Failure> {
    use rollchain_host::speed;
    let repeats = a.repeats as usize;
    let rows = speed::run(repeats);
    if a.json {
        println!("{}", speed::json(&rows, repeats));
    } else {
        print!("{}", speed::table(&rows));
    }
    Ok(())
}

#[derive(Args, Debug)]
struct ExperimentArgs {
    /// The set-up.
    #[arg(value_enum)]
    name: rollchain_host::experiment::Name,
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
}

fn experiment(a: ExperimentArgs) -> Result<(), Failure> {
    use rollchain_host::experiment;
    let setup = experiment::Setup::of(a.name);
    let outcome = experiment::simulate(&setup).map_err(|e| Failure::Run(e.into()))?;
    let report = experiment::analyse(&setup, &outcome).map_err(|e| Failure::Run(e.into()))?;
    let transitions = experiment::transitions(&setup).map_err(|e| Failure::Run(e.into()))?;
    let table =
        rollchain_host::experiment_report::write(&a.out, &setup, &outcome, &report, &transitions)
            .map_err(|e| Failure::Run(e.into()))?;
    println!("{table}");
    Ok(())
}

#[derive(Args, Debug)]
struct AnalyzeArgs {
    /// The CSV file of angles.
    file: PathBuf,
    /// Unit of the column t (labels only: results are in the input's units).
    #[arg(long, value_enum, default_value = "reduced")]
    time_unit: TimeUnit,
    /// Unit of the angle columns (labels only).
    #[arg(long, value_enum, default_value = "reduced")]
    angle_unit: AngleUnit,
    /// Rolling angular velocity omega_p in the input's units (> 0; 1 in reduced units).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true, value_parser = positive_arg)]
    omega_p: f64,
    /// Lag of the short-time angles of the cross-correlation, in samples (Delta t = lag delta t).
    #[arg(long, default_value_t = 1)]
    lag: usize,
    /// Largest lag of the autocorrelation, in samples (default: min(20, samples - 2)).
    #[arg(long)]
    max_lag: Option<usize>,
    /// The cylinder (1-based) of the one-cylinder figures (Figs. 13-15; default: the last).
    #[arg(long)]
    cylinder: Option<usize>,
    /// Output directory for the CSV files and SVG figures (none: no files).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the analysis as one JSON object.
    #[arg(long)]
    json: bool,
}

fn analyze(a: AnalyzeArgs) -> Result<(), Failure> {
    use rollchain_host::analysis;
    let series = rollchain_host::angle_files::read_series(&a.file)
        .map_err(|e| Failure::Usage(e.to_string()))?;
    let samples = series.theta[0].len();
    let opt = analysis::Options {
        lag: a.lag,
        max_lag: a.max_lag.unwrap_or(20.min(samples.saturating_sub(2))),
        omega_p: a.omega_p,
    };
    let report = analysis::analyze(&series, &opt).map_err(|e| Failure::Usage(e.to_string()))?;
    let l = report.cylinders;
    let cylinder = a.cylinder.unwrap_or(l);
    if !(1..=l).contains(&cylinder) {
        return Err(Failure::Usage(format!(
            "--cylinder {cylinder}: must be between 1 and {l} (the file's cylinders)"
        )));
    }
    if let Some(out) = &a.out {
        let units = rollchain_host::angle_files::Units {
            time: a.time_unit,
            angle: a.angle_unit,
        };
        rollchain_host::angle_files::write(out, &report, units, cylinder)
            .map_err(|e| Failure::Run(e.into()))?;
    }
    if a.json {
        let text = serde_json::to_string(&report).map_err(|e| Failure::Run(e.into()))?;
        println!("{text}");
    } else {
        print_analysis(&report, cylinder);
    }
    Ok(())
}

/// The analysis in a few lines.
fn print_analysis(r: &rollchain_host::analysis::Report, cylinder: usize) {
    let c = &r.cylinder[cylinder - 1];
    println!(
        "samples {} interval {} cylinders {}",
        r.samples, r.interval, r.cylinders
    );
    let cc: Vec<String> = r
        .cross_correlation
        .iter()
        .map(|x| format!("{x:.3}"))
        .collect();
    println!("C(i, i+1): {}", cc.join(" "));
    println!(
        "cylinder {cylinder}: A(1) = {:.3} (Bartlett {:.3}), spectrum slope {:.3}, 2D = {:.4e}, tau_bar >= {:.4e}",
        c.autocorrelation.get(1).copied().unwrap_or(f64::NAN),
        c.bartlett.get(1).copied().unwrap_or(f64::NAN),
        c.spectrum_slope,
        c.two_d,
        c.tau_bar_lower_bound
    );
    let p: Vec<String> = r.phase.p_l1.iter().map(|x| format!("{x:.3}")).collect();
    println!("p(L_1), L_1 = 0..{}: {}", r.cylinders, p.join(" "));
}

#[derive(Args, Debug)]
struct PrecisionArgs {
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

/// A progress bar on standard error, drawn only when it is a terminal.
fn progress_bar(len: u64, unit: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(len),
        indicatif::ProgressDrawTarget::stderr(),
    );
    let template = format!("{{msg}} [{{bar:40}}] {{pos}}/{{len}} {unit} ({{eta}} left)");
    if let Ok(style) = indicatif::ProgressStyle::with_template(&template) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

fn precision(a: PrecisionArgs) -> Result<(), Failure> {
    let total = rollchain_host::precision::run_count(a.quick, a.epsilon);
    let bar = progress_bar(total as u64, "runs");
    let ms = rollchain_host::precision::report(a.quick, a.epsilon, |line| {
        bar.set_message(line.to_string());
        if line.starts_with("  ") {
            bar.inc(1);
        }
    });
    bar.finish_and_clear();
    let md = rollchain_host::precision::write(&a.out, &ms, a.epsilon)?;
    println!("{md}");
    Ok(())
}

#[derive(Args, Debug)]
#[group(required = true, multiple = false, id = "confinement")]
struct Confinement {
    /// Total confinement N_0 + N_L (units of m g).
    #[arg(long, allow_negative_numbers = true, value_parser = finite_arg)]
    total: Option<f64>,
    /// Left confinement N_0 alone (units of m g).
    #[arg(long, allow_negative_numbers = true, value_parser = finite_arg)]
    left: Option<f64>,
}

/// The control and its value from `--total` / `--left` (clap lets at most one through).
fn confinement(total: Option<f64>, left: Option<f64>) -> Option<(Control, f64)> {
    match (total, left) {
        (Some(c), _) => Some((Control::Total, c)),
        (None, Some(n0)) => Some((Control::Left, n0)),
        (None, None) => None,
    }
}

/// Friction coefficients (dimensionless).
#[derive(Args, Debug)]
struct Friction {
    /// Cylinder-cylinder friction mu (>= 0, mu mu' < 1).
    #[arg(long, allow_negative_numbers = true, value_parser = non_negative_arg)]
    mu: f64,
    /// Cylinder-plane friction mu' (>= 0).
    #[arg(long, allow_negative_numbers = true, value_parser = non_negative_arg)]
    mu_plane: f64,
    /// Cylinder-wall friction mu'' (>= 0, mu'' mu' < 1).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, value_parser = non_negative_arg)]
    mu_wall: f64,
}

impl Friction {
    fn coefficients(&self) -> Coefficients {
        Coefficients {
            mu: self.mu,
            mu_plane: self.mu_plane,
            mu_wall: self.mu_wall,
        }
    }
}

#[derive(Args, Debug)]
struct SimulateArgs {
    /// Number of cylinders L (1..=256).
    #[arg(long, allow_negative_numbers = true, value_parser = cylinders_arg)]
    cylinders: usize,
    #[command(flatten)]
    friction: Friction,
    #[command(flatten)]
    confinement: Confinement,
    /// Drive amplitude A: compression C + A cos(W t') (units of m g; needs
    /// --angular-frequency).
    #[arg(long, allow_negative_numbers = true, value_parser = non_negative_arg, requires = "angular_frequency")]
    amplitude: Option<f64>,
    /// Drive angular frequency W = 2 pi nu (units of g / v_p; needs --amplitude).
    #[arg(long, allow_negative_numbers = true, value_parser = non_negative_arg, requires = "amplitude")]
    angular_frequency: Option<f64>,
    /// Random drive: standard deviation sigma of a stationary random compression about the
    /// --total or --left value (units of m g, >= 0; needs --correlation-time; not with
    /// --amplitude).
    #[arg(long, allow_negative_numbers = true, value_parser = non_negative_arg, requires = "correlation_time", conflicts_with = "amplitude")]
    noise: Option<f64>,
    /// Correlation time T of the random drive, the integral of its autocorrelation (units of
    /// v_p / g, > 0; needs --noise).
    #[arg(long, allow_negative_numbers = true, value_parser = positive_arg, requires = "noise")]
    correlation_time: Option<f64>,
    /// Seed of the random drive (default 0; needs --noise).
    #[arg(long, requires = "noise")]
    seed: Option<u64>,
    /// Reduced time step dt' (> 0).
    #[arg(long, allow_negative_numbers = true, value_parser = positive_arg)]
    dt: f64,
    /// Number of steps.
    #[arg(long)]
    steps: u64,
    /// Initial reduced angular velocities, comma-separated, one per cylinder (default: rest).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true, value_parser = finite_arg)]
    omega0: Vec<f64>,
    /// Record every K >= 1 steps in the CSV (default 1; needs --csv).
    #[arg(long, allow_negative_numbers = true, value_parser = at_least_one_arg, requires = "csv")]
    every: Option<u64>,
    /// Write the samples to this CSV file (`-`: standard output; a symbolic link is written
    /// through). The file appears only when the run succeeds.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Include the contact forces (CSV and JSON): the sign ansatz's solve at each sample's
    /// t', or, for the other steppers, the forces they imposed over the step ending there
    #[arg(long)]
    forces: bool,
    /// Print one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// Stepper: the paper's explicit sign ansatz, the stick-capturing implicit step, or the
    /// regularised law (explicit or implicit).
    #[arg(long, value_enum, default_value_t = StepperKind::Sign)]
    stepper: StepperKind,
    /// Regularisation function of the regularised steppers (default ramp).
    #[arg(long, value_enum)]
    law: Option<LawChoice>,
    /// Regularisation velocity eps of the regularised steppers (units of v_p, > 0; default
    /// 1e-3).
    #[arg(long, allow_negative_numbers = true, value_parser = positive_arg)]
    epsilon: Option<f64>,
}

/// The stepper; `--law` and `--epsilon` only with a regularised one.
fn stepper_choice(
    s: StepperKind,
    law: Option<LawChoice>,
    epsilon: Option<f64>,
) -> Result<StepperChoice, Failure> {
    if !s.regularized() && (law.is_some() || epsilon.is_some()) {
        let option = if law.is_some() { "--law" } else { "--epsilon" };
        return Err(Failure::Usage(format!(
            "{option} applies only to --stepper regularized or regularized-implicit (it would do nothing with --stepper {})",
            s.name()
        )));
    }
    Ok(s.with(law.unwrap_or(LawChoice::Ramp), epsilon.unwrap_or(1e-3)))
}

#[derive(Args, Debug)]
struct SceneArgs {
    /// Which figure (fig9 runs fig8, whose slow drive is Fig. 9's polar plot).
    #[arg(value_enum)]
    name: SceneName,
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
}

#[derive(Args, Debug)]
struct OracleArgs {
    #[command(flatten)]
    friction: Friction,
    /// Total confinement N_0 + N_L (units of m g; needs --cylinders).
    #[arg(long, allow_negative_numbers = true, value_parser = finite_arg, conflicts_with = "left", requires = "cylinders")]
    total: Option<f64>,
    /// Left confinement N_0 (units of m g).
    #[arg(long, allow_negative_numbers = true, value_parser = finite_arg)]
    left: Option<f64>,
    /// Number of cylinders L (1..=256), for the L-dependent predictions.
    #[arg(long, allow_negative_numbers = true, value_parser = cylinders_arg)]
    cylinders: Option<usize>,
    /// Print one JSON object instead of the plain-text list.
    #[arg(long)]
    json: bool,
}

/// The scene that `simulate`'s arguments describe; refuses options that would do nothing.
fn simulate_scene(a: &SimulateArgs) -> Result<Scene, Failure> {
    let (control, value) = confinement(a.confinement.total, a.confinement.left)
        .ok_or_else(|| Failure::Usage("one of --total, --left is required".into()))?;
    if a.csv.as_deref() == Some(Path::new("-")) && a.json {
        return Err(Failure::Usage(
            "--csv - and --json both write to standard output: choose one".into(),
        ));
    }
    Ok(Scene {
        cylinders: a.cylinders,
        mu: a.friction.mu,
        mu_plane: a.friction.mu_plane,
        mu_wall: a.friction.mu_wall,
        control,
        compression: value,
        amplitude: a.amplitude.unwrap_or(0.0),
        angular_frequency: a.angular_frequency.unwrap_or(0.0),
        noise: a.noise.map(|sigma| Noise {
            sigma,
            correlation_time: a.correlation_time.unwrap_or(1.0),
            seed: a.seed.unwrap_or(0),
        }),
        dt: a.dt,
        steps: a.steps,
        omega0: a.omega0.clone(),
        stepper: stepper_choice(a.stepper, a.law, a.epsilon)?,
    })
}

/// The oracle's report as `name = value` lines (arrays comma-separated).
fn plain_text(v: &serde_json::Value, indent: &str) -> String {
    let mut out = String::new();
    if let Some(m) = v.as_object() {
        for (k, x) in m {
            let shown = match x {
                serde_json::Value::Array(xs) => xs
                    .iter()
                    .map(|e| e.to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
                serde_json::Value::String(t) => t.clone(),
                other => other.to_string(),
            };
            out.push_str(&format!("{indent}{k} = {shown}\n"));
        }
    }
    out
}

fn simulate(a: SimulateArgs) -> Result<(), Failure> {
    let scene = simulate_scene(&a)?;
    // Checks the scene before any file is created.
    rollchain_host::sim::build(&scene)?;
    let csv_error = |path: &Path, e: RunError| {
        let e: Box<dyn std::error::Error> = format!("--csv {}: {e}", path.display()).into();
        Failure::Run(e)
    };
    // The CSV streams into a partial file, renamed only when the run succeeds.
    let mut csv = match &a.csv {
        Some(path) => Some(
            AtomicCsv::create(path, &csv_header(a.cylinders, a.forces))
                .map_err(|e| csv_error(path, e))?,
        ),
        None => None,
    };
    let mut write_error = None;
    let bar = progress_bar(scene.steps, "steps");
    bar.set_message("simulate");
    let summary = run_with_progress(
        &scene,
        a.every.unwrap_or(1),
        a.forces,
        |s| {
            if let Some(out) = csv.as_mut() {
                if let Err(e) = out.row(&csv_row(s)) {
                    write_error.get_or_insert(e);
                }
            }
        },
        |n| {
            bar.set_position(n);
            true
        },
    );
    bar.finish_and_clear();
    let summary = summary?;
    if let (Some(out), Some(path)) = (csv, &a.csv) {
        if let Some(e) = write_error {
            return Err(csv_error(path, e));
        }
        out.commit().map_err(|e| csv_error(path, e))?;
    }
    let oracle = predictions(&scene);
    if a.json {
        let mut v = serde_json::to_value(&summary)?;
        v["oracle"] = oracle;
        v["stepper"] = serde_json::to_value(scene.stepper)?;
        v["drive"] = scene.drive_json();
        println!("{}", serde_json::to_string(&v)?);
    } else {
        let text = format!(
            "t' = {}  pattern {}  leading rolling cylinders {}\nomega' (final) = {:?}\nomega' (mean, last 10 %) = {:?}\noracle:\n{}",
            summary.t_end,
            summary.pattern,
            summary.leading_rolling,
            summary.omega,
            summary.omega_mean,
            plain_text(&oracle, "  ")
        );
        // With the CSV on standard output, the summary goes to standard error.
        if a.csv.as_deref() == Some(Path::new("-")) {
            eprint!("{text}");
        } else {
            print!("{text}");
        }
    }
    Ok(())
}

fn oracle(a: OracleArgs) -> Result<(), Failure> {
    let coeffs = a.friction.coefficients();
    let given = confinement(a.total, a.left);
    // The same checks as `simulate`: coefficients, and the forces of the chain at rest
    // (L = 1 stands for a chain of unknown length under left control: N_0 >= 0).
    let mut scene = Scene::new(
        a.cylinders.unwrap_or(1),
        coeffs.mu,
        coeffs.mu_plane,
        1.0,
        1.0,
        0,
    );
    scene.mu_wall = coeffs.mu_wall;
    rollchain_host::sim::build(&scene)?;
    if let Some((control, value)) = given {
        scene.control = control;
        scene.compression = value;
        rollchain_host::sim::build(&scene)?.forces()?;
    }
    let v = rollchain_host::oracle_report(&coeffs, given, a.cylinders);
    if a.json {
        let text = serde_json::to_string_pretty(&v)?;
        println!("{text}");
    } else {
        print!("{}", plain_text(&v, ""));
    }
    Ok(())
}

fn scene(a: SceneArgs) -> Result<(), Failure> {
    let bar = progress_bar(0, "figures");
    bar.set_style(
        indicatif::ProgressStyle::with_template("{spinner} scene {msg} ({elapsed})")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner()),
    );
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    let result = scenes::run_named(a.name, &a.out, |name| bar.set_message(name.to_string()));
    bar.finish_and_clear();
    Ok(result?)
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
        Command::Simulate(a) => simulate(a),
        Command::Scene(a) => scene(a),
        Command::Oracle(a) => oracle(a),
        Command::Precision(a) => precision(a),
        Command::Analyze(a) => analyze(a),
        Command::Experiment(a) => experiment(a),
        Command::Bench(a) => bench(a),
        Command::Sweep(a) => sweep(a),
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
