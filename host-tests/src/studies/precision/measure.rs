//! One run against the exact reference: the error `|omega' - omega'_exact|` (units of
//! `v_p / R`) at every step, the first lock of every contact the reference locks, and the run
//! time of the stepping loop alone (median of repeats, seconds).

// Index loops over the chain read like the equations (i-1, i, i+1); NaN-catching
// negated comparisons are deliberate.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use super::problems::{problems, steppers, time_steps, Problem};
use crate::reference::event_driven;
use crate::reference::event_driven::{ContactId, Trajectory};
use crate::run::{build, Scene, StepperChoice};
use std::time::Instant;

/// The figures of one run.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Measurement {
    /// Scene name.
    pub scene: String,
    /// Stepper name.
    pub stepper: String,
    /// Time step.
    pub dt: f64,
    /// Steps.
    pub steps: u64,
    /// Median run time of the stepping loop (s).
    pub run_time: f64,
    /// Repeats behind the median.
    pub repeats: usize,
    /// Max over cylinders and steps of the error.
    pub err_max: f64,
    /// Time average of the max over cylinders.
    pub err_mean: f64,
    /// Largest lock-time error (infinite when a contact never locks in the run).
    pub lock_err: f64,
    /// Max over cylinders of the error at the end.
    pub end_err: f64,
    /// "ok" or the error that stopped the run.
    pub status: String,
}

/// Relative velocity of contact `id` (plane: `1 - omega'`).
pub(super) fn contact_velocity(w: &[f64], id: ContactId) -> f64 {
    let l = w.len();
    match id {
        ContactId::Plane(i) => 1.0 - w[i - 1],
        ContactId::Contact(0) => w[0],
        ContactId::Contact(k) if k == l => w[l - 1],
        ContactId::Contact(k) => w[k - 1] + w[k],
    }
}

/// Runs `scene` with `stepper` at `dt` against the reference `exact`.
pub fn measure(
    ps: &Problem,
    exact: &Trajectory,
    stepper: StepperChoice,
    dt: f64,
    time_budget: f64,
) -> Measurement {
    // The run covers round(t_end / dt) steps, which may end up to dt / 2 past t_end: the
    // reference is integrated beyond t_end by the largest step (see `report`).
    let steps = (ps.t_end / dt).round() as u64;
    let t_end = steps as f64 * dt;
    let mut scene = ps.scene.clone().with_stepper(stepper);
    scene.dt = dt;
    scene.steps = steps;
    let mut m = Measurement {
        scene: ps.name.to_string(),
        stepper: stepper.name().to_string(),
        dt,
        steps,
        run_time: f64::NAN,
        repeats: 0,
        err_max: f64::NAN,
        err_mean: f64::NAN,
        lock_err: f64::NAN,
        end_err: f64::NAN,
        status: "ok".into(),
    };
    // Errors, with lock detection.
    let mut chain = match build(&scene) {
        Ok(c) => c,
        Err(e) => {
            m.status = e.to_string();
            return m;
        }
    };
    let mut watch = LockWatch::new(&exact.locks, chain.omega(), stepper);
    let (mut emax, mut esum) = (0.0f64, 0.0f64);
    let mut end_err = 0.0;
    for n in 1..=steps {
        if let Err(e) = chain.step(None) {
            m.status = e.to_string();
            return m;
        }
        let t = n as f64 * dt;
        let w = chain.omega();
        let we = exact.omega_at(t);
        let e = w
            .iter()
            .zip(&we)
            .fold(0.0f64, |s, (a, b)| s.max((a - b).abs()));
        emax = emax.max(e);
        esum += e;
        end_err = e;
        watch.observe(w, t, dt);
    }
    m.err_max = emax;
    m.err_mean = if steps > 0 { esum / steps as f64 } else { 0.0 };
    m.end_err = end_err;
    m.lock_err = watch.lock_err(&exact.locks, t_end.min(exact.end()));
    (m.repeats, m.run_time) = run_time(&scene, steps, time_budget);
    m
}

/// The first lock of every contact that the reference locks (`locks`: the contact and the
/// reference's instant), as the stepper shows it: the first zero crossing of the contact's
/// relative velocity (or, for a regularised law, which never locks exactly, its entry into the
/// band `|v_rel| <= eps`), placed within the step by the last step's slope.
struct LockWatch {
    band: f64,
    ids: Vec<ContactId>,
    first_lock: Vec<Option<f64>>,
    slope: Vec<f64>,
    prev_u: Vec<f64>,
    /// A contact is watched for its first lock once it has moved (|v_rel| above the band);
    /// locks at t' = 0 are initial states, not events, and are left out.
    armed: Vec<bool>,
}

impl LockWatch {
    fn new(locks: &[(ContactId, f64)], omega: &[f64], stepper: StepperChoice) -> Self {
        let band = match stepper {
            StepperChoice::Regularized { epsilon, .. }
            | StepperChoice::RegularizedImplicit { epsilon, .. } => epsilon,
            _ => 0.0,
        };
        let ids: Vec<ContactId> = locks.iter().map(|(id, _)| *id).collect();
        let prev_u: Vec<f64> = ids.iter().map(|id| contact_velocity(omega, *id)).collect();
        LockWatch {
            band,
            first_lock: vec![None; ids.len()],
            slope: vec![0.0; ids.len()],
            armed: prev_u.iter().map(|u| u.abs() > band).collect(),
            prev_u,
            ids,
        }
    }

    /// The velocities `w` at `t`, the end of a step of `dt`.
    fn observe(&mut self, w: &[f64], t: f64, dt: f64) {
        let band = self.band;
        for (k, id) in self.ids.iter().enumerate() {
            if self.first_lock[k].is_some() {
                continue;
            }
            let u = contact_velocity(w, *id);
            let u0 = self.prev_u[k];
            if !self.armed[k] {
                self.armed[k] = u.abs() > band;
                self.slope[k] = (u - u0) / dt;
                self.prev_u[k] = u;
                continue;
            }
            if u.abs() <= band || (u0 != 0.0 && u.signum() != u0.signum()) {
                // Within the step where it locks: where the last step's slope reaches the
                // band (a stuck end state says nothing about where in the step it stuck),
                // else the linear interpolation of the crossing.
                let reach = if u.abs() <= band && self.slope[k] * u0 < 0.0 {
                    ((u0.abs() - band) / self.slope[k].abs()).clamp(0.0, dt)
                } else if u0 != u {
                    (dt * (u0.abs() - band) / (u0 - u).abs()).clamp(0.0, dt)
                } else {
                    dt
                };
                self.first_lock[k] = Some(t - dt + reach);
            }
            self.slope[k] = (u - u0) / dt;
            self.prev_u[k] = u;
        }
    }

    /// The largest error of the first lock times of the reference's locks after `t' = 0` and
    /// up to `until` (infinite for a contact that never locked in the run).
    fn lock_err(&self, locks: &[(ContactId, f64)], until: f64) -> f64 {
        locks
            .iter()
            .zip(&self.first_lock)
            .filter(|((_, te), _)| *te > 0.0 && *te <= until)
            .map(|((_, te), ts)| ts.map_or(f64::INFINITY, |ts| (ts - te).abs()))
            .fold(0.0, f64::max)
    }
}

/// Run time of the stepping loop of `steps` steps of `scene` alone (seconds): the median of
/// repeats (at most five, fewer once `time_budget` seconds are spent), and their number.
fn run_time(scene: &Scene, steps: u64, time_budget: f64) -> (usize, f64) {
    let mut times = Vec::new();
    loop {
        let mut chain = build(scene).expect("built above");
        let start = Instant::now();
        for _ in 0..steps {
            if chain.step(None).is_err() {
                break;
            }
        }
        times.push(start.elapsed().as_secs_f64());
        let spent: f64 = times.iter().sum();
        if times.len() >= 5 || spent > time_budget {
            break;
        }
    }
    times.sort_by(f64::total_cmp);
    (times.len(), times[times.len() / 2])
}

/// How many runs [`report`] makes (for a progress bar).
pub fn run_count(quick: bool, eps: f64) -> usize {
    problems().len() * steppers(eps).len() * time_steps(quick).len()
}

/// The whole report: measurements of every scene, stepper and time step.
pub fn report(quick: bool, eps: f64, mut progress: impl FnMut(&str)) -> Vec<Measurement> {
    let mut out = Vec::new();
    let budget = if quick { 0.2 } else { 2.0 };
    let dt_max = time_steps(quick).into_iter().fold(0.0, f64::max);
    for ps in problems() {
        let exact = event_driven::integrate(&ps.scene, ps.t_end + dt_max);
        progress(&format!(
            "{}: exact reference, {} events, {}",
            ps.name,
            exact.events,
            match &exact.outcome {
                Ok(()) => "admissible throughout".to_string(),
                Err(e) => e.to_string(),
            }
        ));
        for st in steppers(eps) {
            for &dt in &time_steps(quick) {
                let m = measure(&ps, &exact, st, dt, budget);
                progress(&format!(
                    "  {} dt {dt:e}: err_mean {:.3e} in {:.3e} s ({})",
                    m.stepper, m.err_mean, m.run_time, m.status
                ));
                out.push(m);
            }
        }
    }
    out
}
