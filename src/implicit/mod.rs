//! The stick-capturing implicit step (Moreau-Jean): velocities at the end of the step, each
//! contact either sliding with `T = -mu sgn(v_rel^+) N` or sticking with `v_rel^+ = 0` and
//! `|T| <= mu N` (the paper's generalised Coulomb law (2)/(3), Sec. III A).
//!
//! # The per-step problem
//!
//! With `a_i = (omega'^+_i - omega'_i) / dt` the step's mean acceleration and the forces the
//! step's mean forces (impulses over `dt`), the equations are the paper's (8)-(10):
//! `N_i = N_{i-1} + S_i`, `R_i = 1 - T_i + T_{i-1}`, `a_i = 2 (T_{i-1} + T_i + S_i)`, the control
//! (`N_0 + N_L = C` or `N_0 = C`, with `C` the schedule's mean over the step), and one law per
//! contact: sliding `T_k = -mu_k sigma_k N_k`, `S_i = mu' s_i R_i`, or sticking, which
//! replaces the force law by the velocity condition (`omega'^+_i = 1` on the plane,
//! `omega'^+_k + omega'^+_{k+1} = 0` between cylinders, `omega'^+ = 0` at a wall).
//!
//! For given contact states the problem is linear. It is solved in one sweep along the chain,
//! each quantity carried as an affine function of `N_0` and at most one further unknown `lambda`
//! (the tangential force of the latest stuck contact of the current cluster of cylinders
//! locked together by stuck contacts; re-parametrising at every stuck contact keeps the sweep
//! stable where the forces of Eq. (16) grow like `((1 + mu')/(1 - mu'))^k`), followed by one
//! back-substitution pass: O(L), no division but one per stuck contact and cluster end.
//!
//! # Hyperstatic clusters (Sec. III B 2)
//!
//! A cluster locked to the plane or a wall at `g >= 2` contacts (a "ground" each) has `g - 1`
//! redundant velocity conditions, and its forces are not unique. Selection rule: scanning from
//! the left, the first ground of a cluster imposes its velocity; every later ground keeps
//! `v_rel^+ = 0` (it holds automatically) but carries the force at the edge of its friction
//! cone, `S_i = mu' q_i R_i` (or `T_L = -mu'' q N_L` at the right wall), with the saturation sign
//! `q` of the sliding motion it had before it stuck (continuity of the force at the sticking
//! event). If that leaves a stuck contact of the cluster outside its cone, or one of its
//! reactions negative, the saturation sign of the redundant ground nearest to the violation is
//! flipped (each ground at most once per step) before any contact is released.
//!
//! # Iteration
//!
//! The states start from the previous step's (warm start; the common step is one solve).
//! Contacts that move at the start of the step slide with the sign of their velocity; for those
//! at rest, a sliding contact whose new relative velocity has the wrong sign sticks and a stuck
//! contact whose force leaves the cone slides against it, until nothing changes (at most
//! `max_iterations` solves). Where that iteration cycles (a few per cent of random scenes from
//! rest), a complete search takes over: every combination of states of the contacts at rest,
//! in odometer order from the iteration's, each the start of a short iteration, until one is
//! consistent and admissible (at most `3^n` candidates for `n` contacts at rest). If only
//! inadmissible consistent states exist, the step names the force that goes negative
//! ([`StepError::LiftsOff`], [`StepError::ChainOpens`]); if none, [`StepError::NoConvergence`].
//!
//! # Events inside the step
//!
//! If a moving contact's velocity, linear in time for fixed states, reaches zero inside the step,
//! the step is split there: the states hold up to that instant (one more solve over the
//! fraction, with the schedule's mean over it), and the rest of the step starts again from the
//! new state (at most `2 L + 2` splits per step, or per piece of a drive between knots, then
//! one unsplit implicit step). At constant compression
//! the step is therefore exact to round-off whatever `dt`.
//!
//! # Drives linear between knots
//!
//! A schedule that says it is linear between knots ([`Compression::linear_until`]:
//! [`crate::PiecewiseLinear`], [`crate::Fluctuating`]) is stepped piece by piece, split at every
//! knot inside the step. On a piece `C` is linear, so for fixed states the velocities are
//! quadratic in time and the cone margins `mu N -+ T` of the stuck contacts linear (module
//! `pieces`, from two more solves, at the drive's values at the piece's ends). The states that
//! the mean drive gives are kept if they hold at the piece's start (otherwise the iteration
//! runs again with the drive there), and the earliest capture (a root of the quadratic) or
//! release (a root of the margin) splits the piece. A stuck force that starts a piece on the
//! edge of its cone (within 16 round-offs, or due within the time's own resolution) and leaves
//! it is released at once, with the states found a hair later, where its margin is 64
//! round-offs below zero: a hair set by the drive's rate, not by the piece's length, so that
//! the choice does not depend on where a step ends. The step is then exact to round-off at
//! any `dt` under these drives too. Under any other drive (the cosine) releases are taken at
//! the start of the step whose mean force leaves the cone: second order in `dt`.
//!
//! # What a step reuses
//!
//! For fixed contact states the sweep's forms depend on the states, the coefficients and the
//! stick targets only (`(1 - omega'_j) / h` of a stuck plane contact, `-u_k / h` of a stuck
//! contact, `-omega' / h` of a stuck wall: zero on a locked cluster); the compression enters
//! the closure, the other velocities the new velocities alone. The work space
//! ([`ImplicitWork`], kept in the state) holds the forms of the last forward pass with their
//! key, and each solution the compression its forces were evaluated at: a solve of the same
//! key skips the forward pass, and of the same compression the evaluation too. Nothing is
//! approximated: the same operations run on the same inputs, so the bits are those of solving
//! anew (`host-tests/tests/reuse.rs`).

// Index loops over the chain read like the equations (i-1, i, i+1); NaN-catching
// negated comparisons are deliberate.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use crate::drives::Compression;
use crate::error::{Quantity, StepError};
use crate::float::Float;
use crate::forces::ForceSink;
use crate::length::{within, Length};
use crate::params::Walls;
use crate::rotation::Rotation;
use crate::stepper::{trapezoid, StepContext, Stepper};

mod contacts;
mod events;
mod pieces;
mod rest;
mod states;
mod sweep;

use contacts::Frozen;
pub use contacts::Implicit;
use events::{first_crossing, Event};
use pieces::{Ends, Ramp};
use states::{implicit_solve, Solver};
use sweep::{solve_states, Interval, Solution};

/// The stick-capturing stepper's work space ([`Stepper::Work`]): the solves (the step's, and
/// those at the ends of a linear piece of the drive), the sweep's forms, the iteration's
/// verdicts, working copies of the contact states and of the velocities. About `37 L` floats,
/// `3 L` indices and `20 L` bytes: 320 bytes per cylinder in f64 (82 KB at `L = 256`). Every
/// step writes the first `n` slots of what it reads.
#[derive(Clone)]
pub struct ImplicitWork<F, const L: usize> {
    x: Solution<F, L>,
    ends: Ends<F, L>,
    sv: Solver<F, L>,
    /// The states at the start of the step (restored on error), and those after the iteration
    /// on a linear piece of the drive.
    backup: Implicit<L>,
    trial: Implicit<L>,
    frozen: Frozen<L>,
    /// The velocities at the current time, before the last event, at the end of the sub-step
    /// of a crossing, and the angles' increments.
    w: [F; L],
    before: [F; L],
    full: [F; L],
    inc: [F; L],
}

impl<F: Float, const L: usize> ImplicitWork<F, L> {
    fn new() -> Self {
        let z = [F::ZERO; L];
        ImplicitWork {
            x: Solution::zero(0),
            ends: Ends::new(),
            sv: Solver::new(),
            backup: Implicit::new(1),
            trial: Implicit::new(1),
            frozen: Frozen {
                plane: [false; L],
                contact: [false; L],
                right: false,
            },
            w: z,
            before: z,
            full: z,
            inc: z,
        }
    }
}

impl<F, const L: usize> ImplicitWork<F, L> {
    /// The linear solves so far, and how many of them reused the forms of the solve before
    /// (same contact states, coefficients and stick targets: only the closure with the
    /// compression and the back-substitution ran).
    pub fn solves(&self) -> (u64, u64) {
        (self.sv.sweep.solves, self.sv.sweep.reused)
    }
}

impl<F, const L: usize> core::fmt::Debug for ImplicitWork<F, L> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("ImplicitWork { .. }")
    }
}

/// The piece of the step that starts at `t` (step `[start, end]` of length `dt`): up to the
/// drive's next knot inside the step, or the step's end. Returns the knot (if the drive is
/// linear between knots), the piece's end and its length.
fn piece<F: Float, S: Compression<F>>(schedule: &S, t: F, start: F, dt: F) -> (Option<F>, F, F) {
    let end = start + dt;
    let knot = schedule.linear_until(t);
    let stop = match knot {
        Some(k) if k < end => k,
        _ => end,
    };
    // A whole step is `dt` itself (not `end - start`, which may differ in round-off).
    let h = if t == start && stop == end {
        dt
    } else {
        stop - t
    };
    (knot, stop, h)
}

impl<F: Float, const L: usize> Stepper<F, L> for Implicit<L> {
    const NAME: &'static str = "implicit";
    type Work = ImplicitWork<F, L>;

    fn work() -> ImplicitWork<F, L> {
        ImplicitWork::new()
    }

    /// The step works on the states in place (a copy kept to restore them on error).
    fn advance<S: Compression<F>, W: Walls<F>, N: Length, A: Rotation<F, L>, K: ForceSink<F, L>>(
        &mut self,
        work: &mut ImplicitWork<F, L>,
        ctx: &StepContext<'_, F, W, N>,
        schedule: &S,
        old: &[F; L],
        new: &mut [F; L],
        angles: &mut A,
        sink: &mut K,
    ) -> Result<(), StepError> {
        let n = ctx.n::<L>();
        work.backup.assign(self, n);
        let stepped = self.step(work, ctx, schedule, (old, new), angles, sink);
        if stepped.is_err() {
            self.assign(&work.backup, n);
        }
        stepped
    }
}

impl<const L: usize> Implicit<L> {
    /// [`Stepper::advance`], changing the states in place (also on error).
    fn step<
        F: Float,
        S: Compression<F>,
        W: Walls<F>,
        N: Length,
        A: Rotation<F, L>,
        K: ForceSink<F, L>,
    >(
        &mut self,
        work: &mut ImplicitWork<F, L>,
        ctx: &StepContext<'_, F, W, N>,
        schedule: &S,
        (old, new): (&[F; L], &mut [F; L]),
        angles: &mut A,
        sink: &mut K,
    ) -> Result<(), StepError> {
        let p = ctx.params;
        let n = within::<L>(ctx.n::<L>());
        let ImplicitWork {
            x,
            ends,
            sv,
            trial,
            frozen,
            w,
            before,
            full,
            inc,
            ..
        } = work;
        // the states being worked out
        let m = self;
        if !m.started {
            m.guess(old, n);
            m.started = true;
        }
        let start = ctx.time;
        let end = start + ctx.dt;
        let mut t = start;
        w[..n].copy_from_slice(&old[..n]);
        let mut c;
        // The integral of omega' over the pieces so far (only if angles are kept), and whether
        // the step was one piece of constant acceleration (then the trapezoid, as ever).
        if A::KEPT {
            inc[..n].fill(F::ZERO);
        }
        let mut whole = true;
        // Each split consumes one change of contact state, so 2 n + 2 splits cover a step (or
        // a piece of the drive between knots) in which every contact changes once.
        let max_split = 2 * n + 2;
        let mut split = 0;
        loop {
            let (knot, stop, h) = piece(schedule, t, start, ctx.dt);
            c = schedule.mean_over(t, if knot.is_some() { stop } else { t + h });
            if !c.is_finite() {
                return Err(StepError::NotFinite {
                    quantity: Quantity::Compression,
                    index: 0,
                    time: start.to_f64(),
                });
            }
            let last = split >= max_split;
            // Contacts that move at the start slide with the sign of their velocity; the
            // states of those at rest come from the iteration.
            m.freeze(w, n, frozen);
            let iv = Interval { ctx, c, h };
            solve_states(iv, w, m, x, &mut sv.sweep).map_err(|d| d.at(t))?;
            let frozen = if last { None } else { Some(&*frozen) };
            let (c0, c1) = (schedule.at(t), schedule.at(stop));
            let ramp = knot.is_some() && !last && c0 != c1;
            let on_ramp = ramp.then_some((c0, c1, t));
            let event = m.piece_event(iv, w, (x, trial, frozen, ends, sv), on_ramp, last)?;
            let ends = if ramp { Some(&*ends) } else { None };
            whole &= event.is_none() && ends.is_none() && stop == end;
            if let Some(event) = event {
                // An event inside the piece: advance to that instant with the current states,
                // then go on from there.
                let theta = event.theta();
                let h1 = h * theta;
                let c1 = schedule.mean_over(t, t + h1);
                let part = Interval { ctx, c: c1, h: h1 };
                if let Event::Linear(..) = event {
                    full[..n].copy_from_slice(&x.omega[..n]);
                }
                solve_states(part, w, m, x, &mut sv.sweep).map_err(|d| d.at(t))?;
                if A::KEPT {
                    pieces::integral(inc, h, theta, w, ends, &x.omega, n);
                }
                before[..n].copy_from_slice(&w[..n]);
                w[..n].copy_from_slice(&x.omega[..n]);
                event.snap(p, m, (before, full), ends, w, n);
                t += h1;
                split += 1;
                if end - t > F::ZERO {
                    continue;
                }
                break;
            }
            x.admissible(start, n)?;
            if A::KEPT {
                pieces::integral(inc, h, F::ONE, w, ends, &x.omega, n);
            }
            w[..n].copy_from_slice(&x.omega[..n]);
            if stop < end {
                // A new piece of the drive: its own budget of splits.
                t = stop;
                split = 0;
                continue;
            }
            break;
        }
        finish(
            x,
            (old, w, new),
            (whole, inc),
            angles,
            sink,
            (ctx.dt, start, c),
            n,
        )
    }

    /// The states on the piece `iv` from the velocities `w`, and the piece's first event. On a
    /// linear piece of the drive (`ramp`: `C` from `c0` at `t` to `c1`) the event search needs
    /// the states before the iteration (`self`) beside those after it (`trial`), and `self`
    /// takes the latter; otherwise the iteration runs on `self` and the event is the first
    /// zero crossing of a relative velocity (none on the last split, `last`).
    #[allow(clippy::type_complexity)]
    #[inline(always)]
    fn piece_event<F: Float, W: Walls<F>, N: Length>(
        &mut self,
        iv: Interval<'_, F, W, N>,
        w: &[F; L],
        (x, trial, frozen, ends, sv): (
            &mut Solution<F, L>,
            &mut Implicit<L>,
            Option<&Frozen<L>>,
            &mut Ends<F, L>,
            &mut Solver<F, L>,
        ),
        ramp: Option<(F, F, F)>,
        last: bool,
    ) -> Result<Option<Event<F, L>>, StepError> {
        let n = within::<L>(iv.ctx.n::<L>());
        let m = self;
        Ok(match ramp {
            Some((c0, c1, t)) => {
                trial.assign(m, n);
                implicit_solve(iv, w, trial, x, frozen, sv)?;
                let found = Ramp { iv, c0, c1, t }.event(w, m, trial, x, frozen, ends, sv)?;
                m.assign(trial, n);
                found.map(|(s, hit)| Event::Ramp(s, hit))
            }
            None => {
                implicit_solve(iv, w, m, x, frozen, sv)?;
                match last {
                    true => None,
                    false => first_crossing(iv.ctx.params, m, w, &x.omega, n)
                        .map(|(theta, which)| Event::Linear(theta, which)),
                }
            }
        })
    }
}

/// The end of a step from `old` to `w` (over `dt` from `start`, the last sub-step's compression
/// `c`, the last solve `x`): the angles (the trapezoid for a step of one piece of constant
/// acceleration, `whole`, else the pieces' integrals `inc`), the record (the last solve's
/// forces with the step's mean acceleration and `c`; `x` keeps the solve's own, which the next
/// step may reuse), and the new velocities into `new`.
#[allow(clippy::type_complexity)] // the step's velocities, angles and record, each named
fn finish<F: Float, A: Rotation<F, L>, K: ForceSink<F, L>, const L: usize>(
    x: &Solution<F, L>,
    (old, w, new): (&[F; L], &[F; L], &mut [F; L]),
    (whole, inc): (bool, &[F; L]),
    angles: &mut A,
    sink: &mut K,
    (dt, start, c): (F, F, F),
    n: usize,
) -> Result<(), StepError> {
    let n = within::<L>(n);
    if whole {
        trapezoid(angles, old, w, dt, start, n)?;
    } else if let Some(cylinder) = angles.first_non_finite_by(inc, n) {
        return Err(StepError::NotFinite {
            quantity: Quantity::Theta,
            index: cylinder,
            time: start.to_f64(),
        });
    } else {
        angles.advance_by(inc, n);
    }
    let (f, inv_dt) = (&x.f, F::ONE / dt);
    sink.left_wall(f.n_left, f.t_left, c);
    for j in 0..n {
        let (normal, t, r, s) = (f.normal[j], f.tangential[j], f.reaction[j], f.plane[j]);
        sink.cylinder(j, normal, t, r, s, (w[j] - old[j]) * inv_dt);
    }
    new[..n].copy_from_slice(&w[..n]);
    Ok(())
}
