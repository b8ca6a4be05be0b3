//! Why a command failed, and the exit status it sets: 2 for a rejected argument (named by its
//! option), 1 when the run fails (the physics or I/O).

use rollchain_host::figures;
use rollchain_host::run::record::RunError;
use rollchain_host::run::BuildError;
/// Why a command failed, which sets the exit status.
#[derive(Debug)]
pub(crate) enum Failure {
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
            _ => e.to_string(),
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
    rollchain_host::studies::sweep::table::SweepError,
    rollchain_host::plot::PlotError,
    figures::FigureError,
    rollchain_host::studies::precision::ReportError,
    rollchain_host::studies::peers::report::PeersError,
    rollchain_host::run::files::FileError,
    serde_json::Error
);
