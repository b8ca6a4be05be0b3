//! Instruction counts from SysTick under QEMU's `-icount shift=0`.
//!
//! With `-icount shift=0` QEMU's virtual clock advances 1 ns per executed instruction, and the
//! mps2-an386 SysTick counts its 25 MHz processor clock: one tick per [`INSTR_PER_TICK`] = 40
//! instructions. The 24-bit counter counts down from `0xFF_FFFF`; the SysTick exception counts
//! its wraps, so [`Clock::ticks`] is monotonic over the whole run. [`Clock::calibrate`]
//! checks the 40 against a loop of known length. (The DWT cycle counter reads 0 in QEMU.)

use core::sync::atomic::{AtomicU32, Ordering};
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m::peripheral::SYST;

/// Instructions per SysTick tick: 40 ns per tick at 25 MHz, 1 ns per instruction.
pub const INSTR_PER_TICK: u64 = 40;

/// Wraps of the 24-bit counter, counted by the SysTick exception while [`Clock`] runs.
pub static WRAPS: AtomicU32 = AtomicU32::new(0);

const RELOAD: u32 = 0x00FF_FFFF;

/// The running SysTick counter.
pub struct Clock {
    syst: SYST,
}

impl Clock {
    /// Start SysTick free-running on the processor clock, wraps counted by its exception.
    pub fn start(mut syst: SYST) -> Self {
        syst.disable_counter();
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload(RELOAD);
        syst.clear_current();
        syst.enable_interrupt();
        syst.enable_counter();
        // QEMU's current value reads 0 until the counter first loads its reload value.
        while SYST::get_current() == 0 {}
        Self { syst }
    }

    /// Ticks since [`Clock::start`] (wraps and current value read consistently).
    pub fn ticks(&self) -> u64 {
        loop {
            let w = WRAPS.load(Ordering::SeqCst);
            let c = SYST::get_current();
            if WRAPS.load(Ordering::SeqCst) == w {
                return (u64::from(w) << 24) + u64::from(RELOAD - c);
            }
        }
    }

    /// Instructions that `f` executes, to one tick (40 instructions) per call; its result
    /// beside them.
    #[inline(never)]
    pub fn instructions<R>(&self, f: impl FnOnce() -> R) -> (u64, R) {
        let t0 = self.ticks();
        let r = f();
        let t1 = self.ticks();
        ((t1 - t0) * INSTR_PER_TICK, r)
    }

    /// Counted over executed instructions on a loop of `2 n` instructions (`subs`, `bne`),
    /// as the difference of two runs so that the call's own cost cancels: 1 within
    /// `2 * 40 / 2e6 = 4e-5` when [`INSTR_PER_TICK`] is right.
    pub fn calibrate(&self) -> f64 {
        let (a, ()) = self.instructions(|| spin(100_000));
        let (b, ()) = self.instructions(|| spin(1_100_000));
        (b - a) as f64 / 2_000_000.0
    }

    /// Give SysTick back (for the live-input demonstration).
    pub fn free(mut self) -> SYST {
        self.syst.disable_interrupt();
        self.syst.disable_counter();
        self.syst
    }
}

/// `n` iterations of a two-instruction loop.
#[inline(never)]
fn spin(n: u32) {
    // SAFETY: a register-only countdown loop; touches no memory and no stack.
    unsafe {
        core::arch::asm!(
            "1:",
            "subs {0}, #1",
            "bne 1b",
            inout(reg) n => _,
            options(nomem, nostack),
        );
    }
}
