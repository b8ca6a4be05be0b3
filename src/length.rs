//! The chain's length: how many of its `L` slots hold cylinders.
//!
//! A chain's arrays have the capacity `L` (a const generic, so their size is known at compile
//! time and nothing is allocated). The number of cylinders `n`, `1 <= n <= L`, is either `L`
//! itself ([`Fixed`], zero-sized, the default: the length is a compile-time constant and costs
//! nothing) or chosen at run time ([`Runtime`], one `usize`), the way `heapless::Vec` keeps a
//! run-time length in fixed storage. One instantiation of capacity `L` then steps every chain
//! of up to `L` cylinders, which is what a C library or a web page needs (one instantiation
//! per length would be one copy of the steppers per length).
//!
//! A chain of `n` cylinders in capacity `L` steps bit for bit like a chain of length `n`
//! (`Chain<F, n>`): the steppers read only the first `n` slots, in the same order; the slots
//! past `n` hold zeros.

/// How many of the `L` slots of a chain hold cylinders (`1 <= n <= L`), chosen by type.
pub trait Length: Copy + core::fmt::Debug + PartialEq {
    /// The number of cylinders `n` in a chain of capacity `L`, in `1..=L`.
    fn get<const L: usize>(self) -> usize;
}

/// The length is the capacity, `n = L` (zero-sized; the default).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Fixed;

impl Length for Fixed {
    #[inline(always)]
    fn get<const L: usize>(self) -> usize {
        L
    }
}

/// A length chosen at run time, `1 <= n <= L`; made by [`crate::State::with_length`] (or
/// [`crate::Chain::with_length`]), which checks it against the capacity.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Runtime {
    n: usize,
}

impl Runtime {
    pub(crate) const fn new(n: usize) -> Self {
        Self { n }
    }
}

impl Length for Runtime {
    #[inline(always)]
    fn get<const L: usize>(self) -> usize {
        // In 1..=L by construction; the clamp lets the compiler see it (no bounds checks on
        // indices below n) and keeps a misuse in range.
        within::<L>(self.n)
    }
}

/// `n` clamped to a chain length of capacity `L`, `1..=L`: the functions that take the length
/// as an argument clamp it, so that the compiler sees `n - 1` and the indices below `n` in
/// range (no bounds check, no panic path).
#[inline(always)]
pub(crate) fn within<const L: usize>(n: usize) -> usize {
    n.max(1).min(L)
}
