//! `rollchain analyze FILE`: the analysis of Secs. II and IV of an angle series.

use crate::args::positive_arg;
use crate::failure::Failure;
use clap::Args;
use rollchain_host::experiment::angle_files::{AngleUnit, TimeUnit};
use std::path::PathBuf;
#[derive(Args, Debug)]
pub(crate) struct AnalyzeArgs {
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

pub(crate) fn run(a: AnalyzeArgs) -> Result<(), Failure> {
    use rollchain_host::experiment::analysis;
    let series = rollchain_host::experiment::angle_files::read_series(&a.file)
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
        let units = rollchain_host::experiment::angle_files::Units {
            time: a.time_unit,
            angle: a.angle_unit,
        };
        rollchain_host::experiment::angle_files::write(out, &report, units, cylinder)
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
pub(crate) fn print_analysis(r: &rollchain_host::experiment::analysis::Report, cylinder: usize) {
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
