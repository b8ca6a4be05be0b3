//! rollchain on a Cortex-M4F: QEMU's mps2-an386 board, output by semihosting.
//!
//! `cargo run --release` in `hosts/cortex-m` builds the image and runs it under QEMU (see
//! `.cargo/config.toml`). It prints, one line each:
//! * `calibration R`: instructions counted per instruction executed (1 when SysTick's 40
//!   instructions per tick hold);
//! * `digest CASE NAME D instr_per_step N stack B`: the digest of every state of each fixed
//!   golden case ([`Case::ALL`], ensembles included, `rollchain-golden`; compared by `.ci/run` with the native and
//!   wasm32 ones), the mean instructions per step, and the peak stack of the run in bytes;
//! * `cost ...`: instructions per step and stack per stepper, float type and L
//!   ([`costs`]); `cost f64+angles ...`: the same with the angles kept, for sign and implicit
//!   (the reference of the `c_interface` image's `ffi cost` lines);
//! * `micromath ...`: the f32 cosine drive with `micromath` against `libm` ([`micro`]);
//! * `live ...`: the live-input run fed from an interrupt through a `heapless` queue
//!   ([`live`]).
//!
//! It exits QEMU with status 0 when every run succeeded and the live digest equals the
//! directly fed one, 1 otherwise.
#![no_std]
#![no_main]

use core::sync::atomic::{AtomicBool, Ordering};
use cortex_m_rt::{entry, exception};
use cortex_m_semihosting::hprintln;
use rollchain::{Compression, Float, Stepper};
use rollchain_firmware::{clock, costs, exit, live, micro, stack};
use rollchain_golden::{
    ensemble_scene, scene, Case, Digest, Kind, SceneChain, Visit, VisitEnsemble,
};

/// SysTick's role: counting wraps for [`clock::Clock`] (false) or producing live samples.
static LIVE_ON: AtomicBool = AtomicBool::new(false);

#[exception]
fn SysTick() {
    if LIVE_ON.load(Ordering::Relaxed) {
        live::produce();
    } else {
        clock::WRAPS.fetch_add(1, Ordering::Relaxed);
    }
}

/// Mean instructions per step of a scene (the same steps as its digest run, without the
/// folding).
struct Meter<'a>(&'a clock::Clock);

impl Visit for Meter<'_> {
    type Out = Option<u64>;
    fn visit<F: Float, const L: usize, S: Compression<F>, M: Stepper<F, L>>(
        &mut self,
        mut chain: SceneChain<F, L, S, M>,
        steps: u64,
    ) -> Option<u64> {
        let (n, ok) = self.0.instructions(|| chain.run(steps));
        ok.ok()?;
        Some(n / steps)
    }
}

impl VisitEnsemble for Meter<'_> {
    type Out = Option<u64>;
    fn visit_ensemble<F, const L: usize, const K: usize, S, W>(
        &mut self,
        ensemble: &mut rollchain::Ensemble<F, L, K, S, W>,
        steps: u64,
    ) -> Option<u64>
    where
        F: Float,
        S: Compression<F>,
        W: rollchain::Walls<F>,
    {
        let (n, ok) = self.0.instructions(|| ensemble.run(steps));
        ok.ok()?;
        Some(n / steps)
    }
}

fn scenes(clock: &clock::Clock) -> bool {
    let mut ok = true;
    for case in Case::ALL {
        let (stack, d, cost) = match case.kind() {
            Kind::Live => continue, // fed from an interrupt: `live_input`
            Kind::Ensemble => {
                let (stack, d) = stack::peak(|| ensemble_scene(case, &mut Digest));
                (stack, d, ensemble_scene(case, &mut Meter(clock)).flatten())
            }
            Kind::Chain => {
                let (stack, d) = stack::peak(|| scene(case, &mut Digest));
                (stack, d, scene(case, &mut Meter(clock)).flatten())
            }
        };
        let (index, name) = (case.index(), case.name());
        match (d, cost) {
            (Some(d), Some(n)) if d != 0 => {
                hprintln!(
                    "digest {} {} {} instr_per_step {} stack {}",
                    index,
                    name,
                    d,
                    n,
                    stack
                )
            }
            _ => {
                hprintln!("digest {} {} failed", index, name);
                ok = false;
            }
        }
    }
    ok
}

fn micromath(clock: &clock::Clock) -> bool {
    match micro::compare(clock) {
        Some(r) => {
            hprintln!(
                "micromath drive_instr libm {} micromath {} step_instr libm {} micromath {} max_dC {:e} domega_max_mean {:e} {:e} half_dt {:e} {:e} f64 {:e} {:e}",
                r.drive.0, r.drive.1, r.step.0, r.step.1, r.max_dc, r.domega.0, r.domega.1,
                r.domega_half_dt.0, r.domega_half_dt.1, r.domega_f64.0, r.domega_f64.1
            );
            true
        }
        None => {
            hprintln!("micromath failed");
            false
        }
    }
}

fn live_input(syst: cortex_m::peripheral::SYST) -> bool {
    LIVE_ON.store(true, Ordering::Relaxed);
    let Some((r, _)) = live::run(syst) else {
        hprintln!("live failed");
        return false;
    };
    LIVE_ON.store(false, Ordering::Relaxed);
    hprintln!(
        "digest {} {} {} waits {} full {} direct {}",
        Case::LiveQueueF32Sign.index(),
        Case::LiveQueueF32Sign.name(),
        r.digest,
        r.waits,
        r.full,
        r.direct
    );
    r.digest == r.direct && r.digest != 0 && r.waits > 0 && r.full > 0
}

#[entry]
fn main() -> ! {
    let Some(cp) = cortex_m::Peripherals::take() else {
        exit(false)
    };
    let clock = clock::Clock::start(cp.SYST);
    let ratio = clock.calibrate();
    hprintln!("calibration {}", ratio);
    let mut ok = (ratio - 1.0).abs() < 4e-5;
    ok &= scenes(&clock);
    ok &= costs::all(&clock);
    ok &= costs::angles(&clock);
    ok &= micromath(&clock);
    ok &= live_input(clock.free());
    exit(ok)
}
