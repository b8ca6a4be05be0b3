//! A contact that comes to rest ([`Rest`]): the plane contact of a cylinder or a contact
//! `k` (0 and `n` the walls), and its snap to exactly zero relative velocity (units of `v_p`),
//! which moves whole clusters of locked cylinders.

use super::contacts::{Implicit, STUCK};
use crate::float::Float;
use crate::forces::u_at;
use crate::length::within;
use crate::params::{Params, Walls};

/// A contact that comes to rest: plane contact of cylinder `j` (0-based) or contact `k`.
#[derive(Clone, Copy, Debug)]
pub(super) enum Rest {
    Plane(usize),
    Contact(usize),
}

impl Rest {
    /// Sets the contact's relative velocity to exactly zero (the split's linear estimate of the
    /// instant leaves a residue of the drive's curvature, which a stick target `u / h` over a
    /// short remainder `h` would amplify). The correction moves whole clusters of cylinders
    /// locked by stuck contacts (their internal velocities stay exact), and never a cluster held
    /// by a stuck plane or wall contact when the other side can move instead.
    pub(super) fn snap<F: Float, W: Walls<F>, const L: usize>(
        self,
        p: &Params<F, W>,
        m: &Implicit<L>,
        w: &mut [F; L],
        n: usize,
    ) {
        let n = within::<L>(n);
        // Cluster [a, b] of cylinder j, and whether a stuck ground holds it.
        // `move` (and `get`): the closures see `n` and the indices in range, with no bounds check
        let span = move |j: usize| {
            let n = within::<L>(n);
            let j = j.min(n - 1); // j < n already; the compiler can then drop the bounds checks
            let stuck = |k: usize| p.mu() != F::ZERO && m.contact.get(k) == Some(&STUCK);
            let (mut a, mut b) = (j, j);
            while a > 0 && stuck(a) {
                a -= 1;
            }
            while b + 1 < n && stuck(b + 1) {
                b += 1;
            }
            let plane = m.plane.get(a..=b).unwrap_or(&[]); // a <= b < n: never empty
            let mut held = p.mu_plane() != F::ZERO && plane.contains(&STUCK);
            held |= a == 0 && p.mu_wall() != F::ZERO && m.contact[0] == STUCK;
            held |= b == n - 1 && p.mu_wall() != F::ZERO && m.right == STUCK;
            (a, b, held)
        };
        // Sets cylinder j to v and its cluster alternately around it.
        let set = |w: &mut [F; L], j: usize, v: F| {
            let (a, b, _) = span(j);
            for (k, x) in w.iter_mut().enumerate().take(b + 1).skip(a) {
                *x = if (k + j) % 2 == 0 { v } else { -v };
            }
        };
        match self {
            Rest::Plane(j) => set(w, j, F::ONE),
            Rest::Contact(0) => set(w, 0, F::ZERO),
            // k <= n; `>=` lets the compiler see that k - 1 and k index within w below
            Rest::Contact(k) if k >= n => set(w, n - 1, F::ZERO),
            Rest::Contact(k) => {
                let (_, _, left_held) = span(k - 1);
                let (_, _, right_held) = span(k);
                if left_held {
                    let v = -w[k - 1];
                    set(w, k, v);
                } else if right_held {
                    let v = -w[k];
                    set(w, k - 1, v);
                } else {
                    let d = F::HALF * u_at(w, k, n);
                    let v = w[k - 1] - d;
                    set(w, k - 1, v);
                    set(w, k, -v);
                }
            }
        }
    }
}
