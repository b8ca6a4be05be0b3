//! The O(L) force solve for fixed contact signs (sign ansatz `T = -mu sgn(v_rel) N`) and the
//! explicit step built on it.
//!
//! Notation of the paper (Sec. III B), forces in units of m g, cylinders `i = 1..=L`,
//! contact `k = 0..=L` between particle `k` and `k + 1` (0 and L+1 are the walls):
//!
//! * (8) horizontal balance `S_i = N_i - N_{i-1}` (holds to round-off; `S_i` is evaluated
//!   from the plane law),
//! * (9) vertical balance `R_i = 1 - T_i + T_{i-1}`,
//! * (10) rotation `d omega'_i / d t' = 2 (T_{i-1} + T_i + S_i)`,
//! * contacts `T_k = -mu_k sigma_k N_k`, `sigma_k = sgn(omega'_k + omega'_{k+1})` (walls do not
//!   rotate, `omega'_0 = omega'_{L+1} = 0`), plane `S_i = mu' s_i R_i`, `s_i = sgn(1 - omega'_i)`.
//!
//! Eliminating `S_i` and `R_i` gives the first-order recurrence
//! `N_i (1 - mu' s_i m_i) = N_{i-1} (1 - mu' s_i m_{i-1}) + mu' s_i` with `m_k = mu_k sigma_k`,
//! i.e. `N_i = f_i N_{i-1} + g_i`. Its running products from the left give
//! `N_k = a_k N_0 + b_k` up to the middle contact `m = L / 2`, run backwards from the right
//! `N_k = c_k N_L + d_k`; at `k = m` the two meet, and with the control (`N_0 + N_L = C` for
//! [`Control::Total`], `N_0 = C` for [`Control::Left`]) they close the chain with one division
//! (two side by side for the total). The factors take only 27 values per cylinder type,
//! tabulated in [`crate::Params`] and looked up by the three signs, so the per-cylinder loops
//! have no division.
//!
//! The explicit step (time in units of `v_p / g`):
//! `omega'_{n+1} = omega'_n + dt (2 (T_{i-1} + T_i) + 2 mu' s_i R_i)`.

use crate::error::{Quantity, StepError};
use crate::float::Float;
use crate::forces::{ForceSink, Forces};
use crate::length::{within, Length};
use crate::params::{sign_slot, Control, Params, Recurrence, Update, Walls};
use crate::stepper::StepContext;

/// Pass 1's results, by cylinder `j < n`: the table key `9 (s+1) + 3 (sigma_l+1) +
/// (sigma_r+1)` of its plane sign `s = sgn(1 - omega'_j)` and its contacts' signs
/// `sigma = sgn(u)` (the walls do not rotate), and the signs `s` and `sigma_r` alone. All are
/// small integers held in floats (exact), so that the pass vectorises in the lanes of `F`; the
/// key sits in the low bits of `KEY_BASE + 16 key` (a power of two whose last mantissa bit
/// weighs 1), which the sweep reads as bits.
#[derive(Clone)]
struct Signs<F, const L: usize> {
    key: [F; L],
    plane: [F; L],
    right: [F; L],
}

impl<F: Float, const L: usize> Signs<F, L> {
    /// Pass 1 (independent across cylinders), into `out` (in place: a returned value of this
    /// size is copied).
    #[inline(always)]
    fn fill(out: &mut Self, omega: &[F; L], n: usize) {
        let n = within::<L>(n);
        let mut cylinder = |j: usize, w: F, sl: F, ur: F| {
            let j = j.min(L - 1);
            let (key, s, sr) = cylinder_signs(w, sl, ur);
            (out.key[j], out.plane[j], out.right[j]) = (key, s, sr);
            sr
        };
        // the left contact's sign is the right one's of the cylinder before
        let mut sl = omega[0].unit_sign();
        for j in 0..n - 1 {
            let w = omega[j];
            sl = cylinder(j, w, sl, w + omega[(j + 1).min(L - 1)]);
        }
        let w = omega[n - 1];
        cylinder(n - 1, w, sl, w);
    }
}

/// Pass 1's element: the key `KEY_BASE + 16 (9 (s+1) + 3 (sigma_l+1) + (sigma_r+1))`, `s` and
/// `sigma_r` of a cylinder with velocity `w`, left contact sign `sl` and right contact
/// velocity `ur`. `16 (..) = 208 + 144 s + 48 sigma_l + 16 sigma_r`.
#[inline(always)]
pub(crate) fn cylinder_signs<F: Float>(w: F, sl: F, ur: F) -> (F, F, F) {
    let (s, sr) = ((F::ONE - w).unit_sign(), ur.unit_sign());
    let base = F::KEY_BASE + F::from_u64(208);
    let key = ((base + F::from_u64(144) * s) + F::from_u64(48) * sl) + F::KEY_STEP * sr;
    (key, s, sr)
}

/// The table index in a key of [`cylinder_signs`] (its low bits: 16 times the index).
#[inline(always)]
pub(crate) fn table_key<F: Float>(key: F) -> usize {
    (key.low_bits() & 0x1f0) >> 4
}

/// Pass 2's element, one link of a recurrence: `(a, b) -> (a f, b f + g)`.
#[inline(always)]
pub(crate) fn link<F: Float>((a, b): (F, F), [f, g]: [F; 2]) -> (F, F) {
    (a * f, b * f + g)
}

/// Which of a chain's four recurrence tables a cylinder uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Table {
    /// The one cylinder of `n = 1`.
    Single,
    /// Cylinder 1 (the left wall beside it).
    First,
    /// Cylinder `n` (the right wall beside it).
    Last,
    /// Both neighbours cylinders.
    Inner,
}

impl Table {
    #[inline(always)]
    pub(crate) fn of<F: Float, W: Walls<F>>(self, p: &Params<F, W>) -> &Recurrence<F> {
        match self {
            Table::Single => &p.single,
            Table::First => &p.first,
            Table::Last => &p.last,
            Table::Inner => &p.inner,
        }
    }
}

/// What pass 2 does with each link ([`links`]): a trait rather than a closure, so that its
/// body is always inlined (an ensemble's is a loop over the lanes).
pub(crate) trait Links {
    /// Cylinder `j`'s link of the left recurrence (`forward`) or the right one, with `table`,
    /// its product kept at index `at`.
    fn visit(&mut self, forward: bool, j: usize, table: Table, at: Option<usize>);
}

/// Pass 2's links in their order: both recurrences from their ends to the middle contact
/// `m = n / 2`, interleaved so that the two dependency chains overlap; `forward` for the left
/// one (cylinder `j` gives contact `j + 1`), else the right one (cylinder `j` gives contact
/// `j`). `at` is where the product of contact `k` is kept (index `k - 1`), `None` for the
/// right one's middle contact (the left's) and for `n = 1`.
#[inline(always)]
pub(crate) fn links(n: usize, visit: &mut impl Links) {
    let m = n / 2;
    let at_right = |j: usize| if j > m { Some(j - 1) } else { None };
    if n <= 1 {
        visit.visit(false, 0, Table::Single, None);
        return;
    }
    visit.visit(true, 0, Table::First, Some(0));
    visit.visit(false, n - 1, Table::Last, at_right(n - 1));
    for i in 1..m {
        visit.visit(true, i, Table::Inner, Some(i));
        let j = n - 1 - i;
        visit.visit(false, j, Table::Inner, at_right(j));
    }
    if n - m > m {
        visit.visit(false, m, Table::Inner, None);
    }
}

/// Pass 3's contact element: `N = a e + b` and `T = -mu sigma_r N` (`mu (0 - sigma_r)`: `+0`
/// for a zero sign, as the tables).
#[inline(always)]
pub(crate) fn contact<F: Float>(mu: F, (a, b): (F, F), e: F, sr: F) -> (F, F) {
    let nk = a * e + b;
    (nk, (mu * (F::ZERO - sr)) * nk)
}

/// Pass 3's cylinder element: `R = 1 - T_r + T_l` and the new
/// `omega' = w + (2 dt (T_l + T_r) + 2 dt mu' s R)`, and whether `min(N_r, R) + 0 x omega' >= 0`
/// (`0 x omega'` is `+-0`, or NaN for an infinite or NaN `omega'`, which fails the test; a
/// NaN force makes `omega'` NaN through `T` or `R`). Returns `(omega', R, ok)`.
#[inline(always)]
pub(crate) fn advance_cylinder<F: Float>(
    u: &Update<F>,
    (w, s): (F, F),
    t_l: F,
    (n_r, t_r): (F, F),
) -> (F, F, bool) {
    let r = F::ONE - t_r + t_l;
    let next = w + (u.contacts * (t_l + t_r) + (u.plane * s) * r);
    let low = if n_r < r { n_r } else { r };
    (next, r, low + next * F::ZERO >= F::ZERO)
}

/// The running products of both recurrences, by contact: `N_k = coef N_0 + offs` for
/// `k = 1..=m` and `N_k = coef N_L + offs` for `k = m+1..n-1`, at index `k - 1`.
#[derive(Clone)]
struct Products<F, const L: usize> {
    coef: [F; L],
    offs: [F; L],
}

impl<F: Float, const L: usize> Products<F, L> {
    /// Pass 2, the serial part ([`links`]), into `pr`. Returns `(a, b, c, d)` with
    /// `N_m = a N_0 + b = c N_L + d`.
    #[inline(always)]
    fn sweep<W: Walls<F>>(pr: &mut Self, p: &Params<F, W>, keys: &[F; L], n: usize) -> [F; 4] {
        let n = within::<L>(n);
        let one = (F::ONE, F::ZERO);
        let mut sweep = Sweep {
            p,
            keys,
            pr,
            left: one,
            right: one,
        };
        links(n, &mut sweep);
        [sweep.left.0, sweep.left.1, sweep.right.0, sweep.right.1]
    }
}

/// Pass 2 of one chain: the tables, the keys, the products, and both recurrences' running
/// `(a, b)`.
struct Sweep<'a, F: Float, W: Walls<F>, const L: usize> {
    p: &'a Params<F, W>,
    keys: &'a [F; L],
    pr: &'a mut Products<F, L>,
    left: (F, F),
    right: (F, F),
}

impl<F: Float, W: Walls<F>, const L: usize> Links for Sweep<'_, F, W, L> {
    #[inline(always)]
    fn visit(&mut self, forward: bool, j: usize, table: Table, at: Option<usize>) {
        let (t, k) = (table.of(self.p), table_key(self.keys[j.min(L - 1)]) & 31);
        let next = if forward {
            self.left = link(self.left, t.forward[k]);
            self.left
        } else {
            self.right = link(self.right, t.backward[k]);
            self.right
        };
        if let Some(i) = at {
            (self.pr.coef[i.min(L - 1)], self.pr.offs[i.min(L - 1)]) = next;
        }
    }
}

/// The closure: `a N_0 + b = c N_L + d` with `N_0 + N_L = C` (total) or `N_0 = C` (left).
/// Two divisions side by side rather than `N_L = C - N_0`, so that neither end waits.
#[inline(always)]
pub(crate) fn close<F: Float>(control: Control, c: F, [a, b, cr, d]: [F; 4]) -> (F, F) {
    match control {
        Control::Total => {
            let den = a + cr;
            ((cr * c + (d - b)) / den, (a * c + (b - d)) / den)
        }
        Control::Left => (c, (a * c + (b - d)) / cr),
    }
}

/// The wall forces `T_0 = -mu'' sigma_0 N_0`, `T_L = -mu'' sigma_L N_L` (0 for frictionless
/// walls, at compile time), from the end cylinders' velocities (the walls do not rotate).
#[inline(always)]
pub(crate) fn wall_tangentials<F: Float, W: Walls<F>>(
    p: &Params<F, W>,
    (w_first, w_last): (F, F),
    (n0, n_last): (F, F),
    n: usize,
) -> (F, F) {
    if W::FRICTIONLESS {
        return (F::ZERO, F::ZERO);
    }
    let (first, last) = if n == 1 {
        (&p.single, &p.single)
    } else {
        (&p.first, &p.last)
    };
    (
        first.tan_left[sign_slot(w_first) & 3] * n0,
        last.tan[sign_slot(w_last) & 3] * n_last,
    )
}

/// Pass 3 (independent across the chain once `N_0` and `N_L` are known): each cylinder's right
/// contact `N = coef E + offs` (`E` is `N_0` left of the middle, `N_L` right of it),
/// `T = -mu sigma N`, then `R_i = 1 - T_i + T_{i-1}`, `S_i = mu' s_i R_i`, the acceleration and
/// the new `omega'_i`. The left contact's `T` is carried from the cylinder before. Signs enter
/// as `-1`, `+0` or `1`, so that `+-mu`, `+-2 dt mu'` and their zeros are the tables' products.
struct Pass3<'a, F: Float, K, const L: usize> {
    omega: &'a [F; L],
    signs: &'a Signs<F, L>,
    out: &'a mut [F; L],
    sink: &'a mut K,
    update: Update<F>,
    /// `mu` (interior contacts) and `mu'`.
    mu: F,
    mu_plane: F,
    /// Every `N_k >= 0`, `R_i >= 0` and new `omega'_i` finite so far (NaN fails).
    ok: bool,
}

impl<F: Float, K: ForceSink<F, L>, const L: usize> Pass3<'_, F, K, L> {
    /// Cylinder `j` between contacts with tangential forces `t_l` and `(n_r, t_r)`.
    #[inline(always)]
    fn cylinder(&mut self, j: usize, t_l: F, (n_r, t_r): (F, F)) {
        let j = j.min(L - 1);
        let s = self.signs.plane[j];
        let (next, r, ok) = advance_cylinder(&self.update, (self.omega[j], s), t_l, (n_r, t_r));
        self.ok &= ok;
        // only for the sink (dropped by the compiler for `()`)
        let plane = (self.mu_plane * s) * r;
        let accel = F::TWO * ((t_l + t_r) + plane);
        self.sink.cylinder(j, n_r, t_r, r, plane, accel);
        self.out[j] = next;
    }

    /// Cylinders `from..to`, whose right contacts are interior, with `N = coef e + offs`;
    /// `t_l` is the first one's left contact. Returns the last one's right `T`.
    #[inline(always)]
    fn span(&mut self, pr: &Products<F, L>, e: F, (from, to): (usize, usize), t_l: F) -> F {
        let mut t_l = t_l;
        for j in from..to.min(L) {
            let (nk, t) = contact(self.mu, (pr.coef[j], pr.offs[j]), e, self.signs.right[j]);
            self.cylinder(j, t_l, (nk, t));
            t_l = t;
        }
        t_l
    }
}

/// The sign step's work space ([`crate::Stepper::Work`] of [`crate::Sign`]): pass 1's keys
/// and signs and pass 2's running products, five arrays of `L` floats (`40 L` bytes in f64).
/// Every solve writes the first `n` slots of each before it reads them.
#[derive(Clone)]
pub struct SignWork<F, const L: usize> {
    signs: Signs<F, L>,
    pr: Products<F, L>,
}

impl<F: Float, const L: usize> SignWork<F, L> {
    /// Zeros.
    pub(crate) fn new() -> Self {
        let z = [F::ZERO; L];
        Self {
            signs: Signs {
                key: z,
                plane: z,
                right: z,
            },
            pr: Products { coef: z, offs: z },
        }
    }
}

impl<F, const L: usize> core::fmt::Debug for SignWork<F, L> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("SignWork { .. }")
    }
}

/// One force solve at angular velocities `omega` and compression `c`, writing the explicit
/// update into `out` and the forces to `sink`. Returns `true` when every `N_k >= 0`, every
/// `R_i >= 0` and every new angular velocity is finite.
///
/// Three passes over the chain: the table keys and signs ([`Signs::fill`], independent across
/// cylinders); the two recurrences' running products from both ends to the middle contact,
/// the only serial pass (two chains of `n / 2` dependent multiply-adds, [`links`]), closed by
/// the control (the step's only divisions); then every force and new `omega'` (`Pass3`,
/// independent again). The work arrays are `work`'s, of which the first `n` slots are written
/// and read (nothing is cleared).
#[inline(always)]
pub(crate) fn solve<F: Float, W: Walls<F>, N: Length, K: ForceSink<F, L>, const L: usize>(
    ctx: &StepContext<'_, F, W, N>,
    c: F,
    omega: &[F; L],
    work: &mut SignWork<F, L>,
    sink: &mut K,
    out: &mut [F; L],
) -> bool {
    let p = ctx.params;
    let n = ctx.n::<L>();
    let SignWork { signs, pr } = work;
    Signs::fill(signs, omega, n);
    let ends = Products::sweep(pr, p, &signs.key, n);
    let (n0, n_last) = close(ctx.control, c, ends);
    let (t0, t_last) = wall_tangentials(p, (omega[0], omega[n - 1]), (n0, n_last), n);
    sink.left_wall(n0, t0, c);
    let mut pass = Pass3 {
        omega,
        signs,
        out,
        sink,
        // by value: loads through `ctx` may alias `out` for all the compiler knows, and would
        // stay in the loops
        update: *ctx.update,
        mu: p.mu(),
        mu_plane: p.mu_plane(),
        ok: n0 >= F::ZERO,
    };
    let m = n / 2;
    let t_l = pass.span(pr, n0, (0, m), t0);
    let t_l = pass.span(pr, n_last, (m, n - 1), t_l);
    pass.cylinder(n - 1, t_l, (n_last, t_last));
    pass.ok
}

/// [`solve`], with the failure named by [`diagnose`]: the sign ansatz's forces at `omega`.
#[inline(always)]
pub(crate) fn solve_checked<
    F: Float,
    W: Walls<F>,
    N: Length,
    K: ForceSink<F, L>,
    const L: usize,
>(
    ctx: &StepContext<'_, F, W, N>,
    c: F,
    omega: &[F; L],
    work: &mut SignWork<F, L>,
    sink: &mut K,
    out: &mut [F; L],
) -> Result<(), StepError> {
    if solve(ctx, c, omega, work, sink, out) {
        Ok(())
    } else {
        Err(diagnose(ctx, c, omega))
    }
}

/// Names the first violation of a solve that failed (cold path: recomputes with a
/// [`Forces`]): a non-finite compression, force or new `omega'`, else the first negative
/// `N_k` or `R_i` ([`Forces::admissible`], strict).
#[cold]
#[inline(never)]
pub(crate) fn diagnose<F: Float, W: Walls<F>, N: Length, const L: usize>(
    ctx: &StepContext<'_, F, W, N>,
    c: F,
    omega: &[F; L],
) -> StepError {
    let mut f = Forces::default();
    let mut next = *omega;
    if c.is_finite() {
        solve(ctx, c, omega, &mut SignWork::new(), &mut f, &mut next);
    } else {
        f.compression = c;
    }
    let n = ctx.n::<L>();
    let checked = f.finite(&next, ctx.time, n);
    match checked.and_then(|()| f.admissible(F::ZERO, ctx.time, n)) {
        Err(e) => e,
        // unreachable for a failed solve; named as the new velocities then
        Ok(()) => StepError::NotFinite {
            quantity: Quantity::Omega,
            index: 1,
            time: ctx.time.to_f64(),
        },
    }
}
