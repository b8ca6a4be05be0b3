//! The state of one chain: what a step changes, apart from the [`crate::Model`] it reads.
//!
//! * `omega'_i = omega_i R / v_p`, the `L` reduced angular velocities (index `i - 1`);
//! * the reduced angles `theta'_i = integral of omega'_i dt'` when [`Angles`] is chosen
//!   (radians: multiply by `v_p^2 / (g R)`, see [`crate::SiScales`]);
//! * the step count `n` (the time `t' = n dt'` is derived from it, so it never accumulates
//!   round-off);
//! * the stepper's own state (the implicit stepper's contact states; nothing for the others).
//!
//! Many states can be stepped over one model (an ensemble): [`crate::Model::step`].

use crate::error::{ParamError, ParamProblem};
use crate::float::Float;
use crate::length::{Fixed, Length, Runtime};
use crate::params::finite;
use crate::rotation::{Angles, NoAngles, Rotation};
use crate::sign::Sign;
use crate::stepper::Stepper;

/// The state of a chain of `L >= 1` cylinders (`L = 0` does not compile):
///
/// ```compile_fail
/// let _ = rollchain::State::<f64, 0>::new();
/// ```
///
/// * `A`: angle keeping ([`NoAngles`] by default, or [`Angles`]);
/// * `M`: stepper with its state ([`Sign`] by default, [`crate::Implicit`],
///   [`crate::Regularized`]);
/// * `N`: the number of cylinders, the capacity `L` ([`Fixed`], zero-sized, by default) or
///   chosen at run time within it ([`Runtime`], see [`State::with_length`]).
#[derive(Clone, Debug)]
pub struct State<
    F: Float,
    const L: usize,
    A: Rotation<F, L> = NoAngles,
    M: Stepper<F, L> = Sign,
    N: Length = Fixed,
> {
    pub(crate) omega: [F; L],
    pub(crate) angles: A,
    pub(crate) steps: u64,
    pub(crate) stepper: M,
    pub(crate) len: N,
    pub(crate) scratch: Scratch<F, L, M::Work>,
}

/// What a step writes before it reads, kept with the state so that no step clears it: a copy
/// of the old `omega'` (first `n` slots, for chains longer than the model's register copy)
/// and the stepper's work space ([`Stepper::Work`]). Its contents between steps mean nothing.
#[derive(Clone)]
pub(crate) struct Scratch<F, const L: usize, W> {
    pub(crate) old: [F; L],
    pub(crate) stepper: W,
}

impl<F: Float, const L: usize, W> Scratch<F, L, W> {
    fn new(stepper: W) -> Self {
        Self {
            old: [F::ZERO; L],
            stepper,
        }
    }
}

impl<F, const L: usize, W> core::fmt::Debug for Scratch<F, L, W> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("Scratch { .. }")
    }
}

impl<F: Float, const L: usize> State<F, L, NoAngles, Sign> {
    const NONEMPTY: () = assert!(L > 0, "a chain needs at least one cylinder (L >= 1)");

    /// At rest (`omega' = 0`) at step 0, without angles, with the sign stepper.
    pub fn new() -> Self {
        #[allow(clippy::let_unit_value)]
        let () = Self::NONEMPTY;
        State {
            omega: [F::ZERO; L],
            angles: NoAngles,
            steps: 0,
            stepper: Sign,
            len: Fixed,
            scratch: Scratch::new(<Sign as Stepper<F, L>>::work()),
        }
    }

    /// The same state as a chain of `n` cylinders, `1 <= n <= L`, in the storage of `L`
    /// (the slots past `n` are set to zero and stay zero). It steps bit for bit like a
    /// `State<F, n>`, given the same stepper (for [`crate::Implicit`], the same iteration
    /// budget: `Implicit::new(8 + 4 n)` is the default of length `n`). Call it before
    /// [`State::with_angles`] and [`State::with_stepper`].
    ///
    /// ```
    /// let s = rollchain::State::<f64, 256>::new().with_length(16)?;
    /// assert_eq!(s.cylinders(), 16);
    /// assert!(rollchain::State::<f64, 256>::new().with_length(257).is_err());
    /// # Ok::<(), rollchain::ParamError>(())
    /// ```
    pub fn with_length(self, n: usize) -> Result<State<F, L, NoAngles, Sign, Runtime>, ParamError> {
        if n == 0 || n > L {
            let problem = ParamProblem::OutsideCapacity { capacity: L };
            return Err(ParamError::new("cylinders", n as f64, problem));
        }
        let mut omega = self.omega;
        for w in omega.iter_mut().skip(n) {
            *w = F::ZERO;
        }
        Ok(State {
            omega,
            angles: NoAngles,
            steps: self.steps,
            stepper: Sign,
            len: Runtime::new(n),
            scratch: self.scratch,
        })
    }
}

impl<F: Float, const L: usize> Default for State<F, L, NoAngles, Sign> {
    fn default() -> Self {
        Self::new()
    }
}

impl<F: Float, const L: usize, M: Stepper<F, L>, N: Length> State<F, L, NoAngles, M, N> {
    /// Keep the rotation angles from now on (starting at zero).
    pub fn with_angles(self) -> State<F, L, Angles<F, L>, M, N> {
        let State {
            omega,
            steps,
            stepper,
            len,
            scratch,
            ..
        } = self;
        let angles = Angles::start();
        State {
            omega,
            angles,
            steps,
            stepper,
            len,
            scratch,
        }
    }
}

impl<F: Float, const L: usize, A: Rotation<F, L>, N: Length> State<F, L, A, Sign, N> {
    /// Use another stepper from now on (e.g. [`crate::Implicit`]).
    pub fn with_stepper<M: Stepper<F, L>>(self, stepper: M) -> State<F, L, A, M, N> {
        let State {
            omega,
            angles,
            steps,
            len,
            ..
        } = self;
        State {
            omega,
            angles,
            steps,
            stepper,
            len,
            scratch: Scratch::new(M::work()),
        }
    }
}

impl<F: Float, const L: usize, M: Stepper<F, L>, N: Length> State<F, L, Angles<F, L>, M, N> {
    /// Reduced rotation angles `theta'_i` (index `i - 1`), compensated sum.
    pub fn angles(&self) -> [F; L] {
        self.angles.values()
    }
}

impl<F: Float, const L: usize, A: Rotation<F, L>, M: Stepper<F, L>, N: Length>
    State<F, L, A, M, N>
{
    /// Sets the reduced angular velocities (index `i - 1`); each must be finite, and zero past
    /// the chain's length ([`State::cylinders`]). On error the state is unchanged.
    pub fn set_omega(&mut self, omega: [F; L]) -> Result<(), ParamError> {
        let n = self.cylinders();
        for (j, &w) in omega.iter().enumerate() {
            finite("omega", w).map_err(|e| e.at(j + 1))?;
            if j >= n && w != F::ZERO {
                let problem = ParamProblem::PastLength { cylinders: n };
                return Err(ParamError::new("omega", w.to_f64(), problem).at(j + 1));
            }
        }
        self.omega = omega;
        Ok(())
    }

    /// Builder form of [`State::set_omega`].
    pub fn with_omega(mut self, omega: [F; L]) -> Result<Self, ParamError> {
        self.set_omega(omega)?;
        Ok(self)
    }

    /// Reduced angular velocities `omega'_i` (index `i - 1`; zero past the chain's length).
    pub fn omega(&self) -> &[F; L] {
        &self.omega
    }
    /// The number of cylinders `n`, `1 <= n <= L` (`L` unless made by [`State::with_length`]).
    pub fn cylinders(&self) -> usize {
        self.len.get::<L>()
    }
    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }
    /// The stepper (with its state, e.g. the implicit stepper's contact states).
    pub fn stepper(&self) -> &M {
        &self.stepper
    }
    /// The stepper's work space ([`Stepper::Work`]; e.g. [`crate::ImplicitWork::solves`]).
    pub fn work(&self) -> &M::Work {
        &self.scratch.stepper
    }
    /// Discards what the work space keeps from one step to the next (the stick-capturing
    /// step's sweep, reused while the contact states hold): the next step computes everything
    /// anew, to the same bits.
    pub fn reset_work(&mut self) {
        self.scratch.stepper = M::work();
    }
}
