//! Footprint image: regularized_implicit stepper, f32, L = 4 (see `rollchain_firmware::footprint`).
#![no_std]
#![no_main]

#[allow(unused_imports)]
use rollchain::{Implicit, Ramp, Regularized, Sign};

rollchain_firmware::footprint!(f32, 4, Regularized::<f32, Ramp>::implicit(0.01).ok()?);
