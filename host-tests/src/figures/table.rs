//! A figure's table: rows of measured against analytic values (the closed forms of Sec. III B
//! or the paper's statements), with their error, as markdown; and why a figure failed.

use crate::plot;
use crate::reference::oracle;
use crate::run::files::FileError;
use std::fmt::Write as _;

/// Why a scene could not be reproduced.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FigureError {
    /// A run failed.
    #[error(transparent)]
    Run(#[from] crate::run::record::RunError),
    /// A scene could not be built.
    #[error(transparent)]
    Build(#[from] crate::run::BuildError),
    /// A step was refused.
    #[error(transparent)]
    Step(#[from] rollchain::StepError),
    /// A closed form is undefined for the scene.
    #[error(transparent)]
    Oracle(#[from] oracle::OracleError),
    /// A figure could not be drawn or written.
    #[error(transparent)]
    Plot(#[from] plot::PlotError),
    /// A file could not be written.
    #[error(transparent)]
    File(#[from] FileError),
    /// A kernel parameter was rejected.
    #[error(transparent)]
    Param(#[from] rollchain::ParamError),
    /// The run did not give what the scene needs (no samples, no prediction).
    #[error("{scene}: {what}")]
    Unexpected {
        /// The scene.
        scene: &'static str,
        /// What is missing.
        what: &'static str,
    },
}

/// One line of a scene's table.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Figure and case.
    pub scene: String,
    /// What is compared.
    pub quantity: String,
    /// Simulation.
    pub measured: String,
    /// Closed form or the paper's statement.
    pub analytic: String,
    /// `|measured - analytic|` where both are numbers.
    pub error: Option<f64>,
}

pub(super) fn num_row(scene: &str, quantity: &str, measured: f64, analytic: f64) -> Row {
    Row {
        scene: scene.into(),
        quantity: quantity.into(),
        measured: format!("{measured:.6}"),
        analytic: format!("{analytic:.6}"),
        error: Some((measured - analytic).abs()),
    }
}

pub(super) fn text_row(scene: &str, quantity: &str, measured: &str, analytic: &str) -> Row {
    Row {
        scene: scene.into(),
        quantity: quantity.into(),
        measured: measured.into(),
        analytic: analytic.into(),
        error: None,
    }
}

/// The rows as a markdown table.
pub fn markdown(rows: &[Row]) -> String {
    let mut s =
        String::from("| scene | quantity | measured | analytic | error |\n|---|---|---|---|---|\n");
    for r in rows {
        let e = r.error.map(|e| format!("{e:.2e}")).unwrap_or_default();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} |",
            r.scene, r.quantity, r.measured, r.analytic, e
        );
    }
    s
}
