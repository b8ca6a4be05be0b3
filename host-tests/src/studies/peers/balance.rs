//! The paper's per-cylinder balance, Eqs. (8)-(10), read back from an engine's contact
//! forces (all in units of m g; `d omega' / d t'` in units of `g / R`):
//!
//! ```text
//! (8)  0 = N_i - N_{i-1} - S_i                            horizontal force
//! (9)  R_i = 1 - T_i + T_{i-1}                            vertical force, weight 1
//! (10) (1/2) d omega'_i / d t' = T_i + T_{i-1} + S_i      torque / (m g R), I = m R^2 / 2
//! ```
//!
//! for `i = 1..L`, with `N_k`, `T_k` the normal and tangential force of contact `k` (`k = 0`
//! the left wall, `k = L` the right one, else the contact of cylinders `k` and `k + 1`), `T_k`
//! the upward force on cylinder `k` (its anticlockwise torque `+R T_k`; on cylinder `k + 1`
//! the same contact pushes down, again with torque `+R T_k`), and `R_i`, `S_i` the plane's
//! normal and tangential force on cylinder `i` (`S_i` along the plane's motion). An engine
//! reports, per contact, the world-frame force on one cylinder of it; `peers/common.py` and
//! the rapier program map those to `N_k`, `T_k`, `R_i`, `S_i` by where the contact sits on
//! the cylinder alone, and `d omega' / d t'` is the step's `(omega'(t + dt) - omega'(t)) /
//! dt`. So a sign of `omega'`, an inertia, a lever arm or a unit that is not the paper's
//! shows as a residual of order one; a chain that opens (a cylinder that hops) as a
//! residual of (8) or (9); the engine's own consistency does not enter, as every force is
//! read once.
//!
//! The Coulomb cones are read back beside them: `|T_k| <= mu_k N_k` (`mu_k = mu''` at the
//! walls, `mu` between cylinders) and `|S_i| <= mu' R_i`; [`Balance::cone`] is the largest
//! excess (m g), zero where every force lies in its cone.
//!
//! Eqs. (8) and (9) are the paper's closed chain, `d v_i / d t = 0`. Where an engine also
//! reports each cylinder's translational acceleration `a_i = d v'_i / d t'` of the step (units
//! of g), [`momentum`] is the residual of the same forces in its own equations of translation,
//! `a_x = N_{i-1} - N_i + S_i` and `a_y = R_i - 1 + T_i - T_{i-1}`: round-off where the forces
//! are read back right, whatever the chain does (a chain that opens moves its cylinders, and
//! then (8) and (9) fail but these hold). Eq. (10) has no such companion here: where the
//! contacts leave their places (`(+-R, 0)` and `(0, -R)` from the centre) a normal force gets a
//! vertical component and a lever arm that the paper's `T` does not have.

use crate::run::DynForces;

/// Friction coefficients of a chain: between cylinders, on the plane, on the walls.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Cones {
    /// `mu`, between cylinders.
    pub mu: f64,
    /// `mu'`, on the plane.
    pub mu_plane: f64,
    /// `mu''`, on the walls.
    pub mu_wall: f64,
}

/// The largest residuals of one set of forces (m g).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Balance {
    /// `max_i |N_i - N_{i-1} - S_i|`, Eq. (8).
    pub horizontal: f64,
    /// `max_i |R_i - 1 + T_i - T_{i-1}|`, Eq. (9).
    pub vertical: f64,
    /// `max_i |(1/2) d omega'_i / d t' - T_i - T_{i-1} - S_i|`, Eq. (10).
    pub torque: f64,
    /// The largest excess of a force over its Coulomb cone.
    pub cone: f64,
}

impl Balance {
    /// The largest of the three balance residuals, Eqs. (8)-(10).
    pub fn equations(&self) -> f64 {
        self.horizontal.max(self.vertical).max(self.torque)
    }

    /// The larger of `self` and `other`, entry by entry (NaN wins: a non-finite force is a
    /// residual, not a pass).
    pub fn worst(self, other: Balance) -> Balance {
        let m = |a: f64, b: f64| {
            if a.is_nan() || b.is_nan() {
                f64::NAN
            } else {
                a.max(b)
            }
        };
        Balance {
            horizontal: m(self.horizontal, other.horizontal),
            vertical: m(self.vertical, other.vertical),
            torque: m(self.torque, other.torque),
            cone: m(self.cone, other.cone),
        }
    }
}

/// Why a set of forces cannot be read.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BalanceError {
    /// The arrays do not have `L + 1` contacts and `L` cylinders.
    #[error(
        "forces of {cylinders} cylinders need {} contacts and {cylinders} plane entries: \
         got normal {normal}, tangential {tangential}, reaction {reaction}, plane {plane}, \
         accel {accel}",
        cylinders + 1
    )]
    Shape {
        /// `L`.
        cylinders: usize,
        /// Length of `normal`.
        normal: usize,
        /// Length of `tangential`.
        tangential: usize,
        /// Length of `reaction`.
        reaction: usize,
        /// Length of `plane`.
        plane: usize,
        /// Length of `accel`.
        accel: usize,
    },
    /// The translational accelerations are not one per cylinder.
    #[error("translation of {cylinders} cylinders needs {cylinders} entries: got {got}")]
    Translation {
        /// `L`.
        cylinders: usize,
        /// Entries given.
        got: usize,
    },
}

/// `f` holds `L + 1` contacts and `L` cylinders.
fn check_shape(f: &DynForces, l: usize) -> Result<(), BalanceError> {
    if f.normal.len() != l + 1
        || f.tangential.len() != l + 1
        || f.reaction.len() != l
        || f.plane.len() != l
        || f.accel.len() != l
    {
        return Err(BalanceError::Shape {
            cylinders: l,
            normal: f.normal.len(),
            tangential: f.tangential.len(),
            reaction: f.reaction.len(),
            plane: f.plane.len(),
            accel: f.accel.len(),
        });
    }
    Ok(())
}

/// The largest residual of `f` in the engine's own equations of translation with the
/// cylinders' accelerations `a` (`[a_x, a_y]` per cylinder, units of g; module docs), m g.
pub fn momentum(f: &DynForces, a: &[[f64; 2]], cylinders: usize) -> Result<f64, BalanceError> {
    let l = cylinders;
    if a.len() != l {
        return Err(BalanceError::Translation {
            cylinders: l,
            got: a.len(),
        });
    }
    check_shape(f, l)?;
    let (n, t) = (&f.normal, &f.tangential);
    let mut worst = 0.0f64;
    for i in 0..l {
        let (s, r) = (f.plane[i], f.reaction[i]);
        let x = a[i][0] - (n[i] - n[i + 1] + s);
        let y = a[i][1] - (r - 1.0 + t[i + 1] - t[i]);
        for e in [x, y] {
            worst = if e.is_nan() || worst.is_nan() {
                f64::NAN
            } else {
                worst.max(e.abs())
            };
        }
    }
    Ok(worst)
}

/// The residuals of Eqs. (8)-(10) and the cone excess of `f` for a chain of `cylinders`
/// (module docs).
pub fn balance(f: &DynForces, cylinders: usize, cones: Cones) -> Result<Balance, BalanceError> {
    let l = cylinders;
    check_shape(f, l)?;
    let (n, t) = (&f.normal, &f.tangential);
    let mut b = Balance::default();
    for i in 0..l {
        // cylinder i + 1 of the paper: its left contact is k = i, its right one k = i + 1
        let (s, r) = (f.plane[i], f.reaction[i]);
        let one = Balance {
            horizontal: (n[i + 1] - n[i] - s).abs(),
            vertical: (r - 1.0 + t[i + 1] - t[i]).abs(),
            torque: (0.5 * f.accel[i] - t[i + 1] - t[i] - s).abs(),
            cone: (s.abs() - cones.mu_plane * r).max(0.0),
        };
        b = b.worst(one);
    }
    for k in 0..=l {
        let mu = if k == 0 || k == l {
            cones.mu_wall
        } else {
            cones.mu
        };
        let excess = (t[k].abs() - mu * n[k]).max(0.0);
        b = b.worst(Balance {
            cone: excess,
            ..Balance::default()
        });
    }
    Ok(b)
}
