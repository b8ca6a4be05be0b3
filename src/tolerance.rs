//! Round-off tolerances of the kernel: each is a number of machine epsilons `eps` of the scalar
//! type (dimensionless), used as a relative slack scaled by the size of what it compares.

use crate::float::Float;

/// Motion, zero crossings, friction cones and admissibility: a relative velocity or a force
/// out of one O(L) sweep carries a few `eps` per term relative to `1 + |terms|`; 64 `eps` is
/// that rounding with a margin (the L = 256 balance test, `long_chain_force_balance`,
/// measures at most 1.12 `eps` relative), far below any velocity or force of the model.
pub(crate) const SWEEP_ULPS: f64 = 64.0;

/// Smallest pivot of the implicit sweep, relative to its O(1) terms: below 16 `eps` a pivot is
/// the rounding of a cancelled sum (a degenerate state set), not a coefficient of the model.
pub(crate) const PIVOT_ULPS: f64 = 16.0;

/// Newton iteration of the implicit regularised step: it has converged when its largest
/// correction `max_i |delta w_i|` is below 8 `eps` of `max(1, |w|)`, a few roundings of the
/// velocities themselves (the floor the iteration cannot go below).
pub(crate) const NEWTON_ULPS: f64 = 8.0;

/// `ulps` machine epsilons of `F`.
#[inline(always)]
pub(crate) fn ulps<F: Float>(ulps: f64) -> F {
    F::EPSILON * F::from_f64(ulps)
}
