//! std host harness for the `rollchain` kernel, in the rooms of its architecture (each uses only
//! those listed before it; `docs/architecture.md` draws who calls whom):
//!
//! * [`run`]: one run of a [`run::Scene`] at a length chosen at run time, its sampled
//!   output and atomic files;
//! * [`reference`](mod@reference): the analytic oracle (Sec. III B's closed forms) and the exact event-driven
//!   reference;
//! * [`plot`]: the figures' SVG drawing;
//! * [`figures`]: the paper's Figs. 5-11, simulated and checked against the oracle;
//! * [`studies`]: the work-precision report, parameter sweeps and the speed bench;
//! * [`experiment`]: the paper's experiments (Secs. II and IV), the analysis of angle series
//!   and its files.
//!
//! The `rollchain` command-line program (`src/bin/rollchain/`) is one file per subcommand over
//! these rooms.

pub mod experiment;
pub mod figures;
pub mod plot;
pub mod reference;
pub mod run;
pub mod studies;
