//! The event search on a segment of fixed states: a sliding contact's relative velocity reaching
//! zero (linear in `t'` at constant drive: exact; otherwise sampled and bisected to round-off),
//! a stuck contact's force leaving its cone, a normal force or reaction reaching zero.

use super::assembly::{Affine, Integrator, Layout, Modes, Structure};
use super::trajectory::{ContactId, EventError, Segment, REST};

impl Integrator {
    /// The last negative normal force or plane reaction of the exact forces `x` at `t` (beyond
    /// `1e-10`), if any.
    pub(super) fn inadmissible(&self, x: &Affine, t: f64) -> Option<EventError> {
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
    pub(super) fn record_locks(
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
pub(super) struct Piece<'a> {
    pub(super) g: &'a Integrator,
    pub(super) t: f64,
    pub(super) omega: &'a [f64],
    pub(super) m: &'a Modes,
    pub(super) st: &'a Structure,
    pub(super) x: &'a Affine,
    pub(super) a0: Vec<f64>,
    pub(super) a1: Vec<f64>,
}

impl<'a> Piece<'a> {
    pub(super) fn new(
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

    pub(super) fn varying(&self) -> bool {
        self.g.drive.varying()
    }

    /// The velocities at `tt` (exact for the drive).
    pub(super) fn omega_at(&self, tt: f64) -> Vec<f64> {
        let g = self.g;
        let i = g.drive.integral(self.t, tt);
        (0..g.l)
            .map(|j| self.omega[j] + self.a0[j] * (tt - self.t) + self.a1[j] * i)
            .collect()
    }

    /// The segment from `t` to `t_next`.
    pub(super) fn segment(&self, t_next: f64) -> Segment {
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
    pub(super) fn margin(&self, tt: f64) -> f64 {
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
    pub(super) fn next_event(&self, t_end: f64) -> f64 {
        if self.varying() {
            self.bisected_event(t_end)
        } else {
            self.linear_event(t_end)
        }
    }

    /// At constant drive the velocities are linear in time: the exact roots.
    pub(super) fn linear_event(&self, t_end: f64) -> f64 {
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
    pub(super) fn bisected_event(&self, t_end: f64) -> f64 {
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
