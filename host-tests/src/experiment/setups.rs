//! Experiments of the paper's kind (Secs. II and IV), simulated in SI units over their whole
//! duration with the stick-capturing stepper, measured as the camera measures them, and
//! analysed as Sec. IV analyses them ([`crate::experiment::analysis`]). A set-up is a file
//! ([`crate::experiment::setup_file`], every field with its unit); the paper's three ship as
//! `host-tests/setups/fig2.toml`, `fig12.toml`, `fig16.toml`.
//!
//! Model (every choice stated; reduced units are those of [`rollchain::SiScales`]):
//!
//! * The left end is a block of mass `M_b` dragged by the plane: it slides on the plane, so it
//!   pushes cylinder 1 with `N_0 = mu_b M_b g`, in units of `m g` `N = mu_b M_b / m` (the paper's
//!   set-ups: `mu_b = 0.3`, cardboard on a metallic plane); or a given mean push `N`. The right
//!   end is a fixed wall: the control is `Control::Left`, and the wall takes what the plane's
//!   drag adds along the chain. End contacts with friction `mu''` (the paper's: none).
//! * Friction: `mu = 0.4` between the Plexiglas cylinders, `mu' = 0.3` on the plane in the
//!   paper's set-ups (the values of its simulations, Figs. 7-11).
//! * Fluctuating confinement ([`crate::experiment::push`]): the push fluctuates about its mean,
//!   constant, log-normal, clipped Gaussian or two-level. The paper's set-ups take a log-normal
//!   push of log deviation 0.8 and correlation time `T = 1 s`, chosen, not fitted: the paper
//!   blames imperfect shapes, whose contact geometry changes as the plane moves by a roughness
//!   length (tens of micrometres at 75 um/s: about a second); Fig. 13 shows no correlation of
//!   `Delta Theta` from one snapshot (9 s) on, so `T` is well below 9 s; and a log-normal push
//!   stays positive (a block cannot pull) while it moves phase I's length over several
//!   cylinders (that length is linear in `ln N_0`, Eq. (14)).
//! * Measurement: angles at every snapshot, rounded to the camera's resolution (1 deg, 0.4 deg
//!   for Fig. 12), in degrees against seconds.
//! * Stepping: the implicit stepper, exact under these piecewise-linear pushes at any step, at
//!   `substeps` steps per snapshot; the pattern at every step gives the true time fractions of
//!   each phase-I length `L_1`.

use crate::experiment::analysis::{self, Report, Series};
use crate::experiment::push::Push;
pub use crate::experiment::setup::{Confinement, Name, Setup};
use rollchain::{Chain, Control, Implicit, Params, StepError, Walls};
use rollchain::{Friction, WallFriction};

/// What a simulated experiment produced.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Snapshot times (s), from 0.
    pub t: Vec<f64>,
    /// Measured angles (deg), rounded to the resolution, one series per cylinder.
    pub measured: Vec<Vec<f64>>,
    /// The simulation's angles at the snapshots (deg), unrounded.
    pub exact: Vec<Vec<f64>>,
    /// True time fraction of each phase-I length `L_1 = 0 .. L` (the pattern at every step),
    /// and last the fraction of steps in no steady pattern (a transient caught at a step).
    pub fractions: Vec<f64>,
    /// Changes of steady pattern seen from step to step.
    pub changes: u64,
}

impl Outcome {
    /// No snapshot yet, room for `snapshots + 1` of `n` cylinders.
    pub fn empty(n: usize, snapshots: usize) -> Self {
        Outcome {
            t: Vec::with_capacity(snapshots + 1),
            measured: vec![Vec::with_capacity(snapshots + 1); n],
            exact: vec![Vec::with_capacity(snapshots + 1); n],
            fractions: vec![0.0; n + 2],
            changes: 0,
        }
    }

    /// Snapshot `k` of `setup`'s camera: reduced `angles` in degrees, and rounded to its
    /// resolution.
    pub fn record(&mut self, setup: &Setup, angles: &[f64], k: usize) {
        self.t.push(k as f64 * setup.snapshot);
        for (i, th) in angles.iter().enumerate() {
            let d = setup.scales.radians(*th).to_degrees();
            self.exact[i].push(d);
            self.measured[i].push((d / setup.resolution).round() * setup.resolution);
        }
    }
}

/// Why an experiment could not be simulated.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExperimentError {
    /// A parameter was refused.
    #[error(transparent)]
    Param(#[from] rollchain::ParamError),
    /// A step failed (the time is reduced).
    #[error(transparent)]
    Step(#[from] StepError),
    /// The analysis of the filmed angles failed.
    #[error(transparent)]
    Analysis(#[from] analysis::AnalysisError),
    /// The oracle had no finite value for the chain's patterns.
    #[error("{0}")]
    Oracle(String),
    /// The quasi-static chain met a push with no steady pattern
    /// ([`crate::experiment::quasi_static`]).
    #[error(
        "push N_0 = {push:.4e} m g at t = {time:.3} s: no steady pattern (the chain lifts off)"
    )]
    NoPattern {
        /// The push (m g).
        push: f64,
        /// When (s).
        time: f64,
    },
    /// More cylinders than the largest storage (256).
    #[error("cylinders: {0} (at most 256)")]
    Cylinders(usize),
}

/// The phase-I length of a steady pattern (`+` for `n <= L_1`, then `-, +, ...`, every
/// `|omega'| = 1` within `1e-9`), or `None` in a transient.
pub fn phase1_length(omega: &[f64]) -> Option<usize> {
    let one = |w: f64, s: f64| (w - s).abs() <= 1e-9;
    let l1 = omega.iter().take_while(|&&w| one(w, 1.0)).count();
    let rest_ok = omega[l1..]
        .iter()
        .enumerate()
        .all(|(k, &w)| one(w, if k % 2 == 0 { -1.0 } else { 1.0 }));
    rest_ok.then_some(l1)
}

/// Calls `$f::<CAPACITY, W>(setup, params, ...)` with the smallest storage of 16, 64 or 256
/// cylinders that holds the chain (a chain of `n` cylinders steps the same in any storage of
/// `L >= n`, bit for bit: `tests/length.rs`), and the walls' type that its `mu''` needs.
macro_rules! dispatch {
    ($f:ident, $s:expr $(, $arg:expr)*) => {{
        let s: &Setup = $s;
        let friction = Friction { mu: s.mu, mu_plane: s.mu_plane };
        macro_rules! with_walls {
            ($cap:literal) => {
                if s.mu_wall > 0.0 {
                    $f::<$cap, WallFriction<f64>>(s, Params::with_wall_friction(friction, s.mu_wall)? $(, $arg)*)
                } else {
                    $f::<$cap, _>(s, Params::new(friction)? $(, $arg)*)
                }
            };
        }
        match s.cylinders {
            0..=16 => with_walls!(16),
            17..=64 => with_walls!(64),
            65..=256 => with_walls!(256),
            l => Err(ExperimentError::Cylinders(l)),
        }
    }};
}

/// Simulates `setup` (module docs).
pub fn simulate(setup: &Setup) -> Result<Outcome, ExperimentError> {
    dispatch!(run, setup)
}

fn run<const L: usize, W: Walls<f64>>(
    s: &Setup,
    params: Params<f64, W>,
) -> Result<Outcome, ExperimentError> {
    let sc = s.scales;
    let n = s.cylinders;
    let dt = sc.reduced_time(s.snapshot / s.substeps as f64);
    let mut chain = Chain::<f64, L, Push, W>::new(params, Control::Left, s.drive()?, dt)?
        .with_length(n)?
        .with_stepper(Implicit::<L>::new(8 + 4 * n as u16))
        .with_angles();
    let snapshots = s.snapshots();
    let mut out = Outcome::empty(n, snapshots);
    out.record(s, &chain.angles()[..n], 0);
    let mut last = None;
    for k in 1..=snapshots {
        for _ in 0..s.substeps {
            chain.step()?;
            let p = phase1_length(&chain.omega()[..n]);
            out.fractions[p.unwrap_or(n + 1)] += 1.0;
            if p.is_some() && last.is_some() && p != last {
                out.changes += 1;
            }
            if p.is_some() {
                last = p;
            }
        }
        out.record(s, &chain.angles()[..n], k);
    }
    let total = (snapshots * s.substeps) as f64;
    out.fractions.iter_mut().for_each(|f| *f /= total);
    Ok(out)
}

/// The measured angles as the series that [`analysis::analyze`] takes.
pub fn series(setup: &Setup, out: &Outcome) -> Series {
    Series {
        interval: setup.snapshot,
        theta: out.measured.clone(),
    }
}

/// The analysis of the measured angles ([`options`]).
pub fn analyse(setup: &Setup, out: &Outcome) -> Result<Report, analysis::AnalysisError> {
    analysis::analyze(&series(setup, out), &options(setup))
}

/// The analysis options of a set-up's records: lag 1, 20 autocorrelation lags, `omega_p` in
/// deg/s.
pub fn options(setup: &Setup) -> analysis::Options {
    analysis::Options {
        lag: 1,
        max_lag: 20,
        omega_p: setup.omega_p(),
    }
}

/// A measured transition: the push jumps from `from` to `to` (units of m g) on a chain in the
/// steady pattern of `from`; `duration` is the reduced time until the chain is in a steady
/// pattern again (located to `dt' = 1`), `l1` the phase-I lengths before and after.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transition {
    /// Push before (m g).
    pub from: f64,
    /// Push after (m g).
    pub to: f64,
    /// Phase-I lengths before and after.
    pub l1: (usize, usize),
    /// `T'_trans` (reduced time).
    pub duration: f64,
}

/// `T'_trans` between the push's extremes ([`crate::experiment::push::PushModel::extremes`]: the log-normal's
/// `N_g exp(+-2 s)`, the Gaussian's `N (1 +- 2 r)`, the telegraph's levels), both ways (steps
/// of `dt' = 1`, at most `1e6`); none for a constant push.
pub fn transitions(setup: &Setup) -> Result<Vec<Transition>, ExperimentError> {
    match setup.push_model.extremes(setup.push()) {
        Some(ends) => dispatch!(transitions_of, setup, ends),
        None => Ok(Vec::new()),
    }
}

fn transitions_of<const L: usize, W: Walls<f64>>(
    s: &Setup,
    params: Params<f64, W>,
    (lo, hi): (f64, f64),
) -> Result<Vec<Transition>, ExperimentError> {
    let n = s.cylinders;
    let model = |c: f64| {
        rollchain::Model::<f64, rollchain::Constant<f64>, W>::new(
            params,
            Control::Left,
            rollchain::Constant::new(c)?,
            1.0,
        )
    };
    let settle = |m: &rollchain::Model<f64, rollchain::Constant<f64>, W>,
                  st: &mut rollchain::State<
        f64,
        L,
        rollchain::NoAngles,
        Implicit<L>,
        rollchain::Runtime,
    >|
     -> Result<(Option<usize>, f64), ExperimentError> {
        for step in 1..=1_000_000u64 {
            m.step(st)?;
            if let Some(l1) = phase1_length(&st.omega()[..n]) {
                return Ok((Some(l1), step as f64));
            }
        }
        Ok((None, f64::INFINITY))
    };
    let mut out = Vec::new();
    for (a, b) in [(lo, hi), (hi, lo)] {
        let mut st = rollchain::State::<f64, L>::new()
            .with_length(n)?
            .with_stepper(Implicit::<L>::new(8 + 4 * n as u16));
        let (before, _) = settle(&model(a)?, &mut st)?;
        let (after, duration) = settle(&model(b)?, &mut st)?;
        out.push(Transition {
            from: a,
            to: b,
            l1: (before.unwrap_or(n + 1), after.unwrap_or(n + 1)),
            duration,
        });
    }
    Ok(out)
}
