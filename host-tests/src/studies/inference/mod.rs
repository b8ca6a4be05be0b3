//! The fit of the push validated (`rollchain inference`): recovery of records at known
//! parameters by the full simulation ([`recovery`]), the intervals' coverage over records from
//! the prior ([`coverage`]), the paper's printed numbers as a worked example ([`paper`]), and
//! the paper's inference of Eqs. (22)-(23) against the simulation's own events ([`events`]).

pub mod coverage;
pub mod events;
pub mod paper;
pub mod recovery;
