//! Footprint image: sign stepper, f32, L = 16 (see `rollchain_firmware::footprint`).
#![no_std]
#![no_main]

#[allow(unused_imports)]
use rollchain::{Implicit, Ramp, Regularized, Sign};

rollchain_firmware::footprint!(f32, 16, Sign);
