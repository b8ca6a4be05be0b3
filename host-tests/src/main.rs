//! `rollchain`: simulate the chain, reproduce the paper's figures, evaluate the oracle.

use clap::{Args, Parser, Subcommand};
use rollchain::Control;
use rollchain_host::oracle::Coefficients;
use rollchain_host::predictions;
use rollchain_host::run::{csv_header, csv_row, run, AtomicCsv, RunError};
use rollchain_host::scenes;
use rollchain_host::sim::{LawChoice, Scene, StepperChoice, MAX_CYLINDERS};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(
    name = "rollchain",
    version,
    about = "A confined row of cylinders on a moving plane with Coulomb friction (Schliecker et al. 2000), in reduced units"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Integrate one chain (sign-ansatz, implicit or regularised stepper).
    Simulate(SimulateArgs),
    /// Reproduce one of the paper's numerical figures (fig5 ... fig11, or all): CSV, SVG, table.
    Scene(SceneArgs),
    /// Evaluate the closed forms of Sec. III B / III C.
    Oracle(OracleArgs),
    /// Error against run time of every stepper on a fixed scene set, against the exact
    /// event-driven reference: CSV, markdown table and log-log SVG in --out.
    Precision(PrecisionArgs),
}

#[derive(Args, Debug)]
struct PrecisionArgs {
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
    /// Five time steps (0.3 .. 0.003) instead of nine (1 .. 1e-4), one repeat budget of 0.2 s.
    #[arg(long)]
    quick: bool,
    /// Regularisation velocity of the regularised steppers (units of v_p).
    #[arg(long, default_value_t = 1e-3)]
    epsilon: f64,
}

fn precision(a: PrecisionArgs) -> Result<(), String> {
    if !(a.epsilon > 0.0 && a.epsilon.is_finite()) {
        return Err(format!(
            "--epsilon {} must be positive and finite",
            a.epsilon
        ));
    }
    let ms = rollchain_host::precision::report(a.quick, a.epsilon, |line| eprintln!("{line}"));
    let md = rollchain_host::precision::write(&a.out, &ms, a.epsilon)?;
    println!("{md}");
    Ok(())
}

#[derive(Args, Debug)]
#[group(required = true, multiple = false, id = "confinement")]
struct Confinement {
    /// Total confinement N_0 + N_L (units of m g).
    #[arg(long, allow_negative_numbers = true)]
    total: Option<f64>,
    /// Left confinement N_0 alone (units of m g).
    #[arg(long, allow_negative_numbers = true)]
    left: Option<f64>,
}

impl Confinement {
    fn get(&self) -> (Control, f64) {
        match (self.total, self.left) {
            (Some(c), _) => (Control::Total, c),
            (None, Some(n0)) => (Control::Left, n0),
            (None, None) => unreachable!("clap requires one of --total, --left"),
        }
    }
}

/// Friction coefficients (dimensionless).
#[derive(Args, Debug)]
struct Friction {
    /// Cylinder-cylinder friction mu.
    #[arg(long, allow_negative_numbers = true)]
    mu: f64,
    /// Cylinder-plane friction mu'.
    #[arg(long, allow_negative_numbers = true)]
    mu_plane: f64,
    /// Cylinder-wall friction mu''.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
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
    #[arg(long)]
    cylinders: usize,
    #[command(flatten)]
    friction: Friction,
    #[command(flatten)]
    confinement: Confinement,
    /// Drive amplitude A: compression C + A cos(W t').
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    amplitude: f64,
    /// Drive angular frequency W = 2 pi nu (units of g / v_p).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    angular_frequency: f64,
    /// Reduced time step dt'.
    #[arg(long, allow_negative_numbers = true)]
    dt: f64,
    /// Number of steps.
    #[arg(long)]
    steps: u64,
    /// Initial reduced angular velocities, comma-separated, one per cylinder (default: rest).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    omega0: Vec<f64>,
    /// Record every K steps in the CSV.
    #[arg(long, default_value_t = 1)]
    every: u64,
    /// Write the samples to this CSV file.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Include the contact forces (CSV and JSON).
    #[arg(long)]
    forces: bool,
    /// Print one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// Stepper: the paper's explicit sign ansatz, the stick-capturing implicit step, or the
    /// regularised law (explicit or implicit).
    #[arg(long, value_enum, default_value_t = StepperArg::Sign)]
    stepper: StepperArg,
    /// Regularisation function of the regularised steppers.
    #[arg(long, value_enum, default_value_t = LawArg::Ramp)]
    law: LawArg,
    /// Regularisation velocity eps of the regularised steppers (units of v_p, > 0).
    #[arg(long, default_value_t = 1e-3, allow_negative_numbers = true)]
    epsilon: f64,
}

/// `--stepper` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum StepperArg {
    Sign,
    Implicit,
    Regularized,
    RegularizedImplicit,
}

/// `--law` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum LawArg {
    Ramp,
    Tanh,
}

fn stepper_choice(s: StepperArg, law: LawArg, epsilon: f64) -> StepperChoice {
    let law = match law {
        LawArg::Ramp => LawChoice::Ramp,
        LawArg::Tanh => LawChoice::Tanh,
    };
    match s {
        StepperArg::Sign => StepperChoice::Sign,
        StepperArg::Implicit => StepperChoice::Implicit,
        StepperArg::Regularized => StepperChoice::Regularized { law, epsilon },
        StepperArg::RegularizedImplicit => StepperChoice::RegularizedImplicit { law, epsilon },
    }
}

#[derive(Args, Debug)]
struct SceneArgs {
    /// fig5, fig6, fig7, fig8, fig9, fig10, fig11 or all.
    name: String,
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
}

#[derive(Args, Debug)]
struct OracleArgs {
    #[command(flatten)]
    friction: Friction,
    /// Total confinement N_0 + N_L (needs --cylinders for the pattern prediction).
    #[arg(long, allow_negative_numbers = true, conflicts_with = "left")]
    total: Option<f64>,
    /// Left confinement N_0.
    #[arg(long, allow_negative_numbers = true)]
    left: Option<f64>,
    /// Number of cylinders L (1..=256), for the L-dependent predictions.
    #[arg(long)]
    cylinders: Option<usize>,
    /// Print JSON (the default; kept for symmetry with `simulate --json`).
    #[arg(long)]
    json: bool,
}

fn simulate(a: SimulateArgs) -> Result<(), String> {
    let (control, value) = a.confinement.get();
    if a.cylinders == 0 || a.cylinders > MAX_CYLINDERS {
        return Err(format!(
            "--cylinders {} is out of range 1..={MAX_CYLINDERS}",
            a.cylinders
        ));
    }
    if a.every == 0 {
        return Err("--every 0 must be at least 1".into());
    }
    let scene = Scene {
        cylinders: a.cylinders,
        mu: a.friction.mu,
        mu_plane: a.friction.mu_plane,
        mu_wall: a.friction.mu_wall,
        control,
        compression: value,
        amplitude: a.amplitude,
        angular_frequency: a.angular_frequency,
        dt: a.dt,
        steps: a.steps,
        omega0: a.omega0.clone(),
        stepper: stepper_choice(a.stepper, a.law, a.epsilon),
    };
    // The CSV streams into a partial file, renamed only when the run succeeds.
    let csv_error = |path: &std::path::Path, e: RunError| format!("--csv {}: {e}", path.display());
    let mut csv = match &a.csv {
        Some(path) => Some(
            AtomicCsv::create(path, &csv_header(a.cylinders, a.forces))
                .map_err(|e| csv_error(path, e))?,
        ),
        None => None,
    };
    let mut write_error = None;
    let summary = run(&scene, a.every, a.forces, |s| {
        if let Some(out) = csv.as_mut() {
            if let Err(e) = out.row(&csv_row(s)) {
                write_error.get_or_insert(e);
            }
        }
    })
    .map_err(|e| e.to_string())?;
    if let (Some(out), Some(path)) = (csv, &a.csv) {
        if let Some(e) = write_error {
            return Err(csv_error(path, e));
        }
        out.commit().map_err(|e| csv_error(path, e))?;
    }
    let oracle = predictions(&scene);
    if a.json {
        let mut v = serde_json::to_value(&summary).map_err(|e| e.to_string())?;
        v["oracle"] = oracle;
        v["stepper"] = serde_json::to_value(scene.stepper).map_err(|e| e.to_string())?;
        println!("{}", serde_json::to_string(&v).map_err(|e| e.to_string())?);
    } else {
        println!(
            "t' = {}  pattern {}  phase I length {}",
            summary.t_end, summary.pattern, summary.phase1_length
        );
        println!("omega' (final) = {:?}", summary.omega);
        println!("omega' (mean, last 10 %) = {:?}", summary.omega_mean);
        println!("oracle: {}", oracle);
    }
    Ok(())
}

fn oracle(a: OracleArgs) -> Result<(), String> {
    let coeffs = a.friction.coefficients();
    rollchain::Params::with_wall_friction(coeffs.mu, coeffs.mu_plane, coeffs.mu_wall)
        .map_err(|e| e.to_string())?;
    let (control, value) = match (a.total, a.left) {
        (Some(c), _) => (Control::Total, c),
        (None, Some(n)) => (Control::Left, n),
        (None, None) => (Control::Total, f64::NAN),
    };
    if let Some(l) = a.cylinders {
        if l == 0 || l > MAX_CYLINDERS {
            return Err(format!(
                "--cylinders {l} is out of range 1..={MAX_CYLINDERS}"
            ));
        }
    }
    if !value.is_nan() && !value.is_finite() {
        return Err(format!("--total/--left {value} is not finite"));
    }
    let v = rollchain_host::oracle_report(&coeffs, control, value, a.cylinders);
    let _ = a.json;
    println!(
        "{}",
        serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?
    );
    Ok(())
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                let _ = e.print();
                return if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                    ExitCode::from(2)
                } else {
                    ExitCode::SUCCESS
                };
            }
            // one line: the message and its detail lines, without usage and tips
            let text = e.render().to_string();
            let line: Vec<&str> = text
                .lines()
                .map(str::trim)
                .take_while(|l| !l.is_empty() && !l.starts_with("Usage:"))
                .collect();
            eprintln!("{}", line.join(" "));
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Simulate(a) => simulate(a),
        Command::Scene(a) => scenes::run_named(&a.name, &a.out),
        Command::Oracle(a) => oracle(a),
        Command::Precision(a) => precision(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            eprintln!("error: {msg}");
            ExitCode::FAILURE
        }
    }
}
