//! Parts of the firmware shared by its images: the instruction counter, the stack meter, the
//! live-input queue, the micromath comparison, the cost table, and the output (semihosting,
//! no formatting machinery in the footprint images).
#![no_std]

#[allow(unsafe_code)] // the calibration loop in assembly
pub mod clock;
pub mod costs;
pub mod live;
pub mod micro;
#[allow(unsafe_code)] // painting and reading the free RAM below the stack
pub mod stack;

use cortex_m_semihosting::{debug, hio};

/// Write `s` to the host's standard output (semihosting); output errors are ignored, as the
/// exit status tells the outcome.
pub fn print(s: &str) {
    if let Ok(mut out) = hio::hstdout() {
        let _ = out.write_all(s.as_bytes());
    }
}

/// Write `x` in decimal, without `core::fmt`.
pub fn print_u64(x: u64) {
    let mut buf = [0u8; 20];
    let mut i = buf.len();
    let mut x = x;
    loop {
        i -= 1;
        buf[i] = b'0' + (x % 10) as u8;
        x /= 10;
        if x == 0 {
            break;
        }
    }
    if let Ok(s) = core::str::from_utf8(&buf[i..]) {
        print(s);
    }
}

/// Print `ok` or `FAILED` and leave QEMU with status 0 or 1.
pub fn exit(ok: bool) -> ! {
    print(if ok { "ok\n" } else { "FAILED\n" });
    debug::exit(if ok {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    loop {
        cortex_m::asm::wfi();
    }
}

/// The kernel does not panic on the input its API accepts (`README`: panic paths); if
/// anything does, QEMU exits with status 1.
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    print("panic\n");
    exit(false)
}

/// The body of a footprint image: one chain of `$f` with `$l` cylinders and the stepper named
/// `$m` (`sign`, `implicit`, `regularized`, `regularized_implicit`: the ramp law with
/// `eps = 0.01` for the regularised ones) on the cost table's scene, 1000 steps from rest, the
/// digest of its last state printed. The image holds nothing else, so its size is what that
/// configuration costs in flash and RAM. The images, one per float type, stepper and length,
/// are written from one list by `images.py`, which `.ci/run` runs with `--check`.
#[macro_export]
macro_rules! footprint {
    ($f:ty, $l:literal, sign) => {
        $crate::footprint!(@image $f, $l, rollchain::Sign);
    };
    ($f:ty, $l:literal, implicit) => {
        $crate::footprint!(@image $f, $l, rollchain::Implicit::<$l>::default());
    };
    ($f:ty, $l:literal, regularized) => {
        $crate::footprint!(@image $f, $l, rollchain::Regularized::<$f, rollchain::Ramp>::explicit(0.01).ok()?);
    };
    ($f:ty, $l:literal, regularized_implicit) => {
        $crate::footprint!(@image $f, $l, rollchain::Regularized::<$f, rollchain::Ramp>::implicit(0.01).ok()?);
    };
    (@image $f:ty, $l:literal, $m:expr) => {
        #[cortex_m_rt::entry]
        fn main() -> ! {
            let run = || {
                let mut chain = $crate::costs::bench_chain::<$f, $l>()?
                    .with_stepper($m)
                    .with_angles();
                chain.run(1000).ok()?;
                Some(rollchain_golden::fold(
                    rollchain_golden::BASIS,
                    chain.omega(),
                    &chain.angles(),
                ))
            };
            match run() {
                Some(d) => {
                    $crate::print("digest ");
                    $crate::print_u64(d);
                    $crate::print("\n");
                    $crate::exit(true)
                }
                None => $crate::exit(false),
            }
        }
    };
}
