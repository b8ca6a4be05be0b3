//! The regularised Coulomb law (the paper's Ref. 4): `T_k = -mu_k N_k reg(v_k / eps)` at
//! every contact and `S_i = mu' R_i reg((1 - omega'_i) / eps)` on the plane, with `reg` a
//! [`Ramp`] (`clamp(x, -1, 1)`) or [`Tanh`] and `eps` a reduced velocity (units of `v_p`).
//!
//! The force balance (8)-(10) is the sign ansatz's with the signs replaced by `reg` values in
//! `[-1, 1]`: `N_i (1 - mu' r_i mu_r r_r) = N_{i-1} (1 - mu' r_i mu_l r_l) + mu' r_i`, solved
//! forwards as `N_i = A_i N_0 + B_i` and closed by the control (one division per cylinder).
//!
//! The scheme is a type: [`Forward`] or [`Backward`] (zero-sized and a `u16`).
//!
//! * Explicit ([`Regularized::explicit`], [`Forward`]): forward Euler. With normals frozen, the Jacobian of
//!   the accelerations is symmetric tridiagonal with Gershgorin radius
//!   `(2 / eps) (2 mu_l N_{i-1} + 2 mu_r N_i + mu' R_i)` on row `i`, so the step is stable for
//!   `dt <= eps / max_i (2 mu_l N_{i-1} + 2 mu_r N_i + mu' R_i)`; a larger `dt` fails with
//!   [`StepError::Unstable`] before anything changes.
//! * Implicit ([`Regularized::implicit`], [`Backward`]): backward Euler `omega^+ = omega + dt a(omega^+, C)`
//!   (`C` the schedule's mean over the step), by Newton's method on the tridiagonal
//!   frozen-normal Jacobian (Thomas algorithm, O(L)), the normals updated every iteration, so
//!   the fixed point is the exact backward-Euler solution. Unconditionally stable; gives up
//!   with [`StepError::NewtonFails`] after `max_iterations`.

// Index loops over the chain read like the equations (i-1, i, i+1); NaN-catching
// negated comparisons are deliberate.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use crate::drives::Compression;
use crate::error::Quantity;
use crate::error::StepError;
use crate::float::Float;
use crate::forces::{finite_omega, u_at, ForceSink, Forces};
use crate::length::{within, Length};
use crate::params::{Control, Params, Walls};
use crate::rotation::Rotation;
use crate::stepper::{trapezoid, StepContext, Stepper};
use crate::tolerance::{ulps, NEWTON_ULPS};

/// A regularisation `reg(x)` of `sgn(x)`: odd, increasing, `|reg| <= 1`, slope at most 1.
pub trait Law<F: Float>: Copy + core::fmt::Debug + Default {
    /// `reg(x)`.
    fn reg(x: F) -> F;
    /// `d reg / dx`.
    fn slope(x: F) -> F;
    /// The even convex antiderivative `H(x)`, `H' = reg`, `H(0) = 0`.
    fn potential(x: F) -> F;
}

/// `reg(x) = clamp(x, -1, 1)` (zero-sized).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Ramp;

impl<F: Float> Law<F> for Ramp {
    #[inline(always)]
    fn reg(x: F) -> F {
        if x > F::ONE {
            F::ONE
        } else if x < -F::ONE {
            -F::ONE
        } else {
            x
        }
    }
    #[inline(always)]
    fn slope(x: F) -> F {
        if x.abs() < F::ONE {
            F::ONE
        } else {
            F::ZERO
        }
    }
    /// Huber: `x^2 / 2` inside, `|x| - 1/2` outside.
    #[inline(always)]
    fn potential(x: F) -> F {
        let a = x.abs();
        if a <= F::ONE {
            F::HALF * a * a
        } else {
            a - F::HALF
        }
    }
}

/// `reg(x) = tanh(x)` (zero-sized; through `libm`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tanh;

impl<F: Float> Law<F> for Tanh {
    #[inline(always)]
    fn reg(x: F) -> F {
        x.tanh()
    }
    #[inline(always)]
    fn slope(x: F) -> F {
        let t = x.tanh();
        F::ONE - t * t
    }
    /// `ln cosh x = |x| + ln(1 + e^{-2|x|}) - ln 2`, without overflow.
    #[inline(always)]
    fn potential(x: F) -> F {
        let a = x.abs();
        a + (-(F::TWO * a)).exp().ln_1p() - F::from_f64(core::f64::consts::LN_2)
    }
}

/// The explicit scheme: forward Euler, within its stability bound (zero-sized).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Forward;

/// The implicit scheme: backward Euler by Newton's method, at most `max_iterations` (60)
/// iterations per sub-step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Backward {
    max_iterations: u16,
}

impl Default for Backward {
    fn default() -> Self {
        Backward { max_iterations: 60 }
    }
}

/// Regularised-law stepper with law `G` and scheme `E` ([`Forward`] or [`Backward`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Regularized<F, G = Ramp, E = Forward> {
    eps: F,
    law: G,
    scheme: E,
}

impl<F: Float, G: Law<F>, E: Default> Regularized<F, G, E> {
    fn make(eps: F) -> Result<Self, crate::ParamError> {
        Ok(Self {
            eps: crate::params::positive("epsilon", eps)?,
            law: G::default(),
            scheme: E::default(),
        })
    }
    /// The regularisation velocity `eps`.
    pub fn epsilon(&self) -> F {
        self.eps
    }
}

impl<F: Float, G: Law<F>> Regularized<F, G, Forward> {
    /// Explicit (forward Euler) step with regularisation velocity `eps > 0` (units of `v_p`).
    pub fn explicit(eps: F) -> Result<Self, crate::ParamError> {
        Self::make(eps)
    }

    /// Implicit (backward Euler, Newton) step with regularisation velocity `eps > 0`. (Here,
    /// where the default scheme puts it, so that `Regularized::<f32, Tanh>::implicit(eps)`
    /// names it; it returns the [`Backward`] type.)
    pub fn implicit(eps: F) -> Result<Regularized<F, G, Backward>, crate::ParamError> {
        Regularized::make(eps)
    }

    /// The explicit step's stability bound at the forces `x`:
    /// `eps / max_i (2 mu_l N_{i-1} + 2 mu_r N_i + mu' R_i)` (infinite when all are zero).
    fn bound<W: Walls<F>, const L: usize>(
        &self,
        p: &Params<F, W>,
        x: &Forces<F, L>,
        n: usize,
    ) -> F {
        let n = within::<L>(n);
        let mut worst = F::ZERO;
        let mut nl = x.n_left;
        for j in 0..n {
            let mu_l = if j == 0 { p.mu_wall() } else { p.mu() };
            let mu_r = if j == n - 1 { p.mu_wall() } else { p.mu() };
            let k = F::TWO * mu_l * nl.abs()
                + F::TWO * mu_r * x.normal[j].abs()
                + p.mu_plane() * x.reaction[j].abs();
            if k > worst {
                worst = k;
            }
            nl = x.normal[j];
        }
        if worst > F::ZERO {
            self.eps / worst
        } else {
            F::MAX
        }
    }
}

/// The regularised steppers' work space ([`Stepper::Work`]): the forces of a solve and the
/// Newton iteration's arrays, nine arrays of `L` floats and a [`Forces`] (`112 L` bytes in
/// f64). Every step writes the first `n` slots before it reads them.
#[derive(Clone)]
pub struct RegWork<F, const L: usize> {
    x: Forces<F, L>,
    /// A sub-step's start, its iterate and trial, their residuals, the tridiagonal Jacobian
    /// `(d, e)`, the Thomas algorithm's `c'`, `d'` and the Newton update.
    from: [F; L],
    w: [F; L],
    trial: [F; L],
    g: [F; L],
    gt: [F; L],
    d: [F; L],
    e: [F; L],
    cp: [F; L],
    dp: [F; L],
    delta: [F; L],
}

impl<F: Float, const L: usize> RegWork<F, L> {
    fn new() -> Self {
        let z = [F::ZERO; L];
        Self {
            x: Forces::default(),
            from: z,
            w: z,
            trial: z,
            g: z,
            gt: z,
            d: z,
            e: z,
            cp: z,
            dp: z,
            delta: z,
        }
    }
}

impl<F, const L: usize> core::fmt::Debug for RegWork<F, L> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("RegWork { .. }")
    }
}

impl<F: Float, G: Law<F>> Regularized<F, G, Backward> {
    /// One backward-Euler step of size `h` under compression `c` from `work.from` by Newton's
    /// method: the true residual `g(w) = w - from - h a(w)` (normals recomputed at every
    /// iterate), the frozen-normal tridiagonal Jacobian (Thomas algorithm) and a backtracking
    /// line search on `|g|^2`. `Ok(true)` with the solution in `work.w` and its forces in
    /// `work.x`; `Ok(false)` when it does not converge in `max_iterations`.
    fn newton<W: Walls<F>, N: Length, const L: usize>(
        &self,
        ctx: &StepContext<'_, F, W, N>,
        (c, h): (F, F),
        work: &mut RegWork<F, L>,
    ) -> Result<bool, StepError> {
        let (p, control, t) = (ctx.params, ctx.control, ctx.time);
        let n = ctx.n::<L>();
        let inv_eps = F::ONE / self.eps;
        let z = F::ZERO;
        let mup = p.mu_plane();
        let tol = ulps::<F>(NEWTON_ULPS);
        let RegWork {
            x,
            from,
            w,
            trial,
            g,
            gt,
            d,
            e,
            cp,
            dp,
            delta,
        } = work;
        let old: &[F; L] = from;
        // `move`: a closure that borrowed `n` would keep the compiler from seeing it constant
        // (or in range) in the loops below
        let residual = move |w: &[F; L], x: &mut Forces<F, L>, g: &mut [F; L]| -> F {
            let n = within::<L>(n);
            reg_forces::<F, W, G, L>(p, control, c, inv_eps, w, n, x);
            let mut norm = F::ZERO;
            for j in 0..n {
                g[j] = w[j] - old[j] - h * x.accel[j];
                norm += g[j] * g[j];
            }
            norm
        };
        let n = within::<L>(n);
        w[..n].copy_from_slice(&old[..n]);
        let mut norm = residual(w, x, g);
        for _ in 0..self.scheme.max_iterations {
            check(x, w, t, n)?;
            let mut nl = x.n_left;
            for j in 0..n {
                let mu_l = if j == 0 { p.mu_wall() } else { p.mu() };
                let mu_r = if j == n - 1 { p.mu_wall() } else { p.mu() };
                let kl = F::TWO * mu_l * nl * G::slope(u_at(w, j, n) * inv_eps) * inv_eps;
                let kr =
                    F::TWO * mu_r * x.normal[j] * G::slope(u_at(w, j + 1, n) * inv_eps) * inv_eps;
                let kp =
                    F::TWO * mup * x.reaction[j] * G::slope((F::ONE - w[j]) * inv_eps) * inv_eps;
                d[j] = F::ONE + h * (kl + kr + kp);
                e[j] = if j + 1 < n { h * kr } else { z };
                nl = x.normal[j];
            }
            thomas((d, e, g), (cp, dp), delta, n);
            let (mut big, mut scale) = (z, F::ONE);
            for j in 0..n {
                if delta[j].abs() > big {
                    big = delta[j].abs();
                }
                if w[j].abs() > scale {
                    scale = w[j].abs();
                }
            }
            if !big.is_finite() {
                return Ok(false);
            }
            if big <= tol * scale {
                // Converged: x holds the forces at w.
                return Ok(true);
            }
            let mut alpha = F::ONE;
            let mut accepted = false;
            for _ in 0..30 {
                for j in 0..n {
                    trial[j] = w[j] + alpha * delta[j];
                }
                let nt = residual(trial, x, gt);
                if nt < norm || nt == F::ZERO {
                    norm = nt;
                    accepted = true;
                    break;
                }
                alpha = alpha * F::HALF;
            }
            if !accepted {
                return Ok(false);
            }
            w[..n].copy_from_slice(&trial[..n]);
            g[..n].copy_from_slice(&gt[..n]);
        }
        Ok(false)
    }
}

/// The regularised forces and accelerations at `omega`.
fn reg_forces<F: Float, W: Walls<F>, G: Law<F>, const L: usize>(
    p: &Params<F, W>,
    control: Control,
    c: F,
    inv_eps: F,
    omega: &[F; L],
    n: usize,
    x: &mut Forces<F, L>,
) {
    let n = within::<L>(n);
    let mup = p.mu_plane();
    let mu_k = |k: usize| {
        if k == 0 || k == n {
            p.mu_wall()
        } else {
            p.mu()
        }
    };
    // N_i = A_i N_0 + B_i (stored in n, t temporarily).
    let (mut ca, mut cb) = (F::ONE, F::ZERO);
    let mut ml = mu_k(0) * G::reg(u_at(omega, 0, n) * inv_eps);
    for j in 0..n {
        let mr = mu_k(j + 1) * G::reg(u_at(omega, j + 1, n) * inv_eps);
        let sp = mup * G::reg((F::ONE - omega[j]) * inv_eps);
        let den = F::ONE - sp * mr;
        let f = (F::ONE - sp * ml) / den;
        let g = sp / den;
        ca = f * ca;
        cb = f * cb + g;
        x.normal[j] = ca;
        x.tangential[j] = cb;
        ml = mr;
    }
    let nu = match control {
        Control::Total => (c - cb) / (F::ONE + ca),
        Control::Left => c,
    };
    x.compression = c;
    x.n_left = nu;
    x.t_left = -mu_k(0) * G::reg(u_at(omega, 0, n) * inv_eps) * nu;
    let mut tl = x.t_left;
    for j in 0..n {
        let nj = x.normal[j] * nu + x.tangential[j];
        let t = -mu_k(j + 1) * G::reg(u_at(omega, j + 1, n) * inv_eps) * nj;
        let r = F::ONE - t + tl;
        let s = mup * G::reg((F::ONE - omega[j]) * inv_eps) * r;
        x.normal[j] = nj;
        x.tangential[j] = t;
        x.reaction[j] = r;
        x.plane[j] = s;
        x.accel[j] = F::TWO * (tl + t + s);
        tl = t;
    }
}

/// Finiteness (forces, then the velocities `omega`) and strict admissibility of regularised
/// forces.
fn check<F: Float, const L: usize>(
    x: &Forces<F, L>,
    omega: &[F; L],
    t: F,
    n: usize,
) -> Result<(), StepError> {
    x.finite(omega, t, n)?;
    x.admissible(F::ZERO, t, n)
}

/// The compression the step uses, `c` unless it is not finite.
fn finite_compression<F: Float>(c: F, t: F) -> Result<F, StepError> {
    if c.is_finite() {
        Ok(c)
    } else {
        Err(StepError::NotFinite {
            quantity: Quantity::Compression,
            index: 0,
            time: t.to_f64(),
        })
    }
}

impl<F: Float, G: Law<F>, const L: usize> Stepper<F, L> for Regularized<F, G, Forward> {
    const NAME: &'static str = "regularized";
    type Work = RegWork<F, L>;

    fn work() -> RegWork<F, L> {
        RegWork::new()
    }

    fn advance<S: Compression<F>, W: Walls<F>, N: Length, A: Rotation<F, L>, K: ForceSink<F, L>>(
        &mut self,
        work: &mut RegWork<F, L>,
        ctx: &StepContext<'_, F, W, N>,
        schedule: &S,
        old: &[F; L],
        new: &mut [F; L],
        angles: &mut A,
        sink: &mut K,
    ) -> Result<(), StepError> {
        let (dt, t, n) = (ctx.dt, ctx.time, ctx.n::<L>());
        let c = finite_compression(schedule.at(t), t)?;
        let x = &mut work.x;
        let inv_eps = F::ONE / self.eps;
        reg_forces::<F, W, G, L>(ctx.params, ctx.control, c, inv_eps, old, n, x);
        check(x, old, t, n)?;
        let limit = self.bound(ctx.params, x, n);
        if dt > limit {
            return Err(StepError::Unstable {
                dt: dt.to_f64(),
                limit: limit.to_f64(),
                time: t.to_f64(),
            });
        }
        // `new` holds `old` past `n`; on error the chain restores its first `n` slots
        let n = within::<L>(n);
        for j in 0..n {
            new[j] = old[j] + dt * x.accel[j];
        }
        // the forces are those checked above; only the new velocities are new
        finite_omega(new, t, n)?;
        trapezoid(angles, old, new, dt, t, n)?;
        x.report(sink, n);
        Ok(())
    }
}

impl<F: Float, G: Law<F>, const L: usize> Stepper<F, L> for Regularized<F, G, Backward> {
    const NAME: &'static str = "regularized-implicit";
    type Work = RegWork<F, L>;

    fn work() -> RegWork<F, L> {
        RegWork::new()
    }

    /// Backward Euler over the step; a step whose Newton iteration fails is retried as 2, 4,
    /// ... up to 64 backward-Euler sub-steps.
    fn advance<S: Compression<F>, W: Walls<F>, N: Length, A: Rotation<F, L>, K: ForceSink<F, L>>(
        &mut self,
        work: &mut RegWork<F, L>,
        ctx: &StepContext<'_, F, W, N>,
        schedule: &S,
        old: &[F; L],
        new: &mut [F; L],
        angles: &mut A,
        sink: &mut K,
    ) -> Result<(), StepError> {
        let (dt, t) = (ctx.dt, ctx.time);
        let n = within::<L>(ctx.n::<L>());
        let c = finite_compression(schedule.mean_over(t, t + dt), t)?;
        let mut pieces = 1u32;
        while pieces <= 64 {
            let h = dt / F::from_u64(pieces as u64);
            work.from[..n].copy_from_slice(&old[..n]);
            let mut converged = true;
            for k in 0..pieces {
                let t0 = t + h * F::from_u64(k as u64);
                let ck = schedule.mean_over(t0, t0 + h);
                if k > 0 {
                    work.from[..n].copy_from_slice(&work.w[..n]);
                }
                if !self.newton(ctx, (ck, h), work)? {
                    converged = false;
                    break;
                }
            }
            if converged {
                let (x, w) = (&mut work.x, &work.w);
                for j in 0..n {
                    x.accel[j] = (w[j] - old[j]) / dt;
                }
                // the record's compression is the step's mean
                x.compression = c;
                trapezoid(angles, old, w, dt, t, n)?;
                x.report(sink, n);
                new[..n].copy_from_slice(&w[..n]);
                return Ok(());
            }
            pieces *= 2;
        }
        Err(StepError::NewtonFails {
            iterations: self.scheme.max_iterations as u32,
            time: t.to_f64(),
        })
    }
}

/// Solves the symmetric tridiagonal system `(d, e) delta = -g` (Thomas algorithm; the
/// matrix `I - dt J` is diagonally dominant, so no pivoting is needed), with the work arrays
/// `(cp, dp)`: the first `n` slots.
#[allow(clippy::type_complexity)] // the system, the work arrays and the solution, each named
fn thomas<F: Float, const L: usize>(
    (d, e, g): (&[F; L], &[F; L], &[F; L]),
    (cp, dp): (&mut [F; L], &mut [F; L]),
    delta: &mut [F; L],
    n: usize,
) {
    let n = within::<L>(n);
    let mut den = d[0];
    cp[0] = e[0] / den;
    dp[0] = -g[0] / den;
    for j in 1..n {
        den = d[j] - e[j - 1] * cp[j - 1];
        cp[j] = e[j] / den;
        dp[j] = (-g[j] - e[j - 1] * dp[j - 1]) / den;
    }
    delta[n - 1] = dp[n - 1];
    for j in (0..n - 1).rev() {
        delta[j] = dp[j] - cp[j] * delta[j + 1];
    }
}
