//! Exact events under a drive that is linear on the (sub-)step, `C(t + s h) = C_0 + (C_1 - C_0) s`
//! for `s` in `[0, 1]`.
//!
//! While the contact states hold, every force and acceleration is affine in `C`, so with
//! `d_0 = h a(C_0)` and `d_1 = h a(C_1)` the solves' velocity increments at the two ends,
//!
//! * `omega'(s) = omega'(0) + d_0 s + (d_1 - d_0) s^2 / 2` (units of `v_p / R`): a sliding
//!   contact's relative velocity is quadratic in `s`, and it comes to rest at a root of it;
//! * a stuck contact's cone margins `mu N -+ T` (units of m g) are linear in `s`, and it is
//!   released where one of them reaches zero.
//!
//! Both instants are solved in closed form, and the earliest one splits the step.

use super::contacts::{Frozen, Implicit, STUCK};
use super::rest::Rest;
use super::states::{implicit_solve, Solver};
use super::sweep::{solve_states, Interval, Solution, Sweep};
use crate::error::StepError;
use crate::float::Float;
use crate::forces::u_at;
use crate::length::{within, Length};
use crate::params::{Params, Walls};
use crate::tolerance::{ulps, SWEEP_ULPS};

/// The solves at the two ends of a linear piece of the drive, for the same contact states:
/// forces and new velocities at `C_0` and at `C_1` (and the first solve of an iteration run at
/// a point of the piece). Kept in the stepper's work space.
///
/// The two ends' solutions trade places from one piece to the next (`start` says which is
/// the start's): the end of a piece is the start of the next one, whose forces are then those
/// the end's solution holds.
#[derive(Clone)]
pub(super) struct Ends<F, const L: usize> {
    ends: [Solution<F, L>; 2],
    start: usize,
    first: Solution<F, L>,
}

impl<F: Float, const L: usize> Ends<F, L> {
    pub(super) fn new() -> Self {
        Ends {
            ends: [Solution::zero(1), Solution::zero(2)],
            start: 0,
            first: Solution::zero(3),
        }
    }
    /// The solve at the start of the piece.
    pub(super) fn start(&self) -> &Solution<F, L> {
        &self.ends[self.start & 1]
    }
    /// The solve at the end of the piece.
    pub(super) fn end(&self) -> &Solution<F, L> {
        &self.ends[(self.start + 1) & 1]
    }
    /// Both, to solve or check.
    fn both(&mut self) -> (&mut Solution<F, L>, &mut Solution<F, L>) {
        let [a, b] = &mut self.ends;
        if self.start & 1 == 0 {
            (a, b)
        } else {
            (b, a)
        }
    }
}

/// A piece of the step over which the drive is linear: the mean solve's interval (its `c` the
/// mean, its `h` the piece's length), the drive at the two ends and the piece's start `t`.
#[derive(Clone, Copy)]
pub(super) struct Ramp<'a, F: Float, W: Walls<F>, N: Length> {
    pub(super) iv: Interval<'a, F, W, N>,
    pub(super) c0: F,
    pub(super) c1: F,
    pub(super) t: F,
}

impl<F: Float, W: Walls<F>, N: Length> Ramp<'_, F, W, N> {
    /// The solves of the states `m` at the two ends, into `ends`.
    fn ends<const L: usize>(
        &self,
        w: &[F; L],
        m: &Implicit<L>,
        ends: &mut Ends<F, L>,
        sw: &mut Sweep<F, L>,
    ) -> Result<(), StepError> {
        let t = self.iv.ctx.time;
        let at = |c: F| Interval { c, ..self.iv };
        // the last end's forces are the start's if it was solved at `c0` with the forms that
        // this solve will use (the same bits either way; only what is evaluated differs)
        if sw.holds(ends.end(), self.c0, self.iv.ctx.control) {
            ends.start ^= 1;
        }
        let (start, end) = ends.both();
        solve_states(at(self.c0), w, m, start, sw).map_err(|d| d.at(t))?;
        solve_states(at(self.c1), w, m, end, sw).map_err(|d| d.at(t))?;
        Ok(())
    }

    /// The earliest event of the piece for the states `trial` that the mean drive gave (from
    /// the states `m` before the iteration, whose solve is `x`). If those states do not hold at
    /// the start of the piece, the iteration is run again with the drive at the start, and
    /// where that leaves a stuck force on the edge of its cone, leaving it, with the drive a
    /// hair after the start (`trial` and `x` are updated). Without an event, the forces at
    /// both ends must be admissible (they are affine in `C`, so they are inside the piece too).
    /// The ends' solves are left in `ends`.
    #[allow(clippy::too_many_arguments)] // the piece's states, solves and work space, each named
    pub(super) fn event<const L: usize>(
        &self,
        w: &[F; L],
        m: &Implicit<L>,
        trial: &mut Implicit<L>,
        x: &mut Solution<F, L>,
        frozen: Option<&Frozen<L>>,
        ends: &mut Ends<F, L>,
        sv: &mut Solver<F, L>,
    ) -> Result<Option<Found<F>>, StepError> {
        let (p, n) = (self.iv.ctx.params, self.iv.ctx.n::<L>());
        // The shortest fraction of the piece that moves the time `t` on (4 ulps of it).
        let res = F::from_f64(4.0) * F::EPSILON * (F::ONE + self.t.abs()) / self.iv.h;
        self.ends(w, trial, ends, &mut sv.sweep)?;
        // whether the states hold at the start, the first event and the edge release, in one
        // pass over the contacts (each a function of the states and the ends' solves)
        let mut scan = Scan::of(p, trial, w, ends, res, n);
        if !scan.hold {
            self.iterate_at(F::ZERO, w, m, (trial, x, frozen), ends, sv)?;
            scan = Scan::of(p, trial, w, ends, res, n);
        }
        let mut found = scan.found;
        if let Some(hair) = scan.hair {
            // A stuck force on the edge of its cone at the start, leaving it: the states just
            // after the start, from the drive a hair later (where its margin is `4 EDGE` round-offs
            // below zero; an event inside the hair would be taken at its end).
            let from = *trial;
            self.iterate_at(hair, w, &from, (trial, x, frozen), ends, sv)?;
            found = first_event(p, trial, w, ends, n).filter(|&(s, _)| s > hair);
        }
        let t = self.iv.ctx.time;
        if found.is_none() {
            let (start, end) = ends.both();
            start.admissible(t, n)?;
            end.admissible(t, n)?;
        }
        Ok(found)
    }
}

impl<F: Float, W: Walls<F>, N: Length> Ramp<'_, F, W, N> {
    /// Runs the iteration with the drive at the fraction `s` of the piece, from the states `m`
    /// (into `trial`), and solves the mean (`x`) and the ends (`ends`) for those states.
    #[allow(clippy::type_complexity)] // the piece's states and solve, as `event` holds them
    fn iterate_at<const L: usize>(
        &self,
        s: F,
        w: &[F; L],
        m: &Implicit<L>,
        (trial, x, frozen): (&mut Implicit<L>, &mut Solution<F, L>, Option<&Frozen<L>>),
        ends: &mut Ends<F, L>,
        sv: &mut Solver<F, L>,
    ) -> Result<(), StepError> {
        let t = self.iv.ctx.time;
        let at = Interval {
            c: self.c0 + (self.c1 - self.c0) * s,
            ..self.iv
        };
        let mut states = *m;
        let first = &mut ends.first;
        solve_states(at, w, &states, first, &mut sv.sweep).map_err(|d| d.at(t))?;
        implicit_solve(at, w, &mut states, first, frozen, sv)?;
        *trial = states;
        solve_states(self.iv, w, trial, x, &mut sv.sweep).map_err(|d| d.at(t))?;
        self.ends(w, trial, ends, &mut sv.sweep)
    }
}

/// Adds to `inc` the integral of `omega'` over the fraction `theta` of a piece of length `h`
/// that starts at `w`: `h (w theta + d_0 theta^2 / 2 + (d_1 - d_0) theta^3 / 6)` on a linear
/// drive's piece (`ends`), otherwise the trapezoid `h theta (w + w1) / 2` to the velocities
/// `w1` at `theta`.
pub(super) fn integral<F: Float, const L: usize>(
    inc: &mut [F; L],
    h: F,
    theta: F,
    w: &[F; L],
    ends: Option<&Ends<F, L>>,
    w1: &[F; L],
    n: usize,
) {
    let n = within::<L>(n);
    let third = F::ONE / F::from_f64(3.0);
    let sixth = F::HALF * third;
    for j in 0..n {
        inc[j] += match ends {
            Some(e) => {
                let d0 = e.start().omega[j] - w[j];
                let d1 = e.end().omega[j] - w[j];
                h * theta * (w[j] + theta * (F::HALF * d0 + theta * sixth * (d1 - d0)))
            }
            None => F::HALF * (h * theta) * (w[j] + w1[j]),
        };
    }
}

/// What happens at an event of a piece.
#[derive(Clone, Copy, Debug)]
pub(super) enum Hit {
    /// A sliding contact comes to rest.
    Rest(Rest),
    /// A stuck contact leaves its cone.
    Release,
}

/// An event found in a piece: its fraction `s` of the piece, and what happens.
pub(super) type Found<F> = (F, Hit);

/// A contact's relative velocity as a quadratic in `s`: `u0 + b s + c s^2`.
#[derive(Clone, Copy)]
struct Quadratic<F> {
    u0: F,
    b: F,
    c: F,
    /// Round-off of the velocities involved.
    tol: F,
}

impl<F: Float> Quadratic<F> {
    /// Relative velocity of `which` (plane contact: `1 - omega'_j`; contact `k`: [`u_at`]) from
    /// the start velocities `w` and the ends' new velocities.
    fn of<const L: usize>(which: Rest, w: &[F; L], ends: &Ends<F, L>, n: usize) -> Self {
        let n = within::<L>(n);
        let eps = ulps::<F>(SWEEP_ULPS);
        let (w0, w1) = (&ends.start().omega, &ends.end().omega);
        // `lin` of the increments `d = v - w` (plane contact: `-d_j`; contact `k`: [`u_at`] of
        // `d`, the walls' `d_0` and `d_{n-1}`)
        // (`j < n` by every caller; clamped so that the compiler sees it within the array)
        let d = |v: &[F; L], j: usize| {
            let j = j.min(L - 1);
            v[j] - w[j]
        };
        let lin = |v: &[F; L], j: usize| match which {
            Rest::Plane(_) => -d(v, j),
            Rest::Contact(0) => d(v, 0),
            Rest::Contact(k) if k >= n => d(v, n - 1),
            Rest::Contact(k) => d(v, k - 1) + d(v, k),
        };
        // within the array (j < n, k <= n), clamped so that the compiler sees it
        let idx = match which {
            Rest::Plane(j) => j.min(n - 1),
            Rest::Contact(k) => k.min(n - 1),
        };
        // the round-off scale of the cylinders `idx - 1 ..= idx` that `lin` reads
        let mut scale = F::ONE;
        for j in idx.saturating_sub(1)..(idx + 1).min(n) {
            scale += w[j].abs() + w0[j].abs() + w1[j].abs();
        }
        let u0 = match which {
            Rest::Plane(_) => F::ONE - w[idx],
            Rest::Contact(k) => u_at(w, k, n),
        };
        let (b, b1) = (lin(w0, idx), lin(w1, idx));
        Quadratic {
            u0,
            b,
            c: F::HALF * (b1 - b),
            tol: eps * scale,
        }
    }

    /// `sigma u(s)`.
    fn signed(self, sigma: F, s: F) -> F {
        sigma * (self.u0 + (self.b + self.c * s) * s)
    }

    /// The earliest `s` in `(0, 1)` at which `sigma u`, positive at the start (or at rest and
    /// growing), comes back to zero and goes below its round-off.
    fn rest(self, sigma: i8) -> Option<F> {
        let sg = F::from_f64(sigma as f64);
        let (a, b, c) = (sg * self.u0, sg * self.b, sg * self.c);
        let z = F::ZERO;
        if a > self.tol && b >= z && c >= z {
            // moving away from rest: no root in (0, 1) (nor does `smallest_root` find one)
            return None;
        }
        let root = if a > self.tol {
            smallest_root(a, b, c)?
        } else if a.abs() <= self.tol && b > self.tol && c < z {
            // At rest and sliding away: back at rest at s = -b / c.
            -b / c
        } else {
            return None;
        };
        if !(root > z && root < F::ONE) {
            return None;
        }
        // A real crossing: below round-off at the end, or at the minimum inside.
        let vertex = if c > z { -b / (F::TWO * c) } else { F::ONE };
        let low = if vertex > root && vertex < F::ONE {
            self.signed(sg, vertex)
        } else {
            self.signed(sg, F::ONE)
        };
        (low < -self.tol).then_some(root)
    }
}

/// The smallest positive root of `a + b s + c s^2` with `a > 0` (stable form of the quadratic
/// formula), if there is a real one.
fn smallest_root<F: Float>(a: F, b: F, c: F) -> Option<F> {
    let z = F::ZERO;
    if c == z {
        return (b < z).then(|| -a / b);
    }
    let disc = b * b - F::TWO * F::TWO * a * c;
    if disc < z {
        return None;
    }
    let sq = disc.sqrt();
    let q = -F::HALF * (b + if b < z { -sq } else { sq });
    // Roots q / c and a / q; a > 0 rules out q = 0 with a real root.
    let (r1, r2) = (q / c, if q == z { F::MAX } else { a / q });
    let pos = |r: F| if r > z { r } else { F::MAX };
    let r = pos(r1).min_f(pos(r2));
    (r < F::MAX).then_some(r)
}

/// `min` for the kernel's floats (neither is NaN here).
trait MinF {
    fn min_f(self, other: Self) -> Self;
}
impl<F: Float> MinF for F {
    fn min_f(self, other: Self) -> Self {
        if other < self {
            other
        } else {
            self
        }
    }
}

/// The cone margins `mu N - T` and `mu N + T` of a stuck contact that is not a redundant
/// ground (whose force sits on its cone by the selection rule): plane contact `j`, contact
/// `k = 0..n-1` or the right wall `k = n`, in the solve `x`.
fn margins<F: Float, W: Walls<F>, const L: usize>(
    p: &Params<F, W>,
    which: Rest,
    x: &Solution<F, L>,
    n: usize,
) -> (F, F, F) {
    let n = within::<L>(n);
    let (mu, n, t) = match which {
        // j < n and k <= n; clamped (`min`, `>=`) so that the compiler sees it
        Rest::Plane(j) => {
            let j = j.min(n - 1);
            (p.mu_plane(), x.f.reaction[j], x.f.plane[j])
        }
        Rest::Contact(0) => (p.mu_wall(), x.f.n_left, x.f.t_left),
        Rest::Contact(k) if k >= n => (p.mu_wall(), x.f.normal[n - 1], x.f.tangential[n - 1]),
        Rest::Contact(k) => (p.mu(), x.f.normal[k - 1], x.f.tangential[k - 1]),
    };
    let tol = ulps::<F>(SWEEP_ULPS) * (F::ONE + n.abs() + t.abs() + x.f.compression.abs());
    (mu * n - t, mu * n + t, tol)
}

/// Every frictional contact with its state code (sign of its sliding, or [`STUCK`]), and
/// whether it is a redundant ground.
fn contacts<F: Float, W: Walls<F>, const L: usize>(
    p: &Params<F, W>,
    m: &Implicit<L>,
    x: &Solution<F, L>,
    n: usize,
    mut f: impl FnMut(Rest, i8, bool),
) {
    let n = within::<L>(n);
    let z = F::ZERO;
    if p.mu_plane() != z {
        for j in 0..n {
            f(Rest::Plane(j), m.plane[j], x.sat_plane[j]);
        }
    }
    if p.mu_wall() != z {
        f(Rest::Contact(0), m.contact[0], false);
        f(Rest::Contact(n), m.right, x.sat_right);
    }
    if p.mu() != z {
        for k in 1..n {
            f(Rest::Contact(k), m.contact[k], false);
        }
    }
}

/// The earliest event inside the piece, as the fraction `s` in `(0, 1)`: a sliding contact
/// coming to rest or a stuck one leaving its cone.
pub(super) fn first_event<F: Float, W: Walls<F>, const L: usize>(
    p: &Params<F, W>,
    m: &Implicit<L>,
    w: &[F; L],
    ends: &Ends<F, L>,
    n: usize,
) -> Option<Found<F>> {
    let mut best: Option<Found<F>> = None;
    let mut take = |s: F, what: Hit| {
        if best.map_or(true, |(b, _)| s < b) {
            best = Some((s, what));
        }
    };
    contacts(p, m, ends.start(), n, |which, state, sat| {
        if state != STUCK {
            if let Some(s) = Quadratic::of(which, w, ends, n).rest(state) {
                take(s, Hit::Rest(which));
            }
        } else if !sat {
            let (lo0, hi0, tol) = margins(p, which, ends.start(), n);
            let (lo1, hi1, _) = margins(p, which, ends.end(), n);
            for (g0, g1) in [(lo0, lo1), (hi0, hi1)] {
                // On the edge at the start (within round-off, either side), and leaving it:
                // released at once.
                if g0 >= -F::from_f64(EDGE) * tol && g1 < -tol {
                    let g0 = if g0 > F::ZERO { g0 } else { F::ZERO };
                    take(g0 / (g0 - g1), Hit::Release);
                }
            }
        }
    });
    best
}

/// What one pass over the contacts says of a piece, with every margin and quadratic computed
/// once:
///
/// * `hold`: whether the states `m` (found with the mean drive over the piece) hold at its
///   start: every stuck contact inside its cone at `C_0`, and every contact at rest that slides
///   accelerating in its sliding direction (by its first-order term, or by its second where the
///   first vanishes: a contact released at the start, whose relative acceleration starts from
///   zero to round-off of the piece's increments);
/// * `found`: the first event, as [`first_event`] gives it;
/// * `hair`: where a stuck contact is on the edge of its cone at the start of the piece and
///   leaves it (below `-tol` at the end): its margin within `EDGE` round-offs `tol` of zero,
///   either side, or reaching zero within the time's own resolution (the fraction `res` of the
///   piece); the hair of the piece after which every such margin is `4 EDGE tol` below zero (at
///   least `res`, at most the whole piece): set by the drive's rate, not as a fraction of the
///   piece, so that the states chosen do not depend on where the step ends.
struct Scan<F> {
    hold: bool,
    found: Option<Found<F>>,
    hair: Option<F>,
}

impl<F: Float> Scan<F> {
    fn of<W: Walls<F>, const L: usize>(
        p: &Params<F, W>,
        m: &Implicit<L>,
        w: &[F; L],
        ends: &Ends<F, L>,
        res: F,
        n: usize,
    ) -> Self {
        let mut scan = Scan {
            hold: true,
            found: None,
            hair: None,
        };
        let edge = |tol: F| F::from_f64(EDGE) * tol;
        contacts(p, m, ends.start(), n, |which, state, sat| {
            if state == STUCK {
                let (lo0, hi0, tol) = margins(p, which, ends.start(), n);
                scan.hold &= sat || (lo0 >= -tol && hi0 >= -tol);
                if sat {
                    return;
                }
                let (lo1, hi1, _) = margins(p, which, ends.end(), n);
                for (g0, g1) in [(lo0, lo1), (hi0, hi1)] {
                    if g0 >= -edge(tol) && g1 < -tol {
                        let g = if g0 > F::ZERO { g0 } else { F::ZERO };
                        scan.take(g / (g - g1), Hit::Release);
                        if g0 <= edge(tol) || g0 <= (g0 - g1) * res {
                            scan.edge((g0 + F::from_f64(4.0) * edge(tol)) / (g0 - g1), res);
                        }
                    }
                }
            } else {
                let q = Quadratic::of(which, w, ends, n);
                let s = F::from_f64(state as f64);
                let flat = F::from_f64(64.0) * q.tol;
                scan.hold &= q.u0.abs() > q.tol
                    || s * q.b > flat
                    || (q.b.abs() <= flat && s * q.c >= F::ZERO);
                if let Some(s) = q.rest(state) {
                    scan.take(s, Hit::Rest(which));
                }
            }
        });
        scan
    }

    /// [`first_event`]'s choice: the earliest, the first found of equals.
    fn take(&mut self, s: F, what: Hit) {
        if self.found.map_or(true, |(b, _)| s < b) {
            self.found = Some((s, what));
        }
    }

    /// The edge release's hair: the latest, within `[res, 1]`.
    fn edge(&mut self, s: F, res: F) {
        let s = if s > res { s } else { res };
        let s = if s < F::ONE { s } else { F::ONE };
        self.hair = Some(self.hair.map_or(s, |h| if s > h { s } else { h }));
    }
}

/// A cone margin within `EDGE` round-offs of zero is on the edge of its cone: the split at a
/// release leaves the margin at the next piece's start within a few round-offs of zero (of
/// either sign: measured up to 1.0008 of them on the experiment `fig16`).
const EDGE: f64 = 16.0;

/// The sliding contacts that come to rest at `s` too: their velocity there within its
/// round-off (a tolerance on the velocity, not on the instant, so it does not grow with the
/// piece).
pub(super) fn rests_at<F: Float, W: Walls<F>, const L: usize>(
    p: &Params<F, W>,
    m: &Implicit<L>,
    w: &[F; L],
    ends: &Ends<F, L>,
    s: F,
    n: usize,
    mut f: impl FnMut(Rest),
) {
    contacts(p, m, ends.start(), n, |which, state, _| {
        if state != STUCK {
            let q = Quadratic::of(which, w, ends, n);
            let sg = F::from_f64(state as f64);
            if q.rest(state).is_some() && q.signed(sg, s).abs() <= q.tol {
                f(which);
            }
        }
    });
}
