//! One run: a [`sim::Scene`] (one run's parameters) built into a chain of any length within
//! the capacity of 256, stepped with sampling and summaries ([`record`]), written to files
//! that appear whole or not at all ([`files`]).

pub mod files;
pub mod record;
pub mod sim;
