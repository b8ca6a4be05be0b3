//! The linear sweep for given contact states: each quantity an affine form in `N_0` and the
//! current cluster's `lambda` (`Aff`, `subst`, `eliminate`), one pass along the chain and one
//! back-substitution.

use super::contacts::{Implicit, STUCK};
use crate::error::StepError;
use crate::float::Float;
use crate::forces::{u_at, Forces};
use crate::length::{within, Length};
use crate::params::{Control, Params, Walls};
use crate::stepper::StepContext;
use crate::tolerance::{ulps, PIVOT_ULPS, SWEEP_ULPS};
/// One linear solve's model and interval: the step's context, the compression `c` over the
/// (sub-)step and its length `h` (reduced time).
pub(super) struct Interval<'a, F: Float, W: Walls<F>, N: Length> {
    pub(super) ctx: &'a StepContext<'a, F, W, N>,
    pub(super) c: F,
    pub(super) h: F,
}

impl<F: Float, W: Walls<F>, N: Length> Clone for Interval<'_, F, W, N> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<F: Float, W: Walls<F>, N: Length> Copy for Interval<'_, F, W, N> {}

/// Affine form `c0 + c1 N_0 + c2 lambda`.
pub(super) type Aff<F> = [F; 3];

#[inline(always)]
pub(super) fn cst<F: Float>(c: F) -> Aff<F> {
    [c, F::ZERO, F::ZERO]
}
#[inline(always)]
pub(super) fn add<F: Float>(a: Aff<F>, b: Aff<F>) -> Aff<F> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
#[inline(always)]
pub(super) fn sub<F: Float>(a: Aff<F>, b: Aff<F>) -> Aff<F> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
#[inline(always)]
pub(super) fn mul<F: Float>(k: F, a: Aff<F>) -> Aff<F> {
    [k * a[0], k * a[1], k * a[2]]
}
/// Substitutes `lambda = e0 + e1 N_0 + e2 lambda'` (`lambda'` the next generation).
#[inline(always)]
pub(super) fn subst<F: Float>(a: Aff<F>, e: [F; 3]) -> Aff<F> {
    [a[0] + a[2] * e[0], a[1] + a[2] * e[1], a[2] * e[2]]
}

/// No generation.
pub(super) const NONE: usize = usize::MAX;

/// Eliminates the current `lambda` with the equation `r = 0` (`r` affine in `lambda`): returns
/// its resolution `e`, which the caller substitutes in the forms it carries. (Returned rather
/// than applied through references, so that the carried forms stay in registers along the
/// sweep's serial chain.)
#[inline(always)]
pub(super) fn eliminate<F: Float, const L: usize>(
    r: Aff<F>,
    lam: &mut Option<usize>,
    cyl: usize,
    elim: &mut [[F; 3]; L],
) -> Result<[F; 3], Degenerate> {
    let g = lam.ok_or(Degenerate(cyl))?;
    let e = [-r[0] / r[2], -r[1] / r[2], F::ZERO];
    if r[2] == F::ZERO || !e[0].is_finite() || !e[1].is_finite() {
        return Err(Degenerate(cyl));
    }
    *elim.get_mut(g).ok_or(Degenerate(cyl))? = e; // g < L: a multiplier's index
    *lam = None;
    Ok(e)
}

/// A degenerate pivot of the per-step solve (cylinder, 1-based).
pub(super) struct Degenerate(usize);

impl Degenerate {
    /// The step error of this pivot, in the step at `time`.
    pub(super) fn at<F: Float>(self, time: F) -> StepError {
        StepError::Degenerate {
            cylinder: self.0,
            time: time.to_f64(),
        }
    }
}

/// The solution of one linear solve.
#[derive(Clone)]
pub(super) struct Solution<F, const L: usize> {
    /// Forces and accelerations of the solve, and its compression.
    pub(super) f: Forces<F, L>,
    /// New angular velocities, exact on locked clusters.
    pub(super) omega: [F; L],
    /// First cylinder (0-based) of the cluster of each cylinder.
    pub(super) cluster: [usize; L],
    /// Plane contact `j` is a redundant ground (saturated).
    pub(super) sat_plane: [bool; L],
    /// The right wall is a redundant ground (saturated).
    pub(super) sat_right: bool,
    /// Which of the work space's solutions this is ([`Sweep`] keeps what it last evaluated into
    /// each, below [`SOLUTIONS`]).
    tag: usize,
    /// The forces (as evaluated last) were found finite, admissible, and with no plane
    /// reaction below its round-off (at the compression they were evaluated at).
    pub(super) forces_finite: bool,
    forces_admissible: bool,
    pub(super) reactions_hold: bool,
}

/// The solutions of a work space: the step's, the two ends of a linear piece of the drive, and
/// an iteration's first at a point of the piece.
pub(super) const SOLUTIONS: usize = 4;

/// What a solution's forces were last evaluated from, besides the forms: the compression and
/// the control (the forces do not depend on the velocities or the step length).
#[derive(Clone, Copy)]
struct Evaluated<F> {
    c: F,
    control: Control,
}

/// One quantity's affine forms along the chain, by component (`c[0]` the constants, `c[1]` the
/// coefficients of `N_0`, `c[2]` those of `lambda`): the evaluation pass then runs down whole
/// columns, independent across cylinders, in the lanes of `F`.
#[derive(Clone)]
struct Column<F, const L: usize> {
    c: [[F; L]; 3],
}

impl<F: Float, const L: usize> Column<F, L> {
    fn new() -> Self {
        Column {
            c: [[F::ZERO; L]; 3],
        }
    }

    #[inline(always)]
    fn set(&mut self, j: usize, f: Aff<F>) {
        let j = j.min(L - 1); // j < n <= L by every caller
        (self.c[0][j], self.c[1][j], self.c[2][j]) = (f[0], f[1], f[2]);
    }

    #[inline(always)]
    fn get(&self, j: usize) -> Aff<F> {
        let j = j.min(L - 1);
        [self.c[0][j], self.c[1][j], self.c[2][j]]
    }

    /// `out_j = f0 + f1 nu + f2 l_j` over `j < n`, with `l_j` the value of cylinder `j`'s
    /// multiplier (no multiplier where `f2 = 0`, whatever `l_j`).
    #[inline(always)]
    fn evaluate(&self, nu: F, lam: &[F; L], out: &mut [F; L], n: usize) {
        let n = within::<L>(n);
        let [c0, c1, c2] = &self.c;
        for j in 0..n {
            let l = if c2[j] == F::ZERO { F::ZERO } else { lam[j] };
            out[j] = c0[j] + c1[j] * nu + c2[j] * l;
        }
    }
}

/// The sweep's forms along the chain: per cylinder `S`, `N`, `T`, `a` as affine forms and the
/// generation of their `lambda`; how each generation is resolved; the generations' values and
/// each cylinder's. Kept in the stepper's work space: a solve writes every slot below `n` that
/// it reads (`used` of generation `k` is cleared at cylinder `k - 1`, `next` when the
/// generation opens: [`Sweep::open_generation`]), so nothing is cleared in bulk.
#[derive(Clone)]
pub(super) struct Sweep<F, const L: usize> {
    ss: Column<F, L>,
    nn: Column<F, L>,
    tt: Column<F, L>,
    aa: Column<F, L>,
    gen: [usize; L],
    // Each lambda generation (indexed by its contact k, lambda_k = T_k) is resolved as
    // lambda_k = e0 + e1 N_0 + e2 lambda_next: eliminated by an equation (e2 = 0) or, inside a
    // cluster, replaced by the next stuck contact's force. That re-parametrisation keeps the
    // sweep stable: forwards, T grows like ((1 + mu')/(1 - mu'))^k along a counter-rotating
    // cluster (the paper's Eq. (16)); the back-substitution runs the decaying way.
    elim: [[F; 3]; L],
    next: [usize; L],
    used: [bool; L],
    /// Each generation's value and each cylinder's multiplier, of the back-substitution.
    lam_val: [F; L],
    lam: [F; L],
    /// The number of cylinders, `1 <= n <= L`.
    n: usize,
    /// The left wall's `T_0` form, each cylinder's cluster and saturated plane ground, the
    /// saturated right wall: what the forward pass gives besides the forms.
    t0_form: Aff<F>,
    cluster: [usize; L],
    sat_plane: [bool; L],
    sat_right: bool,
    /// The locked clusters of the forms (the first `nlocks`).
    locks: [Lock<F>; L],
    nlocks: usize,
    /// What the forms were built from.
    key: Key<F, L>,
    /// What each solution's forces were evaluated from with the current forms, if they were.
    evaluated: [Option<Evaluated<F>>; SOLUTIONS],
    /// Solves, and those that reused the forms.
    pub(super) solves: u64,
    pub(super) reused: u64,
}

/// What the forward pass reads: the chain's length, the coefficients, the contact states and
/// the stick targets, the only way the velocities enter the forms (units of `g / R`: a
/// velocity over the step). The forms of the last complete pass (`built`) serve every solve
/// of the same key, whatever its compression and however its sliding cylinders move: only the
/// closure and the back-substitution depend on those.
#[derive(Clone)]
struct Key<F, const L: usize> {
    built: bool,
    n: usize,
    /// `mu`, `mu'`, `mu''`.
    coefficients: [F; 3],
    /// The states (plane, saturation, contacts, right wall and its saturation).
    states: Implicit<L>,
    /// Stick targets, zero where the contact is not a frictional stuck one: plane contact `j`,
    /// `(1 - omega'_j) / h`; contact `k`, `-u_k / h` (`k = 0`, the left wall: `-omega'_1 / h`);
    /// the right wall, `-omega'_n / h`.
    plane: [F; L],
    contact: [F; L],
    right: F,
}

impl<F: Float, const L: usize> Key<F, L> {
    /// Sets the key of a solve of the states `m` at velocities `omega` over a step of
    /// `1 / inv_dt`; `true` if it is that of the forms built last.
    #[inline(always)]
    fn refresh<W: Walls<F>>(
        &mut self,
        p: &Params<F, W>,
        m: &Implicit<L>,
        omega: &[F; L],
        inv_dt: F,
        n: usize,
    ) -> bool {
        let n = within::<L>(n);
        let (z, mu, mup, muw) = (F::ZERO, p.mu(), p.mu_plane(), p.mu_wall());
        let coefficients = [mu, mup, muw];
        let mut same = self.built && self.n == n;
        for (a, b) in self.coefficients.iter_mut().zip(coefficients) {
            same &= a.same(b);
            *a = b;
        }
        let k = &mut self.states;
        // the states: compared as slices (`memcmp`), copied only where they differ
        let states = [
            (&mut k.plane, &m.plane),
            (&mut k.plane_q, &m.plane_q),
            (&mut k.contact, &m.contact),
        ];
        for (kept, now) in states {
            if kept[..n] != now[..n] {
                kept[..n].copy_from_slice(&now[..n]);
                same = false;
            }
        }
        for j in 0..n {
            let plane = if mup != z && m.plane[j] == STUCK {
                (F::ONE - omega[j]) * inv_dt
            } else {
                z
            };
            let (mu_k, u) = if j == 0 {
                (muw, omega[0])
            } else {
                (mu, u_at(omega, j, n))
            };
            let contact = if mu_k != z && m.contact[j] == STUCK {
                -u * inv_dt
            } else {
                z
            };
            same &= plane.same(self.plane[j]) & contact.same(self.contact[j]);
            (self.plane[j], self.contact[j]) = (plane, contact);
        }
        let right = if muw != z && m.right == STUCK {
            -omega[n - 1] * inv_dt
        } else {
            z
        };
        same &= right.same(self.right) & (m.right == k.right) & (m.right_q == k.right_q);
        (self.right, k.right, k.right_q) = (right, m.right, m.right_q);
        self.n = n;
        same
    }
}

/// What the sweep carries from one cylinder to the next: the current generation and the forms
/// of the contact left of the current cylinder. A local of its own, apart from the arrays of
/// [`Sweep`], so that it stays in registers along the serial chain.
#[derive(Clone, Copy)]
struct Carry<F> {
    /// The current generation.
    lam: Option<usize>,
    /// `N` and `T` of the contact left of the current cylinder.
    nl: Aff<F>,
    tl: Aff<F>,
}

impl<F: Float> Carry<F> {
    /// At the left wall: `N_0 = nu`, `T_0` still to set.
    fn new() -> Self {
        let z = F::ZERO;
        Carry {
            lam: None,
            nl: [z, F::ONE, z],
            tl: [z; 3],
        }
    }
}

impl<F: Float, const L: usize> Sweep<F, L> {
    /// Whether `x` holds the forces of the current forms at compression `c` under `control`.
    pub(super) fn holds(&self, x: &Solution<F, L>, c: F, control: Control) -> bool {
        let slot = x.tag.min(SOLUTIONS - 1);
        matches!(self.evaluated[slot], Some(e) if e.c.same(c) && e.control == control)
    }

    /// Empty forms.
    pub(super) fn new() -> Self {
        let z = F::ZERO;
        Sweep {
            n: 1,
            ss: Column::new(),
            nn: Column::new(),
            tt: Column::new(),
            aa: Column::new(),
            gen: [NONE; L],
            elim: [[z; 3]; L],
            next: [NONE; L],
            used: [false; L],
            lam_val: [z; L],
            lam: [z; L],
            t0_form: [z; 3],
            cluster: [0; L],
            sat_plane: [false; L],
            sat_right: false,
            key: Key {
                built: false,
                n: 1,
                coefficients: [z; 3],
                states: Implicit::new(1),
                plane: [z; L],
                contact: [z; L],
                right: z,
            },
            locks: [Lock {
                first: 0,
                last: 0,
                v0: None,
            }; L],
            nlocks: 0,
            evaluated: [None; SOLUTIONS],
            solves: 0,
            reused: 0,
        }
    }

    /// Generation `g` (`lambda_g = T_g`) opens: used, not (yet) followed by another. `g < L`,
    /// or the pivot is degenerate at cylinder `cyl`.
    #[inline(always)]
    fn open_generation(&mut self, g: usize, cyl: usize) -> Result<(), Degenerate> {
        *self.used.get_mut(g).ok_or(Degenerate(cyl))? = true;
        *self.next.get_mut(g).ok_or(Degenerate(cyl))? = NONE;
        Ok(())
    }

    /// A stuck ground (plane or right wall) of cylinder `cyl` (1-based) whose velocity
    /// condition makes the acceleration `target`. The cluster's first ground imposes it (and
    /// eliminates the pending `lambda` if the cluster's acceleration is already known); a later
    /// ground is redundant: `true`, and the caller saturates its force (module docs).
    #[inline(always)]
    fn ground(
        &mut self,
        k: &mut Carry<F>,
        target: Aff<F>,
        a_known: &mut Option<Aff<F>>,
        grounded: &mut bool,
        cyl: usize,
    ) -> Result<bool, Degenerate> {
        match *a_known {
            None => {}
            Some(pa) if !*grounded => {
                let r = sub(pa, target);
                let e = eliminate(r, &mut k.lam, cyl, &mut self.elim)?;
                k.nl = subst(k.nl, e);
                k.tl = subst(k.tl, e);
            }
            Some(_) => return Ok(true),
        }
        *a_known = Some(target);
        *grounded = true;
        Ok(false)
    }

    /// Cylinder `j`'s `(S, N, T, a)` from what is known of it: its acceleration `a_known` (from
    /// a stuck contact or ground), its plane law `S = pl R` and its right contact's law
    /// `T = -mc N` (`None`: stuck).
    #[inline(always)]
    fn cylinder(
        &mut self,
        k: &mut Carry<F>,
        j: usize,
        a_known: Option<Aff<F>>,
        pl: Option<F>,
        cl: Option<F>,
    ) -> Result<[Aff<F>; 4], Degenerate> {
        let z = F::ZERO;
        let tiny = ulps::<F>(PIVOT_ULPS);
        let last = j + 1 == self.n;
        let (nl, tl) = (k.nl, k.tl);
        let (s, n, t, a);
        match (a_known, pl, cl) {
            (Some(ak), Some(pl), Some(mc)) => {
                // Over-determined by one: the cluster ends here and fixes its lambda.
                let s1 = mul(
                    pl / (F::ONE - pl * mc),
                    add(cst(F::ONE), add(mul(mc, nl), tl)),
                );
                let n1 = add(nl, s1);
                let t1 = mul(-mc, n1);
                let r = sub(mul(F::TWO, add(add(tl, t1), s1)), ak);
                let e = eliminate(r, &mut k.lam, j + 1, &mut self.elim)?;
                s = subst(s1, e);
                n = subst(n1, e);
                t = subst(t1, e);
                a = subst(ak, e);
                k.nl = subst(k.nl, e);
                k.tl = subst(k.tl, e);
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
                match k.lam {
                    Some(g) if t1[2] != F::ZERO && !last => {
                        // lambda_g = (T_k - t0 - t1 N_0) / t2, T_k the next generation.
                        let e = [-t1[0] / t1[2], -t1[1] / t1[2], F::ONE / t1[2]];
                        if !(e[0].is_finite() && e[1].is_finite() && e[2].is_finite()) {
                            return Err(Degenerate(j + 1));
                        }
                        // g < j + 1 < L (not the last cylinder): `get_mut` instead of
                        // indexing leaves no panic path in the image
                        *self.elim.get_mut(g).ok_or(Degenerate(j + 1))? = e;
                        *self.next.get_mut(g).ok_or(Degenerate(j + 1))? = j + 1;
                        self.open_generation(j + 1, j + 1)?;
                        k.lam = Some(j + 1);
                        k.tl = subst(k.tl, e);
                        k.nl = subst(k.nl, e);
                        ak = subst(ak, e);
                        t = [z, z, F::ONE];
                    }
                    _ => t = t1,
                }
                s = mul(pl, add(sub(cst(F::ONE), t), k.tl));
                n = add(k.nl, s);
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
                t = self.open(k, j)?;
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
                t = self.open(k, j)?;
                s = mul(pl, add(sub(cst(F::ONE), t), tl));
                n = add(nl, s);
                a = mul(F::TWO, add(add(tl, t), s));
            }
            (None, None, _) => return Err(Degenerate(j + 1)),
        }
        Ok([s, n, t, a])
    }

    /// Opens a generation at the stuck contact right of cylinder `j`: its force `T = lambda`.
    #[inline(always)]
    fn open(&mut self, k: &mut Carry<F>, j: usize) -> Result<Aff<F>, Degenerate> {
        if k.lam.is_some() {
            return Err(Degenerate(j + 1));
        }
        k.lam = Some(j + 1);
        self.open_generation(j + 1, j + 1)?;
        Ok([F::ZERO, F::ZERO, F::ONE])
    }

    /// Closes the chain with the control (`N_0 + N_L = c` or `N_0 = c`), back-substitutes the
    /// generations, last first, and evaluates every force, acceleration and new velocity.
    #[inline(always)]
    fn evaluate(
        &mut self,
        control: Control,
        c: F,
        dt: F,
        t0_form: Aff<F>,
        omega: &[F; L],
        x: &mut Solution<F, L>,
    ) -> Result<(), Degenerate> {
        // N_L = n0 + n1 nu.
        let n = within::<L>(self.n);
        let nlast = self.nn.get(n - 1);
        let nu = match control {
            Control::Total => {
                let den = F::ONE + nlast[1];
                if !(den.abs() > ulps::<F>(PIVOT_ULPS)) {
                    return Err(Degenerate(n));
                }
                (c - nlast[0]) / den
            }
            Control::Left => c,
        };
        let lam_val = &mut self.lam_val;
        // the generation resolved last and its value: most often the next one of the one at
        // hand, then read from a register rather than through memory (the serial chain)
        let mut prev: Option<(usize, F)> = None;
        for g in (0..n).rev() {
            if self.used[g] {
                let e = self.elim[g];
                let tail = match prev {
                    Some((k, l)) if k == self.next[g] => e[2] * l,
                    // the next generation's index (< L), or NONE, which `get` reads as none
                    _ => lam_val.get(self.next[g]).map_or(F::ZERO, |&l| e[2] * l),
                };
                let v = e[0] + e[1] * nu + tail;
                lam_val[g] = v;
                prev = Some((g, v));
            }
        }
        // each cylinder's multiplier value: its generation's (< L), or none (NONE), which `get`
        // reads as 0
        let lam = &mut self.lam;
        for j in 0..n {
            lam[j] = lam_val.get(self.gen[j]).copied().unwrap_or(F::ZERO);
        }
        (x.forces_finite, x.forces_admissible, x.reactions_hold) = (false, false, false);
        x.f.compression = c;
        x.f.n_left = nu;
        let l0 = if t0_form[2] == F::ZERO {
            F::ZERO
        } else {
            lam_val[0]
        };
        x.f.t_left = t0_form[0] + t0_form[1] * nu + t0_form[2] * l0;
        self.ss.evaluate(nu, lam, &mut x.f.plane, n);
        self.nn.evaluate(nu, lam, &mut x.f.normal, n);
        self.tt.evaluate(nu, lam, &mut x.f.tangential, n);
        self.aa.evaluate(nu, lam, &mut x.f.accel, n);
        let t = &x.f.tangential;
        x.f.reaction[0] = F::ONE - t[0] + x.f.t_left;
        for j in 1..n {
            x.f.reaction[j] = F::ONE - t[j] + t[j - 1];
        }
        for j in 0..n {
            x.omega[j] = omega[j] + dt * x.f.accel[j];
        }
        Ok(())
    }
}

/// Solves the linear problem for the states in `m`, with the sweep's work space `sw`: the
/// forward pass builds the forms unless those of the last pass have the same key ([`Key`]);
/// the closure with the compression and the back-substitution give the forces unless `x`
/// holds those of the same forms, compression and control already; then the new velocities
/// and the locked clusters. Either way the same arithmetic gives the same bits.
pub(super) fn solve_states<F: Float, W: Walls<F>, N: Length, const L: usize>(
    iv: Interval<'_, F, W, N>,
    omega: &[F; L],
    m: &Implicit<L>,
    x: &mut Solution<F, L>,
    sw: &mut Sweep<F, L>,
) -> Result<(), Degenerate> {
    let (p, control, c, dt) = (iv.ctx.params, iv.ctx.control, iv.c, iv.h);
    let inv_dt = F::ONE / dt;
    let n = within::<L>(iv.ctx.n::<L>());
    sw.solves += 1;
    if sw.key.refresh(p, m, omega, inv_dt, n) {
        sw.reused += 1;
    } else {
        sw.key.built = false;
        sw.evaluated = [None; SOLUTIONS];
        forward(p, m, n, sw)?;
        find_locks(p, m, sw, n);
        sw.key.built = true;
    }
    x.cluster[..n].copy_from_slice(&sw.cluster[..n]);
    x.sat_plane[..n].copy_from_slice(&sw.sat_plane[..n]);
    x.sat_right = sw.sat_right;
    let slot = x.tag.min(SOLUTIONS - 1);
    if sw.holds(x, c, control) {
        // the forces of these forms at this compression: only the velocities are new
        for j in 0..n {
            x.omega[j] = omega[j] + dt * x.f.accel[j];
        }
    } else {
        sw.evaluated[slot] = None;
        let t0_form = sw.t0_form;
        sw.evaluate(control, c, dt, t0_form, omega, x)?;
        sw.evaluated[slot] = Some(Evaluated { c, control });
    }
    lock_clusters(&sw.locks[..sw.nlocks.min(L)], x);
    Ok(())
}

/// The forward pass: every cylinder's forms for the states `m`, from the stick targets of
/// `sw.key` (which [`Key::refresh`] set from the velocities).
fn forward<F: Float, W: Walls<F>, const L: usize>(
    p: &Params<F, W>,
    m: &Implicit<L>,
    n: usize,
    sw: &mut Sweep<F, L>,
) -> Result<(), Degenerate> {
    let mu = p.mu();
    let mup = p.mu_plane();
    let muw = p.mu_wall();
    let z = F::ZERO;
    let n = within::<L>(n);
    sw.n = n;
    sw.used[0] = false;
    let mut carry = Carry::new();

    // Left wall: N_0 = nu; a stuck left wall opens the first generation.
    let mut pend: Option<Aff<F>> = None;
    let mut grounded = false;
    let left_free = muw == z;
    if left_free || m.contact[0] != STUCK {
        carry.tl = [z, -muw * F::from_f64(m.contact[0] as f64), z];
    } else {
        carry.tl = [z, z, F::ONE];
        carry.lam = Some(0);
        sw.open_generation(0, 1)?;
        pend = Some(cst(sw.key.contact[0]));
        grounded = true;
    }
    sw.t0_form = carry.tl;

    let mut start = 0usize;
    for j in 0..n {
        // generation j + 1 is not used until cylinder j opens it
        if let Some(used) = sw.used.get_mut(j + 1) {
            *used = false;
        }
        if pend.is_none() {
            start = j;
        }
        sw.cluster[j] = start;
        sw.sat_plane[j] = false;
        let last = j == n - 1;
        let mu_r = if last { muw } else { mu };
        // j + 1 < n when not the last (`get`: the compiler does not see it)
        let cmode = if last {
            m.right
        } else {
            m.contact.get(j + 1).copied().unwrap_or(STUCK)
        };

        let mut a_known = pend;
        let mut grounded_now = grounded && pend.is_some();
        // Plane law (mu' s) or a stick target.
        let mut pl: Option<F> = None;
        if mup == z {
            pl = Some(z);
        } else if m.plane[j] != STUCK {
            pl = Some(mup * F::from_f64(m.plane[j] as f64));
        } else {
            let target = cst(sw.key.plane[j]);
            if sw.ground(&mut carry, target, &mut a_known, &mut grounded_now, j + 1)? {
                sw.sat_plane[j] = true;
                pl = Some(mup * F::from_f64(m.plane_q[j] as f64));
            }
        }
        // Contact law `T = -m N` (Some(m)) or stuck (None).
        let mut cl: Option<F> = if mu_r == z {
            Some(z)
        } else if cmode != STUCK {
            Some(mu_r * F::from_f64(cmode as f64))
        } else {
            None
        };
        if last {
            sw.sat_right = false;
        }
        if last && cl.is_none() {
            // Right wall stuck: omega'^+_L = 0.
            let target = cst(sw.key.right);
            if sw.ground(&mut carry, target, &mut a_known, &mut grounded_now, j + 1)? {
                sw.sat_right = true;
                cl = Some(muw * F::from_f64(m.right_q as f64));
            }
        }

        let [s, nj, t, a] = sw.cylinder(&mut carry, j, a_known, pl, cl)?;
        sw.ss.set(j, s);
        sw.nn.set(j, nj);
        sw.tt.set(j, t);
        sw.aa.set(j, a);
        sw.gen[j] = carry.lam.unwrap_or(NONE);
        carry.nl = nj;
        carry.tl = t;
        if cl.is_none() && !last {
            // contact j + 1 < n (`get`: the compiler does not see it)
            let target = sw.key.contact.get(j + 1).copied().unwrap_or(z);
            pend = Some(sub(cst(target), a));
            grounded = grounded_now;
        } else {
            pend = None;
            grounded = false;
            if carry.lam.is_some() {
                return Err(Degenerate(j + 1));
            }
        }
    }
    Ok(())
}

/// A locked cluster, cylinders `first..=last` (of more than one cylinder, or held by a stuck
/// ground): its velocities alternate in sign from `v0`, `+-1` from a stuck plane contact, 0
/// from a stuck wall, or the first cylinder's own where no ground holds it.
#[derive(Clone, Copy)]
struct Lock<F> {
    first: usize,
    last: usize,
    v0: Option<F>,
}

/// The locked clusters of the forms just built (the states `m`, each cylinder's cluster and
/// saturated grounds in `sw`), into `sw.locks`: a cluster of one cylinder that no ground
/// holds keeps its velocity and is left out.
fn find_locks<F: Float, W: Walls<F>, const L: usize>(
    p: &Params<F, W>,
    m: &Implicit<L>,
    sw: &mut Sweep<F, L>,
    n: usize,
) {
    let (mup, muw, z) = (p.mu_plane(), p.mu_wall(), F::ZERO);
    let n = within::<L>(n);
    sw.nlocks = 0;
    let mut j = 0;
    while j < n {
        let a0 = j;
        let mut b = j;
        while b + 1 < n && sw.cluster[b + 1] == a0 {
            b += 1;
        }
        let b = b.min(n - 1); // b < n already; the compiler then drops the bounds checks
        let mut v0: Option<F> = None;
        if a0 == 0 && muw != z && m.contact[0] == STUCK {
            v0 = Some(F::ZERO);
        }
        if v0.is_none() {
            let planes = m.plane.iter().zip(&sw.sat_plane).enumerate();
            for (k, (&state, &sat)) in planes.take(b + 1).skip(a0) {
                if mup != z && state == STUCK && !sat {
                    let sign = if (k - a0) % 2 == 0 { F::ONE } else { -F::ONE };
                    v0 = Some(sign);
                    break;
                }
            }
        }
        if v0.is_none() && b == n - 1 && muw != z && m.right == STUCK && !sw.sat_right {
            v0 = Some(F::ZERO);
        }
        if b > a0 || v0.is_some() {
            if let Some(lock) = sw.locks.get_mut(sw.nlocks) {
                *lock = Lock {
                    first: a0,
                    last: b,
                    v0,
                };
                sw.nlocks += 1;
            }
        }
        j = b + 1;
    }
}

/// Locked clusters take their exact velocities ([`Lock`]).
fn lock_clusters<F: Float, const L: usize>(locks: &[Lock<F>], x: &mut Solution<F, L>) {
    for lock in locks {
        let mut v = lock.v0.unwrap_or(x.omega[lock.first.min(L - 1)]);
        for w in x.omega.iter_mut().take(lock.last + 1).skip(lock.first) {
            *w = v;
            v = -v;
        }
    }
}

impl<F: Float, const L: usize> Solution<F, L> {
    /// Admissibility of an accepted solve: every normal force and plane reaction `>= 0` (to
    /// round-off; checked once per evaluation of the forces).
    pub(super) fn admissible(&mut self, t: F, n: usize) -> Result<(), StepError> {
        if !self.forces_admissible {
            self.f.admissible(ulps::<F>(SWEEP_ULPS), t, n)?;
            self.forces_admissible = true;
        }
        Ok(())
    }

    /// Zeros, as the work space's solution `tag` (below [`SOLUTIONS`]; each its own).
    pub(super) fn zero(tag: usize) -> Self {
        Solution {
            f: Forces::default(),
            omega: [F::ZERO; L],
            cluster: [0; L],
            sat_plane: [false; L],
            sat_right: false,
            tag,
            forces_finite: false,
            forces_admissible: false,
            reactions_hold: false,
        }
    }

    /// `T_k`, contact `k = 0..L-1`.
    pub(super) fn t_at(&self, k: usize) -> F {
        if k == 0 {
            self.f.t_left
        } else {
            self.f.tangential[k - 1]
        }
    }
}
