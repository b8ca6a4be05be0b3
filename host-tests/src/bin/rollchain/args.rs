//! The argument parsers and option groups that several subcommands share: numbers checked for
//! range (reduced units: forces of `m g`, times of `v_p / g`), the confinement, the friction
//! coefficients, the progress bar and the plain-text report.

use clap::Args;
use rollchain::Control;
use rollchain_host::reference::oracle::Coefficients;
use rollchain_host::run::cylinder_count;
/// `--cylinders`: an integer in 1..=256 (negative numbers are parsed, then refused).
pub(crate) fn cylinders_arg(s: &str) -> Result<usize, String> {
    let l: i64 = s.parse().map_err(|_| "not an integer".to_string())?;
    cylinder_count(l).map_err(|e| e.to_string())
}

pub(crate) fn number(s: &str) -> Result<f64, String> {
    let x: f64 = s.parse().map_err(|_| "not a number".to_string())?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("{x} is not finite"))
    }
}

/// A finite number.
pub(crate) fn finite_arg(s: &str) -> Result<f64, String> {
    number(s)
}

/// A finite number `>= 0` (friction coefficients, a drive frequency or amplitude).
pub(crate) fn non_negative_arg(s: &str) -> Result<f64, String> {
    let x = number(s)?;
    if x >= 0.0 {
        Ok(x)
    } else {
        Err(format!("{x} is negative"))
    }
}

/// A finite number `> 0` (time step, regularisation velocity).
pub(crate) fn positive_arg(s: &str) -> Result<f64, String> {
    let x = number(s)?;
    if x > 0.0 {
        Ok(x)
    } else {
        Err(format!("{x} must be positive"))
    }
}

/// An integer `>= 1`.
pub(crate) fn at_least_one_arg(s: &str) -> Result<u64, String> {
    let n: i128 = s.parse().map_err(|_| "not an integer".to_string())?;
    if (1..=u64::MAX as i128).contains(&n) {
        Ok(n as u64)
    } else {
        Err(format!("{n} must be at least 1"))
    }
}

/// A progress bar on standard error, drawn only when it is a terminal.
pub(crate) fn progress_bar(len: u64, unit: &str) -> indicatif::ProgressBar {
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

#[derive(Args, Debug)]
#[group(required = true, multiple = false, id = "confinement")]
pub(crate) struct Confinement {
    /// Total confinement N_0 + N_L (units of m g).
    #[arg(long, allow_negative_numbers = true, value_parser = finite_arg)]
    pub(crate) total: Option<f64>,
    /// Left confinement N_0 alone (units of m g).
    #[arg(long, allow_negative_numbers = true, value_parser = finite_arg)]
    pub(crate) left: Option<f64>,
}

/// The control and its value from `--total` / `--left` (clap lets at most one through).
pub(crate) fn confinement(total: Option<f64>, left: Option<f64>) -> Option<(Control, f64)> {
    match (total, left) {
        (Some(c), _) => Some((Control::Total, c)),
        (None, Some(n0)) => Some((Control::Left, n0)),
        (None, None) => None,
    }
}

/// Friction coefficients (dimensionless).
#[derive(Args, Debug)]
pub(crate) struct Friction {
    /// Cylinder-cylinder friction mu (>= 0, mu mu' < 1).
    #[arg(long, allow_negative_numbers = true, value_parser = non_negative_arg)]
    pub(crate) mu: f64,
    /// Cylinder-plane friction mu' (>= 0).
    #[arg(long, allow_negative_numbers = true, value_parser = non_negative_arg)]
    pub(crate) mu_plane: f64,
    /// Cylinder-wall friction mu'' (>= 0, mu'' mu' < 1).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, value_parser = non_negative_arg)]
    pub(crate) mu_wall: f64,
}

impl Friction {
    pub(crate) fn coefficients(&self) -> Coefficients {
        Coefficients {
            mu: self.mu,
            mu_plane: self.mu_plane,
            mu_wall: self.mu_wall,
        }
    }
}

/// The oracle's report as `name = value` lines (arrays comma-separated).
pub(crate) fn plain_text(v: &serde_json::Value, indent: &str) -> String {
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
