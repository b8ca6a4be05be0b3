//! The contact states of the stick-capturing step, which the stepper keeps between steps for
//! the warm start: each plane contact, contact between neighbours and wall contact either
//! slides (its code the sign of its relative velocity, `1 - omega'_j` on the plane, `u_k` between
//! cylinders, `omega'` at a wall, units of `v_p`) or sticks (code [`STUCK`]), and each
//! redundant ground has the saturation sign of its force. Guessed from the velocities at the
//! first step, frozen where a contact moves at the start of a (sub-)step.

use crate::float::Float;
use crate::forces::u_at;
use crate::length::within;
use crate::tolerance::{ulps, SWEEP_ULPS};

/// Contact state code: stuck (sliding contacts store the sign of their relative velocity).
pub(super) const STUCK: i8 = 0;

/// Stick-capturing implicit stepper (Moreau-Jean), holding the contact states of the last step
/// for the warm start. Create with [`Implicit::new`] (or `Default`, 8 + 4 L iterations at most).
/// `L = 0` does not compile:
///
/// ```compile_fail
/// let _ = rollchain::Implicit::<0>::new(8);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Implicit<const L: usize> {
    /// Plane contacts: sign of `1 - omega'_i` when sliding, 0 when stuck.
    pub(super) plane: [i8; L],
    /// Saturation sign of each plane contact (sign of its force when it is a redundant ground).
    pub(super) plane_q: [i8; L],
    /// Contacts `k = 0..L-1` (0 = left wall): sign of the relative velocity, 0 when stuck.
    pub(super) contact: [i8; L],
    /// Right wall contact `k = L`.
    pub(super) right: i8,
    /// Saturation sign of the right wall.
    pub(super) right_q: i8,
    /// States have been guessed from the velocities once.
    pub(super) started: bool,
    pub(super) max_iterations: u16,
}

impl<const L: usize> Default for Implicit<L> {
    fn default() -> Self {
        Self::new(8 + 4 * L.min(4000) as u16)
    }
}

impl<const L: usize> Implicit<L> {
    const NONEMPTY: () = assert!(L > 0, "a chain needs at least one cylinder (L >= 1)");

    /// An implicit stepper that gives up after `max_iterations` solves per step (at least 1).
    pub fn new(max_iterations: u16) -> Self {
        #[allow(clippy::let_unit_value)]
        let () = Self::NONEMPTY;
        Self {
            plane: [1; L],
            plane_q: [1; L],
            contact: [1; L],
            right: 1,
            right_q: 1,
            started: false,
            max_iterations: max_iterations.max(1),
        }
    }

    /// Contact states of the last step: `(plane, contacts 0..L-1, right wall)`, each the sign
    /// of the sliding velocity or 0 when stuck.
    pub fn states(&self) -> ([i8; L], [i8; L], i8) {
        (self.plane, self.contact, self.right)
    }

    /// Saturation signs `(plane, right wall)`: the sign a stuck contact's force takes when it is
    /// a redundant ground of a hyperstatic cluster (see the module docs).
    pub fn saturation(&self) -> ([i8; L], i8) {
        (self.plane_q, self.right_q)
    }

    /// Copies the states of the first `n` cylinders' contacts, the right wall's and the
    /// settings from `src` (what a whole copy gives for the steps of a chain of `n`).
    #[inline(always)]
    pub(super) fn assign(&mut self, src: &Self, n: usize) {
        let n = within::<L>(n);
        self.plane[..n].copy_from_slice(&src.plane[..n]);
        self.plane_q[..n].copy_from_slice(&src.plane_q[..n]);
        self.contact[..n].copy_from_slice(&src.contact[..n]);
        self.right = src.right;
        self.right_q = src.right_q;
        self.started = src.started;
        self.max_iterations = src.max_iterations;
    }

    /// Guesses the states from the velocities: sliding with the sign of the relative velocity,
    /// stuck where it is zero.
    pub(super) fn guess<F: Float>(&mut self, omega: &[F; L], n: usize) {
        let n = within::<L>(n);
        for j in 0..n {
            self.plane[j] = (F::ONE - omega[j]).sgn();
            self.plane_q[j] = 1;
            self.contact[j] = u_at(omega, j, n).sgn();
        }
        self.right = omega[n - 1].sgn();
        self.right_q = if self.right == 0 { 1 } else { self.right };
    }
}

/// Contacts whose state is fixed by their velocity at the start of a (sub-)step.
#[derive(Clone)]
pub(super) struct Frozen<const L: usize> {
    pub(super) plane: [bool; L],
    pub(super) contact: [bool; L],
    pub(super) right: bool,
}

impl<const L: usize> Implicit<L> {
    /// Sets every contact that moves at `w` (beyond round-off) to slide with the sign of its
    /// velocity, and marks which ones these are in `f` (its first `n` slots).
    pub(super) fn freeze<F: Float>(&mut self, w: &[F; L], n: usize, f: &mut Frozen<L>) {
        let n = within::<L>(n);
        let eps = ulps::<F>(SWEEP_ULPS);
        f.right = false;
        let moving = |u: F, scale: F| u.abs() > eps * scale;
        for j in 0..n {
            let u = F::ONE - w[j];
            let moves = moving(u, F::ONE + w[j].abs());
            if moves {
                if self.plane[j] == STUCK {
                    self.plane_q[j] = u.sgn();
                }
                self.plane[j] = u.sgn();
            }
            f.plane[j] = moves;
        }
        for k in 0..n {
            let scale = if k == 0 {
                F::ONE + w[0].abs()
            } else {
                F::ONE + w[k - 1].abs() + w[k].abs()
            };
            let u = u_at(w, k, n);
            let moves = moving(u, scale);
            if moves {
                self.contact[k] = u.sgn();
            }
            f.contact[k] = moves;
        }
        let u = w[n - 1];
        if moving(u, F::ONE + u.abs()) {
            if self.right == STUCK {
                self.right_q = u.sgn();
            }
            self.right = u.sgn();
            f.right = true;
        }
    }
}
