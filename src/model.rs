//! The model of a chain: everything a step reads and does not change, apart from the
//! [`State`] it advances (as a filter's settings are apart from each channel's state).
//!
//! * `Params`: friction coefficients `mu`, `mu'`, the walls' `mu_w` (dimensionless) and
//!   the force recurrence's tables;
//! * the control (`N_0 + N_L = C` or `N_0 = C`, forces in units of m g) and its schedule
//!   `C(t')`;
//! * the reduced time step `dt' = dt g / v_p` and the explicit update's coefficients scaled
//!   by it.
//!
//! One model steps any number of states ([`Model::step`]): an ensemble of chains that share
//! their coefficients and drive keeps one model and `K` states.

use crate::drives::{Compression, Constant};
use crate::error::{ParamError, Quantity, StepError};
use crate::float::Float;
use crate::forces::{ForceSink, Forces};
use crate::length::Length;
use crate::params::Update;
use crate::params::{positive, Control, Frictionless, Params, Walls};
use crate::recurrence::{solve_checked, SignWork};
use crate::rotation::Rotation;
use crate::state::State;
use crate::stepper::{StepContext, Stepper};

/// Coefficients, control, schedule `S` and time step of a chain ([`crate::Chain`] holds one
/// beside its [`State`]).
///
/// ```
/// use rollchain::{Constant, Control, Friction, Model, Params, State};
/// let params = Params::new(Friction { mu: 0.4, mu_plane: 0.3 })?;
/// let model = Model::new(params, Control::Total, Constant::new(4.0)?, 0.001)?;
/// // two chains of two cylinders over one model, from different starts
/// let mut a = State::<f64, 2>::new();
/// let mut b = State::<f64, 2>::new().with_omega([1.0, -1.0])?;
/// for _ in 0..1000 {
///     model.step(&mut a)?;
///     model.step(&mut b)?;
/// }
/// assert_eq!(model.time(&a), model.time(&b));
/// # Ok::<(), Box<dyn core::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct Model<F: Float, S: Compression<F> = Constant<F>, W: Walls<F> = Frictionless> {
    params: Params<F, W>,
    control: Control,
    schedule: S,
    dt: F,
    update: Update<F>,
}

impl<F: Float, S: Compression<F>, W: Walls<F>> Model<F, S, W> {
    /// `dt`: reduced time step `dt' > 0`, finite.
    pub fn new(
        params: Params<F, W>,
        control: Control,
        schedule: S,
        dt: F,
    ) -> Result<Self, ParamError> {
        let dt = positive("dt", dt)?;
        Ok(Self {
            params,
            control,
            schedule,
            dt,
            update: Update::new(&params, dt),
        })
    }

    /// Reduced time step `dt'`.
    pub fn dt(&self) -> F {
        self.dt
    }
    /// Friction coefficients.
    pub fn params(&self) -> &Params<F, W> {
        &self.params
    }
    /// Confinement control.
    pub fn control(&self) -> Control {
        self.control
    }
    /// Compression schedule.
    pub fn schedule(&self) -> &S {
        &self.schedule
    }
    /// Reduced time `t' = n dt'` of a state after `n` steps.
    pub fn time<const L: usize, A: Rotation<F, L>, M: Stepper<F, L>, N: Length>(
        &self,
        state: &State<F, L, A, M, N>,
    ) -> F {
        F::from_u64(state.steps) * self.dt
    }

    /// What a stepper sees for the step that starts at `time`.
    #[inline(always)]
    fn context<N: Length>(&self, time: F, len: N) -> StepContext<'_, F, W, N> {
        StepContext {
            params: &self.params,
            control: self.control,
            update: &self.update,
            time,
            dt: self.dt,
            len,
        }
    }

    /// The sign ansatz's forces and accelerations at a state and its time, without stepping.
    pub fn forces<const L: usize, A: Rotation<F, L>, M: Stepper<F, L>, N: Length>(
        &self,
        state: &State<F, L, A, M, N>,
    ) -> Result<Forces<F, L>, StepError> {
        let ctx = self.context(self.time(state), state.len);
        let c = self.schedule.at(ctx.time);
        let mut f = Forces::default();
        let mut next = state.omega;
        let mut work = SignWork::new();
        solve_checked(&ctx, c, &state.omega, &mut work, &mut f, &mut next).map(|()| f)
    }

    /// One step of the state's stepper (for [`crate::Sign`], the explicit step of the paper,
    /// Sec. III C). On error the state is unchanged.
    #[inline]
    pub fn step<const L: usize, A: Rotation<F, L>, M: Stepper<F, L>, N: Length>(
        &self,
        state: &mut State<F, L, A, M, N>,
    ) -> Result<(), StepError> {
        self.step_into(&self.schedule, state, &mut ())
    }

    /// [`Model::step`] under the schedule `drive` for this step instead of the model's own
    /// (read at this step's time, as the model's would be): live input, a sample of the
    /// compression per step (a load cell's, `C` in units of m g), without rebuilding the model
    /// and its tables. On error the state is unchanged.
    ///
    /// ```
    /// use rollchain::{Constant, Control, Friction, Model, Params, State};
    /// let params = Params::new(Friction { mu: 0.4, mu_plane: 0.3 })?;
    /// let model = Model::new(params, Control::Total, Constant::new(1.58)?, 0.015)?;
    /// let mut live = State::<f32, 4>::new();
    /// for sample in [1.5, 1.6, 1.55] {
    ///     model.step_with(&mut live, &Constant::new(sample)?)?;
    /// }
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    #[inline]
    pub fn step_with<
        const L: usize,
        A: Rotation<F, L>,
        M: Stepper<F, L>,
        N: Length,
        D: Compression<F>,
    >(
        &self,
        state: &mut State<F, L, A, M, N>,
        drive: &D,
    ) -> Result<(), StepError> {
        self.step_into(drive, state, &mut ())
    }

    /// [`Model::step`], also writing the step's forces into `forces` (left unspecified on
    /// error).
    #[inline]
    pub fn step_observed<const L: usize, A: Rotation<F, L>, M: Stepper<F, L>, N: Length>(
        &self,
        state: &mut State<F, L, A, M, N>,
        forces: &mut Forces<F, L>,
    ) -> Result<(), StepError> {
        self.step_into(&self.schedule, state, forces)
    }

    /// `n` steps, stopping at the first error (the state is that before the failed step).
    pub fn run<const L: usize, A: Rotation<F, L>, M: Stepper<F, L>, N: Length>(
        &self,
        state: &mut State<F, L, A, M, N>,
        n: u64,
    ) -> Result<(), StepError> {
        for _ in 0..n {
            self.step(state)?;
        }
        Ok(())
    }

    /// Chains up to this length keep the new state in a local array (see `step_into`).
    const IN_REGISTERS: usize = 8;

    #[inline(always)]
    fn step_into<
        const L: usize,
        A: Rotation<F, L>,
        M: Stepper<F, L>,
        N: Length,
        K: ForceSink<F, L>,
        D: Compression<F>,
    >(
        &self,
        schedule: &D,
        st: &mut State<F, L, A, M, N>,
        sink: &mut K,
    ) -> Result<(), StepError> {
        let ctx = self.context(self.time(st), st.len);
        self.check_time(st, ctx.time)?;
        // Where the new state is written is a matter of speed only (the arithmetic is the same):
        // a short chain's new state stays in registers and is stored once; a longer one keeps a
        // copy of the first `n` old velocities in the state's scratch and is updated in place
        // (one copy of `n` instead of two of `L`). The stepper advances the angles, and leaves
        // them unchanged on error.
        if L <= Self::IN_REGISTERS {
            let mut next = st.omega;
            st.stepper.advance(
                &mut st.scratch.stepper,
                &ctx,
                schedule,
                &st.omega,
                &mut next,
                &mut st.angles,
                sink,
            )?;
            st.omega = next;
        } else {
            let n = ctx.n::<L>();
            let old = &mut st.scratch.old;
            old[..n].copy_from_slice(&st.omega[..n]);
            let stepped = st.stepper.advance(
                &mut st.scratch.stepper,
                &ctx,
                schedule,
                old,
                &mut st.omega,
                &mut st.angles,
                sink,
            );
            if let Err(e) = stepped {
                st.omega[..n].copy_from_slice(&old[..n]);
                return Err(e);
            }
        }
        st.steps += 1;
        Ok(())
    }

    /// The step's end time must be finite and its count representable (the steppers check
    /// `omega'`, the forces and the angles); otherwise the step is refused.
    #[inline(always)]
    fn check_time<const L: usize, A: Rotation<F, L>, M: Stepper<F, L>, N: Length>(
        &self,
        st: &State<F, L, A, M, N>,
        time: F,
    ) -> Result<(), StepError> {
        let time_next = F::from_u64(st.steps.wrapping_add(1)) * self.dt;
        if time_next.is_finite() && st.steps < u64::MAX {
            return Ok(());
        }
        Err(StepError::NotFinite {
            quantity: Quantity::Time,
            index: 0,
            time: time.to_f64(),
        })
    }
}
