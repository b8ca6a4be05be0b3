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
//! `N_i = f_i N_{i-1} + g_i`, so `N_L = a_L N_0 + b_L` with `a_i = a_{i-1} f_i`,
//! `b_i = b_{i-1} f_i + g_i`. The closure is
//! `N_0 = (C - b_L) / (1 + a_L)` for [`Control::Total`] and `N_0 = C` for [`Control::Left`].
//! The factors `f_i, g_i` take only 27 values per cylinder type, tabulated in
//! [`crate::Params`] and looked up by the three signs, so the per-cylinder loop has no
//! division: one division per solve closes the chain.

use crate::error::StepError;
use crate::float::Float;
use crate::params::{sign_slot, Control, Params, Recurrence, Walls};

/// Receives the forces of a solve, contact by contact, left to right. `()` discards them at
/// no cost; [`Forces`] stores them.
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
/// `d omega' / d t'`).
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

/// Calls `body(j, table)` for every cylinder `j = 0..L` (0-based) with the recurrence table of
/// its type; the first and last cylinders are peeled off so the interior loop has no branch.
#[inline(always)]
fn for_each_cylinder<F: Float, W: Walls<F>, const L: usize>(
    p: &Params<F, W>,
    mut body: impl FnMut(usize, &Recurrence<F>),
) {
    if L == 1 {
        body(0, &p.single);
    } else {
        body(0, &p.first);
        for j in 1..L - 1 {
            body(j, &p.inner);
        }
        body(L - 1, &p.last);
    }
}

/// The factors of cylinder `j`: `(f, g, sigma_right slot, s slot)`, so that `N_j = f N_{j-1} + g`.
#[inline(always)]
fn factors<F: Float, const L: usize>(
    omega: &[F; L],
    j: usize,
    table: &Recurrence<F>,
    sigma_left: usize,
) -> (F, F, usize, usize) {
    let w = omega[j];
    let next = if j + 1 < L { omega[j + 1] } else { F::ZERO };
    let sigma_right = sign_slot(w + next);
    let s = sign_slot(F::ONE - w);
    let f = table.f[(9 * s + 3 * sigma_left + sigma_right) & 31];
    let g = table.g[(3 * s + sigma_right) & 15];
    (f, g, sigma_right, s)
}

/// One force solve at angular velocities `omega` and compression `c`, writing the explicit
/// update `omega + dt * accel` into `out`. Returns `true` when every `N_k >= 0`, every
/// `R_i >= 0` and every new angular velocity is finite.
///
/// Two serial passes, no scratch array: pass 1 carries `a_i, b_i` to the right end to close
/// the chain (`N_0`), pass 2 runs the recurrence `N_i = f_i N_{i-1} + g_i` again from the
/// known `N_0` and evaluates the forces on the way. Each pass is one dependent multiply-add per
/// cylinder; the sign and table work is independent and overlaps with it.
#[inline(always)]
pub(crate) fn solve<F: Float, W: Walls<F>, K: ForceSink<F, L>, const L: usize>(
    p: &Params<F, W>,
    control: Control,
    c: F,
    omega: &[F; L],
    dt: F,
    sink: &mut K,
    out: &mut [F; L],
) -> bool {
    let sigma0 = sign_slot(omega[0]);
    // Pass 1: N_L = a_L N_0 + b_L.
    let (mut a, mut b, mut sigma_left) = (F::ONE, F::ZERO, sigma0);
    for_each_cylinder::<F, W, L>(p, |j, table| {
        let (f, g, sigma_right, _) = factors(omega, j, table, sigma_left);
        a = a * f;
        b = b * f + g;
        sigma_left = sigma_right;
    });
    // Closure of the chain: the one division of the solve.
    let n0 = match control {
        Control::Total => (c - b) / (F::ONE + a),
        Control::Left => c,
    };
    let t0 = if W::FRICTIONLESS {
        F::ZERO
    } else {
        p.wall_tan[sigma0 & 3] * n0
    };
    sink.left_wall(n0, t0, c);
    // Pass 2: forces, accelerations and the update.
    let mut min_n = n0;
    let mut min_r = F::ONE;
    let mut nan = F::ZERO; // stays 0 unless a new omega is infinite or NaN
    let (mut n_prev, mut t_prev, mut sigma_left) = (n0, t0, sigma0);
    for_each_cylinder::<F, W, L>(p, |j, table| {
        let (f, g, sigma_right, s) = factors(omega, j, table, sigma_left);
        let n = f * n_prev + g;
        let t = table.tan[sigma_right & 3] * n;
        let r = F::ONE - t + t_prev;
        // Plane law S_i = mu' s_i R_i (equal to N_i - N_{i-1} by the recurrence, without its
        // cancellation at large compression).
        let s = p.plane[s & 3] * r;
        let accel = F::TWO * (t_prev + t + s);
        let w = omega[j] + dt * accel;
        min_n = if n < min_n { n } else { min_n };
        min_r = if r < min_r { r } else { min_r };
        nan += w * F::ZERO;
        sink.cylinder(j, n, t, r, s, accel);
        out[j] = w;
        n_prev = n;
        t_prev = t;
        sigma_left = sigma_right;
    });
    // NaN anywhere reaches `w` (and fails `nan == 0`); NaN in n or r also fails the minima.
    (min_n >= F::ZERO) & (min_r >= F::ZERO) & (nan == F::ZERO)
}

/// Names the first violation of a solve that failed (cold path: recomputes with a [`Forces`]).
#[cold]
#[inline(never)]
pub(crate) fn diagnose<F: Float, W: Walls<F>, const L: usize>(
    p: &Params<F, W>,
    control: Control,
    c: F,
    omega: &[F; L],
    dt: F,
    time: F,
) -> StepError {
    let time = time.to_f64();
    if !c.is_finite() {
        return StepError::NotFinite {
            quantity: "compression",
            index: 0,
            time,
        };
    }
    let mut f = Forces::default();
    let mut next = *omega;
    solve(p, control, c, omega, dt, &mut f, &mut next);
    for k in 0..=L {
        let n = f.normal_at(k).unwrap_or(F::ZERO);
        if !n.is_finite() {
            return StepError::NotFinite {
                quantity: "N",
                index: k,
                time,
            };
        }
        if n < F::ZERO {
            return StepError::ChainOpens {
                contact: k,
                normal: n.to_f64(),
                time,
            };
        }
    }
    for (j, &r) in f.reaction.iter().enumerate() {
        if !r.is_finite() {
            return StepError::NotFinite {
                quantity: "R",
                index: j + 1,
                time,
            };
        }
        if r < F::ZERO {
            return StepError::LiftsOff {
                cylinder: j + 1,
                reaction: r.to_f64(),
                time,
            };
        }
    }
    let index = next.iter().position(|w| !w.is_finite()).unwrap_or(0) + 1;
    StepError::NotFinite {
        quantity: "omega",
        index,
        time,
    }
}
