//! `K` independent chains of `L` cylinders stepped together by the sign ansatz (the paper's
//! explicit step, Sec. III C: `omega'_{n+1} = omega'_n + dt (2 (T_{i-1} + T_i) + 2 mu' s_i R_i)`,
//! reduced units), for ensembles: random-drive realisations, grids of coefficients.
//!
//! Struct of arrays: cylinder `j` of every lane side by side (`[[F; K]; L]`), so that the
//! per-cylinder passes of the solve (signs and keys; forces and update) run across the lanes
//! in the processor's vector registers. Each lane has its own coefficients (`Params`), its own
//! schedule `C(t')` and its own state; the control type, the time step and the time are
//! shared. Lane `k` computes exactly the bits that a [`crate::Chain`] with lane `k`'s inputs
//! computes: the same element functions (`recurrence`) in the same order.
//!
//! The stick-capturing stepper is not offered: its active-set iteration takes a different
//! number of sweeps and event splits in each lane, so lanes would wait for the slowest and
//! the per-lane branching leaves nothing to vectorise; step `K` [`crate::Chain`]s one after
//! another instead (`rollchain bench` and `benches/step.rs` measure both).

use crate::drives::{Compression, Constant};
use crate::error::{ParamError, Quantity, StepError};
use crate::float::Float;
use crate::params::{finite, positive, Control, Frictionless, Params, Update, Walls};
use crate::recurrence::{
    advance_cylinder, close, contact, cylinder_signs, link, links, table_key, wall_tangentials,
    Links, Table,
};
use crate::rotation::NoAngles;
use crate::sign::Sign;
use crate::stepper::{StepContext, Stepper};

/// An error of one lane: `lane` in `0..K` (the first lane that fails) and its error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaneError<E> {
    /// The lane, `0..K`.
    pub lane: usize,
    /// What went wrong there.
    pub error: E,
}

impl<E: core::fmt::Display> core::fmt::Display for LaneError<E> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "lane {}: {}", self.lane, self.error)
    }
}

impl<E: core::fmt::Debug + core::fmt::Display> core::error::Error for LaneError<E> {}

/// `K >= 1` chains of `L >= 1` cylinders under the sign ansatz, stepped together.
///
/// ```
/// use rollchain::{Chain, Constant, Control, Ensemble, Friction, Params};
/// // two lanes: two coefficient pairs, two compressions
/// let p = [
///     Params::new(Friction { mu: 0.4, mu_plane: 0.3 })?,
///     Params::new(Friction { mu: 0.2, mu_plane: 0.1 })?,
/// ];
/// let c = [Constant::new(1.6)?, Constant::new(2.0)?];
/// let mut e = Ensemble::<f64, 4, 2>::new(p, Control::Total, c, 0.01)?;
/// let mut one = Chain::<f64, 4>::new(p[1], Control::Total, c[1], 0.01)?;
/// e.run(100)?;
/// one.run(100)?;
/// assert_eq!(e.lane(1), *one.omega()); // bit for bit
/// # Ok::<(), Box<dyn core::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct Ensemble<
    F: Float,
    const L: usize,
    const K: usize,
    S: Compression<F> = Constant<F>,
    W: Walls<F> = Frictionless,
> {
    params: [Params<F, W>; K],
    update: [Update<F>; K],
    schedules: [S; K],
    control: Control,
    dt: F,
    omega: [[F; K]; L],
    steps: u64,
    /// The step's work arrays, kept between steps so that no step clears them (they are
    /// written before they are read).
    work: Work<F, L, K>,
}

/// One step's work arrays by cylinder and lane: pass 1's keys and signs (see
/// `recurrence::Signs`), pass 2's products `(a, b)` by contact, the new `omega'`.
#[derive(Clone, Debug)]
struct Work<F, const L: usize, const K: usize> {
    key: [[F; K]; L],
    plane: [[F; K]; L],
    right: [[F; K]; L],
    a: [[F; K]; L],
    b: [[F; K]; L],
    next: [[F; K]; L],
}

impl<F: Float, const L: usize, const K: usize, S: Compression<F>, W: Walls<F>>
    Ensemble<F, L, K, S, W>
{
    const NONEMPTY: () = assert!(
        L > 0 && K > 0,
        "an ensemble needs at least one lane (K >= 1) of at least one cylinder (L >= 1)"
    );

    /// At rest (`omega' = 0`) at step 0: lane `k` has coefficients `params[k]` and schedule
    /// `schedules[k]`; `dt` is the reduced time step `dt' > 0` of every lane.
    pub fn new(
        params: [Params<F, W>; K],
        control: Control,
        schedules: [S; K],
        dt: F,
    ) -> Result<Self, ParamError> {
        #[allow(clippy::let_unit_value)]
        let () = Self::NONEMPTY;
        let dt = positive("dt", dt)?;
        Ok(Self {
            update: params.map(|p| Update::new(&p, dt)),
            params,
            schedules,
            control,
            dt,
            omega: [[F::ZERO; K]; L],
            steps: 0,
            work: Work {
                key: [[F::ZERO; K]; L],
                plane: [[F::ZERO; K]; L],
                right: [[F::ZERO; K]; L],
                a: [[F::ZERO; K]; L],
                b: [[F::ZERO; K]; L],
                next: [[F::ZERO; K]; L],
            },
        })
    }

    /// Sets every lane's reduced angular velocities, `omega[k][i - 1]` for lane `k`; each must
    /// be finite. On error (the first lane with a non-finite value) nothing changes.
    pub fn set_omega(&mut self, omega: [[F; L]; K]) -> Result<(), LaneError<ParamError>> {
        for (lane, w) in omega.iter().enumerate() {
            for (j, &x) in w.iter().enumerate() {
                finite("omega", x).map_err(|e| LaneError {
                    lane,
                    error: e.at(j + 1),
                })?;
            }
        }
        for (j, row) in self.omega.iter_mut().enumerate() {
            for (k, x) in row.iter_mut().enumerate() {
                *x = omega[k][j];
            }
        }
        Ok(())
    }

    /// Lane `k`'s reduced angular velocities (index `i - 1`); lanes past `K` read as lane
    /// `K - 1`.
    pub fn lane(&self, k: usize) -> [F; L] {
        let k = k.min(K - 1);
        core::array::from_fn(|j| self.omega[j][k])
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Reduced time `t' = n dt'`.
    pub fn time(&self) -> F {
        F::from_u64(self.steps) * self.dt
    }

    /// `n` steps, stopping at the first error (the ensemble is that before the failed step).
    pub fn run(&mut self, n: u64) -> Result<(), LaneError<StepError>> {
        for _ in 0..n {
            self.step()?;
        }
        Ok(())
    }

    /// One sign-ansatz step of every lane. All or nothing: if a lane's step fails, no lane
    /// moves, and the error names the first such lane with the error its [`crate::Chain`]
    /// gives.
    pub fn step(&mut self) -> Result<(), LaneError<StepError>> {
        let time = self.time();
        let time_next = F::from_u64(self.steps.wrapping_add(1)) * self.dt;
        if !time_next.is_finite() || self.steps == u64::MAX {
            let error = StepError::NotFinite {
                quantity: Quantity::Time,
                index: 0,
                time: time.to_f64(),
            };
            return Err(LaneError { lane: 0, error });
        }
        let c: [F; K] = core::array::from_fn(|k| self.schedules[k].at(time));
        let ok = self.solve(&c);
        if let Some(lane) = ok.iter().position(|&ok| !ok) {
            return Err(LaneError {
                lane,
                error: self.lane_error(lane, time),
            });
        }
        self.omega = self.work.next;
        self.steps += 1;
        Ok(())
    }

    /// The failed lane's error, as its chain names it (cold: the lane's solve again, alone).
    #[cold]
    #[inline(never)]
    fn lane_error(&self, k: usize, time: F) -> StepError {
        let ctx = StepContext {
            params: &self.params[k],
            control: self.control,
            update: &self.update[k],
            time,
            dt: self.dt,
            len: crate::length::Fixed,
        };
        let old = self.lane(k);
        let mut new = old;
        match Sign.advance(
            &mut <Sign as Stepper<F, L>>::work(),
            &ctx,
            &self.schedules[k],
            &old,
            &mut new,
            &mut NoAngles,
            &mut (),
        ) {
            Err(e) => e,
            // unreachable: the lane computes the chain's bits
            Ok(()) => StepError::NotFinite {
                quantity: Quantity::Omega,
                index: 1,
                time: time.to_f64(),
            },
        }
    }

    /// The three passes of `recurrence::solve` with every lane side by side, into the work
    /// arrays (the new `omega'` in `work.next`). Returns each lane's admissibility (every
    /// `N_k >= 0`, `R_i >= 0`, new `omega'` finite).
    #[inline(always)]
    fn solve(&mut self, c: &[F; K]) -> [bool; K] {
        let (w, work) = (&self.omega, &mut self.work);
        signs(w, work);
        let mut sweep = LaneSweep {
            params: &self.params,
            key: &work.key,
            a: &mut work.a,
            b: &mut work.b,
            left: [(F::ONE, F::ZERO); K],
            right: [(F::ONE, F::ZERO); K],
        };
        links(L, &mut sweep);
        let (left, right) = (sweep.left, sweep.right);
        let mut ends = [[F::ZERO; K]; 4]; // N_0, N_L, T_0, T_L by lane
        let mut ok = [true; K];
        for k in 0..K {
            let [a, b] = [left[k], right[k]];
            let (n0, n_last) = close(self.control, c[k], [a.0, a.1, b.0, b.1]);
            let end_w = (w[0][k], w[L - 1][k]);
            let (t0, t_last) = wall_tangentials(&self.params[k], end_w, (n0, n_last), L);
            (ends[0][k], ends[1][k], ends[2][k], ends[3][k]) = (n0, n_last, t0, t_last);
            ok[k] = n0 >= F::ZERO;
        }
        let mu: [F; K] = core::array::from_fn(|k| self.params[k].mu());
        forces(w, work, (&mu, &self.update), &ends, &mut ok);
        ok
    }
}

/// Pass 1, every lane (`recurrence::Signs::fill`).
#[inline(always)]
fn signs<F: Float, const L: usize, const K: usize>(w: &[[F; K]; L], out: &mut Work<F, L, K>) {
    let mut sl: [F; K] = core::array::from_fn(|k| w[0][k].unit_sign());
    for j in 0..L {
        let right: [F; K] = if j + 1 < L { w[j + 1] } else { [F::ZERO; K] };
        for k in 0..K {
            let (key, s, sr) = cylinder_signs(w[j][k], sl[k], w[j][k] + right[k]);
            (out.key[j][k], out.plane[j][k], out.right[j][k]) = (key, s, sr);
            sl[k] = sr;
        }
    }
}

/// Pass 2 of every lane (`recurrence::links`): each lane's tables, the keys, the products
/// `(a, b)` by contact, and both recurrences' running `(a, b)` by lane.
struct LaneSweep<'a, F: Float, W: Walls<F>, const L: usize, const K: usize> {
    params: &'a [Params<F, W>; K],
    key: &'a [[F; K]; L],
    a: &'a mut [[F; K]; L],
    b: &'a mut [[F; K]; L],
    left: [(F, F); K],
    right: [(F, F); K],
}

impl<F: Float, W: Walls<F>, const L: usize, const K: usize> Links for LaneSweep<'_, F, W, L, K> {
    #[inline(always)]
    fn visit(&mut self, forward: bool, j: usize, table: Table, at: Option<usize>) {
        let j = j.min(L - 1);
        for k in 0..K {
            let (t, key) = (table.of(&self.params[k]), table_key(self.key[j][k]) & 31);
            let next = if forward {
                self.left[k] = link(self.left[k], t.forward[key]);
                self.left[k]
            } else {
                self.right[k] = link(self.right[k], t.backward[key]);
                self.right[k]
            };
            if let Some(i) = at {
                let i = i.min(L - 1);
                (self.a[i][k], self.b[i][k]) = next;
            }
        }
    }
}

/// Pass 3, every lane (`recurrence::Pass3`): contacts left of the middle from `N_0`, right of
/// it from `N_L`, the last cylinder against the right wall; `ends` are `N_0`, `N_L`, `T_0`,
/// `T_L` by lane.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // j indexes five arrays and picks the end by its value
fn forces<F: Float, const L: usize, const K: usize>(
    w: &[[F; K]; L],
    work: &mut Work<F, L, K>,
    (mu, update): (&[F; K], &[Update<F>; K]),
    ends: &[[F; K]; 4],
    ok: &mut [bool; K],
) {
    let [n0, n_last, t0, t_last] = ends;
    let mut t_l = *t0;
    let m = L / 2;
    for j in 0..L - 1 {
        let e = if j < m { n0 } else { n_last };
        for k in 0..K {
            let ab = (work.a[j][k], work.b[j][k]);
            let (nk, t) = contact(mu[k], ab, e[k], work.right[j][k]);
            let wj = (w[j][k], work.plane[j][k]);
            let (next, _, fine) = advance_cylinder(&update[k], wj, t_l[k], (nk, t));
            work.next[j][k] = next;
            ok[k] &= fine;
            t_l[k] = t;
        }
    }
    for k in 0..K {
        let wj = (w[L - 1][k], work.plane[L - 1][k]);
        let (next, _, fine) = advance_cylinder(&update[k], wj, t_l[k], (n_last[k], t_last[k]));
        work.next[L - 1][k] = next;
        ok[k] &= fine;
    }
}
