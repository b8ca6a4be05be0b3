//! Peers side by side: the same chains in Siconos, rapier and MuJoCo (`peers/`) and in
//! rollchain's steppers, each against the exact event-driven reference.
//!
//! For every engine, setting, case and time step `dt'`: the error `e(t') = max_i |omega'_i -
//! omega'_exact,i|` (units of `v_p / R`) at the case's sample times (every 0.1 `t'`), its
//! maximum, mean and last value, the spread of `e` over the last quarter of the run (a lock
//! that creeps or chatters), the control's residual at the end (`|N_0 + N_L - C|` or `|N_0 -
//! C|`, m g), the largest residual of the paper's per-cylinder balance, Eqs. (8)-(10), and
//! of the Coulomb cones in the forces read back at the samples ([`balance`]), and the
//! wall-clock time per step; and the time per step of
//! one speed scene at `L = 1, 4, 16, 64`. [`cases`] writes what the peers read
//! (`cases.json`), [`runs`] reads what they write and runs rollchain's steppers, [`rows`]
//! measures each run, [`report`]
//! writes `peers.md` (its tables: [`tables`]), `peers.csv` and the work-precision figure
//! `peers.svg`.

pub mod balance;
pub mod cases;
pub mod report;
pub mod rows;
pub mod runs;
pub mod tables;
