//! The event-driven solution of the generalised Coulomb law (2)/(3), exact to round-off: the
//! tests' and the precision report's reference trajectory.
//!
//! While the contact states hold, the equations (8)-(10) with the contact laws are linear and
//! the compression enters only the control's right-hand side, so every force and acceleration
//! is affine in `C`: `a(C) = a0 + C a1`. With `C(t') = C0 + A cos(w t')`, or the fluctuating
//! drive (piecewise linear between knots, integrated exactly), the angular velocities
//! are then `omega(t') = omega(t0) + a0 (t' - t0) + a1 integral_{t0}^{t'} C`, exactly. The
//! integrator advances from one change of contact state to the next:
//!
//! * a sliding contact's relative velocity reaching zero (linear in `t'` at constant drive:
//!   solved exactly; otherwise sampled at 1/200 of the period (1/16 of the knot spacing of the
//!   random drive) and bisected to round-off);
//! * a stuck contact's force leaving its cone, or a normal force or reaction reaching zero
//!   (affine in `C(t')`; only with a varying drive).
//!
//! At each event the new states are found at the acceleration level: contacts with a nonzero
//! relative velocity slide with its sign; the others start stuck, and the iteration releases
//! a stuck contact whose force leaves its cone (sliding against the force) and re-sticks a
//! released contact that would accelerate against its sliding direction. Hyperstatic clusters
//! use the selection rule of [`rollchain::Implicit`] (the later grounds of a cluster carry the
//! force at the edge of their cone, with the sign of their sliding before they stuck, flipped
//! once if the cluster is otherwise inadmissible); everything else (assembly, dense solve,
//! acceleration-level states, events) is independent of the kernel. The per-state problem is
//! the dense `5 L + 2` system solved by Gaussian elimination with partial pivoting.

// Index loops over the chain read like the equations (i-1, i, i+1); NaN-catching
// negated comparisons are deliberate.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use crate::sim::Scene;
use rollchain::Control;

/// Which contact: the plane contact of cylinder `i` (1-based) or contact `k = 0..=L`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ContactId {
    /// Cylinder-plane contact of cylinder `i` (1-based).
    Plane(usize),
    /// Contact `k` between cylinders `k` and `k + 1` (0 and L are the walls).
    Contact(usize),
}

impl core::fmt::Display for ContactId {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ContactId::Plane(i) => write!(f, "plane {i}"),
            ContactId::Contact(k) => write!(f, "contact {k}"),
        }
    }
}

/// A stretch of constant contact states.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// Start `t0`.
    pub t0: f64,
    /// End.
    pub t1: f64,
    /// `omega'(t0)`.
    pub omega0: Vec<f64>,
    /// `a0` of `a(C) = a0 + C a1`.
    pub a0: Vec<f64>,
    /// `a1`.
    pub a1: Vec<f64>,
    /// Tangential forces `T_0..T_L` as `tan0 + C tan1` (in a hyperstatic cluster: the
    /// selection rule's).
    pub tan0: Vec<f64>,
    /// `tan1`.
    pub tan1: Vec<f64>,
}

/// The exact trajectory.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// The drive followed.
    drive: Schedule,
    /// Segments in time order, covering `[0, end]`.
    pub segments: Vec<Segment>,
    /// First time each contact locked (became stuck after sliding or at the start).
    pub locks: Vec<(ContactId, f64)>,
    /// Number of events (every root of a monitored function, whether or not a contact changes
    /// state there).
    pub events: usize,
    /// Times at which some contact changed between stuck and sliding (a release or a
    /// capture): the events that cost a stepper which locates them to its step.
    pub transitions: Vec<f64>,
    /// `Err` when the exact motion stops being admissible or cannot be continued (the
    /// trajectory ends there).
    pub outcome: Result<(), EventError>,
}

/// A velocity (units of `v_p`) within `REST` of rest counts as at rest: the solution snaps it
/// to rest, so its velocities may be off by that much at each snap (the tests' allowance).
pub const REST: f64 = 1e-12;

/// Why the event-driven solution ends before its end time.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EventError {
    /// The linear system of the contact states is singular.
    #[error("singular contact states at t' = {time}")]
    Singular {
        /// Reduced time `t'`.
        time: f64,
    },
    /// The state iteration found no consistent contact states.
    #[error("no consistent contact states at t' = {time}")]
    NoConsistentStates {
        /// Reduced time `t'`.
        time: f64,
    },
    /// The exact motion's normal force `N_k` (contact `k`) is negative.
    #[error("exact motion inadmissible at t' = {time}: N_{contact} = {normal} < 0")]
    Opens {
        /// Reduced time `t'`.
        time: f64,
        /// Contact `k = 0..=L`.
        contact: usize,
        /// `N_k` (m g).
        normal: f64,
    },
    /// The exact motion's plane reaction `R_i` is negative.
    #[error("exact motion inadmissible at t' = {time}: R_{cylinder} = {reaction} < 0")]
    LiftsOff {
        /// Reduced time `t'`.
        time: f64,
        /// Cylinder `i = 1..=L`.
        cylinder: usize,
        /// `R_i` (m g).
        reaction: f64,
    },
    /// The scene's drive was refused.
    #[error("drive: {0}")]
    Drive(rollchain::ParamError),
    /// More events than the integrator allows.
    #[error("more than {limit} events by t' = {time}")]
    TooManyEvents {
        /// The limit.
        limit: usize,
        /// Reduced time `t'`.
        time: f64,
    },
}

impl Trajectory {
    /// `integral_{t0}^{t} C`.
    fn integral(&self, t0: f64, t: f64) -> f64 {
        self.drive.integral(t0, t)
    }
    /// End of the computed trajectory.
    pub fn end(&self) -> f64 {
        self.segments.last().map_or(0.0, |s| s.t1)
    }
    /// Tangential forces `T_0..T_L` at `t` (clamped to the computed range); at an event, those
    /// of the segment that starts there.
    pub fn tangential_at(&self, t: f64) -> Vec<f64> {
        let k = self.segments.partition_point(|s| s.t1 <= t);
        let s = &self.segments[k.min(self.segments.len() - 1)];
        let c = self.drive.at(t);
        s.tan0.iter().zip(&s.tan1).map(|(a, b)| a + c * b).collect()
    }
    /// The reduced angles `theta'(t) = integral_0^t omega'` from zero at `t' = 0` (clamped to
    /// the computed range): over each segment `omega0 tau + a0 tau^2 / 2 + a1 integral
    /// integral C`, the drive's double integral exact (closed form for the cosine, Simpson on
    /// the random drive's pieces).
    pub fn theta_at(&self, t: f64) -> Vec<f64> {
        let mut theta = vec![0.0; self.segments.first().map_or(0, |s| s.omega0.len())];
        for s in &self.segments {
            if s.t0 >= t {
                break;
            }
            let t1 = s.t1.min(t);
            let tau = t1 - s.t0;
            let d = self.drive.double_integral(s.t0, t1);
            for (j, th) in theta.iter_mut().enumerate() {
                *th += s.omega0[j] * tau + 0.5 * s.a0[j] * tau * tau + s.a1[j] * d;
            }
        }
        theta
    }
    /// `omega'(t)` (clamped to the computed range).
    pub fn omega_at(&self, t: f64) -> Vec<f64> {
        let k = self.segments.partition_point(|s| s.t1 < t);
        let s = &self.segments[k.min(self.segments.len() - 1)];
        let t = t.clamp(s.t0, s.t1);
        let dt = t - s.t0;
        let i = self.integral(s.t0, t);
        s.omega0
            .iter()
            .zip(&s.a0)
            .zip(&s.a1)
            .map(|((w, a0), a1)| w + a0 * dt + a1 * i)
            .collect()
    }
}

/// The drive the solution follows: `C0 + A cos(w t')` (constant for `A = 0`), or the
/// fluctuating drive, piecewise linear between its knots.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Schedule {
    Cosine { c0: f64, amp: f64, w: f64 },
    Random(rollchain::Fluctuating<f64>),
}

impl Schedule {
    /// The scene's drive.
    fn of(scene: &Scene) -> Result<Self, rollchain::ParamError> {
        Ok(match scene.drive()? {
            crate::sim::Drive::Fluctuating(r) => Schedule::Random(r),
            _ => Schedule::Cosine {
                c0: scene.compression,
                amp: scene.amplitude,
                w: scene.angular_frequency,
            },
        })
    }
    /// `C(t)`.
    fn at(&self, t: f64) -> f64 {
        match *self {
            Schedule::Cosine { c0, amp, w } => c0 + amp * (w * t).cos(),
            Schedule::Random(r) => rollchain::Compression::at(&r, t),
        }
    }
    /// `integral_{t0}^{t} C`, exact.
    fn integral(&self, t0: f64, t: f64) -> f64 {
        match *self {
            Schedule::Cosine { c0, amp, w } => drive_integral(c0, amp, w, t0, t),
            Schedule::Random(r) if t > t0 => {
                rollchain::Compression::mean_over(&r, t0, t) * (t - t0)
            }
            Schedule::Random(r) => rollchain::Compression::at(&r, t0) * (t - t0),
        }
    }
    /// `integral_{t0}^{t} integral_{t0}^{s} C(r) dr ds`, exact: in closed form for the cosine,
    /// by Simpson's rule on the pieces between knots for the random drive (the inner integral
    /// is quadratic on each, so the rule is exact).
    fn double_integral(&self, t0: f64, t: f64) -> f64 {
        let tau = t - t0;
        match *self {
            Schedule::Cosine { c0, amp, w } if amp != 0.0 && w != 0.0 => {
                // (cos(w t0) - cos(w t)) = 2 sin(w (t + t0) / 2) sin(w tau / 2)
                let dcos = 2.0 * (w * (t + t0) / 2.0).sin() * (w * tau / 2.0).sin();
                0.5 * c0 * tau * tau + amp / w * (dcos / w - tau * (w * t0).sin())
            }
            Schedule::Cosine { c0, amp, w } => {
                let c = if w == 0.0 { c0 + amp } else { c0 };
                0.5 * c * tau * tau
            }
            Schedule::Random(r) => {
                let h = r.knot_spacing();
                let first = ((t0 - r.knot_time(0)) / h).floor() as i64 + 1;
                let mut cuts = vec![t0];
                cuts.extend(
                    (first..)
                        .map(|k| r.knot_time(k))
                        .take_while(|&tk| tk < t)
                        .filter(|&tk| tk > t0),
                );
                cuts.push(t);
                let inner = |s: f64| self.integral(t0, s);
                cuts.windows(2)
                    .map(|p| {
                        (p[1] - p[0]) / 6.0
                            * (inner(p[0]) + 4.0 * inner(0.5 * (p[0] + p[1])) + inner(p[1]))
                    })
                    .sum()
            }
        }
    }
    /// Whether `C` changes in time (then forces may reach their bounds between events).
    fn varying(&self) -> bool {
        match *self {
            Schedule::Cosine { amp, w, .. } => amp != 0.0 && w != 0.0,
            Schedule::Random(r) => r.sigma() > 0.0,
        }
    }
    /// The sampling interval of the event search under a varying drive: 1/200 of the cosine's
    /// period, 1/16 of the random drive's knot spacing.
    fn sample_interval(&self) -> f64 {
        match *self {
            Schedule::Cosine { w, .. } => std::f64::consts::TAU / w / 200.0,
            Schedule::Random(r) => r.knot_spacing() / 16.0,
        }
    }
}

fn drive_integral(c0: f64, amp: f64, w: f64, t0: f64, t: f64) -> f64 {
    if amp == 0.0 {
        c0 * (t - t0)
    } else if w == 0.0 {
        (c0 + amp) * (t - t0)
    } else {
        // sin(w t) - sin(w t0) = 2 cos(w (t + t0) / 2) sin(w (t - t0) / 2)
        c0 * (t - t0) + amp / w * 2.0 * (w * (t + t0) / 2.0).cos() * (w * (t - t0) / 2.0).sin()
    }
}

/// Contact states: sliding sign or 0 (stuck), and saturation signs.
#[derive(Clone, Debug, PartialEq)]
struct Modes {
    plane: Vec<i8>,
    plane_q: Vec<i8>,
    contact: Vec<i8>,
    right_q: i8,
}

impl Modes {
    /// Whether some contact is stuck in one of `self`, `before` and sliding in the other.
    fn changes_stick(&self, before: &Modes) -> bool {
        let flip = |a: &[i8], b: &[i8]| a.iter().zip(b).any(|(x, y)| (*x == 0) != (*y == 0));
        flip(&self.plane, &before.plane) || flip(&self.contact, &before.contact)
    }
}

/// Solution of the dense system, affine in `C`.
struct Affine {
    x0: Vec<f64>,
    x1: Vec<f64>,
}

struct Layout {
    l: usize,
}

impl Layout {
    fn n(&self, k: usize) -> usize {
        k
    }
    fn t(&self, k: usize) -> usize {
        self.l + 1 + k
    }
    fn r(&self, i: usize) -> usize {
        2 * (self.l + 1) + (i - 1)
    }
    fn s(&self, i: usize) -> usize {
        2 * (self.l + 1) + self.l + (i - 1)
    }
    fn a(&self, i: usize) -> usize {
        2 * (self.l + 1) + 2 * self.l + (i - 1)
    }
    fn size(&self) -> usize {
        5 * self.l + 2
    }
}

/// The event-driven integrator of one scene.
struct Integrator {
    l: usize,
    mu: f64,
    mup: f64,
    muw: f64,
    control: Control,
    drive: Schedule,
}

/// Clusters and grounds of a set of states (left to right, as the kernel).
struct Structure {
    /// First cylinder (0-based) of each cylinder's cluster.
    cluster: Vec<usize>,
    /// Plane contact `j` is a redundant (saturated) ground.
    sat_plane: Vec<bool>,
    /// The right wall is a redundant ground.
    sat_right: bool,
}

impl Integrator {
    fn mu_k(&self, k: usize) -> f64 {
        if k == 0 || k == self.l {
            self.muw
        } else {
            self.mu
        }
    }
    fn c_at(&self, t: f64) -> f64 {
        self.drive.at(t)
    }
    /// Relative velocity of contact `k` from per-cylinder values (walls do not move).
    fn u(&self, v: &[f64], k: usize) -> f64 {
        let l = self.l;
        if k == 0 {
            v[0]
        } else if k == l {
            v[l - 1]
        } else {
            v[k - 1] + v[k]
        }
    }

    fn structure(&self, m: &Modes) -> Structure {
        let l = self.l;
        let mut cluster = vec![0; l];
        let mut sat_plane = vec![false; l];
        let mut sat_right = false;
        let mut grounded = self.muw > 0.0 && m.contact[0] == 0;
        let mut start = 0;
        for j in 0..l {
            if j > 0 && !(self.mu > 0.0 && m.contact[j] == 0) {
                start = j;
                grounded = false;
            }
            cluster[j] = start;
            if self.mup > 0.0 && m.plane[j] == 0 {
                if grounded {
                    sat_plane[j] = true;
                } else {
                    grounded = true;
                }
            }
        }
        if self.muw > 0.0 && m.contact[l] == 0 && grounded {
            sat_right = true;
        }
        Structure {
            cluster,
            sat_plane,
            sat_right,
        }
    }

    /// The dense system of the states `m` at the acceleration level.
    fn solve(&self, m: &Modes, st: &Structure) -> Option<Affine> {
        let l = self.l;
        let ix = Layout { l };
        let size = ix.size();
        let mut a = vec![vec![0.0; size]; size];
        let mut b = vec![[0.0; 2]; size];
        let mut row = 0;
        for i in 1..=l {
            a[row][ix.n(i)] = 1.0;
            a[row][ix.n(i - 1)] = -1.0;
            a[row][ix.s(i)] = -1.0;
            row += 1;
            a[row][ix.r(i)] = 1.0;
            a[row][ix.t(i)] = 1.0;
            a[row][ix.t(i - 1)] = -1.0;
            b[row][0] = 1.0;
            row += 1;
            a[row][ix.a(i)] = 0.5;
            a[row][ix.t(i - 1)] = -1.0;
            a[row][ix.t(i)] = -1.0;
            a[row][ix.s(i)] = -1.0;
            row += 1;
            let j = i - 1;
            if self.mup == 0.0 {
                a[row][ix.s(i)] = 1.0;
            } else if m.plane[j] != 0 || st.sat_plane[j] {
                let p = if st.sat_plane[j] {
                    m.plane_q[j]
                } else {
                    m.plane[j]
                } as f64;
                a[row][ix.s(i)] = 1.0;
                a[row][ix.r(i)] = -self.mup * p;
            } else {
                a[row][ix.a(i)] = 1.0;
            }
            row += 1;
        }
        for k in 0..=l {
            let muk = self.mu_k(k);
            let sat = k == l && st.sat_right;
            if muk == 0.0 {
                a[row][ix.t(k)] = 1.0;
            } else if m.contact[k] != 0 || sat {
                let s = if sat { m.right_q } else { m.contact[k] } as f64;
                a[row][ix.t(k)] = 1.0;
                a[row][ix.n(k)] = muk * s;
            } else if k == 0 {
                a[row][ix.a(1)] = 1.0;
            } else if k == l {
                a[row][ix.a(l)] = 1.0;
            } else {
                a[row][ix.a(k)] = 1.0;
                a[row][ix.a(k + 1)] = 1.0;
            }
            row += 1;
        }
        match self.control {
            Control::Total => {
                a[row][ix.n(0)] = 1.0;
                a[row][ix.n(l)] = 1.0;
            }
            Control::Left => a[row][ix.n(0)] = 1.0,
        }
        b[row][1] = 1.0;
        let x = crate::dense_solve::gauss(a, b, |p| p.abs() < 1e-13)?;
        Some(Affine {
            x0: x.iter().map(|v| v[0]).collect(),
            x1: x.iter().map(|v| v[1]).collect(),
        })
    }

    /// Consistent states at `(t, omega)` starting from `prev` (for the saturation memory).
    fn states(
        &self,
        t: f64,
        omega: &[f64],
        prev: &Modes,
    ) -> Result<(Modes, Structure, Affine), EventError> {
        let l = self.l;
        let ix = Layout { l };
        let tz = REST;
        let c = self.c_at(t);
        let mut m = prev.clone();
        let mut fixed_plane = vec![false; l];
        let mut fixed_contact = vec![false; l + 1];
        for j in 0..l {
            let w = 1.0 - omega[j];
            if w.abs() > tz {
                m.plane[j] = if w > 0.0 { 1 } else { -1 };
                fixed_plane[j] = true;
            } else if prev.plane[j] != 0 {
                m.plane_q[j] = prev.plane[j];
                m.plane[j] = 0;
            }
        }
        for k in 0..=l {
            let u = self.u(omega, k);
            if u.abs() > tz {
                m.contact[k] = if u > 0.0 { 1 } else { -1 };
                fixed_contact[k] = true;
            } else if prev.contact[k] != 0 {
                if k == l {
                    m.right_q = prev.contact[k];
                }
                m.contact[k] = 0;
            }
        }
        let mut flipped = vec![false; l];
        for _ in 0..(20 + 6 * l) {
            let st = self.structure(&m);
            let x = self
                .solve(&m, &st)
                .ok_or(EventError::Singular { time: t })?;
            let v = |i: usize| x.x0[i] + c * x.x1[i];
            let acc: Vec<f64> = (1..=l).map(|i| v(ix.a(i))).collect();
            let amax = acc.iter().fold(1.0f64, |s, a| s.max(a.abs()));
            let tol_a = 1e-10 * amax;
            let mut next = m.clone();
            let mut changed = false;
            let mut violated = vec![false; l];
            let mut release: Vec<ContactId> = Vec::new();
            for j in 0..l {
                if self.mup == 0.0 || fixed_plane[j] {
                    continue;
                }
                let dw = -acc[j];
                if m.plane[j] != 0 {
                    if (m.plane[j] as f64) * dw < -tol_a {
                        next.plane[j] = 0;
                        next.plane_q[j] = m.plane[j];
                        changed = true;
                    }
                } else if st.sat_plane[j] {
                    if dw.abs() > tol_a {
                        next.plane[j] = if dw > 0.0 { 1 } else { -1 };
                        changed = true;
                    }
                } else {
                    let s = v(ix.s(i1(j)));
                    let r = v(ix.r(i1(j)));
                    if s.abs() > self.mup * r + 1e-10 * (1.0 + r.abs()) {
                        violated[st.cluster[j]] = true;
                        release.push(ContactId::Plane(j + 1));
                    }
                }
            }
            for k in 0..=l {
                let muk = self.mu_k(k);
                if muk == 0.0 || fixed_contact[k] {
                    continue;
                }
                let du = self.u(&acc, k);
                let sat = k == l && st.sat_right;
                if m.contact[k] != 0 {
                    if (m.contact[k] as f64) * du < -tol_a {
                        next.contact[k] = 0;
                        if k == l {
                            next.right_q = m.contact[k];
                        }
                        changed = true;
                    }
                } else if sat {
                    if du.abs() > tol_a {
                        next.contact[k] = if du > 0.0 { 1 } else { -1 };
                        changed = true;
                    }
                } else {
                    let tk = v(ix.t(k));
                    let nk = v(ix.n(k));
                    if tk.abs() > muk * nk + 1e-10 * (1.0 + nk.abs()) {
                        let j = if k == 0 { 0 } else { k - 1 };
                        violated[st.cluster[j]] = true;
                        release.push(ContactId::Contact(k));
                    }
                }
            }
            // Flip the saturation signs of a violated hyperstatic cluster once, else release.
            let has_sat = |a0: usize| {
                (a0..l)
                    .take_while(|&j| st.cluster[j] == a0)
                    .any(|j| st.sat_plane[j] || (j == l - 1 && st.sat_right))
            };
            let mut flip_now = vec![false; l];
            for a0 in 0..l {
                if violated[a0] && has_sat(a0) && !flipped[a0] {
                    flip_now[a0] = true;
                }
            }
            for id in release {
                let j = match id {
                    ContactId::Plane(i) => i - 1,
                    ContactId::Contact(k) => k.saturating_sub(1),
                };
                if flip_now[st.cluster[j]] {
                    continue;
                }
                changed = true;
                match id {
                    ContactId::Plane(i) => {
                        let s = v(ix.s(i));
                        next.plane[i - 1] = if s > 0.0 { 1 } else { -1 };
                    }
                    ContactId::Contact(k) => {
                        let tk = v(ix.t(k));
                        next.contact[k] = if tk > 0.0 { -1 } else { 1 };
                    }
                }
            }
            for a0 in 0..l {
                if flip_now[a0] {
                    flipped[a0] = true;
                    changed = true;
                    for j in (a0..l).take_while(|&j| st.cluster[j] == a0) {
                        if st.sat_plane[j] {
                            next.plane_q[j] = -next.plane_q[j];
                        }
                        if j == l - 1 && st.sat_right {
                            next.right_q = -next.right_q;
                        }
                    }
                }
            }
            if !changed {
                return Ok((m, st, x));
            }
            m = next;
        }
        Err(EventError::NoConsistentStates { time: t })
    }

    /// Exact velocities on locked clusters (+-1 from a stuck plane contact, 0 from a stuck
    /// wall, alternating along the cluster).
    fn snap(&self, omega: &mut [f64], m: &Modes, st: &Structure) {
        let l = self.l;
        let mut j = 0;
        while j < l {
            let a0 = j;
            let mut b = j;
            while b + 1 < l && st.cluster[b + 1] == a0 {
                b += 1;
            }
            let mut v0 = None;
            if a0 == 0 && self.muw > 0.0 && m.contact[0] == 0 {
                v0 = Some(0.0);
            }
            if v0.is_none() {
                for k in a0..=b {
                    if self.mup > 0.0 && m.plane[k] == 0 && !st.sat_plane[k] {
                        v0 = Some(if (k - a0) % 2 == 0 { 1.0 } else { -1.0 });
                        break;
                    }
                }
            }
            if v0.is_none() && b == l - 1 && self.muw > 0.0 && m.contact[l] == 0 && !st.sat_right {
                v0 = Some(0.0);
            }
            let mut v = v0.unwrap_or(omega[a0]);
            for w in omega.iter_mut().take(b + 1).skip(a0) {
                *w = v;
                v = -v;
            }
            j = b + 1;
        }
    }
}

fn i1(j: usize) -> usize {
    j + 1
}

/// Integrates `scene` exactly from `t' = 0` to `t_end` (the scene's `dt` and step count
/// are not used).
pub fn integrate(scene: &Scene, t_end: f64) -> Trajectory {
    let l = scene.cylinders;
    let (drive, refused) = match Schedule::of(scene) {
        Ok(d) => (d, None),
        Err(e) => (
            Schedule::Cosine {
                c0: f64::NAN,
                amp: 0.0,
                w: 0.0,
            },
            Some(e),
        ),
    };
    let g = Integrator {
        l,
        mu: scene.mu,
        mup: scene.mu_plane,
        muw: scene.mu_wall,
        control: scene.control,
        drive,
    };
    let mut traj = Trajectory {
        drive,
        segments: Vec::new(),
        locks: Vec::new(),
        events: 0,
        transitions: Vec::new(),
        outcome: Ok(()),
    };
    let mut omega = if scene.omega0.is_empty() {
        vec![0.0; l]
    } else {
        scene.omega0.clone()
    };
    let mut modes = Modes {
        plane: vec![1; l],
        plane_q: vec![1; l],
        contact: vec![1; l + 1],
        right_q: if omega[l - 1] < 0.0 { -1 } else { 1 },
    };
    let mut locked: std::collections::BTreeSet<ContactId> = Default::default();
    let mut t = 0.0;
    let max_events = 200_000usize;
    if let Some(e) = refused {
        traj.outcome = Err(EventError::Drive(e));
        t = t_end;
    }
    while t < t_end {
        let (m, st, x) = match g.states(t, &omega, &modes) {
            Ok(v) => v,
            Err(e) => {
                traj.outcome = Err(e);
                break;
            }
        };
        g.snap(&mut omega, &m, &st);
        if !traj.segments.is_empty() && m.changes_stick(&modes) {
            traj.transitions.push(t);
        }
        if let Some(e) = g.inadmissible(&x, t) {
            traj.outcome = Err(e);
            break;
        }
        g.record_locks(&m, t, &mut locked, &mut traj.locks);
        let piece = Piece::new(&g, t, &omega, &m, &st, &x);
        let t_next = piece.next_event(t_end).max(t).min(t_end);
        let new_omega = piece.omega_at(t_next);
        traj.segments.push(piece.segment(t_next));
        omega = new_omega;
        modes = m;
        if t_next >= t_end {
            break;
        }
        // Contacts whose velocity crossed zero by round-off are set to zero exactly.
        for j in 0..l {
            if modes.plane[j] != 0 && (modes.plane[j] as f64) * (1.0 - omega[j]) <= 1e-12 {
                omega[j] = 1.0;
            }
        }
        t = t_next;
        traj.events += 1;
        if traj.events > max_events {
            traj.outcome = Err(EventError::TooManyEvents {
                limit: max_events,
                time: t,
            });
            break;
        }
    }
    if traj.segments.is_empty() {
        traj.segments.push(Segment {
            t0: 0.0,
            t1: 0.0,
            omega0: omega.clone(),
            a0: vec![0.0; l],
            a1: vec![0.0; l],
            tan0: vec![0.0; l + 1],
            tan1: vec![0.0; l + 1],
        });
    }
    traj
}

impl Integrator {
    /// The last negative normal force or plane reaction of the exact forces `x` at `t` (beyond
    /// `1e-10`), if any.
    fn inadmissible(&self, x: &Affine, t: f64) -> Option<EventError> {
        let (l, ix) = (self.l, Layout { l: self.l });
        let c = self.c_at(t);
        let v = |i: usize| x.x0[i] + c * x.x1[i];
        let mut bad = None;
        for k in 0..=l {
            if v(ix.n(k)) < -1e-10 {
                bad = Some(EventError::Opens {
                    time: t,
                    contact: k,
                    normal: v(ix.n(k)),
                });
            }
        }
        for i in 1..=l {
            if v(ix.r(i)) < -1e-10 {
                bad = Some(EventError::LiftsOff {
                    time: t,
                    cylinder: i,
                    reaction: v(ix.r(i)),
                });
            }
        }
        bad
    }

    /// Notes the first time each contact is stuck.
    fn record_locks(
        &self,
        m: &Modes,
        t: f64,
        locked: &mut std::collections::BTreeSet<ContactId>,
        locks: &mut Vec<(ContactId, f64)>,
    ) {
        for j in 0..self.l {
            if self.mup > 0.0 && m.plane[j] == 0 && locked.insert(ContactId::Plane(j + 1)) {
                locks.push((ContactId::Plane(j + 1), t));
            }
        }
        for k in 0..=self.l {
            if self.mu_k(k) > 0.0 && m.contact[k] == 0 && locked.insert(ContactId::Contact(k)) {
                locks.push((ContactId::Contact(k), t));
            }
        }
    }
}

/// One segment of fixed contact states from `t`: velocities `omega(t') = omega(t) + a0 (t' -
/// t) + a1 integral_t^{t'} C`, and the events that end it.
struct Piece<'a> {
    g: &'a Integrator,
    t: f64,
    omega: &'a [f64],
    m: &'a Modes,
    st: &'a Structure,
    x: &'a Affine,
    a0: Vec<f64>,
    a1: Vec<f64>,
}

impl<'a> Piece<'a> {
    fn new(
        g: &'a Integrator,
        t: f64,
        omega: &'a [f64],
        m: &'a Modes,
        st: &'a Structure,
        x: &'a Affine,
    ) -> Self {
        let ix = Layout { l: g.l };
        let a0 = (1..=g.l).map(|i| x.x0[ix.a(i)]).collect();
        let a1 = (1..=g.l).map(|i| x.x1[ix.a(i)]).collect();
        Piece {
            g,
            t,
            omega,
            m,
            st,
            x,
            a0,
            a1,
        }
    }

    fn varying(&self) -> bool {
        self.g.drive.varying()
    }

    /// The velocities at `tt` (exact for the drive).
    fn omega_at(&self, tt: f64) -> Vec<f64> {
        let g = self.g;
        let i = g.drive.integral(self.t, tt);
        (0..g.l)
            .map(|j| self.omega[j] + self.a0[j] * (tt - self.t) + self.a1[j] * i)
            .collect()
    }

    /// The segment from `t` to `t_next`.
    fn segment(&self, t_next: f64) -> Segment {
        let (l, ix) = (self.g.l, Layout { l: self.g.l });
        Segment {
            t0: self.t,
            t1: t_next,
            omega0: self.omega.to_vec(),
            a0: self.a0.clone(),
            a1: self.a1.clone(),
            tan0: (0..=l).map(|k| self.x.x0[ix.t(k)]).collect(),
            tan1: (0..=l).map(|k| self.x.x1[ix.t(k)]).collect(),
        }
    }

    /// Smallest signed margin of all monitored conditions at `tt` (negative: an event has
    /// passed). Each is positive at the start: `sigma u` of the sliding contacts, and under a
    /// varying drive the normal forces, reactions and the stuck forces' distance to their
    /// cones.
    fn margin(&self, tt: f64) -> f64 {
        let (g, m, omega) = (self.g, self.m, self.omega);
        let (l, ix) = (g.l, Layout { l: g.l });
        let w = self.omega_at(tt);
        let mut worst = f64::INFINITY;
        // Contacts that start this segment at zero velocity (just released) get a slack
        // of 1e-11 so that the start itself is not an event.
        for j in 0..l {
            if g.mup > 0.0 && m.plane[j] != 0 {
                let slack = if (1.0 - omega[j]).abs() <= REST {
                    1e-11
                } else {
                    0.0
                };
                worst = worst.min(m.plane[j] as f64 * (1.0 - w[j]) + slack);
            }
        }
        for k in 0..=l {
            if g.mu_k(k) > 0.0 && m.contact[k] != 0 {
                let slack = if g.u(omega, k).abs() <= REST {
                    1e-11
                } else {
                    0.0
                };
                worst = worst.min(m.contact[k] as f64 * g.u(&w, k) + slack);
            }
        }
        if self.varying() {
            let cc = g.c_at(tt);
            let f = |i: usize| self.x.x0[i] + cc * self.x.x1[i];
            for k in 0..=l {
                worst = worst.min(f(ix.n(k)) + 1e-10);
                let muk = g.mu_k(k);
                if muk > 0.0 && m.contact[k] == 0 && !(k == l && self.st.sat_right) {
                    worst = worst.min(muk * f(ix.n(k)) - f(ix.t(k)).abs() + 1e-10);
                }
            }
            for i in 1..=l {
                worst = worst.min(f(ix.r(i)) + 1e-10);
                if g.mup > 0.0 && m.plane[i - 1] == 0 && !self.st.sat_plane[i - 1] {
                    worst = worst.min(g.mup * f(ix.r(i)) - f(ix.s(i)).abs() + 1e-10);
                }
            }
        }
        worst
    }

    /// The time of the segment's first event, or `t_end`.
    fn next_event(&self, t_end: f64) -> f64 {
        if self.varying() {
            self.bisected_event(t_end)
        } else {
            self.linear_event(t_end)
        }
    }

    /// At constant drive the velocities are linear in time: the exact roots.
    fn linear_event(&self, t_end: f64) -> f64 {
        let (g, m, omega, t) = (self.g, self.m, self.omega, self.t);
        let c = g.c_at(t);
        let acc: Vec<f64> = (0..g.l).map(|j| self.a0[j] + c * self.a1[j]).collect();
        let mut t_next = t_end;
        for j in 0..g.l {
            if g.mup > 0.0 && m.plane[j] != 0 {
                let w0 = 1.0 - omega[j];
                let dw = -acc[j];
                if w0 * (m.plane[j] as f64) > 0.0 && dw * (m.plane[j] as f64) < 0.0 {
                    t_next = t_next.min(t - w0 / dw);
                }
            }
        }
        for k in 0..=g.l {
            if g.mu_k(k) > 0.0 && m.contact[k] != 0 {
                let u0 = g.u(omega, k);
                let du = g.u(&acc, k);
                let s = m.contact[k] as f64;
                if u0 * s > 0.0 && du * s < 0.0 {
                    t_next = t_next.min(t - u0 / du);
                }
            }
        }
        t_next
    }

    /// Under a varying drive: sample the margin ([`Schedule::sample_interval`]), then bisect
    /// its first sign change to round-off.
    fn bisected_event(&self, t_end: f64) -> f64 {
        let t = self.t;
        let h = self.g.drive.sample_interval().min(t_end - t).max(1e-12);
        let start = t + 1e-12 * (1.0 + t.abs());
        let mut lo = start;
        let mut found = false;
        let mut hi = lo;
        while hi < t_end {
            hi = (lo + h).min(t_end);
            if self.margin(hi) < 0.0 {
                found = true;
                break;
            }
            lo = hi;
        }
        if !found {
            return t_end;
        }
        let (mut a, mut b) = (lo, hi);
        for _ in 0..200 {
            let mid = 0.5 * (a + b);
            if mid <= a || mid >= b {
                break;
            }
            if self.margin(mid) < 0.0 {
                b = mid;
            } else {
                a = mid;
            }
        }
        b
    }
}
