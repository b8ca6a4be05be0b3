//! Error against run time: every stepper on a fixed set of scenes at time steps spanning four
//! decades, measured against the exact event-driven reference ([`crate::reference::event_driven`]).
//!
//! For each run: the maximum over cylinders and steps of `|omega' - omega'_exact|`, its time
//! average (the mean over steps of the maximum over cylinders), the largest error of the time
//! at which a contact first locks (the stepper's lock time is the first zero crossing of the
//! contact's relative velocity, interpolated linearly within the step), the error at the end
//! of the run (steady state), and the run time of the stepping loop alone (median of repeats,
//! measured in this process).

mod measure;
mod problems;
mod table;

pub use measure::{measure, report, run_count, Measurement};
pub use problems::{problems, steppers, time_steps, Problem};
pub use table::{condensed, equal_time_ratio, markdown, short_status, summary, write, ReportError};
