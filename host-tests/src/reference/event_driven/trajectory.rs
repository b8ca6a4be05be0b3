//! The exact trajectory: segments of fixed contact states, on which `omega'(t') = omega'(t_0) +
//! a_0 (t' - t_0) + a_1 integral_{t_0}^{t'} C` (units of `v_p / R`, time of `v_p / g`), with
//! the locks, the changes of state and the outcome.

use super::drive::Schedule;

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
    pub(super) drive: Schedule,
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
#[non_exhaustive]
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
    pub(super) fn integral(&self, t0: f64, t: f64) -> f64 {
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
