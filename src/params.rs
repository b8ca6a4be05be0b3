//! Friction coefficients, wall friction (by type) and the confinement control.
//!
//! All forces are in units of `m g`; coefficients are dimensionless.

use crate::error::{ParamError, ParamProblem};
use crate::float::Float;

/// Checks that `value` is finite and non-negative.
pub(crate) fn non_negative<F: Float>(name: &'static str, value: F) -> Result<F, ParamError> {
    if !value.is_finite() {
        Err(ParamError::new(
            name,
            value.to_f64(),
            ParamProblem::NotFinite,
        ))
    } else if value < F::ZERO {
        Err(ParamError::new(
            name,
            value.to_f64(),
            ParamProblem::Negative,
        ))
    } else {
        Ok(value)
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite<F: Float>(name: &'static str, value: F) -> Result<F, ParamError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ParamError::new(
            name,
            value.to_f64(),
            ParamProblem::NotFinite,
        ))
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive<F: Float>(name: &'static str, value: F) -> Result<F, ParamError> {
    let v = finite(name, value)?;
    if v > F::ZERO {
        Ok(v)
    } else {
        Err(ParamError::new(name, v.to_f64(), ParamProblem::NotPositive))
    }
}

/// Friction at the two confining walls (contacts `0` and `L`, coefficient `mu''`), chosen by type.
///
/// [`Frictionless`] (the paper's case) is zero-sized and its coefficient is the constant 0.
pub trait Walls<F: Float>: Copy + core::fmt::Debug {
    /// `true` when `mu_wall` is identically zero; the step then skips the wall forces `T_0`,
    /// `T_L` at compile time (the recurrence tables cover the walls either way, so wall
    /// friction by value costs the same per step).
    const FRICTIONLESS: bool = false;
    /// The wall coefficient `mu''` (dimensionless, >= 0).
    fn mu_wall(&self) -> F;
}

/// Frictionless walls, `mu'' = 0` (the paper's Figs. 5-11). Zero-sized.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Frictionless;

impl<F: Float> Walls<F> for Frictionless {
    const FRICTIONLESS: bool = true;
    #[inline(always)]
    fn mu_wall(&self) -> F {
        F::ZERO
    }
}

/// Coulomb friction at the walls with coefficient `mu''`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallFriction<F>(F);

impl<F: Float> WallFriction<F> {
    /// `mu_wall`: finite, >= 0 (dimensionless).
    pub fn new(mu_wall: F) -> Result<Self, ParamError> {
        non_negative("mu_wall", mu_wall).map(Self)
    }
}

impl<F: Float> Walls<F> for WallFriction<F> {
    #[inline(always)]
    fn mu_wall(&self) -> F {
        self.0
    }
}

/// Which confining force is imposed by the compression schedule `C(t')` (units of m g).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Control {
    /// The total `N_0 + N_L = C(t')` (the paper's choice from Fig. 6 on). Default.
    #[default]
    Total,
    /// The left force `N_0 = C(t')` alone; `N_L` follows from the balance.
    Left,
}

/// Index of a sign in {-1, 0, 1} as 0, 1, 2: `(x > 0) + (x >= 0)` (one comparison).
#[inline(always)]
pub(crate) fn sign_slot<F: Float>(x: F) -> usize {
    (x > F::ZERO) as usize + (x >= F::ZERO) as usize
}

/// The force recurrence's factors for every combination of contact signs, so that the
/// per-cylinder loop does one table lookup and no division.
///
/// For cylinder `i` with plane sign `s = sgn(1 - omega'_i)` and contact signs `sigma_l`
/// (contact `i - 1`) and `sigma_r` (contact `i`), key `9 (s+1) + 3 (sigma_l+1) + (sigma_r+1)`:
/// `f = (1 - mu' mu_l s sigma_l) / (1 - mu' mu_r s sigma_r)` and
/// `g = mu' s / (1 - mu' mu_r s sigma_r)`, so that `N_i = f N_{i-1} + g`, and backwards
/// `N_{i-1} = N_i / f - g / f`. Both denominators stay positive (`mu_k mu' < 1`, checked in
/// [`Params::with_walls`]). One key reads both factors of a direction (they sit side by side);
/// the tables are padded to a power of two so that masked indexing needs no bounds check.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Recurrence<F> {
    /// `[f, g]` by key.
    pub forward: [[F; 2]; 32],
    /// `[1 / f, -g / f]` by key: `1 / f = den / num`, `-g / f = -mu' s / num`.
    pub backward: [[F; 2]; 32],
    /// `-mu_l sigma_l`: `T_{i-1} = tan_left N_{i-1}`, index `sigma_l + 1`.
    pub tan_left: [F; 4],
    /// `-mu_r sigma_r`: `T_i = tan N_i`, index `sigma_r + 1`.
    pub tan: [F; 4],
}

impl<F: Float> Recurrence<F> {
    fn new(mu_left: F, mu_right: F, mu_plane: F) -> Self {
        let mut forward = [[F::ZERO; 2]; 32];
        let mut backward = [[F::ZERO; 2]; 32];
        let sign = [-F::ONE, F::ZERO, F::ONE];
        for (si, &s) in sign.iter().enumerate() {
            for (ri, &sr) in sign.iter().enumerate() {
                let den = F::ONE - mu_plane * mu_right * s * sr;
                for (li, &sl) in sign.iter().enumerate() {
                    let num = F::ONE - mu_plane * mu_left * s * sl;
                    let k = 9 * si + 3 * li + ri;
                    forward[k] = [num / den, mu_plane * s / den];
                    backward[k] = [den / num, -(mu_plane * s) / num];
                }
            }
        }
        Self {
            forward,
            backward,
            tan_left: [mu_left, F::ZERO, -mu_left, F::ZERO],
            tan: [mu_right, F::ZERO, -mu_right, F::ZERO],
        }
    }
}

/// The explicit update's coefficients, pre-multiplied by `dt`:
/// `omega'_{n+1} = omega'_n + (2 dt (T_{i-1} + T_i) + 2 dt mu' s_i R_i)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Update<F> {
    /// `2 dt`.
    pub(crate) contacts: F,
    /// `2 dt mu'`.
    pub(crate) plane: F,
}

impl<F: Float> Update<F> {
    pub(crate) fn new<W: Walls<F>>(p: &Params<F, W>, dt: F) -> Self {
        let two_dt = F::TWO * dt;
        Self {
            contacts: two_dt,
            plane: two_dt * p.mu_plane(),
        }
    }
}

/// Validated friction coefficients of the chain.
///
/// * `mu`: cylinder-cylinder, `mu_plane` (`mu'`): cylinder-plane, `mu_wall` (`mu''`, via `W`):
///   cylinder-wall. All dimensionless, finite and >= 0, with `mu mu' < 1` and `mu'' mu' < 1`
///   (the force recurrence's denominators `1 -+ mu_k mu'` stay positive).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params<F: Float, W: Walls<F> = Frictionless> {
    mu: F,
    mu_plane: F,
    walls: W,
    /// Interior cylinders (both neighbours cylinders).
    pub(crate) inner: Recurrence<F>,
    /// Cylinder 1 of a chain with `L >= 2` (left neighbour the wall).
    pub(crate) first: Recurrence<F>,
    /// Cylinder `L` of a chain with `L >= 2` (right neighbour the wall).
    pub(crate) last: Recurrence<F>,
    /// The single cylinder of `L = 1`.
    pub(crate) single: Recurrence<F>,
}

/// The friction coefficients between cylinders and on the plane, by name (dimensionless;
/// [`Params::new`] checks them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Friction<F> {
    /// Cylinder-cylinder friction `mu` (finite, `>= 0`).
    pub mu: F,
    /// Cylinder-plane friction `mu'` (finite, `>= 0`, `mu mu' < 1`).
    pub mu_plane: F,
}

impl<F: Float> Params<F, Frictionless> {
    /// Frictionless walls (`mu'' = 0`), the paper's case.
    pub fn new(friction: Friction<F>) -> Result<Self, ParamError> {
        Params::with_walls(friction, Frictionless)
    }
}

impl<F: Float> Params<F, WallFriction<F>> {
    /// Walls with Coulomb friction `mu_wall` (`mu''`, finite, `>= 0`, `mu'' mu' < 1`).
    pub fn with_wall_friction(friction: Friction<F>, mu_wall: F) -> Result<Self, ParamError> {
        Params::with_walls(friction, WallFriction::new(mu_wall)?)
    }
}

impl<F: Float, W: Walls<F>> Params<F, W> {
    /// Any wall type.
    pub fn with_walls(friction: Friction<F>, walls: W) -> Result<Self, ParamError> {
        let Friction { mu, mu_plane } = friction;
        let mu = non_negative("mu", mu)?;
        let mu_plane = non_negative("mu_plane", mu_plane)?;
        let mu_wall = non_negative("mu_wall", walls.mu_wall())?;
        if mu * mu_plane >= F::ONE {
            return Err(ParamError::new(
                "mu * mu_plane",
                (mu * mu_plane).to_f64(),
                ParamProblem::Singular,
            ));
        }
        if mu_wall * mu_plane >= F::ONE {
            return Err(ParamError::new(
                "mu_wall * mu_plane",
                (mu_wall * mu_plane).to_f64(),
                ParamProblem::Singular,
            ));
        }
        Ok(Self {
            mu,
            mu_plane,
            walls,
            inner: Recurrence::new(mu, mu, mu_plane),
            first: Recurrence::new(mu_wall, mu, mu_plane),
            last: Recurrence::new(mu, mu_wall, mu_plane),
            single: Recurrence::new(mu_wall, mu_wall, mu_plane),
        })
    }

    /// Cylinder-cylinder coefficient `mu`.
    pub fn mu(&self) -> F {
        self.mu
    }
    /// Cylinder-plane coefficient `mu'`.
    pub fn mu_plane(&self) -> F {
        self.mu_plane
    }
    /// Cylinder-wall coefficient `mu''`.
    pub fn mu_wall(&self) -> F {
        self.walls.mu_wall()
    }
}
