//! `micromath` (the kernel's `Micromath` trig, feature `micromath`) against `libm` for the f32 cosine drive `C(t') = 1.58 + 0.2 cos(0.2 t')`
//! (units of m g) on Fig. 8's chain (digest case 2: L = 4, mu = 0.4, mu' = 0.3, total
//! control, dt' = 0.015, sign stepper, 20000 steps). Both chains are stepped side by side;
//! the report gives the instructions of one drive evaluation and of one step with each
//! cosine, and the largest differences in `C` and in `omega'` (units of v_p / R) over the run.

use crate::clock::Clock;
use rollchain::{Chain, Compression, Control, Float, Micromath, Oscillating, Params};
use rollchain::{CosineDrive, Friction};

const MEAN: f32 = 1.58;
const AMPLITUDE: f32 = 0.2;
const OMEGA: f32 = 0.2;
const STEPS: u64 = 20_000;
const DT: f32 = 0.015;

/// What the comparison gives.
pub struct Report {
    /// Instructions of one `C(t')` with libm, with micromath.
    pub drive: (u64, u64),
    /// Instructions of one step with libm, with micromath.
    pub step: (u64, u64),
    /// Largest `|C_micromath - C_libm|` at the step times.
    pub max_dc: f32,
    /// `omega'_micromath - omega'_libm` over cylinders and steps: largest and mean modulus.
    pub domega: (f32, f32),
    /// For scale, the same for two libm runs: `dt'` against `dt' / 2` (the stepper's own
    /// error), and f32 against f64 (round-off, sign changes of contacts moved by it).
    pub domega_half_dt: (f32, f32),
    /// See [`Report::domega_half_dt`].
    pub domega_f64: (f32, f32),
}

/// Largest and mean `|x - y|` over pairs fed one at a time.
#[derive(Default)]
struct Spread {
    max: f32,
    sum: f32,
    n: u32,
}

impl Spread {
    fn add(&mut self, x: f32, y: f32) {
        let d = (x - y).abs();
        self.max = self.max.max(d);
        self.sum += d;
        self.n += 1;
    }
    fn get(&self) -> (f32, f32) {
        (self.max, self.sum / self.n.max(1) as f32)
    }
}

/// Fig. 8's chain (f32 or f64) under `drive` at step `dt`.
fn fig8<F: Float, S: Compression<F>>(drive: S, dt: F) -> Option<Chain<F, 4, S>> {
    let p = Params::new(Friction {
        mu: F::from_f64(0.4),
        mu_plane: F::from_f64(0.3),
    })
    .ok()?;
    Chain::new(p, Control::Total, drive, dt).ok()
}

#[inline(never)]
fn drive_cost<S: Compression<f32>>(clock: &Clock, s: &S) -> u64 {
    const N: u64 = 1000;
    let (n, _) = clock.instructions(|| {
        let mut acc = 0.0f32;
        for k in 0..N {
            acc += s.at(core::hint::black_box(k as f32 * DT));
        }
        acc
    });
    n / N
}

#[inline(never)]
fn step_cost<S: Compression<f32>>(clock: &Clock, s: S) -> Option<u64> {
    let mut chain = fig8(s, DT)?;
    let (n, ok) = clock.instructions(|| chain.run(STEPS));
    ok.ok()?;
    Some(n / STEPS)
}

/// Run the comparison; `None` if a chain refused its parameters or a step failed.
pub fn compare(clock: &Clock) -> Option<Report> {
    let libm_drive = Oscillating::new(CosineDrive {
        mean: MEAN,
        amplitude: AMPLITUDE,
        angular_frequency: OMEGA,
    })
    .ok()?;
    let fast = libm_drive.with_trig::<Micromath>();
    let drive = (drive_cost(clock, &libm_drive), drive_cost(clock, &fast));
    let step = (step_cost(clock, libm_drive)?, step_cost(clock, fast)?);
    let mut a = fig8(libm_drive, DT)?;
    let mut b = fig8(fast, DT)?;
    let (mut max_dc, mut domega) = (0.0f32, Spread::default());
    for _ in 0..STEPS {
        let t = a.time();
        max_dc = max_dc.max((fast.at(t) - libm_drive.at(t)).abs());
        a.step().ok()?;
        b.step().ok()?;
        for (x, y) in a.omega().iter().zip(b.omega()) {
            domega.add(*x, *y);
        }
    }
    Some(Report {
        drive,
        step,
        max_dc,
        domega: domega.get(),
        domega_half_dt: half_step_difference(libm_drive)?,
        domega_f64: f64_difference()?,
    })
}

/// `omega'(dt') - omega'(dt' / 2)` of the libm run, at the times of the `dt'` run.
fn half_step_difference(drive: Oscillating<f32>) -> Option<(f32, f32)> {
    let mut a = fig8(drive, DT)?;
    let mut h = fig8(drive, DT / 2.0)?;
    let mut d = Spread::default();
    for _ in 0..STEPS {
        a.step().ok()?;
        h.run(2).ok()?;
        for (x, y) in a.omega().iter().zip(h.omega()) {
            d.add(*x, *y);
        }
    }
    Some(d.get())
}

/// `omega'_f32 - omega'_f64` of the libm runs.
fn f64_difference() -> Option<(f32, f32)> {
    let drive = Oscillating::new(CosineDrive {
        mean: MEAN,
        amplitude: AMPLITUDE,
        angular_frequency: OMEGA,
    })
    .ok()?;
    let wide = Oscillating::new(CosineDrive {
        mean: MEAN as f64,
        amplitude: AMPLITUDE as f64,
        angular_frequency: OMEGA as f64,
    })
    .ok()?;
    let mut a = fig8(drive, DT)?;
    let mut b = fig8(wide, DT as f64)?;
    let mut d = Spread::default();
    for _ in 0..STEPS {
        a.step().ok()?;
        b.step().ok()?;
        for (x, y) in a.omega().iter().zip(b.omega()) {
            d.add(*x, *y as f32);
        }
    }
    Some(d.get())
}
