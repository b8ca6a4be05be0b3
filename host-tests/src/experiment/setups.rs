//! The paper's experiments (Secs. II and IV), simulated in SI units over their whole duration
//! with the stick-capturing stepper, measured as the camera measures them, and analysed as
//! Sec. IV analyses them ([`crate::experiment::analysis`]).
//!
//! Model (every choice stated; reduced units are those of [`rollchain::SiScales`]):
//!
//! * The left end is a block of mass `M_b` dragged by the plane: it slides on the plane, so it
//!   pushes cylinder 1 with `N_0 = mu_b M_b g`, in units of `m g` `N_0 = mu_b M_b / m`, with
//!   `mu_b = 0.45` (cardboard on a metallic plane). The right end is a fixed wall: the control
//!   is `Control::Left`, and the wall takes what the plane's drag adds along the chain.
//! * Friction: `mu = 0.4` between the Plexiglas cylinders, `mu' = 0.3` on the plane (the values
//!   of the paper's simulations, Figs. 7-11), frictionless end faces (`mu'' = 0`).
//! * Fluctuating confinement ([`rollchain::Fluctuating`]): the block's push fluctuates about its
//!   mean with relative standard deviation 0.2 and correlation time `T = 1 s`. Why: the paper
//!   blames imperfect shapes, whose contact geometry changes as the plane moves by a roughness
//!   length (tens of micrometres at 75 um/s: about a second); Fig. 13 shows no correlation of
//!   `Delta Theta` from one snapshot (9 s) on, so `T` is well below 9 s; and `sigma / mean =
//!   0.2` keeps the push positive (a block cannot pull; the knots' 1.22 sigma puts zero 4
//!   standard deviations away) while it moves phase I's length over several cylinders.
//! * Measurement: angles at every snapshot, rounded to the camera's resolution (1 deg, 0.4 deg
//!   for Fig. 12), in degrees against seconds.
//! * Stepping: the implicit stepper, exact under this piecewise-linear drive at any step, at
//!   `substeps` steps per snapshot; the pattern at every step gives the true time fractions of
//!   each phase-I length `L_1`.

use crate::experiment::analysis::{self, Report, Series};
use rollchain::{Chain, Control, Fluctuating, Implicit, Params, SiScales, StepError};
use rollchain::{Friction, RandomDrive, Rig};

/// One of the paper's set-ups.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Name {
    /// Fig. 2 (and 3): L = 10, 7.5 g block, 6870 s, angles to 1 deg.
    Fig2,
    /// Figs. 12-15: L = 9, 23.8 g block, cylinder 7, angles to 0.4 deg.
    Fig12,
    /// Figs. 16-17: L = 14, v_p = 125 um/s, 7.5 g block.
    Fig16,
}

/// Everything that defines an experiment (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setup {
    /// Which.
    pub name: Name,
    /// Cylinders `L`.
    pub cylinders: usize,
    /// `R`, `m`, `g`, `v_p`.
    pub scales: SiScales<f64>,
    /// Run length (s).
    pub duration: f64,
    /// Time between snapshots `delta t` (s).
    pub snapshot: f64,
    /// Angle resolution of the camera (deg).
    pub resolution: f64,
    /// Block mass `M_b` (kg).
    pub block_mass: f64,
    /// Block-plane friction `mu_b`.
    pub block_friction: f64,
    /// Cylinder-cylinder friction `mu`.
    pub mu: f64,
    /// Cylinder-plane friction `mu'`.
    pub mu_plane: f64,
    /// Log standard deviation `s` of the push ([`LogNormalPush`]).
    pub noise: f64,
    /// Correlation time of the push (s).
    pub correlation_time: f64,
    /// Seed of the drive.
    pub seed: u64,
    /// Steps per snapshot.
    pub substeps: usize,
    /// The cylinder of the one-cylinder figures (1-based).
    pub cylinder: usize,
}

impl Setup {
    /// The paper's set-up `name` (module docs).
    pub fn of(name: Name) -> Self {
        let paper = SiScales::EXPERIMENT;
        let base = Setup {
            name,
            cylinders: 10,
            scales: paper,
            duration: 6870.0,
            snapshot: 9.0,
            resolution: 1.0,
            block_mass: 7.5e-3,
            block_friction: 0.3,
            mu: 0.4,
            mu_plane: 0.3,
            noise: 0.8,
            correlation_time: 1.0,
            seed: 2000,
            substeps: 9,
            cylinder: 10,
        };
        match name {
            Name::Fig2 => base,
            Name::Fig12 => Setup {
                cylinders: 9,
                block_mass: 23.8e-3,
                resolution: 0.4,
                cylinder: 7,
                ..base
            },
            Name::Fig16 => Setup {
                cylinders: 14,
                scales: SiScales::new(Rig {
                    radius: 12.5e-3,
                    mass: 56.1e-3,
                    gravity: 9.81,
                    plane_speed: 125e-6,
                })
                .expect("positive scales"),
                cylinder: 14,
                ..base
            },
        }
    }

    /// The block's mean push `N_0 = mu_b M_b / m` (units of m g).
    pub fn push(&self) -> f64 {
        self.block_friction * self.block_mass / self.scales.mass()
    }

    /// Rolling angular velocity `omega_p = v_p / R` (deg/s).
    pub fn omega_p(&self) -> f64 {
        self.scales.rad_per_second(1.0).to_degrees()
    }
}

/// The block's fluctuating push: log-normal knots `N_k = N_g exp(s z_k)` (`z_k` the standard
/// normal numbers of [`Fluctuating`]'s knots, the same seed, spacing and phase; `N_g` the
/// geometric mean), linear between them, so the push stays positive however large `s`, and a
/// relative change moves phase I's length evenly (its length is linear in `ln N_0`, Eq. (14)).
/// It says where it is linear, so the implicit stepper steps it exactly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LogNormalPush {
    knots: Fluctuating<f64>,
    geometric_mean: f64,
    s: f64,
}

impl LogNormalPush {
    /// Mean push `mean` (m g), log standard deviation `s`, correlation time `t` (reduced) of
    /// the underlying knots (spacing `4 t / 3`), `seed`.
    pub fn new(mean: f64, s: f64, t: f64, seed: u64) -> Result<Self, rollchain::ParamError> {
        let knots = Fluctuating::new(RandomDrive {
            mean: 0.0,
            sigma: 1.0 / 1.5f64.sqrt(),
            correlation_time: t,
            seed,
        })?;
        Ok(Self {
            knots,
            geometric_mean: mean * (-0.5 * s * s).exp(),
            s,
        })
    }
    fn value(&self, k: i64) -> f64 {
        self.geometric_mean * (self.s * self.knots.knot(k)).exp()
    }
    /// `(k, u)`: the knot interval of `t` and the fraction in it.
    fn locate(&self, t: f64) -> (i64, f64) {
        let x = (t - self.knots.knot_time(0)) / self.knots.knot_spacing();
        let k = x.floor();
        (k as i64, x - k)
    }
}

impl rollchain::Compression<f64> for LogNormalPush {
    fn at(&self, t: f64) -> f64 {
        let (k, u) = self.locate(t);
        let (a, b) = (self.value(k), self.value(k + 1));
        a + (b - a) * u
    }
    fn mean_over(&self, t0: f64, t1: f64) -> f64 {
        if t1 <= t0 || t1.is_nan() {
            return self.at(t0);
        }
        let (k0, _) = self.locate(t0);
        let (mut t, mut c, mut sum) = (t0, self.at(t0), 0.0);
        let mut k = k0 + 1;
        while self.knots.knot_time(k) < t1 {
            let (tk, ck) = (self.knots.knot_time(k), self.value(k));
            sum += 0.5 * (c + ck) * (tk - t);
            (t, c) = (tk, ck);
            k += 1;
        }
        sum += 0.5 * (c + self.at(t1)) * (t1 - t);
        sum / (t1 - t0)
    }
    fn linear_until(&self, t: f64) -> Option<f64> {
        let (k, _) = self.locate(t);
        let next = self.knots.knot_time(k + 1);
        Some(if next > t {
            next
        } else {
            self.knots.knot_time(k + 2)
        })
    }
}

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
    /// No kernel instance for this length.
    #[error("cylinders: {0} (the experiments have 9, 10 or 14)")]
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

/// Simulates `setup` (module docs).
pub fn simulate(setup: &Setup) -> Result<Outcome, ExperimentError> {
    match setup.cylinders {
        9 => run::<9>(setup),
        10 => run::<10>(setup),
        14 => run::<14>(setup),
        l => Err(ExperimentError::Cylinders(l)),
    }
}

fn run<const L: usize>(s: &Setup) -> Result<Outcome, ExperimentError> {
    let sc = s.scales;
    let mean = s.push();
    let drive = LogNormalPush::new(mean, s.noise, sc.reduced_time(s.correlation_time), s.seed)?;
    let dt = sc.reduced_time(s.snapshot / s.substeps as f64);
    let params = Params::new(Friction {
        mu: s.mu,
        mu_plane: s.mu_plane,
    })?;
    let mut chain = Chain::<f64, L, _>::new(params, Control::Left, drive, dt)?
        .with_stepper(Implicit::<L>::default())
        .with_angles();
    let snapshots = (s.duration / s.snapshot).round() as usize;
    let deg = |th: f64| sc.radians(th).to_degrees();
    let mut out = Outcome {
        t: Vec::with_capacity(snapshots + 1),
        measured: vec![Vec::with_capacity(snapshots + 1); L],
        exact: vec![Vec::with_capacity(snapshots + 1); L],
        fractions: vec![0.0; L + 2],
        changes: 0,
    };
    let record = |chain: &Chain<f64, L, _, _, _, _>, k: usize, out: &mut Outcome| {
        out.t.push(k as f64 * s.snapshot);
        for (i, th) in chain.angles().iter().enumerate() {
            let d = deg(*th);
            out.exact[i].push(d);
            out.measured[i].push((d / s.resolution).round() * s.resolution);
        }
    };
    record(&chain, 0, &mut out);
    let mut last = None;
    for k in 1..=snapshots {
        for _ in 0..s.substeps {
            chain.step()?;
            let p = phase1_length(chain.omega());
            out.fractions[p.unwrap_or(L + 1)] += 1.0;
            if p.is_some() && last.is_some() && p != last {
                out.changes += 1;
            }
            if p.is_some() {
                last = p;
            }
        }
        record(&chain, k, &mut out);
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

/// The analysis of the measured angles (lag 1, 20 autocorrelation lags, `omega_p` in deg/s).
pub fn analyse(setup: &Setup, out: &Outcome) -> Result<Report, analysis::AnalysisError> {
    let opt = analysis::Options {
        lag: 1,
        max_lag: 20,
        omega_p: setup.omega_p(),
    };
    analysis::analyze(&series(setup, out), &opt)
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

/// `T'_trans` between the drive's two-sigma extremes `N_g exp(+-2 s)`, both ways (steps of
/// `dt' = 1`, at most `1e6`).
pub fn transitions(setup: &Setup) -> Result<Vec<Transition>, ExperimentError> {
    match setup.cylinders {
        9 => transitions_of::<9>(setup),
        10 => transitions_of::<10>(setup),
        14 => transitions_of::<14>(setup),
        l => Err(ExperimentError::Cylinders(l)),
    }
}

fn transitions_of<const L: usize>(s: &Setup) -> Result<Vec<Transition>, ExperimentError> {
    let params = Params::new(Friction {
        mu: s.mu,
        mu_plane: s.mu_plane,
    })?;
    let g = s.push() * (-0.5 * s.noise * s.noise).exp();
    let (lo, hi) = (g * (-2.0 * s.noise).exp(), g * (2.0 * s.noise).exp());
    let model =
        |c: f64| rollchain::Model::new(params, Control::Left, rollchain::Constant::new(c)?, 1.0);
    let settle = |m: &rollchain::Model<f64, rollchain::Constant<f64>>,
                  st: &mut rollchain::State<f64, L, rollchain::NoAngles, Implicit<L>>|
     -> Result<(Option<usize>, f64), ExperimentError> {
        for n in 1..=1_000_000u64 {
            m.step(st)?;
            if let Some(l1) = phase1_length(st.omega()) {
                return Ok((Some(l1), n as f64));
            }
        }
        Ok((None, f64::INFINITY))
    };
    let mut out = Vec::new();
    for (a, b) in [(lo, hi), (hi, lo)] {
        let mut st = rollchain::State::<f64, L>::new().with_stepper(Implicit::<L>::default());
        let (before, _) = settle(&model(a)?, &mut st)?;
        let (after, duration) = settle(&model(b)?, &mut st)?;
        out.push(Transition {
            from: a,
            to: b,
            l1: (before.unwrap_or(L + 1), after.unwrap_or(L + 1)),
            duration,
        });
    }
    Ok(out)
}
