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

mod assembly;
mod drive;
mod events;
mod states;
mod trajectory;

use crate::run::Scene;
use assembly::{Integrator, Modes};
use drive::Schedule;
use events::Piece;
pub use trajectory::{ContactId, EventError, Segment, Trajectory, REST};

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
