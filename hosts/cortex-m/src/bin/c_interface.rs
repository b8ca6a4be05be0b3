//! The C interface on the Cortex-M4F (`hosts/ffi`, capacity 64): what C firmware gets when it
//! links `rollchain-ffi`. One chain in a static buffer, its length chosen at run time.
//!
//! * `ffi digest <case> <value>`: the golden cases that the C interface expresses
//!   (`rollchain_golden::Case::C_INTERFACE`, as `hosts/ffi/tests/golden.c` runs them), through
//!   the interface; `.ci/run` compares them with the native digests of those cases.
//! * `ffi cost <stepper> <n> steady <instructions per step> per_cylinder <..> stack <bytes>
//!   init_stack <bytes>`:
//!   the benches' scene (`mu = 0.05`, `mu' = 0.02`, total `0.02 n + 0.5`, `dt' = 0.01`), mean
//!   over 1000 steps after 2000 from rest, for n = 4, 16, 64 in the storage of 64; compare the
//!   main image's fixed-length chains that keep their angles too (`cost f64+angles ...`). The
//!   stack of the steps and of `init` (which builds the chain and moves it into the storage).
//!
//! Its flash (`footprint.sh`) is the interface with both steppers for every length up to 64.
#![no_std]
#![no_main]
// calls the C interface through its `unsafe extern "C"` functions
#![allow(unsafe_code)]

use core::sync::atomic::Ordering;
use rollchain_golden::Case;

use cortex_m_rt::exception;
use rollchain_ffi_api::*;
use rollchain_firmware::{clock::Clock, exit, print, print_u64, stack};

/// The chain's storage, as C firmware keeps it: static and aligned (`rollchain_chain_size()`
/// is checked against it at start: 35832 B at capacity 64, the steppers' work spaces
/// included, so that a step's stack is a few KB whatever the length).
#[repr(C, align(16))]
struct Storage([u8; 36864]);

static mut STORAGE: Storage = Storage([0; 36864]);

fn chain() -> *mut RollchainChain {
    // only the address is taken; the interface checks alignment and initialisation
    core::ptr::addr_of_mut!(STORAGE).cast()
}

#[exception]
fn SysTick() {
    rollchain_firmware::clock::WRAPS.fetch_add(1, Ordering::Relaxed);
}

/// One run: init, drive, `steps` steps; every state folded into the digest (0 on failure).
#[allow(clippy::too_many_arguments)]
fn digest(
    n: u32,
    mu: [f64; 3],
    control: i32,
    c: [f64; 3],
    dt: f64,
    stepper: i32,
    steps: u64,
) -> u64 {
    let mut omega = [0.0f64; 64];
    let mut theta = [0.0f64; 64];
    let p = chain();
    // SAFETY: `p` is the static storage, aligned and large enough (checked in `main`); the
    // output arrays hold 64 doubles.
    unsafe {
        if rollchain_chain_init(p, n, mu[0], mu[1], mu[2], control, c[0], dt, stepper) != 0
            || rollchain_chain_drive(p, c[1], c[2]) != 0
        {
            return 0;
        }
        let mut h = rollchain_golden::BASIS;
        for _ in 0..steps {
            if rollchain_chain_step(p, 1) != 0
                || rollchain_chain_omega(p, omega.as_mut_ptr(), 64) != 0
                || rollchain_chain_theta(p, theta.as_mut_ptr(), 64) != 0
            {
                return 0;
            }
            let used = omega
                .iter()
                .take(n as usize)
                .chain(theta.iter().take(n as usize));
            h = used.fold(h, |h, x| rollchain_golden::fnv(h, x.to_bits()));
        }
        h
    }
}

fn golden() -> bool {
    let (fig7, fig8) = ([0.4, 0.3, 0.0], [0.4, 0.3, 0.0]);
    let cosine = [1.58, 0.2, 0.2];
    let mut ok = true;
    // every case the C interface expresses, each through the interface (0: not expressed here)
    for case in Case::C_INTERFACE {
        let d = match case {
            Case::Fig7F64Sign => digest(
                4,
                fig7,
                ROLLCHAIN_TOTAL,
                [1.4, 0.0, 0.0],
                0.01,
                ROLLCHAIN_SIGN,
                6000,
            ),
            Case::Fig8CosineF64Sign => digest(
                4,
                fig8,
                ROLLCHAIN_TOTAL,
                cosine,
                0.015,
                ROLLCHAIN_SIGN,
                20_000,
            ),
            Case::L16WallLeftF64Sign => digest(
                16,
                [0.1, 0.2, 0.1],
                ROLLCHAIN_LEFT,
                [0.5, 0.0, 0.0],
                0.01,
                ROLLCHAIN_SIGN,
                3000,
            ),
            Case::Fig8CosineF64Implicit => digest(
                4,
                fig8,
                ROLLCHAIN_TOTAL,
                cosine,
                0.015,
                ROLLCHAIN_IMPLICIT,
                20_000,
            ),
            _ => 0,
        };
        print("ffi digest ");
        print_u64(u64::from(case.index()));
        print(" ");
        print_u64(d);
        print("\n");
        ok &= d != 0;
    }
    ok
}

/// Instructions per steady step and peak stack (of the steps, and of `init`) of the benches'
/// scene for `n` cylinders.
fn cost(clock: &Clock, stepper: i32, n: u32) -> bool {
    let p = chain();
    let c = 0.02 * n as f64 + 0.5;
    // SAFETY (both blocks): as in `digest`.
    let (init_stack, code) = stack::peak(|| unsafe {
        rollchain_chain_init(p, n, 0.05, 0.02, 0.0, ROLLCHAIN_TOTAL, c, 0.01, stepper)
    });
    let (stack, steady) = stack::peak(|| unsafe {
        if code != 0 || rollchain_chain_step(p, 2000) != 0 {
            return None;
        }
        let (steady, code) = clock.instructions(|| rollchain_chain_step(p, 1000));
        (code == 0).then_some(steady / 1000)
    });
    let Some(steady) = steady else { return false };
    print(if stepper == ROLLCHAIN_SIGN {
        "ffi cost sign "
    } else {
        "ffi cost implicit "
    });
    print_u64(n as u64);
    print(" steady ");
    print_u64(steady);
    print(" per_cylinder ");
    print_u64(steady / u64::from(n.max(1))); // n is 4, 16 or 64
    print(" stack ");
    print_u64(stack as u64);
    print(" init_stack ");
    print_u64(init_stack as u64);
    print("\n");
    true
}

#[cortex_m_rt::entry]
fn main() -> ! {
    let Some(cp) = cortex_m::Peripherals::take() else {
        exit(false)
    };
    let fits = rollchain_chain_size() <= core::mem::size_of::<Storage>()
        && rollchain_chain_align() <= core::mem::align_of::<Storage>()
        && rollchain_capacity() == 64;
    print("ffi storage ");
    print_u64(rollchain_chain_size() as u64);
    print("\n");
    if !fits {
        exit(false)
    }
    let clock = Clock::start(cp.SYST);
    let mut ok = golden();
    for stepper in [ROLLCHAIN_SIGN, ROLLCHAIN_IMPLICIT] {
        for n in [4, 16, 64] {
            ok &= cost(&clock, stepper, n);
        }
    }
    exit(ok)
}
