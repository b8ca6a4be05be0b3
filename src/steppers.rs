//! Steppers, chosen by type parameter of [`crate::Chain`]:
//!
//! * [`Sign`] (default, zero-sized): the paper's explicit sign-ansatz step (Sec. III C),
//!   `omega'_{n+1} = omega'_n + dt f(omega'_n, C(t'_n))` with `T = -mu sgn(v_rel) N`,
//!   `sgn(0) = 0`. It chatters around stuck contacts with an amplitude `~ dt`.
//! * [`crate::Implicit`]: stick-capturing implicit step (Moreau-Jean); stuck contacts hold
//!   exactly.
//! * [`crate::Regularized`]: regularised Coulomb law `T = -mu N reg(v_rel / eps)`, explicit
//!   (with its stability bound) or implicit (backward Euler).

use crate::drives::Compression;
use crate::error::StepError;
use crate::float::Float;
use crate::forces::{solve, solve_checked, u_at, ForceSink, Forces, Update};
use crate::params::{Control, Params, Walls};

/// What a stepper sees of the chain for one step.
#[derive(Debug)]
pub struct StepContext<'a, F: Float, W: Walls<F>> {
    pub(crate) params: &'a Params<F, W>,
    pub(crate) control: Control,
    pub(crate) update: &'a Update<F>,
    /// Reduced time `t'_n` at the start of the step.
    pub(crate) time: F,
    /// Reduced time step `dt'`.
    pub(crate) dt: F,
}

/// A time-stepping scheme. Implemented by [`Sign`], [`crate::Implicit`] and
/// [`crate::Regularized`]; the context's fields are private to the kernel.
pub trait Stepper<F: Float, const L: usize>: Clone + core::fmt::Debug {
    /// The scheme's name, as the benchmarks and the `rollchain` program's `--stepper` give it.
    const NAME: &'static str;

    /// Writes the angular velocities at `t'_n + dt` into `new` (which holds a copy of `old` on
    /// entry) and reports the step's forces to `sink`. On error the stepper's own state is
    /// unchanged (the chain restores `new`).
    fn advance<S: Compression<F>, W: Walls<F>, K: ForceSink<F, L>>(
        &mut self,
        ctx: &StepContext<'_, F, W>,
        schedule: &S,
        old: &[F; L],
        new: &mut [F; L],
        sink: &mut K,
    ) -> Result<(), StepError>;
}

/// The paper's explicit sign-ansatz step (zero-sized, the default). Bit-for-bit the scheme of
/// the kernel's first release.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Sign;

impl<F: Float, const L: usize> Stepper<F, L> for Sign {
    const NAME: &'static str = "sign";

    #[inline(always)]
    fn advance<S: Compression<F>, W: Walls<F>, K: ForceSink<F, L>>(
        &mut self,
        ctx: &StepContext<'_, F, W>,
        schedule: &S,
        old: &[F; L],
        new: &mut [F; L],
        sink: &mut K,
    ) -> Result<(), StepError> {
        let c = schedule.at(ctx.time);
        solve_checked(ctx, c, old, sink, new).map_err(|e| chatter(ctx, schedule, old, c, e))
    }
}

/// The sign stepper's failure `e` (the first violation), turned into
/// [`StepError::ChatterLiftOff`] when a lift-off comes from the ansatz's chatter: either the
/// stick-capturing step is admissible at this state, or a contact of the lifting cylinder is
/// within one step of rest, `|v_rel| <= 2 dt max_i |a_i|` (its sign, and so its force
/// `+-mu N`, is the ansatz's artefact; this also covers states the chatter has already led
/// astray).
#[cold]
#[inline(never)]
fn chatter<F: Float, W: Walls<F>, S: Compression<F>, const L: usize>(
    ctx: &StepContext<'_, F, W>,
    schedule: &S,
    old: &[F; L],
    c: F,
    e: StepError,
) -> StepError {
    let StepError::LiftsOff {
        cylinder,
        reaction,
        time,
    } = e
    else {
        return e;
    };
    let mut forces = Forces::<F, L>::default();
    let mut scratch = *old;
    let _ = solve(ctx, c, old, &mut forces, &mut scratch);
    let a_max = forces
        .accel
        .iter()
        .fold(F::ZERO, |m, a| if a.abs() > m { a.abs() } else { m });
    let band = F::TWO * ctx.dt * a_max;
    let j = cylinder - 1;
    let near_rest = |u: F| u.abs() <= band;
    let (left, right) = (u_at(old, j), u_at(old, j + 1));
    let chatter = near_rest(left) || near_rest(right) || near_rest(F::ONE - old[j]);
    let mut implicit = crate::Implicit::<L>::default();
    let mut new = *old;
    if chatter
        || implicit
            .advance(ctx, schedule, old, &mut new, &mut ())
            .is_ok()
    {
        return StepError::ChatterLiftOff {
            cylinder,
            reaction,
            time,
        };
    }
    e
}
