//! Footprint image: sign stepper, f64, L = 4 (see `rollchain_firmware::footprint`).
#![no_std]
#![no_main]

#[allow(unused_imports)]
use rollchain::{Implicit, Ramp, Regularized, Sign};

rollchain_firmware::footprint!(f64, 4, Sign);
