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
//! `max_iterations` solves, otherwise [`StepError::NoConvergence`]).
//!
//! # Events inside the step
//!
//! If a moving contact's velocity, linear in time for fixed states, reaches zero inside the step,
//! the step is split there: the states hold up to that instant (one more solve over the
//! fraction, with the schedule's mean over it), and the rest of the step starts again from the
//! new state (at most `2 L + 2` splits, then one unsplit implicit step). At constant compression
//! the step is therefore exact to round-off whatever `dt`; with a drive, releases (a stuck force
//! leaving its cone as `C` changes) are taken at the start of the step.

// Index loops over the chain read like the equations (i-1, i, i+1); NaN-catching
// negated comparisons are deliberate.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use crate::drives::Compression;
use crate::error::StepError;
use crate::float::Float;
use crate::forces::{admissibility, ForceSink};
use crate::params::{Control, Params, Walls};
use crate::steppers::{StepContext, Stepper};

/// Contact state code: stuck (sliding contacts store the sign of their relative velocity).
const STUCK: i8 = 0;

/// Affine form `c0 + c1 N_0 + c2 lambda`.
type Aff<F> = [F; 3];

#[inline(always)]
fn cst<F: Float>(c: F) -> Aff<F> {
    [c, F::ZERO, F::ZERO]
}
#[inline(always)]
fn add<F: Float>(a: Aff<F>, b: Aff<F>) -> Aff<F> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
#[inline(always)]
fn sub<F: Float>(a: Aff<F>, b: Aff<F>) -> Aff<F> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
#[inline(always)]
fn mul<F: Float>(k: F, a: Aff<F>) -> Aff<F> {
    [k * a[0], k * a[1], k * a[2]]
}
/// Substitutes `lambda = e0 + e1 N_0 + e2 lambda'` (`lambda'` the next generation).
#[inline(always)]
fn subst<F: Float>(a: Aff<F>, e: [F; 3]) -> Aff<F> {
    [a[0] + a[2] * e[0], a[1] + a[2] * e[1], a[2] * e[2]]
}

/// No generation.
const NONE: usize = usize::MAX;

/// Eliminates the current `lambda` with the equation `r = 0` (`r` affine in `lambda`), and
/// substitutes it in `carried`.
fn eliminate<F: Float, const L: usize>(
    r: Aff<F>,
    lam: &mut Option<usize>,
    carried: &mut [&mut Aff<F>],
    cyl: usize,
    elim: &mut [[F; 3]; L],
) -> Result<(), Degenerate> {
    let g = lam.ok_or(Degenerate(cyl))?;
    let e = [-r[0] / r[2], -r[1] / r[2], F::ZERO];
    if r[2] == F::ZERO || !e[0].is_finite() || !e[1].is_finite() {
        return Err(Degenerate(cyl));
    }
    elim[g] = e;
    for v in carried.iter_mut() {
        **v = subst(**v, e);
    }
    *lam = None;
    Ok(())
}

/// Stick-capturing implicit stepper (Moreau-Jean), holding the contact states of the last step
/// for the warm start. Create with [`Implicit::new`] (or `Default`, 8 + 4 L iterations at most).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Implicit<const L: usize> {
    /// Plane contacts: sign of `1 - omega'_i` when sliding, 0 when stuck.
    plane: [i8; L],
    /// Saturation sign of each plane contact (sign of its force when it is a redundant ground).
    plane_q: [i8; L],
    /// Contacts `k = 0..L-1` (0 = left wall): sign of the relative velocity, 0 when stuck.
    contact: [i8; L],
    /// Right wall contact `k = L`.
    right: i8,
    /// Saturation sign of the right wall.
    right_q: i8,
    /// States have been guessed from the velocities once.
    started: bool,
    max_iterations: u16,
}

impl<const L: usize> Default for Implicit<L> {
    fn default() -> Self {
        Self::new(8 + 4 * L.min(4000) as u16)
    }
}

impl<const L: usize> Implicit<L> {
    /// An implicit stepper that gives up after `max_iterations` solves per step (at least 1).
    pub fn new(max_iterations: u16) -> Self {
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

    /// Guesses the states from the velocities: sliding with the sign of the relative velocity,
    /// stuck where it is zero.
    fn guess<F: Float>(&mut self, omega: &[F; L]) {
        for j in 0..L {
            self.plane[j] = (F::ONE - omega[j]).sgn();
            self.plane_q[j] = 1;
            let u = if j == 0 {
                omega[0]
            } else {
                omega[j - 1] + omega[j]
            };
            self.contact[j] = u.sgn();
        }
        self.right = omega[L - 1].sgn();
        self.right_q = if self.right == 0 { 1 } else { self.right };
    }
}

/// Contacts whose state is fixed by their velocity at the start of a (sub-)step.
struct Frozen<const L: usize> {
    plane: [bool; L],
    contact: [bool; L],
    right: bool,
}

impl<const L: usize> Implicit<L> {
    /// Sets every contact that moves at `w` (beyond round-off) to slide with the sign of its
    /// velocity, and returns which ones these are.
    fn freeze<F: Float>(&mut self, w: &[F; L]) -> Frozen<L> {
        let eps = F::EPSILON * F::from_f64(64.0);
        let mut f = Frozen {
            plane: [false; L],
            contact: [false; L],
            right: false,
        };
        let moving = |u: F, scale: F| u.abs() > eps * scale;
        for j in 0..L {
            let u = F::ONE - w[j];
            if moving(u, F::ONE + w[j].abs()) {
                if self.plane[j] == STUCK {
                    self.plane_q[j] = u.sgn();
                }
                self.plane[j] = u.sgn();
                f.plane[j] = true;
            }
        }
        for k in 0..L {
            let (u, scale) = if k == 0 {
                (w[0], F::ONE + w[0].abs())
            } else {
                (w[k - 1] + w[k], F::ONE + w[k - 1].abs() + w[k].abs())
            };
            if moving(u, scale) {
                self.contact[k] = u.sgn();
                f.contact[k] = true;
            }
        }
        let u = w[L - 1];
        if moving(u, F::ONE + u.abs()) {
            if self.right == STUCK {
                self.right_q = u.sgn();
            }
            self.right = u.sgn();
            f.right = true;
        }
        f
    }
}

/// A degenerate pivot of the per-step solve (cylinder, 1-based).
struct Degenerate(usize);

/// The solution of one linear solve.
struct Solution<F, const L: usize> {
    n0: F,
    t0: F,
    n: [F; L],
    t: [F; L],
    s: [F; L],
    r: [F; L],
    a: [F; L],
    /// New angular velocities, exact on locked clusters.
    omega: [F; L],
    /// First cylinder (0-based) of the cluster of each cylinder.
    cluster: [usize; L],
    /// Plane contact `j` is a redundant ground (saturated).
    sat_plane: [bool; L],
    /// The right wall is a redundant ground (saturated).
    sat_right: bool,
}

/// Solves the linear problem for the states in `m`.
#[allow(clippy::too_many_arguments)]
fn solve_states<F: Float, W: Walls<F>, const L: usize>(
    p: &Params<F, W>,
    control: Control,
    c: F,
    dt: F,
    omega: &[F; L],
    m: &Implicit<L>,
    x: &mut Solution<F, L>,
) -> Result<(), Degenerate> {
    let inv_dt = F::ONE / dt;
    let mu = p.mu();
    let mup = p.mu_plane();
    let muw = p.mu_wall();
    let z = F::ZERO;
    let tiny = F::EPSILON * F::from_f64(16.0);

    // Per cylinder: S, N, T, a as affine forms, and the generation of their lambda.
    let mut ss = [[z; 3]; L];
    let mut nn = [[z; 3]; L];
    let mut tt = [[z; 3]; L];
    let mut aa = [[z; 3]; L];
    let mut gen = [usize::MAX; L];
    // Each lambda generation (indexed by its contact k, lambda_k = T_k) is resolved as
    // lambda_k = e0 + e1 N_0 + e2 lambda_next: eliminated by an equation (e2 = 0) or, inside a
    // cluster, replaced by the next stuck contact's force. That re-parametrisation keeps the
    // sweep stable: forwards, T grows like ((1 + mu')/(1 - mu'))^k along a counter-rotating
    // cluster (the paper's Eq. (16)); the back-substitution runs the decaying way.
    let mut elim = [[z; 3]; L];
    let mut next = [NONE; L];
    let mut used = [false; L];

    let mut lam: Option<usize> = None;

    // Left wall: N_0 = nu.
    let mut nl: Aff<F> = [z, F::ONE, z];
    let mut tl: Aff<F>;
    let mut pend: Option<Aff<F>> = None;
    let mut grounded = false;
    let left_free = muw == z;
    if left_free || m.contact[0] != STUCK {
        tl = [z, -muw * F::from_f64(m.contact[0] as f64), z];
    } else {
        tl = [z, z, F::ONE];
        lam = Some(0);
        used[0] = true;
        pend = Some(cst(-omega[0] * inv_dt));
        grounded = true;
    }
    let t0_form: Aff<F> = tl;

    let mut start = 0usize;
    for j in 0..L {
        if pend.is_none() {
            start = j;
        }
        x.cluster[j] = start;
        x.sat_plane[j] = false;
        let last = j == L - 1;
        let mu_r = if last { muw } else { mu };
        let cmode = if last { m.right } else { m.contact[j + 1] };
        let right_free = mu_r == z;

        let mut a_known = pend;
        let mut grounded_now = grounded && pend.is_some();
        // Plane law (mu' s) or a stick target.
        let mut pl: Option<F> = None;
        if mup == z {
            pl = Some(z);
        } else if m.plane[j] != STUCK {
            pl = Some(mup * F::from_f64(m.plane[j] as f64));
        } else {
            let target = cst((F::ONE - omega[j]) * inv_dt);
            match a_known {
                None => {
                    a_known = Some(target);
                    grounded_now = true;
                }
                Some(pa) if !grounded_now => {
                    let r = sub(pa, target);
                    let mut carried = [&mut nl, &mut tl];
                    eliminate(r, &mut lam, &mut carried, j + 1, &mut elim)?;
                    a_known = Some(target);
                    grounded_now = true;
                }
                Some(_) => {
                    x.sat_plane[j] = true;
                    pl = Some(mup * F::from_f64(m.plane_q[j] as f64));
                }
            }
        }
        // Contact law `T = -m N` (Some(m)) or stuck (None).
        let mut cl: Option<F> = if right_free {
            Some(z)
        } else if cmode != STUCK {
            Some(mu_r * F::from_f64(cmode as f64))
        } else {
            None
        };
        if last {
            x.sat_right = false;
        }
        if last && cl.is_none() {
            // Right wall stuck: omega'^+_L = 0.
            let target = cst(-omega[j] * inv_dt);
            match a_known {
                None => {
                    a_known = Some(target);
                    grounded_now = true;
                }
                Some(pa) if !grounded_now => {
                    let r = sub(pa, target);
                    let mut carried = [&mut nl, &mut tl];
                    eliminate(r, &mut lam, &mut carried, j + 1, &mut elim)?;
                    a_known = Some(target);
                    grounded_now = true;
                }
                Some(_) => {
                    x.sat_right = true;
                    cl = Some(muw * F::from_f64(m.right_q as f64));
                }
            }
        }

        let (s, n, t, a);
        match (a_known, pl, cl) {
            (Some(ak), Some(pl), Some(mc)) => {
                // Over-determined by one: the cluster ends here and fixes its lambda.
                let mut s1 = mul(
                    pl / (F::ONE - pl * mc),
                    add(cst(F::ONE), add(mul(mc, nl), tl)),
                );
                let mut n1 = add(nl, s1);
                let mut t1 = mul(-mc, n1);
                let r = sub(mul(F::TWO, add(add(tl, t1), s1)), ak);
                let mut a1 = ak;
                let mut carried = [&mut s1, &mut n1, &mut t1, &mut a1, &mut nl, &mut tl];
                eliminate(r, &mut lam, &mut carried, j + 1, &mut elim)?;
                s = s1;
                n = n1;
                t = t1;
                a = a1;
            }
            (Some(ak), Some(pl), None) => {
                let piv = F::ONE - pl;
                if !(piv.abs() > tiny) {
                    return Err(Degenerate(j + 1));
                }
                let t1 = mul(
                    F::ONE / piv,
                    sub(sub(mul(F::HALF, ak), mul(F::ONE + pl, tl)), cst(pl)),
                );
                let mut ak = ak;
                match lam {
                    Some(g) if t1[2] != F::ZERO && !last => {
                        // lambda_g = (T_k - t0 - t1 N_0) / t2, T_k the next generation.
                        let e = [-t1[0] / t1[2], -t1[1] / t1[2], F::ONE / t1[2]];
                        if !(e[0].is_finite() && e[1].is_finite() && e[2].is_finite()) {
                            return Err(Degenerate(j + 1));
                        }
                        elim[g] = e;
                        next[g] = j + 1;
                        used[j + 1] = true;
                        lam = Some(j + 1);
                        tl = subst(tl, e);
                        nl = subst(nl, e);
                        ak = subst(ak, e);
                        t = [z, z, F::ONE];
                    }
                    _ => t = t1,
                }
                s = mul(pl, add(sub(cst(F::ONE), t), tl));
                n = add(nl, s);
                a = ak;
            }
            (Some(ak), None, Some(mc)) => {
                let piv = F::ONE - mc;
                if !(piv.abs() > tiny) {
                    return Err(Degenerate(j + 1));
                }
                s = mul(F::ONE / piv, add(sub(mul(F::HALF, ak), tl), mul(mc, nl)));
                n = add(nl, s);
                t = mul(-mc, n);
                a = ak;
            }
            (Some(ak), None, None) => {
                if lam.is_some() {
                    return Err(Degenerate(j + 1));
                }
                lam = Some(j + 1);
                used[j + 1] = true;
                t = [z, z, F::ONE];
                s = sub(sub(mul(F::HALF, ak), tl), t);
                n = add(nl, s);
                a = ak;
            }
            (None, Some(pl), Some(mc)) => {
                s = mul(
                    pl / (F::ONE - pl * mc),
                    add(cst(F::ONE), add(mul(mc, nl), tl)),
                );
                n = add(nl, s);
                t = mul(-mc, n);
                a = mul(F::TWO, add(add(tl, t), s));
            }
            (None, Some(pl), None) => {
                if lam.is_some() {
                    return Err(Degenerate(j + 1));
                }
                lam = Some(j + 1);
                used[j + 1] = true;
                t = [z, z, F::ONE];
                s = mul(pl, add(sub(cst(F::ONE), t), tl));
                n = add(nl, s);
                a = mul(F::TWO, add(add(tl, t), s));
            }
            (None, None, _) => return Err(Degenerate(j + 1)),
        }
        ss[j] = s;
        nn[j] = n;
        tt[j] = t;
        aa[j] = a;
        gen[j] = lam.unwrap_or(usize::MAX);
        nl = n;
        tl = t;
        if cl.is_none() && !last {
            let u = omega[j] + omega[j + 1];
            pend = Some(sub(cst(-u * inv_dt), a));
            grounded = grounded_now;
        } else {
            pend = None;
            grounded = false;
            if lam.is_some() {
                return Err(Degenerate(j + 1));
            }
        }
    }

    // Control closes the chain: N_L = n0 + n1 nu.
    let nlast = nn[L - 1];
    let nu = match control {
        Control::Total => {
            let den = F::ONE + nlast[1];
            if !(den.abs() > tiny) {
                return Err(Degenerate(L));
            }
            (c - nlast[0]) / den
        }
        Control::Left => c,
    };
    // Back-substitution of the generations, last first.
    let mut lam_val = [z; L];
    for g in (0..L).rev() {
        if used[g] {
            let e = elim[g];
            let tail = if next[g] == NONE {
                z
            } else {
                e[2] * lam_val[next[g]]
            };
            lam_val[g] = e[0] + e[1] * nu + tail;
        }
    }
    let val = |f: Aff<F>, g: usize| -> F {
        let l = if g == NONE || f[2] == F::ZERO {
            F::ZERO
        } else {
            lam_val[g]
        };
        f[0] + f[1] * nu + f[2] * l
    };
    x.n0 = nu;
    x.t0 = val(t0_form, 0);
    let mut t_prev = x.t0;
    for j in 0..L {
        let g = gen[j];
        x.s[j] = val(ss[j], g);
        x.n[j] = val(nn[j], g);
        x.t[j] = val(tt[j], g);
        x.a[j] = val(aa[j], g);
        x.r[j] = F::ONE - x.t[j] + t_prev;
        t_prev = x.t[j];
        x.omega[j] = omega[j] + dt * x.a[j];
    }
    // Locked clusters take their exact velocities: +-1 from a stuck plane contact, 0 from a
    // stuck wall, alternating signs along the cluster.
    let mut j = 0;
    while j < L {
        let a0 = j;
        let mut b = j;
        while b + 1 < L && x.cluster[b + 1] == a0 {
            b += 1;
        }
        let mut v0: Option<F> = None;
        if a0 == 0 && !left_free && m.contact[0] == STUCK {
            v0 = Some(F::ZERO);
        }
        if v0.is_none() {
            for k in a0..=b {
                if mup != z && m.plane[k] == STUCK && !x.sat_plane[k] {
                    let sign = if (k - a0) % 2 == 0 { F::ONE } else { -F::ONE };
                    v0 = Some(sign);
                    break;
                }
            }
        }
        if v0.is_none() && b == L - 1 && muw != z && m.right == STUCK && !x.sat_right {
            v0 = Some(F::ZERO);
        }
        let mut v = v0.unwrap_or(x.omega[a0]);
        for k in a0..=b {
            x.omega[k] = v;
            v = -v;
        }
        j = b + 1;
    }
    Ok(())
}

impl<F: Float, const L: usize> Stepper<F, L> for Implicit<L> {
    fn advance<S: Compression<F>, W: Walls<F>, K: ForceSink<F, L>>(
        &mut self,
        ctx: &StepContext<'_, F, W>,
        schedule: &S,
        old: &[F; L],
        new: &mut [F; L],
        sink: &mut K,
    ) -> Result<(), StepError> {
        let p = ctx.params;
        let mut m = *self;
        if !m.started {
            m.guess(old);
            m.started = true;
        }
        let start = ctx.time;
        let end = start + ctx.dt;
        let mut t = start;
        let mut h = ctx.dt;
        let mut w = *old;
        let mut x = Solution::zero();
        let mut c;
        // Each split consumes one change of contact state, so 2 L + 2 splits cover a step
        // in which every contact changes once.
        let max_split = 2 * L + 2;
        let mut split = 0;
        loop {
            c = schedule.mean_over(t, t + h);
            if !c.is_finite() {
                return Err(StepError::NotFinite {
                    quantity: "compression",
                    index: 0,
                    time: start.to_f64(),
                });
            }
            let last = split >= max_split;
            // Contacts that move at the start slide with the sign of their velocity; the
            // states of those at rest come from the iteration.
            let frozen = m.freeze(&w);
            if let Err(Degenerate(i)) = solve_states(p, ctx.control, c, h, &w, &m, &mut x) {
                return Err(StepError::Degenerate {
                    cylinder: i,
                    time: t.to_f64(),
                });
            }
            let mut trial = m;
            x = implicit_solve(
                p,
                ctx.control,
                c,
                h,
                &w,
                &mut trial,
                start,
                x,
                if last { None } else { Some(&frozen) },
            )?;
            if !last {
                if let Some((theta, which)) = first_crossing(p, &trial, &w, &x.omega) {
                    let full = x.omega;
                    // A moving contact comes to rest inside the step: advance to that instant
                    // with the current states, then go on from there.
                    let h1 = h * theta;
                    let c1 = schedule.mean_over(t, t + h1);
                    if let Err(Degenerate(i)) =
                        solve_states(p, ctx.control, c1, h1, &w, &trial, &mut x)
                    {
                        return Err(StepError::Degenerate {
                            cylinder: i,
                            time: t.to_f64(),
                        });
                    }
                    m = trial;
                    let before = w;
                    w = x.omega;
                    // Every moving contact that reaches rest at the same instant (to round-off
                    // of theta) is set to rest exactly.
                    which.snap(p, &m, &mut w);
                    for other in simultaneous(p, &m, &before, &full, theta) {
                        other.snap(p, &m, &mut w);
                    }
                    t += h1;
                    h = end - t;
                    split += 1;
                    if h > F::ZERO {
                        continue;
                    }
                    break;
                }
            }
            x.admissible(c, start)?;
            m = trial;
            w = x.omega;
            break;
        }
        sink.left_wall(x.n0, x.t0, c);
        let inv_dt = F::ONE / ctx.dt;
        for j in 0..L {
            sink.cylinder(j, x.n[j], x.t[j], x.r[j], x.s[j], (w[j] - old[j]) * inv_dt);
        }
        *new = w;
        *self = m;
        Ok(())
    }
}

/// A contact that comes to rest: plane contact of cylinder `j` (0-based) or contact `k`.
#[derive(Clone, Copy)]
enum Rest {
    Plane(usize),
    Contact(usize),
}

impl Rest {
    /// Sets the contact's relative velocity to exactly zero (the split's linear estimate of the
    /// instant leaves a residue of the drive's curvature, which a stick target `u / h` over a
    /// short remainder `h` would amplify). The correction moves whole clusters of cylinders
    /// locked by stuck contacts (their internal velocities stay exact), and never a cluster held
    /// by a stuck plane or wall contact when the other side can move instead.
    fn snap<F: Float, W: Walls<F>, const L: usize>(
        self,
        p: &Params<F, W>,
        m: &Implicit<L>,
        w: &mut [F; L],
    ) {
        // Cluster [a, b] of cylinder j, and whether a stuck ground holds it.
        let span = |j: usize| {
            let stuck = |k: usize| p.mu() != F::ZERO && m.contact[k] == STUCK;
            let (mut a, mut b) = (j, j);
            while a > 0 && stuck(a) {
                a -= 1;
            }
            while b + 1 < L && stuck(b + 1) {
                b += 1;
            }
            let mut held = (a..=b).any(|k| p.mu_plane() != F::ZERO && m.plane[k] == STUCK);
            held |= a == 0 && p.mu_wall() != F::ZERO && m.contact[0] == STUCK;
            held |= b == L - 1 && p.mu_wall() != F::ZERO && m.right == STUCK;
            (a, b, held)
        };
        // Sets cylinder j to v and its cluster alternately around it.
        let set = |w: &mut [F; L], j: usize, v: F| {
            let (a, b, _) = span(j);
            for k in a..=b {
                w[k] = if (k + j) % 2 == 0 { v } else { -v };
            }
        };
        match self {
            Rest::Plane(j) => set(w, j, F::ONE),
            Rest::Contact(0) => set(w, 0, F::ZERO),
            Rest::Contact(k) if k == L => set(w, L - 1, F::ZERO),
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
                    let d = F::HALF * (w[k - 1] + w[k]);
                    let v = w[k - 1] - d;
                    set(w, k - 1, v);
                    set(w, k, -v);
                }
            }
        }
    }
}

/// The moving contacts whose velocity, linear from `w0` to `w1`, reaches zero at `theta`
/// (within `1e-9` of it, relative).
fn simultaneous<F: Float, W: Walls<F>, const L: usize>(
    p: &Params<F, W>,
    m: &Implicit<L>,
    w0: &[F; L],
    w1: &[F; L],
    theta: F,
) -> impl Iterator<Item = Rest> {
    let near = F::from_f64(1e-9) * (F::ONE + theta);
    let hit = |sigma: i8, u0: F, u1: F| {
        if sigma == STUCK {
            return false;
        }
        let s = F::from_f64(sigma as f64);
        let (a, b) = (s * u0, s * u1);
        a > F::ZERO && b < F::ZERO && (a / (a - b) - theta).abs() <= near
    };
    let mut planes = [false; L];
    let mut contacts = [false; L];
    let mut right = false;
    for j in 0..L {
        planes[j] = p.mu_plane() != F::ZERO && hit(m.plane[j], F::ONE - w0[j], F::ONE - w1[j]);
    }
    for k in 0..L {
        let (mu, u0, u1) = if k == 0 {
            (p.mu_wall(), w0[0], w1[0])
        } else {
            (p.mu(), w0[k - 1] + w0[k], w1[k - 1] + w1[k])
        };
        contacts[k] = mu != F::ZERO && hit(m.contact[k], u0, u1);
    }
    if p.mu_wall() != F::ZERO {
        right = hit(m.right, w0[L - 1], w1[L - 1]);
    }
    (0..L)
        .filter(move |&j| planes[j])
        .map(Rest::Plane)
        .chain((0..L).filter(move |&k| contacts[k]).map(Rest::Contact))
        .chain(right.then_some(Rest::Contact(L)))
}

/// The earliest fraction `theta` in (0, 1) of the step at which a sliding contact's relative
/// velocity, linear in time from `w0` to `w1`, reaches zero.
fn first_crossing<F: Float, W: Walls<F>, const L: usize>(
    p: &Params<F, W>,
    m: &Implicit<L>,
    w0: &[F; L],
    w1: &[F; L],
) -> Option<(F, Rest)> {
    let eps = F::EPSILON * F::from_f64(64.0);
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
        for j in 0..L {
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
        for j in k.saturating_sub(1)..(k + 1).min(L) {
            s += w0[j].abs() + w1[j].abs();
        }
        s
    };
    if p.mu_wall() != F::ZERO {
        consider(Rest::Contact(0), m.contact[0], w0[0], w1[0], scale(0));
        consider(Rest::Contact(L), m.right, w0[L - 1], w1[L - 1], scale(L));
    }
    if p.mu() != F::ZERO {
        for k in 1..L {
            consider(
                Rest::Contact(k),
                m.contact[k],
                w0[k - 1] + w0[k],
                w1[k - 1] + w1[k],
                scale(k),
            );
        }
    }
    best
}

impl<F: Float, const L: usize> Solution<F, L> {
    /// Admissibility of an accepted solve: every normal force and plane reaction `>= 0` (to
    /// round-off).
    fn admissible(&self, c: F, t: F) -> Result<(), StepError> {
        let slack = F::EPSILON * F::from_f64(64.0);
        admissibility(self.n0, &self.n, &self.r, c, slack, t)
    }

    fn zero() -> Self {
        let z = F::ZERO;
        Solution {
            n0: z,
            t0: z,
            n: [z; L],
            t: [z; L],
            s: [z; L],
            r: [z; L],
            a: [z; L],
            omega: [z; L],
            cluster: [0; L],
            sat_plane: [false; L],
            sat_right: false,
        }
    }
}

/// The active-set iteration (see the module docs). On success `m` holds the consistent
/// states.
#[allow(clippy::too_many_arguments)]
fn implicit_solve<F: Float, W: Walls<F>, const L: usize>(
    p: &Params<F, W>,
    control: Control,
    c: F,
    dt: F,
    omega: &[F; L],
    m: &mut Implicit<L>,
    t: F,
    first: Solution<F, L>,
    frozen: Option<&Frozen<L>>,
) -> Result<Solution<F, L>, StepError> {
    let z = F::ZERO;
    // `first` is the solve of the states in `m`.
    let mut x = first;
    let mut solved = true;
    let mu = p.mu();
    let mup = p.mu_plane();
    let muw = p.mu_wall();
    let eps = F::EPSILON * F::from_f64(64.0);
    let mut flipped = [false; L];
    let mut flipped_right = false;
    for _ in 0..m.max_iterations {
        if !solved {
            if let Err(Degenerate(i)) = solve_states(p, control, c, dt, omega, m, &mut x) {
                return Err(StepError::Degenerate {
                    cylinder: i,
                    time: t.to_f64(),
                });
            }
        }
        solved = false;
        for j in 0..L {
            let fin = x.n[j].is_finite()
                && x.t[j].is_finite()
                && x.s[j].is_finite()
                && x.omega[j].is_finite();
            if !fin {
                return Err(StepError::NotFinite {
                    quantity: "omega",
                    index: j + 1,
                    time: t.to_f64(),
                });
            }
        }
        let mut changed = false;
        let mut sticking = false;
        let mut release = [false; L]; // plane j
        let mut release_c = [false; L]; // contact j (0..L-1)
        let mut release_r = false;
        let mut next = *m;
        // Velocity tolerance: round-off of omega + dt a.
        let tol_u = |k: usize| eps * (F::ONE + omega[k].abs() + (dt * x.a[k]).abs());
        let tol_f = |nk: F, tk: F| eps * (F::ONE + nk.abs() + tk.abs() + c.abs());
        // Plane contacts.
        for j in 0..L {
            if mup == z {
                continue;
            }
            let w = F::ONE - x.omega[j];
            let tu = tol_u(j);
            if m.plane[j] != STUCK {
                let s = F::from_f64(m.plane[j] as f64);
                if s * w < -tu && !frozen.is_some_and(|f| f.plane[j]) {
                    next.plane[j] = STUCK;
                    next.plane_q[j] = m.plane[j];
                    changed = true;
                    sticking = true;
                }
            } else if x.sat_plane[j] {
                if w.abs() > tu {
                    next.plane[j] = w.sgn();
                    changed = true;
                }
            } else if x.s[j].abs() > mup * x.r[j] + tol_f(x.r[j], x.s[j]) {
                release[j] = true;
            }
        }
        // Contacts between cylinders and the walls.
        for k in 0..=L {
            let (mode, muk, nk, tk, u) = if k == 0 {
                (m.contact[0], muw, x.n0, x.t0, x.omega[0])
            } else if k == L {
                (m.right, muw, x.n[L - 1], x.t[L - 1], x.omega[L - 1])
            } else {
                (
                    m.contact[k],
                    mu,
                    x.n[k - 1],
                    x.t[k - 1],
                    x.omega[k - 1] + x.omega[k],
                )
            };
            if muk == z {
                continue;
            }
            let tu = if k == 0 {
                tol_u(0)
            } else if k == L {
                tol_u(L - 1)
            } else {
                tol_u(k - 1) + tol_u(k)
            };
            let is_frozen = frozen.is_some_and(|f| if k == L { f.right } else { f.contact[k] });
            if mode != STUCK {
                let sgn = F::from_f64(mode as f64);
                if sgn * u < -tu && !is_frozen {
                    if k == L {
                        next.right = STUCK;
                        next.right_q = mode;
                    } else {
                        next.contact[k] = STUCK;
                    }
                    changed = true;
                    sticking = true;
                }
            } else if k == L && x.sat_right {
                if u.abs() > tu {
                    next.right = u.sgn();
                    changed = true;
                }
            } else if tk.abs() > muk * nk + tol_f(nk, tk) {
                if k == L {
                    release_r = true;
                } else {
                    release_c[k] = true;
                }
            }
        }
        // Contacts that stick are settled before any contact is released: a release decided on
        // forces computed with a contact still sliding past rest would be spurious.
        if sticking {
            *m = next;
            continue;
        }
        // Violations in a hyperstatic cluster (a stuck force outside its cone, a negative
        // reaction) first flip the saturation sign of the cluster's redundant ground nearest to
        // them, each ground at most once per step; otherwise a violating contact is released.
        let mut chosen = [false; L]; // saturated plane grounds to flip now
        let mut chosen_right = false;
        let try_flip = |j: usize,
                        x: &Solution<F, L>,
                        flipped: &[bool; L],
                        flipped_right: bool,
                        chosen: &mut [bool; L],
                        chosen_right: &mut bool|
         -> bool {
            let a0 = x.cluster[j];
            let mut best: Option<(usize, usize)> = None; // (distance, position)
            for k in (a0..L).take_while(|&k| x.cluster[k] == a0) {
                let plane = x.sat_plane[k] && !flipped[k];
                let right = k == L - 1 && x.sat_right && !flipped_right;
                if plane || right {
                    let d = k.abs_diff(j);
                    if best.map_or(true, |(bd, _)| d < bd) {
                        best = Some((d, k));
                    }
                }
            }
            match best {
                Some((_, k)) => {
                    if x.sat_plane[k] && !flipped[k] {
                        chosen[k] = true;
                    } else {
                        *chosen_right = true;
                    }
                    true
                }
                None => false,
            }
        };
        for j in 0..L {
            if x.r[j] < -tol_f(x.r[j], z) {
                try_flip(
                    j,
                    &x,
                    &flipped,
                    flipped_right,
                    &mut chosen,
                    &mut chosen_right,
                );
            }
        }
        for j in 0..L {
            if release[j]
                && !try_flip(
                    j,
                    &x,
                    &flipped,
                    flipped_right,
                    &mut chosen,
                    &mut chosen_right,
                )
            {
                next.plane[j] = x.s[j].sgn();
                changed = true;
            }
        }
        for k in 0..L {
            let j = if k == 0 { 0 } else { k - 1 };
            if release_c[k]
                && !try_flip(
                    j,
                    &x,
                    &flipped,
                    flipped_right,
                    &mut chosen,
                    &mut chosen_right,
                )
            {
                next.contact[k] = -x.t_at(k).sgn();
                changed = true;
            }
        }
        if release_r
            && !try_flip(
                L - 1,
                &x,
                &flipped,
                flipped_right,
                &mut chosen,
                &mut chosen_right,
            )
        {
            next.right = -x.t[L - 1].sgn();
            changed = true;
        }
        for k in 0..L {
            if chosen[k] {
                flipped[k] = true;
                next.plane_q[k] = -next.plane_q[k];
                changed = true;
            }
        }
        if chosen_right {
            flipped_right = true;
            next.right_q = -next.right_q;
            changed = true;
        }
        if !changed {
            // Consistent (admissibility is checked by the caller on the accepted solve).
            return Ok(x);
        }
        *m = next;
    }
    Err(StepError::NoConvergence {
        iterations: m.max_iterations as u32,
        time: t.to_f64(),
    })
}

impl<F: Float, const L: usize> Solution<F, L> {
    /// `T_k`, contact `k = 0..L-1`.
    fn t_at(&self, k: usize) -> F {
        if k == 0 {
            self.t0
        } else {
            self.t[k - 1]
        }
    }
}
