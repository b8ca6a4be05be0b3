//! `rollchain-ffi`: the C interface of rollchain (`include/rollchain.h`) as a static library
//! (C programs, C firmware) and as a WebAssembly module without imports (the browser). The
//! interface itself is the crate `rollchain-ffi-api` (`api/`), which Rust images that bring
//! their own panic handler link directly; this crate adds what a library linked from C needs.
#![no_std]

pub use rollchain_ffi_api::*;

#[cfg(not(test))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    // Unreachable: `hosts/cortex-m/panics.py` finds no panic path in the interface's image.
    loop {}
}

/// The unwinder's personality routine, which the precompiled `core` of hosted targets refers
/// to. Never called: the library is built with `panic = "abort"` and has no panic path.
#[cfg(all(not(test), not(target_os = "none"), not(target_arch = "wasm32")))]
#[no_mangle]
pub extern "C" fn rust_eh_personality() {}
