//! Peak stack: paint the free stack with a pattern, run, and find the deepest word that
//! changed. Bytes below the stack pointer at the time of painting; the unused RAM between the
//! end of static data (`__sheap`, no heap is linked) and the stack pointer is the paintable
//! region.

const PAINT: u32 = 0xC0DE_C0DE;
/// Bytes left unpainted below the stack pointer (none: the painting loop runs in the frame of
/// [`peak`], above it).
const MARGIN: usize = 0;

extern "C" {
    static mut __sheap: u32;
}

fn bottom() -> usize {
    // only the address of the linker symbol is taken, never its value
    core::ptr::addr_of_mut!(__sheap) as usize
}

fn sp() -> usize {
    cortex_m::register::msp::read() as usize
}

/// Peak stack use of `f` in bytes (below the caller's stack pointer), beside its result.
#[inline(never)]
pub fn peak<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let top = sp() - MARGIN;
    let mut a = bottom();
    while a < top {
        // SAFETY: [__sheap, sp - MARGIN) is RAM that no static and no live frame uses.
        unsafe { core::ptr::write_volatile(a as *mut u32, PAINT) };
        a += 4;
    }
    let r = f();
    let mut a = bottom();
    // SAFETY: the same region, read back.
    while a < top && unsafe { core::ptr::read_volatile(a as *const u32) } == PAINT {
        a += 4;
    }
    (top + MARGIN - a, r)
}
