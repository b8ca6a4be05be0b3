//! Footprint image: sign stepper, f64, L = 16 (written by `images.py`; see
//! `rollchain_firmware::footprint`).
#![no_std]
#![no_main]

rollchain_firmware::footprint!(f64, 16, sign);
