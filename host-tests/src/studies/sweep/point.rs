//! One point of a sweep: from rest to the steady state (or `t'_end`) with the stick-capturing
//! stepper.
//!
//! * Steady state: every cylinder rolls on the plane, `omega'_i = +-1` exactly (the stepper
//!   captures the stick), and a step leaves every `omega'_i` unchanged. With a constant
//!   drive this is a fixed point of the step, so the run stops there.
//! * `T'_trans`: the time `t'` from which `omega'` stays at that steady value, to within one
//!   step `dt'` (the first sample at which every cylinder rolls for good).
//! * `L_1`: the length of phase I in the steady pattern, the number of leading cylinders
//!   rolling with the plane (`omega' = +1`), as Sec. IV reads a pattern (phase III starts
//!   with `-1`). Fig. 7 at `N_0 + N_L = 1.4`: `++-+`, `L_1 = 2` ("the first two cylinders
//!   roll on the plane"), while its transient phase I has one cylinder (`docs/errata.md`, E1).
//! * A random drive has no steady state: each realisation runs to `t'_end`, and from
//!   `t'_end / 10` on every step counts towards the time fraction `p(L_1)` of its
//!   instantaneous `L_1`, the leading cylinders with `omega' > ROLLING` (0.9) (the pattern's
//!   threshold); `L_1` is then the most frequent one.
//! * `N_0`: at the steady state (the force the last step imposed), or its mean over the
//!   counted steps.

use super::{Param, Spec};
use crate::run::record::{pattern_of, RunError, ROLLING};
use crate::run::{build, DynForces};
use std::collections::BTreeMap;

/// What one point records.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// `+`, `-` (or `?`) per cylinder: the steady pattern, the mean over the last 10 % of a
    /// run that did not settle, or the sign of the mean over the counted steps of a random
    /// drive.
    pub pattern: String,
    /// `L_1` (none for a constant drive that did not settle by `t'_end`).
    pub l1: Option<usize>,
    /// `T'_trans` (constant drive that settled only).
    pub t_trans: Option<f64>,
    /// `N_0` (m g).
    pub n_left: f64,
    /// Time the run stopped (the last realisation's).
    pub t_end: f64,
    /// `p(L_1)`, `L_1 = 0 ..= L` (random drive only).
    pub fractions: Option<Vec<f64>>,
}

/// Runs point `at` of `spec`.
pub fn run(spec: &Spec, at: &BTreeMap<Param, f64>) -> Result<Outcome, RunError> {
    if spec.random() {
        random(spec, at)
    } else {
        settle(spec, at)
    }
}

/// Leading `omega' > ROLLING`: the instantaneous `L_1`.
fn leading_rolling(omega: &[f64]) -> usize {
    omega.iter().take_while(|&&w| w > ROLLING).count()
}

/// A constant drive, from rest until the steady state or `t'_end`.
fn settle(spec: &Spec, at: &BTreeMap<Param, f64>) -> Result<Outcome, RunError> {
    let scene = spec.scene(at, 0);
    let mut chain = build(&scene)?;
    let l = scene.cylinders;
    let mut previous = chain.omega().to_vec();
    let mut since = chain.time();
    let tail_from = scene.steps - (scene.steps / 10).max(1).min(scene.steps);
    let mut tail = vec![0.0; l];
    for n in 1..=scene.steps {
        chain.step(None)?;
        let w = chain.omega();
        if w != previous.as_slice() {
            since = chain.time();
            previous.copy_from_slice(w);
        } else if w.iter().all(|x| x.abs() == 1.0) {
            // a fixed point: one more step reports the forces it imposes
            let mut f = DynForces::default();
            chain.step(Some(&mut f))?;
            let pattern = pattern_of(chain.omega());
            return Ok(Outcome {
                l1: Some(pattern.chars().take_while(|&c| c == '+').count()),
                pattern,
                t_trans: Some(since),
                n_left: f.normal[0],
                t_end: chain.time(),
                fractions: None,
            });
        }
        if n > tail_from {
            tail.iter_mut()
                .zip(chain.omega())
                .for_each(|(s, w)| *s += w);
        }
    }
    let count = (scene.steps - tail_from).max(1) as f64;
    let mean: Vec<f64> = tail.iter().map(|s| s / count).collect();
    Ok(Outcome {
        pattern: pattern_of(&mean),
        l1: None,
        t_trans: None,
        n_left: chain.forces()?.normal[0],
        t_end: chain.time(),
        fractions: None,
    })
}

/// A random drive: `spec.realisations` runs to `t'_end`, pooled.
fn random(spec: &Spec, at: &BTreeMap<Param, f64>) -> Result<Outcome, RunError> {
    let l = spec.cylinders;
    let mut counts = vec![0u64; l + 1];
    let mut sum = vec![0.0; l];
    let (mut n_left, mut counted, mut t_end) = (0.0, 0u64, 0.0);
    let mut f = DynForces::default();
    for seed in 0..u64::from(spec.realisations) {
        let scene = spec.scene(at, seed);
        let mut chain = build(&scene)?;
        let from = scene.steps / 10;
        for n in 1..=scene.steps {
            if n <= from {
                chain.step(None)?;
                continue;
            }
            chain.step(Some(&mut f))?;
            let w = chain.omega();
            counts[leading_rolling(w)] += 1;
            sum.iter_mut().zip(w).for_each(|(s, x)| *s += x);
            n_left += f.normal[0];
            counted += 1;
        }
        t_end = chain.time();
    }
    let total = counted.max(1) as f64;
    let fractions: Vec<f64> = counts.iter().map(|&c| c as f64 / total).collect();
    let mode = (0..=l).rev().max_by_key(|&k| counts[k]).unwrap_or(0);
    let mean: Vec<f64> = sum.iter().map(|s| s / total).collect();
    Ok(Outcome {
        pattern: pattern_of(&mean),
        l1: Some(mode),
        t_trans: None,
        n_left: n_left / total,
        t_end,
        fractions: Some(fractions),
    })
}
