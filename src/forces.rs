//! The forces of a solve: their record [`Forces`] (units of m g; accelerations in units of
//! `g / R`) and the [`ForceSink`] that receives them, the checks on them (finite, admissible:
//! `N_k >= 0`, `R_i >= 0`) and the contacts' relative velocities `u_k` (units of `v_p`).
//! The solve itself is in `recurrence`.

use crate::error::{Quantity, StepError};
use crate::float::Float;
use crate::length::within;

/// Receives the forces of a solve: the left wall first, then every cylinder once, in an
/// unspecified order (the solve works from both ends). `()` discards them at no cost; [`Forces`]
/// stores them.
pub trait ForceSink<F: Float, const L: usize> {
    /// The left wall contact: `N_0`, `T_0`, and the compression `C(t')`.
    fn left_wall(&mut self, n0: F, t0: F, compression: F);
    /// Cylinder `j` (0-based, the paper's `i = j + 1`): `N_i`, `T_i` of its right contact,
    /// plane forces `R_i`, `S_i`, and its acceleration `d omega'_i / d t'`.
    fn cylinder(&mut self, j: usize, n: F, t: F, r: F, s: F, accel: F);
}

impl<F: Float, const L: usize> ForceSink<F, L> for () {
    #[inline(always)]
    fn left_wall(&mut self, _: F, _: F, _: F) {}
    #[inline(always)]
    fn cylinder(&mut self, _: usize, _: F, _: F, _: F, _: F, _: F) {}
}

/// All forces of one solve (units of m g) and the accelerations (units of `g / R`, i.e.
/// `d omega' / d t'`). A chain of `n < L` cylinders ([`crate::Chain::with_length`]) writes the
/// first `n` entries of each array (its right wall is `normal[n - 1]`) and leaves the others.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Forces<F, const L: usize> {
    /// Compression `C(t')` the solve used.
    pub compression: F,
    /// `N_0`, left wall normal force.
    pub n_left: F,
    /// `T_0`, left wall tangential force.
    pub t_left: F,
    /// `N_i`, `i = 1..=L` (index `i - 1`); `N_L` is the right wall.
    pub normal: [F; L],
    /// `T_i`, `i = 1..=L` (index `i - 1`).
    pub tangential: [F; L],
    /// `R_i`, plane normal reaction on cylinder `i` (index `i - 1`).
    pub reaction: [F; L],
    /// `S_i`, plane tangential force on cylinder `i` (index `i - 1`), positive along the
    /// plane's motion.
    pub plane: [F; L],
    /// `d omega'_i / d t'` (index `i - 1`).
    pub accel: [F; L],
}

impl<F: Float, const L: usize> Default for Forces<F, L> {
    fn default() -> Self {
        let z = [F::ZERO; L];
        Self {
            compression: F::ZERO,
            n_left: F::ZERO,
            t_left: F::ZERO,
            normal: z,
            tangential: z,
            reaction: z,
            plane: z,
            accel: z,
        }
    }
}

impl<F: Float, const L: usize> Forces<F, L> {
    /// Reports the record to `sink`: the left wall, then cylinders `0..n` in order (`n <= L`
    /// the chain's length).
    #[inline(always)]
    pub(crate) fn report<K: ForceSink<F, L>>(&self, sink: &mut K, n: usize) {
        sink.left_wall(self.n_left, self.t_left, self.compression);
        for j in 0..within::<L>(n) {
            let (n, t, r) = (self.normal[j], self.tangential[j], self.reaction[j]);
            sink.cylinder(j, n, t, r, self.plane[j], self.accel[j]);
        }
    }

    /// The first NaN or infinite entry, in the order: the compression; contacts `k = 0..=L`
    /// (`N_k`, then `T_k`); cylinders `i = 1..=L` (`R_i`, `S_i`, then the acceleration).
    #[inline]
    pub fn first_non_finite(&self) -> Option<(Quantity, usize)> {
        self.first_non_finite_in(L)
    }

    /// [`Forces::first_non_finite`] over the first `n <= L` cylinders (a chain's length).
    #[inline]
    pub(crate) fn first_non_finite_in(&self, n: usize) -> Option<(Quantity, usize)> {
        let n = within::<L>(n);
        // Fast path, one pass without branches (the ordered search runs only on failure):
        // `x * 0` is 0 for a finite `x` and NaN otherwise, and a sum of zeros is 0.
        let z = F::ZERO;
        let mut acc = (self.compression * z + self.n_left * z) + self.t_left * z;
        for j in 0..n {
            let contact = self.normal[j] * z + self.tangential[j] * z;
            let plane = (self.reaction[j] * z + self.plane[j] * z) + self.accel[j] * z;
            acc += contact + plane;
        }
        let ok = acc == z;
        if ok {
            None
        } else {
            self.scan_non_finite(n)
        }
    }

    /// [`Forces::first_non_finite`]'s ordered search.
    #[cold]
    fn scan_non_finite(&self, n: usize) -> Option<(Quantity, usize)> {
        if !self.compression.is_finite() {
            return Some((Quantity::Compression, 0));
        }
        for k in 0..=n {
            let (n, t) = (self.normal_at(k), self.tangential_at(k));
            if !n.unwrap_or(F::ZERO).is_finite() {
                return Some((Quantity::Normal, k));
            }
            if !t.unwrap_or(F::ZERO).is_finite() {
                return Some((Quantity::Tangential, k));
            }
        }
        for j in 0..n {
            let cylinder = [
                (Quantity::Reaction, self.reaction[j]),
                (Quantity::Plane, self.plane[j]),
                (Quantity::Accel, self.accel[j]),
            ];
            if let Some(&(q, _)) = cylinder.iter().find(|(_, v)| !v.is_finite()) {
                return Some((q, j + 1));
            }
        }
        None
    }

    /// [`Forces::first_non_finite`] as the step error at `time`, then [`finite_omega`] (the
    /// first `n` cylinders).
    #[inline]
    pub(crate) fn finite(&self, omega: &[F; L], time: F, n: usize) -> Result<(), StepError> {
        match self.first_non_finite_in(n) {
            None => finite_omega(omega, time, n),
            Some((quantity, index)) => Err(StepError::NotFinite {
                quantity,
                index,
                time: time.to_f64(),
            }),
        }
    }

    /// Admissibility: the first `N_k < -slack (1 + |N_k| + |C|)` (the chain opens), else the
    /// first `R_i < -slack (1 + |R_i| + |C|)` (a cylinder lifts off). `slack` is the round-off
    /// allowance relative to the forces (0 for a strict check). The first `n` cylinders.
    pub(crate) fn admissible(&self, slack: F, time: F, n: usize) -> Result<(), StepError> {
        let tol = |v: F| slack * (F::ONE + v.abs() + self.compression.abs());
        // the common case first, in one pass without early exit (it vectorises); the loops
        // below name the first violation. `!(v < ..)`: a NaN passes here, as in the loops.
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        let ok = |v: F| !(v < -tol(v));
        let normal = self.normal.iter().take(n).fold(true, |all, &v| all & ok(v));
        let reaction = self
            .reaction
            .iter()
            .take(n)
            .fold(true, |all, &v| all & ok(v));
        if ok(self.n_left) & normal & reaction {
            return Ok(());
        }
        let opens = |contact: usize, n: F| StepError::ChainOpens {
            contact,
            normal: n.to_f64(),
            time: time.to_f64(),
        };
        if self.n_left < -tol(self.n_left) {
            return Err(opens(0, self.n_left));
        }
        for (j, &nk) in self.normal.iter().take(n).enumerate() {
            if nk < -tol(nk) {
                return Err(opens(j + 1, nk));
            }
        }
        for (j, &r) in self.reaction.iter().take(n).enumerate() {
            if r < -tol(r) {
                return Err(StepError::LiftsOff {
                    cylinder: j + 1,
                    reaction: r.to_f64(),
                    time: time.to_f64(),
                });
            }
        }
        Ok(())
    }

    /// `N_k` for contact `k = 0..=L`; `None` past the right wall.
    pub fn normal_at(&self, k: usize) -> Option<F> {
        if k == 0 {
            Some(self.n_left)
        } else {
            self.normal.get(k - 1).copied()
        }
    }
    /// `T_k` for contact `k = 0..=L`; `None` past the right wall.
    pub fn tangential_at(&self, k: usize) -> Option<F> {
        if k == 0 {
            Some(self.t_left)
        } else {
            self.tangential.get(k - 1).copied()
        }
    }
}

impl<F: Float, const L: usize> ForceSink<F, L> for Forces<F, L> {
    #[inline(always)]
    fn left_wall(&mut self, n0: F, t0: F, compression: F) {
        self.compression = compression;
        self.n_left = n0;
        self.t_left = t0;
    }
    #[inline(always)]
    fn cylinder(&mut self, j: usize, n: F, t: F, r: F, s: F, accel: F) {
        if j < L {
            self.normal[j] = n;
            self.tangential[j] = t;
            self.reaction[j] = r;
            self.plane[j] = s;
            self.accel[j] = accel;
        }
    }
}

/// The first non-finite new angular velocity `omega'_i` (of the first `n`) as the step error at
/// `time`.
#[inline]
pub(crate) fn finite_omega<F: Float, const L: usize>(
    omega: &[F; L],
    time: F,
    n: usize,
) -> Result<(), StepError> {
    if omega.iter().take(n).fold(true, |ok, w| ok & w.is_finite()) {
        return Ok(());
    }
    let j = omega
        .iter()
        .take(n)
        .position(|w| !w.is_finite())
        .unwrap_or(0);
    Err(StepError::NotFinite {
        quantity: Quantity::Omega,
        index: j + 1,
        time: time.to_f64(),
    })
}

/// Relative velocity of contact `k` of a chain of `n <= L` cylinders (units of `v_p`, the
/// walls do not rotate): `u_0 = omega'_1`, `u_k = omega'_k + omega'_{k+1}`, `u_n = omega'_n`
/// (the right wall).
#[inline(always)]
pub(crate) fn u_at<F: Float, const L: usize>(omega: &[F; L], k: usize, n: usize) -> F {
    let n = within::<L>(n);
    if k == 0 {
        omega[0]
    } else if k >= n {
        // k == n; `>=` lets the compiler see that the arm below indexes within the array
        omega[n - 1]
    } else {
        omega[k - 1] + omega[k]
    }
}
