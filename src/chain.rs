//! The chain: configuration (coefficients, control, schedule, time step) apart from the state
//! (angular velocities, optional angles, step count), and the paper's explicit step.
//!
//! State is the `L` reduced angular velocities `omega' = omega R / v_p`, the `L` reduced
//! angles when [`Angles`] is chosen, and the step count; the time `t' = n dt` is derived
//! from the count, so it never accumulates round-off.

use crate::drives::{Compression, Constant};
use crate::error::{ParamError, StepError};
use crate::float::Float;
use crate::forces::{diagnose, solve, ForceSink, Forces, Update};
use crate::params::{finite, positive, Control, Frictionless, Params, Walls};
use crate::steppers::{Sign, StepContext, Stepper};

/// What the chain keeps of the rotation angles, chosen by type.
pub trait Rotation<F: Float, const L: usize>: Clone + core::fmt::Debug {
    /// Starting value (all angles zero).
    fn start() -> Self;
    /// Advances over one step from `old` to `new` angular velocities.
    fn advance(&mut self, old: &[F; L], new: &[F; L], half_dt: F);
    /// The first cylinder (1-based) whose angle [`Rotation::advance`] would make NaN or
    /// infinite, if any; the step is refused then and nothing changes.
    fn first_non_finite(&self, old: &[F; L], new: &[F; L], half_dt: F) -> Option<usize>;
}

/// Angles are not kept (zero-sized, no cost). Default.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NoAngles;

impl<F: Float, const L: usize> Rotation<F, L> for NoAngles {
    #[inline(always)]
    fn start() -> Self {
        NoAngles
    }
    #[inline(always)]
    fn advance(&mut self, _: &[F; L], _: &[F; L], _: F) {}
    #[inline(always)]
    fn first_non_finite(&self, _: &[F; L], _: &[F; L], _: F) -> Option<usize> {
        None
    }
}

/// Reduced rotation angles `theta'_i = integral of omega'_i dt'` (multiply by
/// `v_p^2 / (g R)` for radians, see [`crate::SiScales`]).
///
/// The step holds the acceleration constant over `[t'_n, t'_n + dt]`, so `omega'` is linear in
/// time there and the trapezoid `theta' += dt (omega'_n + omega'_{n+1}) / 2` is its exact
/// integral (for the implicit stepper, exact except in a step that it splits at a change of
/// contact state). The sum is compensated (Neumaier): the rounding error of every addition
/// is carried in a second array, so `10^7` steps lose no more than a few ulps instead of
/// `10^7` roundings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Angles<F, const L: usize> {
    theta: [F; L],
    carry: [F; L],
}

impl<F: Float, const L: usize> Angles<F, L> {
    /// The angles `theta'_i` (index `i - 1`), compensation included.
    pub fn values(&self) -> [F; L] {
        let mut v = self.theta;
        for (x, c) in v.iter_mut().zip(&self.carry) {
            *x += *c;
        }
        v
    }
}

impl<F: Float, const L: usize> Rotation<F, L> for Angles<F, L> {
    fn start() -> Self {
        Angles {
            theta: [F::ZERO; L],
            carry: [F::ZERO; L],
        }
    }
    #[inline(always)]
    fn advance(&mut self, old: &[F; L], new: &[F; L], half_dt: F) {
        for j in 0..L {
            let inc = half_dt * (old[j] + new[j]);
            let s = self.theta[j] + inc;
            // Neumaier: the exact rounding error of s = theta + inc.
            let err = if self.theta[j].abs() >= inc.abs() {
                (self.theta[j] - s) + inc
            } else {
                (inc - s) + self.theta[j]
            };
            self.theta[j] = s;
            self.carry[j] += err;
        }
    }
    #[inline(always)]
    fn first_non_finite(&self, old: &[F; L], new: &[F; L], half_dt: F) -> Option<usize> {
        // `advance` is finite iff every `theta + inc` is (the compensation is a difference of
        // finite numbers of that size).
        let ok = (0..L).fold(true, |ok, j| {
            ok & (self.theta[j] + half_dt * (old[j] + new[j])).is_finite()
        });
        if ok {
            None
        } else {
            (0..L)
                .position(|j| !(self.theta[j] + half_dt * (old[j] + new[j])).is_finite())
                .map(|j| j + 1)
        }
    }
}

/// A confined chain of `L >= 1` cylinders. `L = 0` does not compile:
///
/// ```compile_fail
/// use rollchain::{Chain, Constant, Control, Params};
/// let p = Params::new(0.4, 0.3).unwrap();
/// let _ = Chain::<f64, 0>::new(p, Control::Total, Constant::new(1.0).unwrap(), 0.01);
/// ```
///
/// * `F`: `f32` or `f64`;
/// * `S`: compression schedule ([`Constant`] by default);
/// * `W`: wall friction ([`Frictionless`] by default);
/// * `A`: angle keeping ([`NoAngles`] by default, or [`Angles`]);
/// * `M`: stepper ([`Sign`] by default, [`crate::Implicit`], [`crate::Regularized`]).
///
/// ```
/// use rollchain::{Chain, Constant, Control, Params};
/// let params = Params::new(0.4, 0.3)?;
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
> {
    params: Params<F, W>,
    control: Control,
    schedule: S,
    dt: F,
    half_dt: F,
    update: Update<F>,
    omega: [F; L],
    angles: A,
    steps: u64,
    stepper: M,
}

impl<F: Float, const L: usize, S: Compression<F>, W: Walls<F>> Chain<F, L, S, W, NoAngles, Sign> {
    const NONEMPTY: () = assert!(L > 0, "a chain needs at least one cylinder (L >= 1)");

    /// A chain at rest (`omega' = 0`) at `t' = 0`. `dt`: reduced time step `dt' > 0`, finite.
    pub fn new(
        params: Params<F, W>,
        control: Control,
        schedule: S,
        dt: F,
    ) -> Result<Self, ParamError> {
        #[allow(clippy::let_unit_value)]
        let () = Self::NONEMPTY;
        let dt = positive("dt", dt)?;
        Ok(Self {
            params,
            control,
            schedule,
            dt,
            half_dt: dt * F::HALF,
            update: Update::new(&params, dt),
            omega: [F::ZERO; L],
            angles: NoAngles,
            steps: 0,
            stepper: Sign,
        })
    }
}

impl<F: Float, const L: usize, S: Compression<F>, W: Walls<F>, M: Stepper<F, L>>
    Chain<F, L, S, W, NoAngles, M>
{
    /// Keep the rotation angles from now on (starting at zero).
    pub fn with_angles(self) -> Chain<F, L, S, W, Angles<F, L>, M> {
        Chain {
            params: self.params,
            control: self.control,
            schedule: self.schedule,
            dt: self.dt,
            half_dt: self.half_dt,
            update: self.update,
            omega: self.omega,
            angles: Angles::start(),
            steps: self.steps,
            stepper: self.stepper,
        }
    }
}

impl<F: Float, const L: usize, S: Compression<F>, W: Walls<F>, A: Rotation<F, L>>
    Chain<F, L, S, W, A, Sign>
{
    /// Use another stepper from now on (e.g. [`crate::Implicit`]).
    pub fn with_stepper<M: Stepper<F, L>>(self, stepper: M) -> Chain<F, L, S, W, A, M> {
        Chain {
            params: self.params,
            control: self.control,
            schedule: self.schedule,
            dt: self.dt,
            half_dt: self.half_dt,
            update: self.update,
            omega: self.omega,
            angles: self.angles,
            steps: self.steps,
            stepper,
        }
    }
}

impl<F: Float, const L: usize, S: Compression<F>, W: Walls<F>, M: Stepper<F, L>>
    Chain<F, L, S, W, Angles<F, L>, M>
{
    /// Reduced rotation angles `theta'_i` (index `i - 1`), compensated sum.
    pub fn angles(&self) -> [F; L] {
        self.angles.values()
    }
}

impl<
        F: Float,
        const L: usize,
        S: Compression<F>,
        W: Walls<F>,
        A: Rotation<F, L>,
        M: Stepper<F, L>,
    > Chain<F, L, S, W, A, M>
{
    /// The stepper (with its state, e.g. the implicit stepper's contact states).
    pub fn stepper(&self) -> &M {
        &self.stepper
    }

    /// Sets the reduced angular velocities (index `i - 1`); each must be finite. On error the
    /// chain is unchanged.
    pub fn set_omega(&mut self, omega: [F; L]) -> Result<(), ParamError> {
        for (j, &w) in omega.iter().enumerate() {
            finite("omega", w).map_err(|e| e.at(j + 1))?;
        }
        self.omega = omega;
        Ok(())
    }

    /// Builder form of [`Chain::set_omega`].
    pub fn with_omega(mut self, omega: [F; L]) -> Result<Self, ParamError> {
        self.set_omega(omega)?;
        Ok(self)
    }

    /// Reduced angular velocities `omega'_i = omega_i R / v_p` (index `i - 1`).
    pub fn omega(&self) -> &[F; L] {
        &self.omega
    }
    /// Reduced time `t' = n dt'`.
    pub fn time(&self) -> F {
        F::from_u64(self.steps) * self.dt
    }
    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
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

    /// Forces and accelerations at the current state and time, without stepping.
    pub fn forces(&self) -> Result<Forces<F, L>, StepError> {
        let t = self.time();
        let c = self.schedule.at(t);
        let mut f = Forces::default();
        let mut next = self.omega;
        let ok = solve(
            &self.params,
            self.control,
            c,
            &self.omega,
            &self.update,
            &mut f,
            &mut next,
        );
        if ok {
            Ok(f)
        } else {
            Err(diagnose(
                &self.params,
                self.control,
                c,
                &self.omega,
                &self.update,
                t,
            ))
        }
    }

    /// One explicit step of the paper (Sec. III C): `omega_{n+1} = omega_n + dt f(omega_n,
    /// C(t'_n))` with `T = -mu sgn(v_rel) N`, `sgn(0) = 0`. On error nothing changes.
    #[inline]
    pub fn step(&mut self) -> Result<(), StepError> {
        self.step_into(&mut ())
    }

    /// [`Chain::step`], also writing the forces of the solve at `t'_n` into `forces`
    /// (left unspecified on error).
    #[inline]
    pub fn step_observed(&mut self, forces: &mut Forces<F, L>) -> Result<(), StepError> {
        self.step_into(forces)
    }

    /// `n` steps, stopping at the first error (the state is that before the failed step).
    pub fn run(&mut self, n: u64) -> Result<(), StepError> {
        for _ in 0..n {
            self.step()?;
        }
        Ok(())
    }

    /// Chains up to this length keep the new state in a local array (see `step_into`).
    const IN_REGISTERS: usize = 8;

    #[inline(always)]
    fn step_into<K: ForceSink<F, L>>(&mut self, sink: &mut K) -> Result<(), StepError> {
        let ctx = StepContext {
            params: &self.params,
            control: self.control,
            update: &self.update,
            time: self.time(),
            dt: self.dt,
        };
        // Where the new state is written is a matter of speed only (the arithmetic is the same):
        // a short chain's new state stays in registers and is stored once; a long chain keeps a
        // copy of the old state and is updated in place (one copy instead of two).
        if L <= Self::IN_REGISTERS {
            let mut next = self.omega;
            self.stepper
                .advance(&ctx, &self.schedule, &self.omega, &mut next, sink)?;
            self.check_finite(&self.omega, &next, ctx.time)?;
            self.angles.advance(&self.omega, &next, self.half_dt);
            self.omega = next;
        } else {
            let old = self.omega;
            let checked = self
                .stepper
                .advance(&ctx, &self.schedule, &old, &mut self.omega, sink)
                .and_then(|()| self.check_finite(&old, &self.omega, ctx.time));
            if let Err(e) = checked {
                self.omega = old;
                return Err(e);
            }
            self.angles.advance(&old, &self.omega, self.half_dt);
        }
        self.steps += 1;
        Ok(())
    }

    /// The step's new angles and end time must be finite (the steppers check `omega'` and the
    /// forces); otherwise the step is refused.
    #[inline(always)]
    fn check_finite(&self, old: &[F; L], new: &[F; L], time: F) -> Result<(), StepError> {
        let time_next = F::from_u64(self.steps.wrapping_add(1)) * self.dt;
        let cylinder = self.angles.first_non_finite(old, new, self.half_dt);
        if time_next.is_finite() && self.steps < u64::MAX && cylinder.is_none() {
            return Ok(());
        }
        Err(StepError::NotFinite {
            quantity: if cylinder.is_some() { "theta" } else { "time" },
            index: cylinder.unwrap_or(0),
            time: time.to_f64(),
        })
    }
}
