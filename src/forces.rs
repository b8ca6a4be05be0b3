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
//! so `N_i = a_i N_0 + b_i` with `a_i = a_{i-1} f_i`, `b_i = b_{i-1} f_i + g_i`. The closure is
//! `N_0 = (C - b_L) / (1 + a_L)` for [`Control::Total`] and `N_0 = C` for [`Control::Left`].
//! The factors `f_i, g_i` take only a few values, tabulated in [`crate::Params`], so the
//! per-cylinder loop has no division: one division per solve closes the chain.

use crate::error::StepError;
use crate::float::Float;
use crate::params::{Control, Params, Walls};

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

#[inline(always)]
fn slot(sign: i8) -> usize {
    (sign + 1) as usize & 3
}

/// One force solve at angular velocities `omega` and compression `c`, followed by the explicit
/// update `omega + dt * accel`, which it returns with a flag: `true` when every `N_k >= 0`,
/// every `R_i >= 0` and every new angular velocity is finite (NaN fails every test).
#[inline(always)]
pub(crate) fn solve<F: Float, W: Walls<F>, K: ForceSink<F, L>, const L: usize>(
    p: &Params<F, W>,
    control: Control,
    c: F,
    omega: &[F; L],
    dt: F,
    sink: &mut K,
) -> ([F; L], bool) {
    let inner = &p.inner;
    let wall = &p.wall;
    // Pass 1: signs and the forward recurrence N_i = a_i N_0 + b_i.
    let sigma0 = omega[0].sgn();
    let mut sigma_left = sigma0;
    let mut a = F::ONE;
    let mut b = F::ZERO;
    let pass1: [(F, F, i8, F); L] = core::array::from_fn(|j| {
        let w = omega[j];
        let next = if j + 1 < L { omega[j + 1] } else { F::ZERO };
        let sigma_right = (w + next).sgn();
        let s = (F::ONE - w).sgn();
        let num_left = if j == 0 {
            if W::FRICTIONLESS {
                F::ONE
            } else {
                wall.num[slot(s * sigma_left)]
            }
        } else {
            inner.num[slot(s * sigma_left)]
        };
        let inv_right = if j + 1 == L {
            if W::FRICTIONLESS {
                F::ONE
            } else {
                wall.inv[slot(s * sigma_right)]
            }
        } else {
            inner.inv[slot(s * sigma_right)]
        };
        let f = num_left * inv_right;
        let mu_s = p.plane[slot(s)];
        let g = mu_s * inv_right;
        a = a * f;
        b = b * f + g;
        sigma_left = sigma_right;
        (a, b, sigma_right, mu_s)
    });
    // Closure of the chain.
    let (a_l, b_l, _, _) = pass1[L - 1];
    let n0 = match control {
        Control::Total => (c - b_l) / (F::ONE + a_l),
        Control::Left => c,
    };
    let t0 = if W::FRICTIONLESS {
        F::ZERO
    } else {
        wall.tan[slot(sigma0)] * n0
    };
    sink.left_wall(n0, t0, c);
    // Pass 2: forces, accelerations, update; independent across cylinders but for the
    // carried left-contact values.
    let mut ok = n0 >= F::ZERO;
    let mut t_prev = t0;
    let next: [F; L] = core::array::from_fn(|j| {
        let (aj, bj, sigma_right, mu_s) = pass1[j];
        let n = aj * n0 + bj;
        let t = if j + 1 == L {
            if W::FRICTIONLESS {
                F::ZERO
            } else {
                wall.tan[slot(sigma_right)] * n
            }
        } else {
            inner.tan[slot(sigma_right)] * n
        };
        let r = F::ONE - t + t_prev;
        // Plane law S_i = mu' s_i R_i (equal to N_i - N_{i-1} by the recurrence, without its
        // cancellation at large compression).
        let s = mu_s * r;
        let accel = F::TWO * (t_prev + t + s);
        let w = omega[j] + dt * accel;
        ok &= (n >= F::ZERO) & (r >= F::ZERO) & (w.abs() <= F::MAX);
        sink.cylinder(j, n, t, r, s, accel);
        t_prev = t;
        w
    });
    (next, ok)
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
    let (next, _) = solve(p, control, c, omega, dt, &mut f);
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
