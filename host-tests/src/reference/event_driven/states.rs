//! The contact states at an event, found at the acceleration level: moving contacts slide with
//! the sign of their relative velocity, contacts at rest start stuck, and the iteration releases
//! a stuck contact whose force leaves its cone and re-sticks one that would accelerate against
//! its sliding direction; hyperstatic clusters by the kernel's selection rule.

use super::assembly::{Affine, Integrator, Layout, Modes, Structure};
use super::trajectory::{ContactId, EventError, REST};

/// The contacts whose state the velocities fix at an event: those that move.
struct Moving {
    plane: Vec<bool>,
    contact: Vec<bool>,
}

/// One pass of the iteration: the next states, whether they differ, the clusters with a
/// stuck contact outside its cone (by first cylinder), and the contacts to release.
struct Pass {
    next: Modes,
    changed: bool,
    violated: Vec<bool>,
    release: Vec<ContactId>,
}

impl Integrator {
    /// Consistent states at `(t, omega)` starting from `prev` (for the saturation memory).
    pub(super) fn states(
        &self,
        t: f64,
        omega: &[f64],
        prev: &Modes,
    ) -> Result<(Modes, Structure, Affine), EventError> {
        let l = self.l;
        let c = self.c_at(t);
        let (mut m, moving) = self.start(omega, prev);
        let mut flipped = vec![false; l];
        for _ in 0..(20 + 6 * l) {
            let st = self.structure(&m);
            let x = self
                .solve(&m, &st)
                .ok_or(EventError::Singular { time: t })?;
            let mut pass = self.classify(&m, &st, &x, c, &moving);
            self.release_or_flip(&mut pass, &st, &x, c, &mut flipped);
            if !pass.changed {
                return Ok((m, st, x));
            }
            m = pass.next;
        }
        Err(EventError::NoConsistentStates { time: t })
    }

    /// The first guess from `prev`: contacts that move at `omega` (beyond [`REST`]) slide with
    /// the sign of their velocity and are fixed so; those at rest stick (a stuck right wall or
    /// plane contact keeps the sign it slid with as its saturation sign).
    fn start(&self, omega: &[f64], prev: &Modes) -> (Modes, Moving) {
        let l = self.l;
        let tz = REST;
        let mut m = prev.clone();
        let mut moving = Moving {
            plane: vec![false; l],
            contact: vec![false; l + 1],
        };
        for j in 0..l {
            let w = 1.0 - omega[j];
            if w.abs() > tz {
                m.plane[j] = if w > 0.0 { 1 } else { -1 };
                moving.plane[j] = true;
            } else if prev.plane[j] != 0 {
                m.plane_q[j] = prev.plane[j];
                m.plane[j] = 0;
            }
        }
        for k in 0..=l {
            let u = self.u(omega, k);
            if u.abs() > tz {
                m.contact[k] = if u > 0.0 { 1 } else { -1 };
                moving.contact[k] = true;
            } else if prev.contact[k] != 0 {
                if k == l {
                    m.right_q = prev.contact[k];
                }
                m.contact[k] = 0;
            }
        }
        (m, moving)
    }

    /// One pass over the solution `x` of the states `m` at compression `c`: a sliding contact
    /// at rest that would accelerate against its sliding direction sticks, a redundant ground
    /// that accelerates slides, and a stuck contact whose force leaves its cone is marked for
    /// release (with its cluster as violated).
    fn classify(&self, m: &Modes, st: &Structure, x: &Affine, c: f64, moving: &Moving) -> Pass {
        let l = self.l;
        let ix = Layout { l };
        let v = |i: usize| x.x0[i] + c * x.x1[i];
        let acc: Vec<f64> = (1..=l).map(|i| v(ix.a(i))).collect();
        let amax = acc.iter().fold(1.0f64, |s, a| s.max(a.abs()));
        let tol_a = 1e-10 * amax;
        let mut pass = Pass {
            next: m.clone(),
            changed: false,
            violated: vec![false; l],
            release: Vec::new(),
        };
        for j in 0..l {
            if self.mup == 0.0 || moving.plane[j] {
                continue;
            }
            let dw = -acc[j];
            if m.plane[j] != 0 {
                if (m.plane[j] as f64) * dw < -tol_a {
                    pass.next.plane[j] = 0;
                    pass.next.plane_q[j] = m.plane[j];
                    pass.changed = true;
                }
            } else if st.sat_plane[j] {
                if dw.abs() > tol_a {
                    pass.next.plane[j] = if dw > 0.0 { 1 } else { -1 };
                    pass.changed = true;
                }
            } else {
                let s = v(ix.s(i1(j)));
                let r = v(ix.r(i1(j)));
                if s.abs() > self.mup * r + 1e-10 * (1.0 + r.abs()) {
                    pass.violated[st.cluster[j]] = true;
                    pass.release.push(ContactId::Plane(j + 1));
                }
            }
        }
        for k in 0..=l {
            let muk = self.mu_k(k);
            if muk == 0.0 || moving.contact[k] {
                continue;
            }
            let du = self.u(&acc, k);
            let sat = k == l && st.sat_right;
            if m.contact[k] != 0 {
                if (m.contact[k] as f64) * du < -tol_a {
                    pass.next.contact[k] = 0;
                    if k == l {
                        pass.next.right_q = m.contact[k];
                    }
                    pass.changed = true;
                }
            } else if sat {
                if du.abs() > tol_a {
                    pass.next.contact[k] = if du > 0.0 { 1 } else { -1 };
                    pass.changed = true;
                }
            } else {
                let tk = v(ix.t(k));
                let nk = v(ix.n(k));
                if tk.abs() > muk * nk + 1e-10 * (1.0 + nk.abs()) {
                    let j = if k == 0 { 0 } else { k - 1 };
                    pass.violated[st.cluster[j]] = true;
                    pass.release.push(ContactId::Contact(k));
                }
            }
        }
        pass
    }

    /// The saturation signs of a violated hyperstatic cluster flipped once (`flipped` remembers
    /// which were), else the pass's releases: a contact slides against its force.
    fn release_or_flip(
        &self,
        pass: &mut Pass,
        st: &Structure,
        x: &Affine,
        c: f64,
        flipped: &mut [bool],
    ) {
        let l = self.l;
        let ix = Layout { l };
        let v = |i: usize| x.x0[i] + c * x.x1[i];
        let has_sat = |a0: usize| {
            (a0..l)
                .take_while(|&j| st.cluster[j] == a0)
                .any(|j| st.sat_plane[j] || (j == l - 1 && st.sat_right))
        };
        let mut flip_now = vec![false; l];
        for a0 in 0..l {
            if pass.violated[a0] && has_sat(a0) && !flipped[a0] {
                flip_now[a0] = true;
            }
        }
        let next = &mut pass.next;
        for id in std::mem::take(&mut pass.release) {
            let j = match id {
                ContactId::Plane(i) => i - 1,
                ContactId::Contact(k) => k.saturating_sub(1),
            };
            if flip_now[st.cluster[j]] {
                continue;
            }
            pass.changed = true;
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
                pass.changed = true;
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
    }

    /// Exact velocities on locked clusters (+-1 from a stuck plane contact, 0 from a stuck
    /// wall, alternating along the cluster).
    pub(super) fn snap(&self, omega: &mut [f64], m: &Modes, st: &Structure) {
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

pub(super) fn i1(j: usize) -> usize {
    j + 1
}
