//! `rollchain oracle`: the closed forms of Sec. III B / III C for given coefficients.

use crate::args::{confinement, plain_text, Friction};
use crate::args::{cylinders_arg, finite_arg};
use crate::failure::Failure;
use clap::Args;
use rollchain_host::run::{Drive, Scene};
#[derive(Args, Debug)]
pub(crate) struct OracleArgs {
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

pub(crate) fn run(a: OracleArgs) -> Result<(), Failure> {
    let coeffs = a.friction.coefficients();
    let given = confinement(a.total, a.left);
    // The same checks as `simulate`: coefficients, and the forces of the chain at rest
    // (L = 1 stands for a chain of unknown length under left control: N_0 >= 0).
    let mut scene = Scene::new(
        a.cylinders.unwrap_or(1),
        rollchain::Friction {
            mu: coeffs.mu,
            mu_plane: coeffs.mu_plane,
        },
        Drive::Constant { mean: 1.0 },
        1.0,
        0,
    );
    scene.mu_wall = coeffs.mu_wall;
    rollchain_host::run::build(&scene)?;
    if let Some((control, value)) = given {
        scene.control = control;
        scene.drive = Drive::Constant { mean: value };
        rollchain_host::run::build(&scene)?.forces()?;
    }
    let v = rollchain_host::reference::predictions::oracle_report(&coeffs, given, a.cylinders);
    if a.json {
        let text = serde_json::to_string_pretty(&v)?;
        println!("{text}");
    } else {
        print!("{}", plain_text(&v, ""));
    }
    Ok(())
}
