//! The drive the reference follows, and its exact integrals: `C(t') = C_0 + A cos(w t')`
//! (`integral C = C_0 (t - t_0) + (A / w) (sin w t - sin w t_0)`, units of `m g` and `v_p / g`),
//! or the fluctuating drive, piecewise linear between its knots.

use crate::run::{Drive, Scene};

/// The drive the solution follows: `C0 + A cos(w t')` (constant for `A = 0`), or the
/// fluctuating drive, piecewise linear between its knots.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Schedule {
    Cosine { c0: f64, amp: f64, w: f64 },
    Random(rollchain::Fluctuating<f64>),
}

impl Schedule {
    /// The scene's drive, or the parameter the kernel refuses.
    pub(super) fn of(scene: &Scene) -> Result<Self, rollchain::ParamError> {
        Ok(match (scene.drive, scene.drive.schedule()?) {
            (_, rollchain::Schedule::Random(r)) => Schedule::Random(r),
            (
                Drive::Cosine {
                    mean,
                    amplitude,
                    angular_frequency,
                },
                _,
            ) => Schedule::Cosine {
                c0: mean,
                amp: amplitude,
                w: angular_frequency,
            },
            (d, _) => Schedule::Cosine {
                c0: d.mean(),
                amp: 0.0,
                w: 0.0,
            },
        })
    }
    /// `C(t)`.
    pub(super) fn at(&self, t: f64) -> f64 {
        match *self {
            Schedule::Cosine { c0, amp, w } => c0 + amp * (w * t).cos(),
            Schedule::Random(r) => rollchain::Compression::at(&r, t),
        }
    }
    /// `integral_{t0}^{t} C`, exact.
    pub(super) fn integral(&self, t0: f64, t: f64) -> f64 {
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
    pub(super) fn double_integral(&self, t0: f64, t: f64) -> f64 {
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
    pub(super) fn varying(&self) -> bool {
        match *self {
            Schedule::Cosine { amp, w, .. } => amp != 0.0 && w != 0.0,
            Schedule::Random(r) => r.sigma() > 0.0,
        }
    }
    /// The sampling interval of the event search under a varying drive: 1/200 of the cosine's
    /// period, 1/16 of the random drive's knot spacing.
    pub(super) fn sample_interval(&self) -> f64 {
        match *self {
            Schedule::Cosine { w, .. } => std::f64::consts::TAU / w / 200.0,
            Schedule::Random(r) => r.knot_spacing() / 16.0,
        }
    }
}

pub(super) fn drive_integral(c0: f64, amp: f64, w: f64, t0: f64, t: f64) -> f64 {
    if amp == 0.0 {
        c0 * (t - t0)
    } else if w == 0.0 {
        (c0 + amp) * (t - t0)
    } else {
        // sin(w t) - sin(w t0) = 2 cos(w (t + t0) / 2) sin(w (t - t0) / 2)
        c0 * (t - t0) + amp / w * 2.0 * (w * (t + t0) / 2.0).cos() * (w * (t - t0) / 2.0).sin()
    }
}
