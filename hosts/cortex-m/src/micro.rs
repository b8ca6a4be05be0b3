//! `micromath` against `libm` for the f32 cosine drive `C(t') = 1.58 + 0.2 cos(0.2 t')`
//! (units of m g) on Fig. 8's chain (digest case 2: L = 4, mu = 0.4, mu' = 0.3, total
//! control, dt' = 0.015, sign stepper, 20000 steps). Both chains are stepped side by side;
//! the report gives the instructions of one drive evaluation and of one step with each
//! cosine, and the largest differences in `C` and in `omega'` (units of v_p / R) over the run.

use crate::clock::Clock;
use micromath::F32Ext;
use rollchain::{Chain, Compression, Control, Oscillating, Params};

const MEAN: f32 = 1.58;
const AMPLITUDE: f32 = 0.2;
const OMEGA: f32 = 0.2;
const STEPS: u64 = 20_000;
const DT: f32 = 0.015;

/// The cosine drive with `micromath`'s cosine (its documented error is about 1e-3 absolute).
#[derive(Clone, Copy)]
pub struct MicroCosine;

impl Compression<f32> for MicroCosine {
    #[inline]
    fn at(&self, t: f32) -> f32 {
        MEAN + AMPLITUDE * F32Ext::cos(OMEGA * t)
    }
}

/// What the comparison gives.
pub struct Report {
    /// Instructions of one `C(t')` with libm, with micromath.
    pub drive: (u64, u64),
    /// Instructions of one step with libm, with micromath.
    pub step: (u64, u64),
    /// Largest `|C_micromath - C_libm|` at the step times.
    pub max_dc: f32,
    /// Largest `|omega'_micromath - omega'_libm|` over cylinders and steps.
    pub max_domega: f32,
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
    let p = Params::new(0.4f32, 0.3).ok()?;
    let mut chain = Chain::<f32, 4, S>::new(p, Control::Total, s, DT).ok()?;
    let (n, ok) = clock.instructions(|| chain.run(STEPS));
    ok.ok()?;
    Some(n / STEPS)
}

/// Run the comparison; `None` if a chain refused its parameters or a step failed.
pub fn compare(clock: &Clock) -> Option<Report> {
    let libm_drive = Oscillating::new(MEAN, AMPLITUDE, OMEGA).ok()?;
    let drive = (
        drive_cost(clock, &libm_drive),
        drive_cost(clock, &MicroCosine),
    );
    let step = (
        step_cost(clock, libm_drive)?,
        step_cost(clock, MicroCosine)?,
    );
    let p = Params::new(0.4f32, 0.3).ok()?;
    let mut a = Chain::<f32, 4, _>::new(p, Control::Total, libm_drive, DT).ok()?;
    let mut b = Chain::<f32, 4, _>::new(p, Control::Total, MicroCosine, DT).ok()?;
    let (mut max_dc, mut max_domega) = (0.0f32, 0.0f32);
    for _ in 0..STEPS {
        let t = a.time();
        max_dc = max_dc.max((MicroCosine.at(t) - libm_drive.at(t)).abs());
        a.step().ok()?;
        b.step().ok()?;
        for (x, y) in a.omega().iter().zip(b.omega()) {
            max_domega = max_domega.max((x - y).abs());
        }
    }
    Some(Report {
        drive,
        step,
        max_dc,
        max_domega,
    })
}
