//! Events inside a step: the first zero crossing of a moving contact's relative velocity
//! (`first_crossing`), contacts that reach rest together (`simultaneous`), and the snap of a
//! contact that comes to rest (`Rest::snap`).

use super::pieces::{rests_at, Ends, Hit};
use super::*;

/// An event inside a (sub-)step, at the fraction `theta` of it.
pub(super) enum Event<F, const L: usize> {
    /// A sliding contact comes to rest, its velocity linear in time up to the solve's at the
    /// end of the (sub-)step (`full` of [`Event::snap`]).
    Linear(F, Rest),
    /// Under a linear drive: a sliding contact comes to rest, or a stuck one leaves its cone.
    Ramp(F, Hit),
}

impl<F: Float, const L: usize> Event<F, L> {
    /// The fraction of the (sub-)step at which the event happens.
    pub(super) fn theta(&self) -> F {
        match self {
            Event::Linear(theta, _) | Event::Ramp(theta, _) => *theta,
        }
    }

    /// Sets every contact that comes to rest at the event exactly to rest in `w` (the
    /// velocities at the event; `before` those at the start of the step, `full` those the
    /// solve gave at the end of a [`Event::Linear`]'s (sub-)step, `ends` the solves at the ends
    /// of a linear drive's piece).
    #[allow(clippy::too_many_arguments)] // the event's states and velocities, each named
    pub(super) fn snap<W: Walls<F>>(
        &self,
        p: &Params<F, W>,
        m: &Implicit<L>,
        (before, full): (&[F; L], &[F; L]),
        ends: Option<&Ends<F, L>>,
        w: &mut [F; L],
        n: usize,
    ) {
        match self {
            Event::Linear(theta, which) => {
                which.snap(p, m, w, n);
                for other in simultaneous(p, m, before, full, *theta, n) {
                    other.snap(p, m, w, n);
                }
            }
            Event::Ramp(s, hit) => {
                if let Hit::Rest(which) = hit {
                    which.snap(p, m, w, n);
                }
                if let Some(ends) = ends {
                    rests_at(p, m, before, ends, *s, n, |r| r.snap(p, m, w, n));
                }
            }
        }
    }
}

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

/// The moving contacts whose velocity, linear from `w0` to `w1`, is at rest at `theta` too
/// (within its round-off there, `64 eps (1 + |u_0| + |u_1|)`: a tolerance on the velocity,
/// not on the instant, so that it does not grow with the step).
fn simultaneous<F: Float, W: Walls<F>, const L: usize>(
    p: &Params<F, W>,
    m: &Implicit<L>,
    w0: &[F; L],
    w1: &[F; L],
    theta: F,
    n: usize,
) -> impl Iterator<Item = Rest> {
    let n = within::<L>(n);
    let eps = ulps::<F>(SWEEP_ULPS);
    let hit = |sigma: i8, u0: F, u1: F| {
        if sigma == STUCK {
            return false;
        }
        let s = F::from_f64(sigma as f64);
        let (a, b) = (s * u0, s * u1);
        let tol = eps * (F::ONE + a.abs() + b.abs());
        a > F::ZERO && b < F::ZERO && (a + (b - a) * theta).abs() <= tol
    };
    let mut planes = [false; L];
    let mut contacts = [false; L];
    let mut right = false;
    for j in 0..n {
        planes[j] = p.mu_plane() != F::ZERO && hit(m.plane[j], F::ONE - w0[j], F::ONE - w1[j]);
    }
    for k in 0..n {
        let mu = if k == 0 { p.mu_wall() } else { p.mu() };
        let (u0, u1) = (u_at(w0, k, n), u_at(w1, k, n));
        contacts[k] = mu != F::ZERO && hit(m.contact[k], u0, u1);
    }
    if p.mu_wall() != F::ZERO {
        right = hit(m.right, w0[n - 1], w1[n - 1]);
    }
    // `get`: the iterator does not see n <= L
    (0..n)
        .filter(move |&j| planes.get(j) == Some(&true))
        .map(Rest::Plane)
        .chain(
            (0..n)
                .filter(move |&k| contacts.get(k) == Some(&true))
                .map(Rest::Contact),
        )
        .chain(right.then_some(Rest::Contact(n)))
}

/// The earliest fraction `theta` in (0, 1) of the step at which a sliding contact's relative
/// velocity, linear in time from `w0` to `w1`, reaches zero.
pub(super) fn first_crossing<F: Float, W: Walls<F>, const L: usize>(
    p: &Params<F, W>,
    m: &Implicit<L>,
    w0: &[F; L],
    w1: &[F; L],
    n: usize,
) -> Option<(F, Rest)> {
    let n = within::<L>(n);
    let eps = ulps::<F>(SWEEP_ULPS);
    let mut best: Option<(F, Rest)> = None;
    let mut consider = |which: Rest, sigma: i8, u0: F, u1: F, scale: F| {
        if sigma == STUCK {
            return;
        }
        let s = F::from_f64(sigma as f64);
        let (a, b) = (s * u0, s * u1);
        let tol = eps * scale;
        if a > tol && b < -tol {
            let theta = a / (a - b);
            if theta < F::ONE && best.map_or(true, |(x, _)| theta < x) {
                best = Some((theta, which));
            }
        }
    };
    if p.mu_plane() != F::ZERO {
        for j in 0..n {
            consider(
                Rest::Plane(j),
                m.plane[j],
                F::ONE - w0[j],
                F::ONE - w1[j],
                F::ONE + w0[j].abs() + w1[j].abs(),
            );
        }
    }
    let scale = |k: usize| {
        let mut s = F::ONE;
        for j in k.saturating_sub(1)..(k + 1).min(n) {
            s += w0[j].abs() + w1[j].abs();
        }
        s
    };
    if p.mu_wall() != F::ZERO {
        consider(Rest::Contact(0), m.contact[0], w0[0], w1[0], scale(0));
        consider(Rest::Contact(n), m.right, w0[n - 1], w1[n - 1], scale(n));
    }
    if p.mu() != F::ZERO {
        for k in 1..n {
            consider(
                Rest::Contact(k),
                m.contact[k],
                u_at(w0, k, n),
                u_at(w1, k, n),
                scale(k),
            );
        }
    }
    best
}
