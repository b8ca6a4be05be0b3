//! Every round-off tolerance of the tests in one reviewed list, each with its derivation (as
//! libm's test crate keeps its precisions). `eps` is the float's machine epsilon (`f64` unless
//! an argument says otherwise); forces scale with `1 + C` (C the compression, units of m g),
//! so a force's rounding is a multiple of `eps (1 + C)`. Each figure is an upper bound that the
//! tests measure well inside (their docs give the measured value where it was looked at); none
//! has been widened to make a test pass.

use rollchain_host::run::Scene;

const EPS: f64 = f64::EPSILON;

/// One rounded operation on values of size `scale`, and the rounding of its inputs: 4 ulps.
/// (`N_1 = C_left - 1 + ...` of a short chain; `dt`'s stability bound `eps / max row`.)
pub fn one_operation(scale: f64) -> f64 {
    4.0 * EPS * scale
}

/// A sum of a few forces of size `scale`, each rounded once, and its own roundings: 8 ulps.
/// (`N_0 + N_L = C`; `(omega_{n+1} - omega_n) / dt` of an exact step, `scale = 1 / dt`.)
pub fn short_sum(scale: f64) -> f64 {
    8.0 * EPS * scale
}

/// A closed form of a force or acceleration against the kernel's solve at one state: the
/// closed form is a few operations on `O(1 + C)` terms, the solve backward stable with
/// factors of size one: 16 ulps of `1 + C`.
pub fn closed_form(c: f64) -> f64 {
    16.0 * EPS * (1.0 + c)
}

/// One force solve against an independent solve of the same system (the dense elimination,
/// or the event-driven solution's segment solve): both backward stable, each entry a sum of
/// `O(L)` terms whose factors stay below one in magnitude: 64 ulps of `1 + C`.
pub fn force_solve(c: f64) -> f64 {
    64.0 * EPS * (1.0 + c)
}

/// [`force_solve`] over an `L`-cylinder chain with forces of size `scale`, for random states
/// whose factors are not bounded by one: `64 L eps scale` (one rounding per cylinder and
/// recurrence step).
pub fn force_solve_chain(l: usize, scale: f64) -> f64 {
    64.0 * l as f64 * EPS * scale
}

/// Eq. (18)'s forces along a counter-rotating array of `L` cylinders: the recurrence (16)
/// amplifies a rounding by at most `alpha` per contact, so [`force_solve`] times `L alpha^L`.
pub fn counter_rotating_forces(c: f64, alpha: f64, l: usize) -> f64 {
    force_solve(c) * alpha.powi(l as i32) * l as f64
}

/// `n` explicit steps of an `L`-cylinder chain in precision `eps`: a few roundings per step
/// and cylinder, each carried forward unamplified (the update is a contraction or a rigid
/// shift for the scenes tested): `64 (n + 1) L eps`.
pub fn steps(n: u64, l: usize, eps: f64) -> f64 {
    64.0 * (n as f64 + 1.0) * l as f64 * eps
}

/// `n` steps of one cylinder at a constant acceleration: one multiply-add per step, so at most
/// 8 ulps (velocities of size one) per step: `8 (n + 1) eps`.
pub fn one_cylinder_steps(n: u64) -> f64 {
    8.0 * (n as f64 + 1.0) * EPS
}

/// The trapezoid angle after `n` steps of velocities of size one, uncompensated part: each
/// step adds one rounding of the increment and one of the sum, `4 n eps`.
pub fn trapezoid_angle(n: u64) -> f64 {
    4.0 * n as f64 * EPS
}

/// A compensated (Neumaier) sum of `t / dt` increments to `t`: two roundings of the result,
/// whatever the count, `2 eps t`.
pub fn compensated_angle(t: f64) -> f64 {
    2.0 * EPS * t
}

/// An angle whose first `steps` increments carry one rounding each (a spin-up, whose
/// increments are not all representable) and the rest none: `steps eps t`.
pub fn rounded_increments(steps: f64, t: f64) -> f64 {
    steps * EPS * t
}

/// The event-driven reference snaps a velocity within `event_driven::REST = 1e-12` of rest:
/// each of `L` cylinders may carry that offset, and an offset in a velocity that sets a force
/// grows at most at the largest acceleration `a_max` over `t_end`: `REST L (1 + t_end a_max)`.
pub fn rest_snap(l: usize, t_end: f64, a_max: f64) -> f64 {
    rollchain_host::reference::event_driven::REST * l as f64 * (1.0 + t_end * a_max)
}

// Allowances beyond round-off: the sign ansatz's chatter and the implicit stepper's
// releases located to the step.

/// Bound on `|d omega'/d t'|` for any sign pattern at compression `c` (total or left):
/// `|a_i| = 2 |T_{i-1} + T_i + S_i| <= 2 (mu_l N_{i-1} + mu_r N_i + mu' R_i)` with
/// `N <= n_max`, `R <= 1 + 2 mu_max n_max`. `n_max` is the largest normal force seen.
pub fn accel_bound(scene: &Scene, n_max: f64) -> f64 {
    let m = scene.mu.max(scene.mu_wall);
    2.0 * (2.0 * m * n_max + scene.mu_plane * (1.0 + 2.0 * m * n_max))
}

/// Chatter amplitude of the sign ansatz: one step of the largest acceleration, `dt a_max`.
/// A single stuck contact's relative velocity, or a lone rolling cylinder's `omega' - 1`,
/// stays within it once reached (each step moves at most that far past the fixed point and is
/// then pushed back); along a stuck cluster of k contacts the deviations add up to k bands.
pub fn chatter(scene: &Scene, n_max: f64) -> f64 {
    scene.dt * accel_bound(scene, n_max)
}

/// What the contact transitions (releases and captures) of the exact reference cost the
/// implicit stepper, which locates them to its step, under the drive
/// `C(t') = C + A cos(w t')`. Between events the step is exact for the step-mean compression
/// (the accelerations are affine in `C`, `a = a0 + C a1`, and the mean is exact). A stuck
/// force leaves its cone at `t_r`; the stepper releases it from the start `t_s` of the step
/// whose step-mean force (the force at the step's midpoint, to `O(dt^2)`) is outside the cone,
/// so `|t_s - t_r| <= dt / 2`. The acceleration of the new state differs from the stepper's by
/// `|a1| |C'| |t - t_r|` over that half step, so one release costs at most
/// `|a1| |C'| dt^2 / 8` of velocity, with `a1` the exact reference's slope in the segment that
/// the transition opens and `|C'| <= A w (|sin(w t_r)| + w dt)` over the step. A capture is located inside the step for
/// the step-mean drive, so its time, and the velocities, are off by the same order. Second
/// order, `K dt^2` per transition. A drive taken at the wrong time level (`C(t + dt)` for the
/// step mean) costs as much at every step instead, `t / dt` times as much.
pub fn release_allowance(
    scene: &Scene,
    reference: &rollchain_host::reference::event_driven::Trajectory,
) -> f64 {
    let (amp, w) = match scene.drive {
        rollchain_host::run::Drive::Cosine {
            amplitude,
            angular_frequency,
            ..
        } => (amplitude, angular_frequency),
        _ => (0.0, 0.0),
    };
    let dt = scene.dt;
    reference
        .transitions
        .iter()
        .map(|&t| {
            let k = reference.segments.partition_point(|s| s.t0 < t);
            let slope = reference
                .segments
                .get(k)
                .map_or(0.0, |s| s.a1.iter().fold(0.0f64, |m, a| m.max(a.abs())));
            let rate = amp * w * ((w * t).sin().abs() + w * dt);
            0.125 * slope * rate * dt * dt
        })
        .sum()
}
