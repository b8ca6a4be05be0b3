#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![doc = include_str!("../README.md")]

mod chain;
mod drives;
mod error;
mod float;
mod forces;
mod implicit;
mod params;
mod regularized;
mod steppers;
mod tolerance;
mod units;

pub use chain::{Angles, Chain, NoAngles, Rotation};
pub use drives::{Compression, Constant, Oscillating, PiecewiseLinear};
pub use error::{ParamError, ParamProblem, StepError};
pub use float::Float;
pub use forces::{ForceSink, Forces};
pub use implicit::Implicit;
pub use params::{Control, Frictionless, Params, WallFriction, Walls};
pub use regularized::{Law, Ramp, Regularized, Tanh};
pub use steppers::{Sign, StepContext, Stepper};
pub use units::SiScales;
