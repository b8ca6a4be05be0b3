//! Instructions per step and peak stack of each stepper, for L in {4, 16, 64}, in f32 and f64,
//! on the benches' scene (`rollchain::floors::bench`): `mu = 0.05`, `mu' = 0.02`, frictionless walls,
//! total compression `C = 0.02 L + 0.5` (units of m g), `dt' = 0.01`, from rest. Two figures
//! per case: the mean over the first 2000 steps (the chain starts up, contacts change
//! state) and over the 1000 steady steps after them.

use crate::clock::Clock;
use crate::stack;
use cortex_m_semihosting::hprintln;
use rollchain::{Chain, Float, Implicit, Ramp, Regularized, Sign, Stepper};

const START: u64 = 2000;
const STEADY: u64 = 1000;
/// Regularisation velocity of both regularised steppers (units of v_p); the explicit one is
/// stable at dt' = 0.01 up to L = 64 (bound eps / (4 mu C + mu') ~ 0.026).
const EPS: f64 = 0.01;

/// The benches' scene from rest (`None` if the kernel refused it): also the footprint
/// images' chain ([`crate::footprint`]).
pub fn bench_chain<F: Float, const L: usize>() -> Option<Chain<F, L>> {
    rollchain::floors::bench::chain().ok()
}

/// Mean instructions per step over the start and over the steady run (`None` if a step
/// failed), and peak stack in bytes.
#[inline(never)]
fn measure<F: Float, const L: usize, M: Stepper<F, L>>(
    clock: &Clock,
    m: M,
) -> (usize, Option<(u64, u64)>) {
    stack::peak(|| {
        let mut chain = bench_chain::<F, L>()?.with_stepper(m);
        let (start, ok) = clock.instructions(|| chain.run(START));
        ok.ok()?;
        let (steady, ok) = clock.instructions(|| chain.run(STEADY));
        ok.ok()?;
        Some((start / START, steady / STEADY))
    })
}

fn row<F: Float, const L: usize, M: Stepper<F, L>>(clock: &Clock, ty: &str, m: M) -> bool {
    let (stack, r) = measure::<F, L, M>(clock, m);
    match r {
        Some((start, steady)) => {
            hprintln!(
                "cost {} {} {} start {} steady {} per_cylinder {} stack {}",
                ty,
                M::NAME,
                L,
                start,
                steady,
                steady / L as u64,
                stack
            );
            true
        }
        None => {
            hprintln!("cost {} {} {} failed", ty, M::NAME, L);
            false
        }
    }
}

fn size<F: Float, const L: usize>(clock: &Clock, ty: &str) -> bool {
    let eps = F::from_f64(EPS);
    let (Ok(re), Ok(ri)) = (
        Regularized::<F, Ramp>::explicit(eps),
        Regularized::<F, Ramp>::implicit(eps),
    ) else {
        return false;
    };
    row::<F, L, _>(clock, ty, Sign)
        & row::<F, L, _>(clock, ty, Implicit::<L>::default())
        & row::<F, L, _>(clock, ty, re)
        & row::<F, L, _>(clock, ty, ri)
}

/// Steady instructions per step and peak stack of the benches' scene for a fixed-length f64
/// chain that keeps its angles, as the C interface's chains do: the reference of the
/// `ffi cost` lines of the `c_interface` image (the same scene in the storage of 64).
#[inline(never)]
fn with_angles<const L: usize, M: Stepper<f64, L>>(clock: &Clock, m: M) -> bool {
    let (stack, r) = stack::peak(|| {
        let mut chain = bench_chain::<f64, L>()?.with_stepper(m).with_angles();
        chain.run(START).ok()?;
        let (steady, ok) = clock.instructions(|| chain.run(STEADY));
        ok.ok().map(|()| steady / STEADY)
    });
    match r {
        Some(steady) => {
            let per = steady / L as u64;
            hprintln!(
                "cost f64+angles {} {} steady {} per_cylinder {} stack {}",
                M::NAME,
                L,
                steady,
                per,
                stack
            );
            true
        }
        None => false,
    }
}

/// The `with_angles` lines for the sign and implicit steppers at L = 4, 16, 64.
pub fn angles(clock: &Clock) -> bool {
    with_angles::<4, _>(clock, Sign)
        & with_angles::<16, _>(clock, Sign)
        & with_angles::<64, _>(clock, Sign)
        & with_angles::<4, _>(clock, Implicit::<4>::default())
        & with_angles::<16, _>(clock, Implicit::<16>::default())
        & with_angles::<64, _>(clock, Implicit::<64>::default())
}

/// Print one `cost` line per float type, stepper and L; false if any run failed.
pub fn all(clock: &Clock) -> bool {
    size::<f32, 4>(clock, "f32")
        & size::<f32, 16>(clock, "f32")
        & size::<f32, 64>(clock, "f32")
        & size::<f64, 4>(clock, "f64")
        & size::<f64, 16>(clock, "f64")
        & size::<f64, 64>(clock, "f64")
}
