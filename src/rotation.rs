//! The rotation angles a state keeps, chosen by type: none ([`NoAngles`], zero-sized, the
//! default) or the reduced angles `theta'_i = integral of omega'_i dt'` ([`Angles`], radians
//! after multiplying by `v_p^2 / (g R)`, see [`crate::SiScales`]), summed with compensation.

use crate::float::Float;
use crate::length::within;

/// What the state keeps of the rotation angles, chosen by type.
pub trait Rotation<F: Float, const L: usize>: Clone + core::fmt::Debug {
    /// Starting value (all angles zero).
    fn start() -> Self;
    /// Advances the first `n` angles (`n <= L`, the chain's length) over one step from `old`
    /// to `new` angular velocities.
    fn advance(&mut self, old: &[F; L], new: &[F; L], half_dt: F, n: usize);
    /// The first cylinder (1-based) whose angle [`Rotation::advance`] would make NaN or
    /// infinite, if any; the step is refused then and nothing changes.
    fn first_non_finite(&self, old: &[F; L], new: &[F; L], half_dt: F, n: usize) -> Option<usize>;

    /// Whether angles are kept at all (`false` for [`NoAngles`]: a stepper then need not
    /// compute the increments of [`Rotation::advance_by`]).
    const KEPT: bool = true;

    /// Advances by the increments `inc` (`inc[j]` the integral of `omega'_{j+1}` over the
    /// step; a stepper that splits its step sums its pieces). Default: [`Rotation::advance`]
    /// from zero to `inc` with `half_dt = 1`, which adds `inc` exactly.
    fn advance_by(&mut self, inc: &[F; L], n: usize) {
        self.advance(&[F::ZERO; L], inc, F::ONE, n);
    }

    /// The first cylinder (1-based) whose angle [`Rotation::advance_by`] would make NaN or
    /// infinite, if any.
    fn first_non_finite_by(&self, inc: &[F; L], n: usize) -> Option<usize> {
        self.first_non_finite(&[F::ZERO; L], inc, F::ONE, n)
    }
}

/// Angles are not kept (zero-sized, no cost). Default.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NoAngles;

impl<F: Float, const L: usize> Rotation<F, L> for NoAngles {
    const KEPT: bool = false;
    #[inline(always)]
    fn start() -> Self {
        NoAngles
    }
    #[inline(always)]
    fn advance(&mut self, _: &[F; L], _: &[F; L], _: F, _: usize) {}
    #[inline(always)]
    fn first_non_finite(&self, _: &[F; L], _: &[F; L], _: F, _: usize) -> Option<usize> {
        None
    }
}

/// Reduced rotation angles `theta'_i = integral of omega'_i dt'` (multiply by
/// `v_p^2 / (g R)` for radians, see [`crate::SiScales`]).
///
/// The steppers advance the angles ([`crate::Stepper::advance`]): a step that holds the
/// acceleration constant over `[t'_n, t'_n + dt]` has `omega'` linear in time there, and the
/// trapezoid `theta' += dt (omega'_n + omega'_{n+1}) / 2` is its exact integral; the implicit
/// stepper sums the exact integrals of the pieces of a step that it splits (at a change of
/// contact state, or at a knot of the drive, where `omega'` is quadratic in time). The sum is compensated (Neumaier): the rounding error of every addition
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
    fn advance(&mut self, old: &[F; L], new: &[F; L], half_dt: F, n: usize) {
        for j in 0..within::<L>(n) {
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
    fn first_non_finite(&self, old: &[F; L], new: &[F; L], half_dt: F, n: usize) -> Option<usize> {
        // `advance` is finite iff every `theta + inc` is (the compensation is a difference of
        // finite numbers of that size).
        let n = within::<L>(n);
        let ok = (0..n).fold(true, |ok, j| {
            ok & (self.theta[j] + half_dt * (old[j] + new[j])).is_finite()
        });
        if ok {
            None
        } else {
            (0..n)
                .position(|j| !(self.theta[j] + half_dt * (old[j] + new[j])).is_finite())
                .map(|j| j + 1)
        }
    }
}
