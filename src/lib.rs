#![no_std]
#![doc = include_str!("../README.md")]

mod chain;
mod drives;
mod ensemble;
mod error;
mod float;
pub mod floors;
mod fluctuating;
mod forces;
mod implicit;
mod length;
mod model;
mod params;
mod recurrence;
mod regularized;
mod rotation;
mod schedule;
mod sign;
mod state;
mod stepper;
mod tolerance;
mod units;

pub use chain::Chain;
#[cfg(feature = "micromath")]
pub use drives::Micromath;
pub use drives::{Compression, Constant, CosineDrive, Libm, Oscillating, PiecewiseLinear, Trig};
pub use ensemble::{Ensemble, LaneError};
pub use error::{ParamError, ParamProblem, Quantity, StepError};
pub use float::Float;
pub use fluctuating::{Fluctuating, RandomDrive};
pub use forces::{ForceSink, Forces};
pub use implicit::{Implicit, ImplicitWork};
pub use length::{Fixed, Length, Runtime};
pub use model::Model;
pub use params::{Control, Friction, Frictionless, Params, WallFriction, Walls};
pub use recurrence::SignWork;
pub use regularized::{Backward, Forward, Law, Ramp, RegWork, Regularized, Tanh};
pub use rotation::{Angles, NoAngles, Rotation};
pub use schedule::Schedule;
pub use sign::Sign;
pub use state::State;
pub use stepper::{trapezoid, StepContext, Stepper};
pub use units::{Rig, SiScales};
