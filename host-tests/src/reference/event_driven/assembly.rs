//! The dense problem of one set of contact states: the `5 L + 2` unknowns (`N_0..N_L`,
//! `T_0..T_L`, `R_i`, `S_i`, `a_i`, forces in units of `m g`, accelerations of `g / R`) of
//! Eqs. (8)-(10) with the control and one law per contact, assembled and solved by Gaussian
//! elimination with partial pivoting, affine in the compression `C`.

use super::drive::Schedule;
use rollchain::Control;

/// Contact states: sliding sign or 0 (stuck), and saturation signs.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Modes {
    pub(super) plane: Vec<i8>,
    pub(super) plane_q: Vec<i8>,
    pub(super) contact: Vec<i8>,
    pub(super) right_q: i8,
}

impl Modes {
    /// Whether some contact is stuck in one of `self`, `before` and sliding in the other.
    pub(super) fn changes_stick(&self, before: &Modes) -> bool {
        let flip = |a: &[i8], b: &[i8]| a.iter().zip(b).any(|(x, y)| (*x == 0) != (*y == 0));
        flip(&self.plane, &before.plane) || flip(&self.contact, &before.contact)
    }
}

/// Solution of the dense system, affine in `C`.
pub(super) struct Affine {
    pub(super) x0: Vec<f64>,
    pub(super) x1: Vec<f64>,
}

pub(super) struct Layout {
    pub(super) l: usize,
}

impl Layout {
    pub(super) fn n(&self, k: usize) -> usize {
        k
    }
    pub(super) fn t(&self, k: usize) -> usize {
        self.l + 1 + k
    }
    pub(super) fn r(&self, i: usize) -> usize {
        2 * (self.l + 1) + (i - 1)
    }
    pub(super) fn s(&self, i: usize) -> usize {
        2 * (self.l + 1) + self.l + (i - 1)
    }
    pub(super) fn a(&self, i: usize) -> usize {
        2 * (self.l + 1) + 2 * self.l + (i - 1)
    }
    pub(super) fn size(&self) -> usize {
        5 * self.l + 2
    }
}

/// The event-driven integrator of one scene.
pub(super) struct Integrator {
    pub(super) l: usize,
    pub(super) mu: f64,
    pub(super) mup: f64,
    pub(super) muw: f64,
    pub(super) control: Control,
    pub(super) drive: Schedule,
}

/// Clusters and grounds of a set of states (left to right, as the kernel).
pub(super) struct Structure {
    /// First cylinder (0-based) of each cylinder's cluster.
    pub(super) cluster: Vec<usize>,
    /// Plane contact `j` is a redundant (saturated) ground.
    pub(super) sat_plane: Vec<bool>,
    /// The right wall is a redundant ground.
    pub(super) sat_right: bool,
}

impl Integrator {
    pub(super) fn mu_k(&self, k: usize) -> f64 {
        if k == 0 || k == self.l {
            self.muw
        } else {
            self.mu
        }
    }
    pub(super) fn c_at(&self, t: f64) -> f64 {
        self.drive.at(t)
    }
    /// Relative velocity of contact `k` from per-cylinder values (walls do not move).
    pub(super) fn u(&self, v: &[f64], k: usize) -> f64 {
        let l = self.l;
        if k == 0 {
            v[0]
        } else if k == l {
            v[l - 1]
        } else {
            v[k - 1] + v[k]
        }
    }

    pub(super) fn structure(&self, m: &Modes) -> Structure {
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
    pub(super) fn solve(&self, m: &Modes, st: &Structure) -> Option<Affine> {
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
        let x = crate::reference::dense_solve::gauss(a, b, |p| p.abs() < 1e-13)?;
        Some(Affine {
            x0: x.iter().map(|v| v[0]).collect(),
            x1: x.iter().map(|v| v[1]).collect(),
        })
    }
}
