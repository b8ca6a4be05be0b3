//! Typed errors. Every error names the offending parameter, contact or cylinder and the value.
//! Values are reported as `f64` (exact for `f32` inputs).

use core::fmt;

/// What is wrong with a parameter value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ParamProblem {
    /// NaN or infinite.
    NotFinite,
    /// Below zero where only non-negative values are physical.
    Negative,
    /// Zero or below where only positive values make sense (time step, SI scales).
    NotPositive,
    /// `mu_k * mu_plane >= 1`: the force recurrence's denominator `1 - mu_k mu'` would vanish
    /// or change sign, the force solve is singular (the chain can jam).
    Singular,
    /// Times of a piecewise-linear table are not strictly increasing.
    NotIncreasing,
    /// A chain length outside `1..=capacity` (the chain's storage `L`).
    OutsideCapacity {
        /// The capacity `L`.
        capacity: usize,
    },
    /// A non-zero value for a slot past the chain's length.
    PastLength {
        /// The chain's number of cylinders.
        cylinders: usize,
    },
}

/// A rejected parameter: its name, its value and the problem.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamError {
    /// Name of the parameter as in the API (`"mu"`, `"mu_plane"`, `"mu_wall * mu_plane"`, ...).
    pub name: &'static str,
    /// Index into an array parameter (initial `omega`, a table row), if any.
    pub index: Option<usize>,
    /// The rejected value.
    pub value: f64,
    /// What is wrong with it.
    pub problem: ParamProblem,
}

impl ParamError {
    pub(crate) const fn new(name: &'static str, value: f64, problem: ParamProblem) -> Self {
        Self {
            name,
            index: None,
            value,
            problem,
        }
    }
    pub(crate) const fn at(mut self, index: usize) -> Self {
        self.index = Some(index);
        self
    }
}

/// A value as a message shows it: plain decimals between `1e-4` and `1e15`, scientific
/// notation outside (so `1e300` is not printed as a 301-digit integer); both are shortest
/// round-trip forms.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.0.abs();
        if a == 0.0 || !a.is_finite() || (1e-4..1e15).contains(&a) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "parameter `{}`", self.name)?;
        if let Some(i) = self.index {
            write!(f, "[{i}]")?;
        }
        write!(f, " = {} ", Num(self.value))?;
        f.write_str(match self.problem {
            ParamProblem::NotFinite => "is not finite",
            ParamProblem::Negative => "is negative",
            ParamProblem::NotPositive => "must be positive",
            ParamProblem::Singular => {
                "must be below 1: the force recurrence's denominator 1 - mu_k mu' must stay positive"
            }
            ParamProblem::NotIncreasing => "is not above the previous time of the table",
            ParamProblem::OutsideCapacity { capacity } => {
                return write!(f, "must be between 1 and the capacity {capacity}");
            }
            ParamProblem::PastLength { cylinders } => {
                return write!(f, "must be 0: the chain has {cylinders} cylinders");
            }
        })
    }
}

impl core::error::Error for ParamError {}

/// A quantity of a step that came out NaN or infinite ([`StepError::NotFinite`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Quantity {
    /// The compression `C(t')` the schedule gave.
    Compression,
    /// A normal force `N_k` (index: contact `k = 0..=L`).
    Normal,
    /// A tangential force `T_k` (index: contact `k = 0..=L`).
    Tangential,
    /// A plane reaction `R_i` (index: cylinder `i`).
    Reaction,
    /// A plane tangential force `S_i` (index: cylinder `i`).
    Plane,
    /// An acceleration `d omega'_i / d t'` (index: cylinder `i`).
    Accel,
    /// A new angular velocity `omega'_i` (index: cylinder `i`).
    Omega,
    /// A new angle `theta'_i` (index: cylinder `i`).
    Theta,
    /// The new time `t' + dt'` (or the step count overflows).
    Time,
}

/// A force solve that is physically inadmissible. The chain's state is left exactly as it was.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum StepError {
    /// A normal force `N_k` (contact `k = 0..=L`, `0` and `L` are the walls) is negative:
    /// the chain would open at that contact.
    ChainOpens {
        /// Contact index `k` (0 = left wall, L = right wall).
        contact: usize,
        /// `N_k` in units of m g.
        normal: f64,
        /// Reduced time `t'` at the start of the step.
        time: f64,
    },
    /// A plane reaction `R_i` (cylinder `i = 1..=L`) is negative: the cylinder would lift off.
    LiftsOff {
        /// Cylinder index `i`, 1-based as in the paper.
        cylinder: usize,
        /// `R_i` in units of m g.
        reaction: f64,
        /// Reduced time `t'` at the start of the step.
        time: f64,
    },
    /// The sign ansatz made a plane reaction `R_i` negative while the stick-capturing
    /// ([`crate::Implicit`]) forces at the same state are admissible: the chattering tangential
    /// force `+-mu N` of a contact that should stick is an artefact of the explicit scheme, not
    /// physics. Use the implicit stepper for this scene.
    ChatterLiftOff {
        /// Cylinder index `i`, 1-based.
        cylinder: usize,
        /// The sign ansatz's `R_i` (units of m g).
        reaction: f64,
        /// Reduced time `t'` at the start of the step.
        time: f64,
    },
    /// The implicit stepper's contact-state iteration did not settle.
    NoConvergence {
        /// Solves tried.
        iterations: u32,
        /// Reduced time `t'` at the start of the step.
        time: f64,
    },
    /// The implicit stepper's linear solve met a zero pivot for the contact states tried
    /// (e.g. `mu' = 1` with a stuck neighbour, or `mu = 1` with a sliding contact beside a stuck
    /// plane contact).
    Degenerate {
        /// Cylinder index `i`, 1-based, where the pivot vanished.
        cylinder: usize,
        /// Reduced time `t'` at the start of the step.
        time: f64,
    },
    /// The explicit regularised step would be unstable: `dt` exceeds the stability bound
    /// `eps / max_i (2 mu N_{i-1} + 2 mu N_i + mu' R_i)` at this state.
    Unstable {
        /// The time step `dt'`.
        dt: f64,
        /// The bound at this state.
        limit: f64,
        /// Reduced time `t'` at the start of the step.
        time: f64,
    },
    /// The implicit regularised step's Newton iteration did not converge.
    NewtonFails {
        /// Iterations tried.
        iterations: u32,
        /// Reduced time `t'` at the start of the step.
        time: f64,
    },
    /// A force, the compression, the new angular velocity, a new angle or the new time is NaN
    /// or infinite.
    NotFinite {
        /// Which quantity.
        quantity: Quantity,
        /// Contact `k = 0..=L` for [`Quantity::Normal`] and [`Quantity::Tangential`],
        /// cylinder `i = 1..=L` (1-based, as in the paper) for the per-cylinder quantities, 0
        /// where no index applies ([`Quantity::Compression`], [`Quantity::Time`]).
        index: usize,
        /// Reduced time `t'` at the start of the step.
        time: f64,
    },
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            StepError::ChainOpens {
                contact,
                normal,
                time,
            } => write!(
                f,
                "inadmissible at t' = {}: normal force N_{contact} = {} < 0 (the chain opens)",
                Num(time),
                Num(normal)
            ),
            StepError::LiftsOff {
                cylinder,
                reaction,
                time,
            } => write!(
                f,
                "inadmissible at t' = {}: plane reaction R_{cylinder} = {} < 0 (cylinder {cylinder} lifts off)",
                Num(time),
                Num(reaction)
            ),
            StepError::ChatterLiftOff {
                cylinder,
                reaction,
                time,
            } => write!(
                f,
                "sign-ansatz chatter at t' = {}: plane reaction R_{cylinder} = {} < 0, although the sticking forces are admissible (use the implicit stepper)",
                Num(time),
                Num(reaction)
            ),
            StepError::NoConvergence { iterations, time } => write!(
                f,
                "implicit step at t' = {}: contact states did not settle in {iterations} solves",
                Num(time)
            ),
            StepError::Degenerate { cylinder, time } => write!(
                f,
                "implicit step at t' = {}: the stuck-contact solve is singular at cylinder {cylinder} (zero pivot 1 - mu_k mu': mu' = 1, or mu = 1 beside a stuck plane contact)",
                Num(time)
            ),
            StepError::Unstable { dt, limit, time } => write!(
                f,
                "explicit regularised step at t' = {}: dt = {} exceeds the stability bound {}",
                Num(time),
                Num(dt),
                Num(limit)
            ),
            StepError::NewtonFails { iterations, time } => write!(
                f,
                "implicit regularised step at t' = {}: Newton did not converge in {iterations} iterations",
                Num(time)
            ),
            StepError::NotFinite {
                quantity,
                index,
                time,
            } => {
                write!(f, "non-finite ")?;
                let k = index;
                match quantity {
                    Quantity::Compression => write!(f, "compression")?,
                    Quantity::Normal => write!(f, "normal force N_{k} (contact {k})")?,
                    Quantity::Tangential => write!(f, "tangential force T_{k} (contact {k})")?,
                    Quantity::Reaction => write!(f, "plane reaction R_{k} of cylinder {k}")?,
                    Quantity::Plane => write!(f, "plane force S_{k} of cylinder {k}")?,
                    Quantity::Accel => write!(f, "acceleration of cylinder {k}")?,
                    Quantity::Omega => write!(f, "omega' of cylinder {k}")?,
                    Quantity::Theta => write!(f, "angle theta' of cylinder {k}")?,
                    Quantity::Time => write!(f, "time")?,
                }
                write!(f, " in the step from t' = {}", Num(time))
            }
        }
    }
}

impl core::error::Error for StepError {}
