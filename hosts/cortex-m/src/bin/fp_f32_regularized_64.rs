//! Footprint image: regularized stepper, f32, L = 64 (written by `images.py`; see
//! `rollchain_firmware::footprint`).
#![no_std]
#![no_main]

rollchain_firmware::footprint!(f32, 64, regularized);
