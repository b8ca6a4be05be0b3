//! One run: a [`Scene`] (one run's parameters: the chain, its [`Drive`], its stepper) built
//! into a chain of any length within the capacity of 256 ([`build`]), stepped with sampling
//! and summaries ([`record`]), written to files that appear whole or not at all ([`files`]).

mod chain;
mod drive;
pub mod files;
pub mod record;
mod scene;
mod stepper;

pub use chain::{build, cylinder_count, BuildError, DynChain, DynForces, MAX_CYLINDERS};
pub use drive::Drive;
pub use scene::Scene;
pub use stepper::{LawChoice, StepperChoice, StepperKind};
