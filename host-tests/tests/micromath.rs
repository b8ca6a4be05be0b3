//! The `micromath` feature: `Oscillating::with_trig::<Micromath>()` against the `libm` drive.
//!
//! micromath documents its f32 cosine and sine to 0.002 absolute, so the drive
//! `C(t') = C0 + A cos(w t')` may differ from libm's by at most `0.002 A` (units of m g), and the
//! step mean `C0 + A cos(w tm) sinc(w h)` by at most `0.002 A` plus the sinc's error, which the
//! Taylor branch keeps below 1e-8 for the small `w h` of a step.

use rollchain::CosineDrive;
use rollchain::{Compression, Micromath, Oscillating};

const A: f32 = 0.2;
/// micromath's documented bound on `|cos_approx - cos|`, times the amplitude, plus the f32
/// round-off of `C` (a few ulps of 1.8).
const BOUND: f32 = 0.002 * A + 1e-6;

fn drives() -> (Oscillating<f32>, Oscillating<f32, Micromath>) {
    let libm = Oscillating::new(CosineDrive {
        mean: 1.58f32,
        amplitude: A,
        angular_frequency: 0.2,
    })
    .unwrap();
    (libm, libm.with_trig::<Micromath>())
}

#[test]
fn micromath_drive_stays_within_its_documented_error() {
    let (libm, fast) = drives();
    let mut worst = 0.0f32;
    // Fig. 8's run: 20000 steps of 0.015 (some 10 periods)
    for k in 0..20_000 {
        let t = k as f32 * 0.015;
        worst = worst.max((fast.at(t) - libm.at(t)).abs());
    }
    assert!(worst <= BOUND, "|dC| = {worst:e} > {BOUND:e}");
    // it is the approximation that runs, not libm again (measured: 2.2e-4)
    assert!(worst > 1e-5, "|dC| = {worst:e}: not micromath's cosine");
}

#[test]
fn micromath_step_mean_stays_within_its_documented_error() {
    let (libm, fast) = drives();
    // step lengths from 1e-3 to 1 (w h from 1e-4 to 0.1), over the run
    for dt in [1e-3f32, 0.015, 0.1, 1.0] {
        let mut worst = 0.0f32;
        for k in 0..2000 {
            let t0 = k as f32 * 1.5;
            worst = worst.max((fast.mean_over(t0, t0 + dt) - libm.mean_over(t0, t0 + dt)).abs());
        }
        assert!(
            worst <= BOUND,
            "dt = {dt}: |d mean| = {worst:e} > {BOUND:e}"
        );
    }
}
