//! Studies over many runs: the fit of the push validated ([`inference`]), the work-precision report against the exact reference
//! ([`precision`]), parameter sweeps and phase maps ([`sweep`]), and the speed bench of
//! `rollchain bench` ([`speed`]).

pub mod inference;
pub mod peers;
pub mod precision;
pub mod speed;
pub mod sweep;
