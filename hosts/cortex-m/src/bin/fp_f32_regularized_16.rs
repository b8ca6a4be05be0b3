//! Footprint image: regularized stepper, f32, L = 16 (written by `images.py`; see
//! `rollchain_firmware::footprint`).
#![no_std]
#![no_main]

rollchain_firmware::footprint!(f32, 16, regularized);
