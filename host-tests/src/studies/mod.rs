//! Studies over many runs: the work-precision report against the exact reference
//! ([`precision`]), parameter sweeps and phase maps ([`sweep`]), and the speed bench of
//! `rollchain bench` ([`speed`]).

pub mod peers;
pub mod precision;
pub mod speed;
pub mod sweep;
