//! The O(L) force solve for fixed contact signs (sign ansatz `T = -mu sgn(v_rel) N`).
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
//! i.e. `N_i = f_i N_{i-1} + g_i`. Run from the left to the middle contact `m = L / 2` it gives
//! `N_m = a N_0 + b`, run backwards from the right `N_m = c N_L + d`; the control
//! (`N_0 + N_L = C` for [`Control::Total`], `N_0 = C` for [`Control::Left`]) closes the chain
//! with one division (two side by side for the total). The factors take only 27 values per
//! cylinder type, tabulated in [`crate::Params`] and looked up by the three signs, so the
//! per-cylinder loops have no division.

use crate::error::{Quantity, StepError};
use crate::float::Float;
use crate::length::{within, Length};
use crate::params::{sign_slot, Control, Params, Recurrence, Walls};
use crate::steppers::StepContext;

/// Receives the forces of a solve: the left wall first, then every cylinder once, in an
/// unspecified order (the solve works from both ends). `()` discards them at no cost; [`Forces`]
/// stores them.
pub trait ForceSink<F: Float, const L: usize> {
    /// The left wall contact: `N_0`, `T_0`, and the compression `C(t')`.
    fn left_wall(&mut self, n0: F, t0: F, compression: F);
    /// Cylinder `j` (0-based, the paper's `i = j + 1`): `N_i`, `T_i` of its right contact,
    /// plane forces `R_i`, `S_i`, and its acceleration `d omega'_i / d t'`.
    fn cylinder(&mut self, j: usize, n: F, t: F, r: F, s: F, accel: F);
}

impl<F: Float, const L: usize> ForceSink<F, L> for () {
    #[inline(always)]
    fn left_wall(&mut self, _: F, _: F, _: F) {}
    #[inline(always)]
    fn cylinder(&mut self, _: usize, _: F, _: F, _: F, _: F, _: F) {}
}

/// All forces of one solve (units of m g) and the accelerations (units of `g / R`, i.e.
/// `d omega' / d t'`). A chain of `n < L` cylinders ([`crate::Chain::with_length`]) writes the
/// first `n` entries of each array (its right wall is `normal[n - 1]`) and leaves the others.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Forces<F, const L: usize> {
    /// Compression `C(t')` the solve used.
    pub compression: F,
    /// `N_0`, left wall normal force.
    pub n_left: F,
    /// `T_0`, left wall tangential force.
    pub t_left: F,
    /// `N_i`, `i = 1..=L` (index `i - 1`); `N_L` is the right wall.
    pub normal: [F; L],
    /// `T_i`, `i = 1..=L` (index `i - 1`).
    pub tangential: [F; L],
    /// `R_i`, plane normal reaction on cylinder `i` (index `i - 1`).
    pub reaction: [F; L],
    /// `S_i`, plane tangential force on cylinder `i` (index `i - 1`), positive along the
    /// plane's motion.
    pub plane: [F; L],
    /// `d omega'_i / d t'` (index `i - 1`).
    pub accel: [F; L],
}

impl<F: Float, const L: usize> Default for Forces<F, L> {
    fn default() -> Self {
        let z = [F::ZERO; L];
        Self {
            compression: F::ZERO,
            n_left: F::ZERO,
            t_left: F::ZERO,
            normal: z,
            tangential: z,
            reaction: z,
            plane: z,
            accel: z,
        }
    }
}

impl<F: Float, const L: usize> Forces<F, L> {
    /// Reports the record to `sink`: the left wall, then cylinders `0..n` in order (`n <= L`
    /// the chain's length).
    #[inline(always)]
    pub(crate) fn report<K: ForceSink<F, L>>(&self, sink: &mut K, n: usize) {
        sink.left_wall(self.n_left, self.t_left, self.compression);
        for j in 0..within::<L>(n) {
            let (n, t, r) = (self.normal[j], self.tangential[j], self.reaction[j]);
            sink.cylinder(j, n, t, r, self.plane[j], self.accel[j]);
        }
    }

    /// The first NaN or infinite entry, in the order: the compression; contacts `k = 0..=L`
    /// (`N_k`, then `T_k`); cylinders `i = 1..=L` (`R_i`, `S_i`, then the acceleration).
    #[inline]
    pub fn first_non_finite(&self) -> Option<(Quantity, usize)> {
        self.first_non_finite_in(L)
    }

    /// [`Forces::first_non_finite`] over the first `n <= L` cylinders (a chain's length).
    #[inline]
    pub(crate) fn first_non_finite_in(&self, n: usize) -> Option<(Quantity, usize)> {
        let n = within::<L>(n);
        // Fast path, one pass without branches (the ordered search runs only on failure):
        // `x * 0` is 0 for a finite `x` and NaN otherwise, and a sum of zeros is 0.
        let z = F::ZERO;
        let mut acc = (self.compression * z + self.n_left * z) + self.t_left * z;
        for j in 0..n {
            let contact = self.normal[j] * z + self.tangential[j] * z;
            let plane = (self.reaction[j] * z + self.plane[j] * z) + self.accel[j] * z;
            acc += contact + plane;
        }
        let ok = acc == z;
        if ok {
            None
        } else {
            self.scan_non_finite(n)
        }
    }

    /// [`Forces::first_non_finite`]'s ordered search.
    #[cold]
    fn scan_non_finite(&self, n: usize) -> Option<(Quantity, usize)> {
        if !self.compression.is_finite() {
            return Some((Quantity::Compression, 0));
        }
        for k in 0..=n {
            let (n, t) = (self.normal_at(k), self.tangential_at(k));
            if !n.unwrap_or(F::ZERO).is_finite() {
                return Some((Quantity::Normal, k));
            }
            if !t.unwrap_or(F::ZERO).is_finite() {
                return Some((Quantity::Tangential, k));
            }
        }
        for j in 0..n {
            let cylinder = [
                (Quantity::Reaction, self.reaction[j]),
                (Quantity::Plane, self.plane[j]),
                (Quantity::Accel, self.accel[j]),
            ];
            if let Some(&(q, _)) = cylinder.iter().find(|(_, v)| !v.is_finite()) {
                return Some((q, j + 1));
            }
        }
        None
    }

    /// [`Forces::first_non_finite`] as the step error at `time`, then [`finite_omega`] (the
    /// first `n` cylinders).
    #[inline]
    pub(crate) fn finite(&self, omega: &[F; L], time: F, n: usize) -> Result<(), StepError> {
        match self.first_non_finite_in(n) {
            None => finite_omega(omega, time, n),
            Some((quantity, index)) => Err(StepError::NotFinite {
                quantity,
                index,
                time: time.to_f64(),
            }),
        }
    }

    /// Admissibility: the first `N_k < -slack (1 + |N_k| + |C|)` (the chain opens), else the
    /// first `R_i < -slack (1 + |R_i| + |C|)` (a cylinder lifts off). `slack` is the round-off
    /// allowance relative to the forces (0 for a strict check). The first `n` cylinders.
    pub(crate) fn admissible(&self, slack: F, time: F, n: usize) -> Result<(), StepError> {
        let tol = |v: F| slack * (F::ONE + v.abs() + self.compression.abs());
        let opens = |contact: usize, n: F| StepError::ChainOpens {
            contact,
            normal: n.to_f64(),
            time: time.to_f64(),
        };
        if self.n_left < -tol(self.n_left) {
            return Err(opens(0, self.n_left));
        }
        for (j, &nk) in self.normal.iter().take(n).enumerate() {
            if nk < -tol(nk) {
                return Err(opens(j + 1, nk));
            }
        }
        for (j, &r) in self.reaction.iter().take(n).enumerate() {
            if r < -tol(r) {
                return Err(StepError::LiftsOff {
                    cylinder: j + 1,
                    reaction: r.to_f64(),
                    time: time.to_f64(),
                });
            }
        }
        Ok(())
    }

    /// `N_k` for contact `k = 0..=L`; `None` past the right wall.
    pub fn normal_at(&self, k: usize) -> Option<F> {
        if k == 0 {
            Some(self.n_left)
        } else {
            self.normal.get(k - 1).copied()
        }
    }
    /// `T_k` for contact `k = 0..=L`; `None` past the right wall.
    pub fn tangential_at(&self, k: usize) -> Option<F> {
        if k == 0 {
            Some(self.t_left)
        } else {
            self.tangential.get(k - 1).copied()
        }
    }
}

impl<F: Float, const L: usize> ForceSink<F, L> for Forces<F, L> {
    #[inline(always)]
    fn left_wall(&mut self, n0: F, t0: F, compression: F) {
        self.compression = compression;
        self.n_left = n0;
        self.t_left = t0;
    }
    #[inline(always)]
    fn cylinder(&mut self, j: usize, n: F, t: F, r: F, s: F, accel: F) {
        if j < L {
            self.normal[j] = n;
            self.tangential[j] = t;
            self.reaction[j] = r;
            self.plane[j] = s;
            self.accel[j] = accel;
        }
    }
}

/// The explicit update `omega'_{n+1} = omega'_n + dt (c0 + c1 T_{i-1} + c2 T_i)` (see
/// `Params::accel`) with the coefficients pre-multiplied by `dt`, so that the far contact's
/// force enters through one multiply-add.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Update<F> {
    /// `dt [c0, c1, c2]` by `s + 1`.
    pub scaled: [[F; 4]; 3],
}

impl<F: Float> Update<F> {
    pub(crate) fn new<W: Walls<F>>(p: &Params<F, W>, dt: F) -> Self {
        let mut scaled = p.accel;
        for row in scaled.iter_mut() {
            for x in row.iter_mut() {
                *x = dt * *x;
            }
        }
        Self { scaled }
    }
}

/// Which end a recurrence starts from.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Side {
    /// From `N_0` rightwards: cylinders `0..L/2`.
    Left,
    /// From `N_L` leftwards: cylinders `L/2..L`.
    Right,
}

/// Calls `body(side, j, table)` once for every cylinder `j = 0..L` (0-based): the left half
/// from the left end, the right half from the right end, interleaved so that the two
/// dependency chains overlap. The end cylinders are peeled off (their tables differ) so the
/// interior loop has no branch.
#[inline(always)]
fn two_ended<F: Float, W: Walls<F>>(
    p: &Params<F, W>,
    n: usize,
    mut body: impl FnMut(Side, usize, &Recurrence<F>),
) {
    let m = n / 2;
    if n <= 1 {
        body(Side::Right, 0, &p.single);
        return;
    }
    body(Side::Left, 0, &p.first);
    body(Side::Right, n - 1, &p.last);
    for k in 1..m {
        body(Side::Left, k, &p.inner);
        body(Side::Right, n - 1 - k, &p.inner);
    }
    if n - m > m && m >= 1 {
        body(Side::Right, m, &p.inner);
    }
}

/// Contact signs carried along the two recurrences: each side computes one new contact sign
/// per cylinder (the far contact) and the plane sign.
struct Carried {
    /// Sign slot of the left contact of the next left-side cylinder.
    left: usize,
    /// Sign slot of the right contact of the next right-side cylinder.
    right: usize,
}

impl Carried {
    #[inline(always)]
    fn start<F: Float, const L: usize>(omega: &[F; L], n: usize) -> Self {
        Self {
            left: sign_slot(omega[0]),
            right: sign_slot(omega[within::<L>(n) - 1]),
        }
    }

    /// Table index `9 (s+1) + 3 (sigma_l+1) + (sigma_r+1)` of cylinder `j` and its sign slots
    /// `(s, sigma_l, sigma_r)`.
    #[inline(always)]
    fn next<F: Float, const L: usize>(
        &mut self,
        side: Side,
        omega: &[F; L],
        j: usize,
    ) -> (usize, usize, usize, usize) {
        // j < n <= L (clamped: a run-time length's j is not visibly in range; free for L fixed)
        let w = omega[j.min(L - 1)];
        let s = sign_slot(F::ONE - w);
        let (sl, sr) = match side {
            Side::Left => {
                // a left-side cylinder is left of the middle, j + 1 <= n / 2 < n, so its right
                // neighbour is a cylinder (`get`: no bounds check, and 0 past the array)
                let next = omega.get(j + 1).copied().unwrap_or(F::ZERO);
                let sr = sign_slot(w + next);
                let sl = self.left;
                self.left = sr;
                (sl, sr)
            }
            Side::Right => {
                let prev = if j > 0 {
                    omega[(j - 1).min(L - 1)]
                } else {
                    F::ZERO
                };
                let sl = sign_slot(prev + w);
                let sr = self.right;
                self.right = sl;
                (sl, sr)
            }
        };
        ((9 * s + 3 * sl + sr) & 31, s, sl, sr)
    }
}

/// One force solve at angular velocities `omega` and compression `c`, writing the explicit
/// update `omega + dt * accel` (coefficients in `update`) into `out`. Returns `true` when every
/// `N_k >= 0`, every `R_i >= 0` and every new angular velocity is finite.
///
/// No scratch array. Pass 1 carries the recurrence from both ends to the middle contact
/// `m = L / 2`: `N_m = a N_0 + b` from the left, `N_m = c N_L + d` from the right, which with
/// the control closes the chain (the only divisions of the step). Pass 2 runs both recurrences again from the
/// now known `N_0`, `N_m = a N_0 + b` and `N_L` and evaluates the forces on the way. Each pass
/// is two independent chains of about `L / 2` dependent multiply-adds; the sign and table work
/// overlaps with them.
#[inline(always)]
pub(crate) fn solve<F: Float, W: Walls<F>, N: Length, K: ForceSink<F, L>, const L: usize>(
    ctx: &StepContext<'_, F, W, N>,
    c: F,
    omega: &[F; L],
    sink: &mut K,
    out: &mut [F; L],
) -> bool {
    let (p, update) = (ctx.params, ctx.update);
    let n = ctx.n::<L>();
    // Pass 1.
    let (mut a, mut b, mut cr, mut d) = (F::ONE, F::ZERO, F::ONE, F::ZERO);
    let mut carried = Carried::start(omega, n);
    two_ended(p, n, |side, j, table| {
        let (k, s, sl, sr) = carried.next(side, omega, j);
        match side {
            Side::Left => {
                a = a * table.f[k];
                b = b * table.f[k] + table.g[(3 * s + sr) & 15];
            }
            Side::Right => {
                cr = cr * table.f_back[k];
                d = d * table.f_back[k] + table.g_back[(3 * s + sl) & 15];
            }
        }
    });
    // Closure: a N_0 + b = cr N_L + d with N_0 + N_L = C (total) or N_0 = C (left).
    // (Two divisions side by side rather than N_L = C - N_0, so that neither end waits.)
    let (n0, n_last) = match ctx.control {
        Control::Total => {
            let den = a + cr;
            ((cr * c + (d - b)) / den, (a * c + (b - d)) / den)
        }
        Control::Left => (c, (a * c + (b - d)) / cr),
    };
    let sigma_first = sign_slot(omega[0]);
    let sigma_last = sign_slot(omega[n - 1]);
    let (t0, t_last) = if W::FRICTIONLESS {
        (F::ZERO, F::ZERO)
    } else {
        let (first, last) = if n == 1 {
            (&p.single, &p.single)
        } else {
            (&p.first, &p.last)
        };
        (
            first.tan_left[sigma_first & 3] * n0,
            last.tan[sigma_last & 3] * n_last,
        )
    };
    sink.left_wall(n0, t0, c);
    // Pass 2: forces, accelerations and the update.
    let m = n / 2;
    let n_mid = a * n0 + b;
    let mut min_n = if n0 < n_last { n0 } else { n_last };
    let mut min_r = F::ONE;
    let mut nan = F::ZERO; // stays 0 unless a new omega is infinite or NaN
    let (mut n_left, mut t_left) = (n0, t0); // left chain: contact left of the next cylinder
    let (mut n_right, mut t_right) = (n_last, t_last); // right chain: contact right of the next
    let mut carried = Carried::start(omega, n);
    two_ended(p, n, |side, j, table| {
        let (k, s, sl, sr) = carried.next(side, omega, j);
        // (N, T) of the cylinder's left contact and of its right contact
        let ((n_lc, t_lc), (n_rc, t_rc)) = match side {
            Side::Left => {
                // the middle contact N_m comes straight from pass 1, off the chains
                let n = if j + 1 == m {
                    n_mid
                } else {
                    table.f[k] * n_left + table.g[(3 * s + sr) & 15]
                };
                let t = table.tan[sr & 3] * n;
                let left = (n_left, t_left);
                n_left = n;
                t_left = t;
                (left, (n, t))
            }
            Side::Right => {
                let n = if j == m {
                    n_mid
                } else {
                    table.f_back[k] * n_right + table.g_back[(3 * s + sl) & 15]
                };
                let t = table.tan_left[sl & 3] * n;
                let right = (n_right, t_right);
                n_right = n;
                t_right = t;
                ((n, t), right)
            }
        };
        let r = F::ONE - t_rc + t_lc;
        // Plane law S_i = mu' s_i R_i (equal to N_i - N_{i-1} by the recurrence, without its
        // cancellation at large compression).
        let plane = p.plane[s & 3] * r;
        // d omega'/dt' = 2 (T_{i-1} + T_i + S_i) = c0 + c1 T_{i-1} + c2 T_i (only for the sink)
        let accel = p.accel[0][s & 3] + p.accel[1][s & 3] * t_lc + p.accel[2][s & 3] * t_rc;
        let u = &update.scaled;
        let wj = omega[j.min(L - 1)]; // j < n <= L (clamped, as in `Carried::next`)
        let w = (wj + u[0][s & 3]) + u[1][s & 3] * t_lc + u[2][s & 3] * t_rc;
        // the contact force this side has just computed
        let n = match side {
            Side::Left => n_rc,
            Side::Right => n_lc,
        };
        min_n = if n < min_n { n } else { min_n };
        min_r = if r < min_r { r } else { min_r };
        nan += w * F::ZERO;
        sink.cylinder(j, n_rc, t_rc, r, plane, accel);
        out[j.min(L - 1)] = w;
    });
    // A NaN or infinite force reaches `w` through T (0 x NaN is NaN), so `nan == 0` catches it;
    // NaN compares false, so the minima alone would not.
    (min_n >= F::ZERO) & (min_r >= F::ZERO) & (nan == F::ZERO)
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
    sink: &mut K,
    out: &mut [F; L],
) -> Result<(), StepError> {
    if solve(ctx, c, omega, sink, out) {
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
        solve(ctx, c, omega, &mut f, &mut next);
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

/// The first non-finite new angular velocity `omega'_i` (of the first `n`) as the step error at
/// `time`.
#[inline]
pub(crate) fn finite_omega<F: Float, const L: usize>(
    omega: &[F; L],
    time: F,
    n: usize,
) -> Result<(), StepError> {
    if omega.iter().take(n).fold(true, |ok, w| ok & w.is_finite()) {
        return Ok(());
    }
    let j = omega
        .iter()
        .take(n)
        .position(|w| !w.is_finite())
        .unwrap_or(0);
    Err(StepError::NotFinite {
        quantity: Quantity::Omega,
        index: j + 1,
        time: time.to_f64(),
    })
}

/// Relative velocity of contact `k` of a chain of `n <= L` cylinders (units of `v_p`, the
/// walls do not rotate): `u_0 = omega'_1`, `u_k = omega'_k + omega'_{k+1}`, `u_n = omega'_n`
/// (the right wall).
#[inline(always)]
pub(crate) fn u_at<F: Float, const L: usize>(omega: &[F; L], k: usize, n: usize) -> F {
    let n = within::<L>(n);
    if k == 0 {
        omega[0]
    } else if k >= n {
        // k == n; `>=` lets the compiler see that the arm below indexes within the array
        omega[n - 1]
    } else {
        omega[k - 1] + omega[k]
    }
}
