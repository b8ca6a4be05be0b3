//! Footprint image: sign stepper, f64, L = 64 (see `rollchain_firmware::footprint`).
#![no_std]
#![no_main]

#[allow(unused_imports)]
use rollchain::{Implicit, Ramp, Regularized, Sign};

rollchain_firmware::footprint!(f64, 64, Sign);
