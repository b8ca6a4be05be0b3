//! The paper's explicit sign-ansatz step (Sec. III C): `omega'_{n+1} = omega'_n + dt
//! f(omega'_n, C(t'_n))` with `T = -mu sgn(v_rel) N`, `sgn(0) = 0`, the forces from the
//! three-pass recurrence of Eqs. (8)-(10) (module `recurrence`). Units: `omega'` of `v_p / R`,
//! forces of `m g`, time of `v_p / g`. It chatters around stuck contacts with an amplitude
//! `~ dt`.

use crate::drives::Compression;
use crate::error::StepError;
use crate::float::Float;
use crate::forces::{u_at, ForceSink, Forces};
use crate::implicit::Implicit;
use crate::length::Length;
use crate::params::Walls;
use crate::recurrence::{solve, solve_checked, SignWork};
use crate::rotation::{NoAngles, Rotation};
use crate::stepper::{trapezoid, StepContext, Stepper};

/// The paper's explicit sign-ansatz step (zero-sized, the default; its work space, five arrays
/// of `L` floats, is the state's).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Sign;

impl<F: Float, const L: usize> Stepper<F, L> for Sign {
    const NAME: &'static str = "sign";
    type Work = SignWork<F, L>;

    fn work() -> SignWork<F, L> {
        SignWork::new()
    }

    #[inline(always)]
    fn advance<S: Compression<F>, W: Walls<F>, N: Length, A: Rotation<F, L>, K: ForceSink<F, L>>(
        &mut self,
        work: &mut SignWork<F, L>,
        ctx: &StepContext<'_, F, W, N>,
        schedule: &S,
        old: &[F; L],
        new: &mut [F; L],
        angles: &mut A,
        sink: &mut K,
    ) -> Result<(), StepError> {
        let c = schedule.at(ctx.time);
        solve_checked(ctx, c, old, work, sink, new)
            .map_err(|e| chatter(ctx, schedule, old, c, e))?;
        trapezoid(angles, old, new, ctx.dt, ctx.time, ctx.n::<L>())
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
fn chatter<F: Float, W: Walls<F>, N: Length, S: Compression<F>, const L: usize>(
    ctx: &StepContext<'_, F, W, N>,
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
    let _ = solve(ctx, c, old, &mut SignWork::new(), &mut forces, &mut scratch);
    let n = ctx.n::<L>();
    let a_max = forces
        .accel
        .iter()
        .take(n)
        .fold(F::ZERO, |m, a| if a.abs() > m { a.abs() } else { m });
    let band = F::TWO * ctx.dt * a_max;
    // cylinder is in 1..=n; clamped so that the compiler drops the bounds checks below
    let j = cylinder.saturating_sub(1).min(n - 1);
    let near_rest = |u: F| u.abs() <= band;
    let (left, right) = (u_at(old, j, n), u_at(old, j + 1, n));
    let chatter = near_rest(left) || near_rest(right) || near_rest(F::ONE - old[j]);
    let mut implicit = Implicit::<L>::default();
    let mut work = <Implicit<L> as Stepper<F, L>>::work();
    let mut new = *old;
    if chatter
        || implicit
            .advance(
                &mut work,
                ctx,
                schedule,
                old,
                &mut new,
                &mut NoAngles,
                &mut (),
            )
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
