//! The active-set iteration over contact states, with the hyperstatic selection rule (see the
//! parent module's docs): classify every contact of a solve (sticks, slides on, leaves its
//! cone), settle the sticking ones first, then flip a redundant ground's saturation sign or
//! release the violating contact.

use super::contacts::{Frozen, Implicit, STUCK};
use super::sweep::{solve_states, Interval, Solution, Sweep};
use crate::error::StepError;
use crate::float::Float;
use crate::forces::{finite_omega, u_at};
use crate::length::{within, Length};
use crate::params::{Params, Walls};
use crate::tolerance::{ulps, SWEEP_ULPS};

/// What one solve says about each contact (whose states for the next solve [`classify`] and
/// [`resolve`] write in place): whether they changed, and the stuck contacts whose force
/// leaves its cone (`release`: plane `j`; `release_c`: contact `k = 0..n-1`; `release_r`: the
/// right wall). Kept in the work space.
#[derive(Clone)]
pub(super) struct Verdict<const L: usize> {
    changed: bool,
    sticking: bool,
    release: [bool; L],
    release_c: [bool; L],
    release_r: bool,
    /// Some `release` or `release_c` is set (cleared by the next [`classify`]).
    released: bool,
}

/// The saturated grounds flipped so far in this step (each at most once) and those chosen in
/// the current iteration. Kept in the work space; [`iterate`] and [`resolve`] clear their
/// first `n` slots.
#[derive(Clone)]
pub(super) struct Flips<const L: usize> {
    flipped: [bool; L],
    flipped_right: bool,
    /// Some `flipped` is set (cleared by the next [`Flips::reset`]).
    any_flipped: bool,
    /// Cleared by [`Flips::apply`], which every [`resolve`] ends with.
    chosen: [bool; L],
    chosen_right: bool,
    /// Some `chosen` is set.
    any_chosen: bool,
    /// The number of cylinders, `1 <= n <= L`.
    n: usize,
}

/// The iteration's work space: the sweep's, and what each iteration says of the contacts.
#[derive(Clone)]
pub(super) struct Solver<F, const L: usize> {
    pub(super) sweep: Sweep<F, L>,
    verdict: Verdict<L>,
    flips: Flips<L>,
}

impl<F: Float, const L: usize> Solver<F, L> {
    pub(super) fn new() -> Self {
        Solver {
            sweep: Sweep::new(),
            verdict: Verdict {
                changed: false,
                sticking: false,
                release: [false; L],
                release_c: [false; L],
                release_r: false,
                released: false,
            },
            flips: Flips {
                flipped: [false; L],
                flipped_right: false,
                any_flipped: false,
                chosen: [false; L],
                chosen_right: false,
                any_chosen: false,
                n: 1,
            },
        }
    }
}

impl<const L: usize> Flips<L> {
    /// No ground flipped or chosen, for a chain of `n` cylinders.
    fn reset(&mut self, n: usize) {
        let n = within::<L>(n);
        self.n = n;
        if self.any_flipped {
            self.flipped[..n].fill(false);
            self.any_flipped = false;
        }
        self.flipped_right = false;
    }

    /// Chooses the redundant ground of `j`'s cluster nearest to `j` not yet flipped; `false`
    /// if there is none.
    fn try_flip<F: Float>(&mut self, j: usize, x: &Solution<F, L>) -> bool {
        let n = within::<L>(self.n);
        let Some(&a0) = x.cluster.get(j) else {
            return false; // j < n by every caller
        };
        let mut best: Option<(usize, usize)> = None; // (distance, position)
        for k in (a0..n).take_while(|&k| x.cluster[k] == a0) {
            let plane = x.sat_plane[k] && !self.flipped[k];
            let right = k == n - 1 && x.sat_right && !self.flipped_right;
            if plane || right {
                let d = k.abs_diff(j);
                if best.map_or(true, |(bd, _)| d < bd) {
                    best = Some((d, k));
                }
            }
        }
        match best {
            Some((_, k)) => {
                if x.sat_plane[k] && !self.flipped[k] {
                    self.chosen[k] = true;
                    self.any_chosen = true;
                } else {
                    self.chosen_right = true;
                }
                true
            }
            None => false,
        }
    }

    /// Flips the chosen grounds' saturation signs in `next`; `true` if any.
    fn apply(&mut self, next: &mut Implicit<L>) -> bool {
        let n = within::<L>(self.n);
        let mut changed = false;
        // (no `chosen` is set unless `any_chosen`)
        let chosen = if self.any_chosen { 0..n } else { 0..0 };
        for k in chosen {
            if self.chosen[k] {
                self.chosen[k] = false;
                self.flipped[k] = true;
                self.any_flipped = true;
                next.plane_q[k] = -next.plane_q[k];
                changed = true;
            }
        }
        self.any_chosen = false;
        if self.chosen_right {
            self.chosen_right = false;
            self.flipped_right = true;
            next.right_q = -next.right_q;
            changed = true;
        }
        changed
    }
}

/// Round-off of a force `tk` compared with `nk` (a cone `|T| <= mu N`, or `R >= 0` with
/// `tk = 0`) under compression `c`.
fn force_tol<F: Float>(nk: F, tk: F, c: F) -> F {
    ulps::<F>(SWEEP_ULPS) * (F::ONE + nk.abs() + tk.abs() + c.abs())
}

/// Every force, acceleration and new `omega'` of a solve finite, or the first that is not
/// ([`Forces::finite`]; the forces checked once per evaluation).
fn finite<F: Float, const L: usize>(
    x: &mut Solution<F, L>,
    t: F,
    n: usize,
) -> Result<(), StepError> {
    if !x.forces_finite {
        x.f.finite(&x.omega, t, n)?;
        x.forces_finite = true;
        return Ok(());
    }
    finite_omega(&x.omega, t, n)
}

/// Classifies every contact of the solve `x` of the states `m`, and changes `m` in place to
/// the states of the next solve (each contact's state is read before it is written): a
/// sliding contact whose new relative velocity has the wrong sign sticks (unless `frozen` by
/// its motion at the start), a redundant ground that moves slides, and a stuck contact outside
/// its cone is marked for release in `v`.
fn classify<F: Float, W: Walls<F>, N: Length, const L: usize>(
    iv: Interval<'_, F, W, N>,
    omega: &[F; L],
    m: &mut Implicit<L>,
    x: &Solution<F, L>,
    frozen: Option<&Frozen<L>>,
    v: &mut Verdict<L>,
) {
    let (p, c, dt) = (iv.ctx.params, iv.c, iv.h);
    let n = within::<L>(iv.ctx.n::<L>());
    let (z, mu, mup, muw) = (F::ZERO, p.mu(), p.mu_plane(), p.mu_wall());
    let eps = ulps::<F>(SWEEP_ULPS);
    v.changed = false;
    v.sticking = false;
    if v.released {
        v.release[..n].fill(false);
        v.release_c[..n].fill(false);
        v.released = false;
    }
    v.release_r = false;
    // Velocity tolerance: round-off of omega + dt a.
    // (`get`: k < n <= L, which the closure does not see)
    let tol_u = |k: usize| {
        let (w, a) = (omega.get(k).copied(), x.f.accel.get(k).copied());
        eps * (F::ONE + w.unwrap_or(F::ZERO).abs() + (dt * a.unwrap_or(F::ZERO)).abs())
    };
    // Plane contacts (a sliding one frozen by its motion has nothing to decide).
    let planes = if mup == z { 0 } else { n };
    for j in 0..planes {
        if m.plane[j] != STUCK && frozen.is_some_and(|f| f.plane[j]) {
            continue;
        }
        let w = F::ONE - x.omega[j];
        let tu = tol_u(j);
        if m.plane[j] != STUCK {
            let s = F::from_f64(m.plane[j] as f64);
            if s * w < -tu {
                // (the saturation sign first: it is the sign before the contact sticks)
                m.plane_q[j] = m.plane[j];
                m.plane[j] = STUCK;
                v.changed = true;
                v.sticking = true;
            }
        } else if x.sat_plane[j] {
            if w.abs() > tu {
                m.plane[j] = w.sgn();
                v.changed = true;
            }
        } else if x.f.plane[j].abs()
            > mup * x.f.reaction[j] + force_tol(x.f.reaction[j], x.f.plane[j], c)
        {
            v.release[j] = true;
            v.released = true;
        }
    }
    // Contacts between cylinders and the walls: the left wall, the contacts between
    // cylinders, the right wall (in this order; the walls apart, so that the loop between
    // them has no branch on its ends).
    let judge = |(mode, muk): (i8, F), (nk, tk): (F, F), k: usize, frozen: bool, sat: bool| {
        // (a sliding contact frozen by its motion has nothing to decide)
        if muk == z || (mode != STUCK && frozen) {
            return Outcome::Holds;
        }
        let u = u_at(&x.omega, k, n);
        let tu = if k == 0 {
            tol_u(0)
        } else if k == n {
            tol_u(n - 1)
        } else {
            tol_u(k - 1) + tol_u(k)
        };
        if mode != STUCK {
            if F::from_f64(mode as f64) * u < -tu {
                return Outcome::Sticks;
            }
        } else if sat {
            if u.abs() > tu {
                return Outcome::Slides(u.sgn());
            }
        } else if tk.abs() > muk * nk + force_tol(nk, tk, c) {
            return Outcome::Releases;
        }
        Outcome::Holds
    };
    let frozen_at = |k: usize| frozen.is_some_and(|f| f.contact.get(k) == Some(&true));
    // contact k's outcome: sticks, or marked for release
    let mut apply = |outcome: Outcome, state: &mut i8, release: &mut bool| match outcome {
        Outcome::Sticks => {
            *state = STUCK;
            (v.changed, v.sticking) = (true, true);
        }
        Outcome::Releases => (*release, v.released) = (true, true),
        _ => {}
    };
    let left = (m.contact[0], muw);
    let outcome = judge(left, (x.f.n_left, x.f.t_left), 0, frozen_at(0), false);
    apply(outcome, &mut m.contact[0], &mut v.release_c[0]);
    for k in 1..n {
        let forces = (x.f.normal[k - 1], x.f.tangential[k - 1]);
        let outcome = judge((m.contact[k], mu), forces, k, frozen_at(k), false);
        apply(outcome, &mut m.contact[k], &mut v.release_c[k]);
    }
    let right = (m.right, muw);
    let forces = (x.f.normal[n - 1], x.f.tangential[n - 1]);
    let right_frozen = frozen.is_some_and(|f| f.right);
    match judge(right, forces, n, right_frozen, x.sat_right) {
        Outcome::Sticks => {
            (m.right, m.right_q) = (STUCK, right.0);
            (v.changed, v.sticking) = (true, true);
        }
        Outcome::Slides(s) => (m.right, v.changed) = (s, true),
        Outcome::Releases => v.release_r = true,
        Outcome::Holds => {}
    }
}

/// What [`classify`] decides for one contact between cylinders or at a wall.
enum Outcome {
    /// Its state holds.
    Holds,
    /// A sliding contact whose relative velocity changed sign: it sticks.
    Sticks,
    /// A redundant ground (the right wall) that moves: it slides with this sign.
    Slides(i8),
    /// A stuck contact outside its cone: released by [`resolve`] unless a flip settles it.
    Releases,
}

/// Violations in a hyperstatic cluster (a stuck force outside its cone, a negative reaction)
/// first flip the saturation sign of the cluster's redundant ground nearest to them, each
/// ground at most once per step; otherwise a violating contact is released. `true` if the
/// states `m` changed (here or in [`classify`]).
fn resolve<F: Float, const L: usize>(
    v: &Verdict<L>,
    m: &mut Implicit<L>,
    x: &mut Solution<F, L>,
    flips: &mut Flips<L>,
    c: F,
) -> bool {
    let n = within::<L>(flips.n);
    // (`c` is the compression `x` was evaluated at: its reactions' verdict is kept with it)
    if !x.reactions_hold {
        let mut negative = false;
        for j in 0..n {
            if x.f.reaction[j] < -force_tol(x.f.reaction[j], F::ZERO, c) {
                negative = true;
                flips.try_flip(j, x);
            }
        }
        x.reactions_hold = !negative;
    }
    let mut changed = v.changed;
    // (every `release` and `release_c` is false unless `released`)
    if v.released {
        for j in 0..n {
            if v.release[j] && !flips.try_flip(j, x) {
                m.plane[j] = x.f.plane[j].sgn();
                changed = true;
            }
        }
        for k in 0..n {
            let j = if k == 0 { 0 } else { k - 1 };
            if v.release_c[k] && !flips.try_flip(j, x) {
                m.contact[k] = -x.t_at(k).sgn();
                changed = true;
            }
        }
    }
    if v.release_r && !flips.try_flip(n - 1, x) {
        m.right = -x.f.tangential[n - 1].sgn();
        changed = true;
    }
    flips.apply(m) || changed
}

/// The active-set iteration (see the module docs), completed by [`search`] where it does not
/// settle. On success `m` holds the consistent states and `x` (on entry the solve of `m`'s
/// states) their solve.
/// Errors are dated at the start of the whole step, `iv.ctx.time`.
pub(super) fn implicit_solve<F: Float, W: Walls<F>, N: Length, const L: usize>(
    iv: Interval<'_, F, W, N>,
    omega: &[F; L],
    m: &mut Implicit<L>,
    x: &mut Solution<F, L>,
    frozen: Option<&Frozen<L>>,
    sv: &mut Solver<F, L>,
) -> Result<(), StepError> {
    match iterate(iv, omega, m, x, frozen, sv) {
        Err(StepError::NoConvergence { iterations, time }) => match frozen {
            Some(f) => search(iv, omega, m, x, f, sv).map_err(|e| match e {
                StepError::NoConvergence { .. } => StepError::NoConvergence { iterations, time },
                e => e,
            }),
            None => Err(StepError::NoConvergence { iterations, time }),
        },
        r => r,
    }
}

/// Iterations of [`iterate`] from each candidate of [`search`] (enough for the saturation
/// flips of a hyperstatic cluster around a candidate that is otherwise consistent).
const SEARCH_ITERATIONS: u16 = 4;

/// Candidates that [`search`] tries at most: `3^9`, every combination of states of up to 9
/// contacts at rest.
const SEARCH_BUDGET: u32 = 19_683;

/// The complete search behind the iteration, over the states (stuck, sliding either way) of
/// the frictional contacts at rest at the start (those in `frozen` keep the sign of their
/// velocity): first every candidate one or two changes away from `m`'s states, then every
/// combination in odometer order from them, each the start of a short [`iterate`], within
/// [`SEARCH_BUDGET`] candidates (so complete for up to 9 contacts at rest). The first
/// admissible consistent states found are taken (`m` updated); if the only consistent states
/// are inadmissible, the first one's error names the force that goes negative; if there are
/// none, [`StepError::NoConvergence`]. Only reached where the iteration does not settle.
fn search<F: Float, W: Walls<F>, N: Length, const L: usize>(
    iv: Interval<'_, F, W, N>,
    omega: &[F; L],
    m: &mut Implicit<L>,
    x: &mut Solution<F, L>,
    frozen: &Frozen<L>,
    sv: &mut Solver<F, L>,
) -> Result<(), StepError> {
    let (t, p, n) = (iv.ctx.time, iv.ctx.params, iv.ctx.n::<L>());
    let origin = *m;
    let mut base = origin;
    base.max_iterations = SEARCH_ITERATIONS;
    let mut inadmissible = None;
    let mut tried = 0u32;
    // One candidate: Some(x) if it leads to admissible consistent states.
    let mut attempt = |cand: &Implicit<L>, tried: &mut u32, x: &mut Solution<F, L>| {
        *tried += 1;
        let mut trial = *cand;
        solve_states(iv, omega, cand, x, &mut sv.sweep).ok()?;
        iterate(iv, omega, &mut trial, x, Some(frozen), sv).ok()?;
        match x.admissible(t, n) {
            Ok(()) => Some(trial),
            Err(e) => {
                inadmissible.get_or_insert(e);
                None
            }
        }
    };
    let slots = 2 * n + 1;
    let free = |i: usize| free_slot(p, frozen, i, n);
    // One and two changes away from the iteration's states.
    'near: for a in (0..slots).filter(|&i| free(i)) {
        for b in (a..slots).filter(|&i| free(i)) {
            for turns in 1..=if a == b { 2 } else { 4 } {
                let mut cand = base;
                let (ta, tb) = if a == b {
                    (turns, 0)
                } else {
                    (1 + (turns - 1) % 2, 1 + (turns - 1) / 2)
                };
                turn_slot(&mut cand, a, ta, n);
                turn_slot(&mut cand, b, tb, n);
                if tried >= SEARCH_BUDGET {
                    break 'near;
                }
                if let Some(trial) = attempt(&cand, &mut tried, x) {
                    found(m, trial, origin);
                    return Ok(());
                }
            }
        }
    }
    // Everything, in odometer order.
    let mut cand = base;
    while tried < SEARCH_BUDGET {
        if let Some(trial) = attempt(&cand, &mut tried, x) {
            found(m, trial, origin);
            return Ok(());
        }
        if !next_candidate(p, &mut cand, &origin, frozen, n) {
            break;
        }
    }
    Err(inadmissible.unwrap_or(StepError::NoConvergence {
        iterations: origin.max_iterations as u32,
        time: t.to_f64(),
    }))
}

/// Takes the search's states `trial` (with the iteration budget of `origin`) into `m`.
fn found<const L: usize>(m: &mut Implicit<L>, mut trial: Implicit<L>, origin: Implicit<L>) {
    trial.max_iterations = origin.max_iterations;
    *m = trial;
}

/// Whether slot `i` of the search (plane contacts `0..n`, contacts `n..2n`, the right wall
/// `2n`, for `n` cylinders) is a frictional contact at rest.
fn free_slot<F: Float, W: Walls<F>, const L: usize>(
    p: &Params<F, W>,
    frozen: &Frozen<L>,
    i: usize,
    n: usize,
) -> bool {
    let z = F::ZERO;
    // `get`: the slot's index is below n <= L, which the compiler cannot see from `i < 2 n`
    match Slot::of(i, n) {
        Slot::Plane(j) => p.mu_plane() != z && frozen.plane.get(j) == Some(&false),
        Slot::Contact(k) => {
            let mu = if k == 0 { p.mu_wall() } else { p.mu() };
            mu != z && frozen.contact.get(k) == Some(&false)
        }
        Slot::Right => p.mu_wall() != z && !frozen.right,
    }
}

/// A slot of the search: plane contact `j`, contact `k`, or the right wall.
#[derive(Clone, Copy)]
enum Slot {
    Plane(usize),
    Contact(usize),
    Right,
}

impl Slot {
    /// Slot `i` of a chain of `n` cylinders (plane contacts `0..n`, contacts `n..2n`, the right
    /// wall `2n`).
    fn of(i: usize, n: usize) -> Slot {
        if i < n {
            Slot::Plane(i)
        } else if i < 2 * n {
            Slot::Contact(i - n)
        } else {
            Slot::Right
        }
    }

    /// The slot's state in `m` (`None` past the arrays, which no slot of a chain reaches).
    fn value<const L: usize>(self, m: &Implicit<L>) -> Option<i8> {
        match self {
            Slot::Plane(j) => m.plane.get(j).copied(),
            Slot::Contact(k) => m.contact.get(k).copied(),
            Slot::Right => Some(m.right),
        }
    }

    /// [`Slot::value`], to change.
    fn state<const L: usize>(self, m: &mut Implicit<L>) -> Option<&mut i8> {
        match self {
            Slot::Plane(j) => m.plane.get_mut(j),
            Slot::Contact(k) => m.contact.get_mut(k),
            Slot::Right => Some(&mut m.right),
        }
    }
}

/// Turns the state of slot `i` (of [`free_slot`], `n` cylinders) `turns` times along
/// stuck -> sliding + -> sliding - -> stuck.
fn turn_slot<const L: usize>(m: &mut Implicit<L>, i: usize, turns: u32, n: usize) {
    if let Some(v) = Slot::of(i, n).state(m) {
        for _ in 0..turns {
            *v = next_state(*v);
        }
    }
}

/// stuck (0) -> +1 -> -1 -> stuck.
fn next_state(v: i8) -> i8 {
    match v {
        0 => 1,
        1 => -1,
        _ => 0,
    }
}

/// Advances the odometer over the states of the frictional contacts at rest (the slots of
/// [`free_slot`]): each digit turns from its value in `origin`; `false` once every combination
/// has been visited.
fn next_candidate<F: Float, W: Walls<F>, const L: usize>(
    p: &Params<F, W>,
    cand: &mut Implicit<L>,
    origin: &Implicit<L>,
    frozen: &Frozen<L>,
    n: usize,
) -> bool {
    let n = within::<L>(n);
    for i in (0..2 * n + 1).filter(|&i| free_slot(p, frozen, i, n)) {
        turn_slot(cand, i, 1, n);
        let slot = Slot::of(i, n);
        if slot.value(cand) != slot.value(origin) {
            return true;
        }
    }
    false
}

/// The active-set iteration proper: at most `m.max_iterations` solves.
fn iterate<F: Float, W: Walls<F>, N: Length, const L: usize>(
    iv: Interval<'_, F, W, N>,
    omega: &[F; L],
    m: &mut Implicit<L>,
    x: &mut Solution<F, L>,
    frozen: Option<&Frozen<L>>,
    sv: &mut Solver<F, L>,
) -> Result<(), StepError> {
    let (c, t) = (iv.c, iv.ctx.time);
    let n = iv.ctx.n::<L>();
    // on entry `x` is the solve of the states in `m`
    let mut solved = true;
    sv.flips.reset(n);
    for _ in 0..m.max_iterations {
        if !solved {
            solve_states(iv, omega, m, x, &mut sv.sweep).map_err(|d| d.at(t))?;
        }
        solved = false;
        finite(x, t, n)?;
        let v = &mut sv.verdict;
        classify(iv, omega, m, x, frozen, v);
        // Contacts that stick are settled before any contact is released: a release decided on
        // forces computed with a contact still sliding past rest would be spurious.
        if v.sticking {
            continue;
        }
        if !resolve(v, m, x, &mut sv.flips, c) {
            // Consistent (admissibility is checked by the caller on the accepted solve): the
            // states did not change.
            return Ok(());
        }
    }
    Err(StepError::NoConvergence {
        iterations: m.max_iterations as u32,
        time: t.to_f64(),
    })
}
