//! `rollchain simulate`: one chain integrated, its samples as CSV, its summary with the
//! oracle's predictions.

use crate::args::{at_least_one_arg, cylinders_arg, finite_arg, non_negative_arg, positive_arg};
use crate::args::{confinement, plain_text, progress_bar, Confinement, Friction};
use crate::failure::Failure;
use clap::Args;
use rollchain_host::reference::predictions::predictions;
use rollchain_host::run::record::{csv_header, csv_row, run_with_progress, AtomicCsv, RunError};
use rollchain_host::run::{Drive, LawChoice, Scene, StepperChoice, StepperKind};
use std::path::{Path, PathBuf};
#[derive(Args, Debug)]
pub(crate) struct SimulateArgs {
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
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_parser = finite_arg)]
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
pub(crate) fn stepper_choice(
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

/// The scene that `simulate`'s arguments describe; refuses options that would do nothing.
pub(crate) fn simulate_scene(a: &SimulateArgs) -> Result<Scene, Failure> {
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
        drive: match a.noise {
            Some(sigma) => Drive::Random {
                mean: value,
                sigma,
                correlation_time: a.correlation_time.unwrap_or(1.0),
                seed: a.seed.unwrap_or(0),
            },
            None => Drive::cosine(
                value,
                a.amplitude.unwrap_or(0.0),
                a.angular_frequency.unwrap_or(0.0),
            ),
        },
        dt: a.dt,
        steps: a.steps,
        omega0: a.omega0.clone(),
        stepper: stepper_choice(a.stepper, a.law, a.epsilon)?,
    })
}

pub(crate) fn run(a: SimulateArgs) -> Result<(), Failure> {
    let scene = simulate_scene(&a)?;
    // Checks the scene before any file is created.
    rollchain_host::run::build(&scene)?;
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
