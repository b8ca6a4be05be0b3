//! Latency floors of the force solve, for benchmarks (`cargo bench`, `rollchain bench`): what a
//! step of `L` cylinders cannot go below on a given machine, measured in the same run as the
//! step so that the ratio does not depend on the machine's speed or load.
//!
//! * [`serial`]: one dependent chain of two multiply-adds per cylinder along the whole chain,
//!   `x = (x a_i + b_i) c_i + d_i`, the floor of a one-ended recurrence;
//! * [`critical`]: two independent chains of one multiply-add over `L / 2` cylinders each,
//!   `x = x a_i + b_i` from the left and `y = y c_i + d_i` from the right, the critical path of
//!   the two-ended recurrence `N_i = f_i N_{i-1} + g_i` that the solve runs
//!   (`crate::Sign`'s pass 2). Everything else in the step is independent across cylinders.
//!
//! * [`bench`](mod@bench): the benches' scene, defined once for every bench that steps it.
//!
//! Written like the kernel (no fused multiply-add); the caller hides the inputs from the
//! optimiser (`core::hint::black_box`).

use crate::float::Float;

/// The serial floor: `x = x a_i + b_i; x = x c_i + d_i` for `i = 0..L`, from `x0`.
pub fn serial<F: Float, const L: usize>(
    x0: F,
    a: &[F; L],
    b: &[F; L],
    c: &[F; L],
    d: &[F; L],
) -> F {
    let mut x = x0;
    for i in 0..L {
        x = x * a[i] + b[i];
        x = x * c[i] + d[i];
    }
    x
}

/// The critical-path floor: `x = x a_i + b_i` for `i = 0..L/2` and, independently,
/// `y = y c_i + d_i` for `i = L-1` down to `L - L/2`, both from `x0`; returns `x + y`.
pub fn critical<F: Float, const L: usize>(
    x0: F,
    a: &[F; L],
    b: &[F; L],
    c: &[F; L],
    d: &[F; L],
) -> F {
    let (mut x, mut y) = (x0, x0);
    for i in 0..L / 2 {
        x = x * a[i] + b[i];
        y = y * c[L - 1 - i] + d[L - 1 - i];
    }
    x + y
}

/// Inputs for both floors: four arrays near 0.5, 0.25, 0.75 and 0.125 (contractions, so that
/// the chains stay finite and normal however long), `(a, b, c, d)`.
pub fn inputs<F: Float, const L: usize>() -> [[F; L]; 4] {
    let v = |k: f64| core::array::from_fn(|i| F::from_f64(k + 1e-3 * (i % 7) as f64));
    [v(0.5), v(0.25), v(0.75), v(0.125)]
}

/// The benches' scene, the one definition that `benches/step.rs`, `rollchain bench` and the
/// firmware's cost table step: `mu = 0.05`, `mu' = 0.02`, frictionless walls, total
/// compression `C = 0.02 L + 0.5` (units of m g: admissible for every `L`, so no step takes an
/// error path), `dt' = 0.01`, from rest.
pub mod bench {
    use crate::chain::Chain;
    use crate::drives::Constant;
    use crate::error::ParamError;
    use crate::float::Float;
    use crate::params::{Control, Friction, Params};

    /// Cylinder-cylinder friction `mu`.
    pub const MU: f64 = 0.05;
    /// Cylinder-plane friction `mu'`.
    pub const MU_PLANE: f64 = 0.02;
    /// Reduced time step `dt'`.
    pub const DT: f64 = 0.01;

    /// The total compression of a chain of `l` cylinders, `0.02 l + 0.5` (m g).
    pub fn compression(l: usize) -> f64 {
        0.02 * l as f64 + 0.5
    }

    /// The coefficients in `F`.
    pub fn params<F: Float>() -> Result<Params<F>, ParamError> {
        Params::new(Friction {
            mu: F::from_f64(MU),
            mu_plane: F::from_f64(MU_PLANE),
        })
    }

    /// The scene's chain of `L` cylinders in `F`, at rest.
    pub fn chain<F: Float, const L: usize>() -> Result<Chain<F, L>, ParamError> {
        let c = Constant::new(F::from_f64(compression(L)))?;
        Chain::new(params()?, Control::Total, c, F::from_f64(DT))
    }
}
