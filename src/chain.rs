//! The chain: a [`Model`] (coefficients, control, schedule, time step) and the [`State`] it
//! steps (angular velocities `omega'` in units of `v_p / R`, optional angles, step count,
//! the stepper's state), with the paper's explicit step (Sec. III C) by default.
//!
//! The time `t' = n dt'` is derived from the step count, so it never accumulates round-off.

use crate::drives::{Compression, Constant};
use crate::error::{ParamError, StepError};
use crate::float::Float;
use crate::forces::Forces;
use crate::length::{Fixed, Length, Runtime};
use crate::model::Model;
use crate::params::{Control, Frictionless, Params, Walls};
use crate::rotation::{Angles, NoAngles, Rotation};
use crate::sign::Sign;
use crate::state::State;
use crate::stepper::Stepper;

/// A confined chain of `L >= 1` cylinders. `L = 0` does not compile:
///
/// ```compile_fail
/// use rollchain::{Chain, Constant, Control, Friction, Params};
/// let p = Params::new(Friction { mu: 0.4, mu_plane: 0.3 }).unwrap();
/// let _ = Chain::<f64, 0>::new(p, Control::Total, Constant::new(1.0).unwrap(), 0.01);
/// ```
///
/// * `F`: `f32` or `f64`;
/// * `S`: compression schedule ([`Constant`] by default);
/// * `W`: wall friction ([`Frictionless`] by default);
/// * `A`: angle keeping ([`NoAngles`] by default, or [`Angles`]);
/// * `M`: stepper ([`Sign`] by default, [`crate::Implicit`], [`crate::Regularized`]);
/// * `N`: the number of cylinders: the capacity `L` ([`Fixed`] by default) or chosen at run
///   time within it ([`Runtime`], [`Chain::with_length`]).
///
/// [`Chain::into_parts`] gives the model and the state, to step many states over one model.
///
/// ```
/// use rollchain::{Chain, Constant, Control, Friction, Params};
/// let params = Params::new(Friction { mu: 0.4, mu_plane: 0.3 })?;
/// let mut chain = Chain::<f64, 2>::new(params, Control::Total, Constant::new(4.0)?, 0.001)?;
/// chain.run(1000)?;
/// // both cylinders spun up at 2 mu' from rest during the first steps
/// assert!(chain.omega()[0] > 0.0);
/// # Ok::<(), Box<dyn core::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct Chain<
    F: Float,
    const L: usize,
    S: Compression<F> = Constant<F>,
    W: Walls<F> = Frictionless,
    A: Rotation<F, L> = NoAngles,
    M: Stepper<F, L> = Sign,
    N: Length = Fixed,
> {
    model: Model<F, S, W>,
    state: State<F, L, A, M, N>,
}

impl<F: Float, const L: usize, S: Compression<F>, W: Walls<F>> Chain<F, L, S, W, NoAngles, Sign> {
    /// A chain at rest (`omega' = 0`) at `t' = 0`. `dt`: reduced time step `dt' > 0`, finite.
    pub fn new(
        params: Params<F, W>,
        control: Control,
        schedule: S,
        dt: F,
    ) -> Result<Self, ParamError> {
        let state = State::new();
        let model = Model::new(params, control, schedule, dt)?;
        Ok(Self { model, state })
    }

    /// The same chain as one of `n` cylinders, `1 <= n <= L`, in the storage of `L`: one
    /// instantiation of capacity `L` then serves every length up to `L` (see
    /// [`State::with_length`]; call it before [`Chain::with_angles`] and
    /// [`Chain::with_stepper`]).
    ///
    /// ```
    /// use rollchain::{Chain, Constant, Control, Friction, Params};
    /// let p = Params::new(Friction { mu: 0.4, mu_plane: 0.3 })?;
    /// let c = Constant::new(1.4)?;
    /// // Fig. 7's chain of four, in the storage of 256
    /// let mut a = Chain::<f64, 256>::new(p, Control::Total, c, 0.01)?.with_length(4)?;
    /// let mut b = Chain::<f64, 4>::new(p, Control::Total, c, 0.01)?;
    /// a.run(1000)?;
    /// b.run(1000)?;
    /// assert_eq!(&a.omega()[..4], b.omega());
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    pub fn with_length(
        self,
        n: usize,
    ) -> Result<Chain<F, L, S, W, NoAngles, Sign, Runtime>, ParamError> {
        let state = self.state.with_length(n)?;
        Ok(Chain {
            model: self.model,
            state,
        })
    }
}

impl<F: Float, const L: usize, S: Compression<F>, W: Walls<F>, M: Stepper<F, L>, N: Length>
    Chain<F, L, S, W, NoAngles, M, N>
{
    /// Keep the rotation angles from now on (starting at zero).
    pub fn with_angles(self) -> Chain<F, L, S, W, Angles<F, L>, M, N> {
        let state = self.state.with_angles();
        Chain {
            model: self.model,
            state,
        }
    }
}

impl<F: Float, const L: usize, S: Compression<F>, W: Walls<F>, A: Rotation<F, L>, N: Length>
    Chain<F, L, S, W, A, Sign, N>
{
    /// Use another stepper from now on (e.g. [`crate::Implicit`]).
    pub fn with_stepper<M: Stepper<F, L>>(self, stepper: M) -> Chain<F, L, S, W, A, M, N> {
        let state = self.state.with_stepper(stepper);
        Chain {
            model: self.model,
            state,
        }
    }
}

impl<F: Float, const L: usize, S: Compression<F>, W: Walls<F>, M: Stepper<F, L>, N: Length>
    Chain<F, L, S, W, Angles<F, L>, M, N>
{
    /// Reduced rotation angles `theta'_i` (index `i - 1`), compensated sum.
    pub fn angles(&self) -> [F; L] {
        self.state.angles()
    }
}

impl<
        F: Float,
        const L: usize,
        S: Compression<F>,
        W: Walls<F>,
        A: Rotation<F, L>,
        M: Stepper<F, L>,
        N: Length,
    > Chain<F, L, S, W, A, M, N>
{
    /// A chain of a model and a state.
    pub fn from_parts(model: Model<F, S, W>, state: State<F, L, A, M, N>) -> Self {
        Self { model, state }
    }
    /// The model and the state.
    #[allow(clippy::type_complexity)] // the chain's own two halves, each named by its type
    pub fn into_parts(self) -> (Model<F, S, W>, State<F, L, A, M, N>) {
        (self.model, self.state)
    }
    /// The model: coefficients, control, schedule, time step.
    pub fn model(&self) -> &Model<F, S, W> {
        &self.model
    }
    /// The state: angular velocities, angles, step count, the stepper's state.
    pub fn state(&self) -> &State<F, L, A, M, N> {
        &self.state
    }

    /// The stepper (with its state, e.g. the implicit stepper's contact states).
    pub fn stepper(&self) -> &M {
        self.state.stepper()
    }
    /// The stepper's work space ([`Stepper::Work`]; e.g. [`crate::ImplicitWork::solves`]).
    pub fn work(&self) -> &M::Work {
        self.state.work()
    }
    /// [`State::reset_work`]: the next step computes everything anew, to the same bits.
    pub fn reset_work(&mut self) {
        self.state.reset_work();
    }

    /// Sets the reduced angular velocities (index `i - 1`); each must be finite. On error the
    /// chain is unchanged.
    pub fn set_omega(&mut self, omega: [F; L]) -> Result<(), ParamError> {
        self.state.set_omega(omega)
    }

    /// Builder form of [`Chain::set_omega`].
    pub fn with_omega(mut self, omega: [F; L]) -> Result<Self, ParamError> {
        self.set_omega(omega)?;
        Ok(self)
    }

    /// Reduced angular velocities `omega'_i = omega_i R / v_p` (index `i - 1`; zero past the
    /// chain's length).
    pub fn omega(&self) -> &[F; L] {
        self.state.omega()
    }
    /// The number of cylinders `n`, `1 <= n <= L` (`L` unless made by [`Chain::with_length`]).
    pub fn cylinders(&self) -> usize {
        self.state.cylinders()
    }
    /// Reduced time `t' = n dt'`.
    pub fn time(&self) -> F {
        self.model.time(&self.state)
    }
    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.state.steps()
    }
    /// Reduced time step `dt'`.
    pub fn dt(&self) -> F {
        self.model.dt()
    }
    /// Friction coefficients.
    pub fn params(&self) -> &Params<F, W> {
        self.model.params()
    }
    /// Confinement control.
    pub fn control(&self) -> Control {
        self.model.control()
    }
    /// Compression schedule.
    pub fn schedule(&self) -> &S {
        self.model.schedule()
    }

    /// The sign ansatz's forces and accelerations at the current state and time, without
    /// stepping ([`Model::forces`]).
    pub fn forces(&self) -> Result<Forces<F, L>, StepError> {
        self.model.forces(&self.state)
    }

    /// One step of the chain's stepper; for [`Sign`] the explicit step of the paper
    /// (Sec. III C): `omega_{n+1} = omega_n + dt f(omega_n, C(t'_n))` with
    /// `T = -mu sgn(v_rel) N`, `sgn(0) = 0`. On error nothing changes.
    #[inline]
    pub fn step(&mut self) -> Result<(), StepError> {
        self.model.step(&mut self.state)
    }

    /// [`Chain::step`], also writing the step's forces into `forces` (left unspecified on
    /// error).
    #[inline]
    pub fn step_observed(&mut self, forces: &mut Forces<F, L>) -> Result<(), StepError> {
        self.model.step_observed(&mut self.state, forces)
    }

    /// `n` steps, stopping at the first error (the state is that before the failed step).
    pub fn run(&mut self, n: u64) -> Result<(), StepError> {
        self.model.run(&mut self.state, n)
    }
}
