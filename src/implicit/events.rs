//! Events inside a step: the first zero crossing of a moving contact's relative velocity
//! (`first_crossing`), contacts that reach rest together (`simultaneous`), and the snap of a
//! contact that comes to rest (`Rest::snap`).

use super::contacts::{Implicit, STUCK};
use super::pieces::{rests_at, Ends, Hit};
use super::rest::Rest;
use crate::float::Float;
use crate::forces::u_at;
use crate::length::within;
use crate::params::{Params, Walls};
use crate::tolerance::{ulps, SWEEP_ULPS};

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
