//! The stepper contract: what a time-stepping scheme, chosen by type parameter of
//! [`crate::Chain`], sees of the chain for one step ([`StepContext`]) and what it must do
//! ([`Stepper::advance`]). The schemes:
//!
//! * [`crate::Sign`] (default, zero-sized): the paper's explicit sign-ansatz step (Sec. III C),
//!   `omega'_{n+1} = omega'_n + dt f(omega'_n, C(t'_n))` with `T = -mu sgn(v_rel) N`,
//!   `sgn(0) = 0`. It chatters around stuck contacts with an amplitude `~ dt`.
//! * [`crate::Implicit`]: stick-capturing implicit step (Moreau-Jean); stuck contacts hold
//!   exactly.
//! * [`crate::Regularized`]: regularised Coulomb law `T = -mu N reg(v_rel / eps)`, explicit
//!   (with its stability bound) or implicit (backward Euler).

use crate::drives::Compression;
use crate::error::{Quantity, StepError};
use crate::float::Float;
use crate::forces::ForceSink;
use crate::length::{Fixed, Length};
use crate::params::{Control, Params, Update, Walls};
use crate::rotation::Rotation;

/// What a stepper sees of the chain for one step.
#[derive(Debug)]
pub struct StepContext<'a, F: Float, W: Walls<F>, N: Length = Fixed> {
    pub(crate) params: &'a Params<F, W>,
    pub(crate) control: Control,
    pub(crate) update: &'a Update<F>,
    /// Reduced time `t'_n` at the start of the step.
    pub(crate) time: F,
    /// Reduced time step `dt'`.
    pub(crate) dt: F,
    /// The number of cylinders (the chain's length within its capacity).
    pub(crate) len: N,
}

impl<F: Float, W: Walls<F>, N: Length> StepContext<'_, F, W, N> {
    /// The number of cylinders `n` in `1..=L` (the constant `L` for [`Fixed`]).
    #[inline(always)]
    pub(crate) fn n<const L: usize>(&self) -> usize {
        self.len.get::<L>()
    }
}

/// A time-stepping scheme. Implemented by [`crate::Sign`], [`crate::Implicit`] and
/// [`crate::Regularized`]; the context's fields are private to the kernel.
pub trait Stepper<F: Float, const L: usize>: Clone + core::fmt::Debug {
    /// The scheme's name, as the benchmarks and the `rollchain` program's `--stepper` give it.
    const NAME: &'static str;

    /// The scheme's work space: arrays that every step writes, for the `n` cylinders in use,
    /// before it reads them. The [`crate::State`] keeps one, made once by [`Stepper::work`],
    /// so that a step neither clears nor copies storage beyond the chain's length: the cost of
    /// a step is sized by `n`, not by the capacity `L`. Its contents between steps mean
    /// nothing (no result depends on them).
    type Work: Clone + core::fmt::Debug;

    /// A new work space (zeros).
    fn work() -> Self::Work;

    /// Writes the angular velocities at `t'_n + dt` into `new` (which holds a copy of `old` on
    /// entry, in the first `n` slots at least; `work` is the state's work space), advances `angles` by the integral of `omega'` over the step (the trapezoid
    /// [`trapezoid`] for a step with constant acceleration) and reports the step's forces to
    /// `sink`. On error the stepper's own state and `angles` are unchanged (the chain restores
    /// `new`).
    #[allow(clippy::too_many_arguments)] // the step's inputs and outputs, each named
    fn advance<S: Compression<F>, W: Walls<F>, N: Length, A: Rotation<F, L>, K: ForceSink<F, L>>(
        &mut self,
        work: &mut Self::Work,
        ctx: &StepContext<'_, F, W, N>,
        schedule: &S,
        old: &[F; L],
        new: &mut [F; L],
        angles: &mut A,
        sink: &mut K,
    ) -> Result<(), StepError>;
}

/// Advances `angles` over a step of length `dt` with constant acceleration from `old` to `new`
/// by the trapezoid `theta' += dt (old + new) / 2` (its exact integral), or refuses the step
/// ([`StepError::NotFinite`] of [`Quantity::Theta`], dated `time`) if an angle would become
/// NaN or infinite; `angles` are unchanged then. `n <= L`: the chain's length (`StepContext`).
#[inline(always)]
pub fn trapezoid<F: Float, A: Rotation<F, L>, const L: usize>(
    angles: &mut A,
    old: &[F; L],
    new: &[F; L],
    dt: F,
    time: F,
    n: usize,
) -> Result<(), StepError> {
    let half_dt = dt * F::HALF;
    if let Some(cylinder) = angles.first_non_finite(old, new, half_dt, n) {
        return Err(StepError::NotFinite {
            quantity: Quantity::Theta,
            index: cylinder,
            time: time.to_f64(),
        });
    }
    angles.advance(old, new, half_dt, n);
    Ok(())
}
