//! The kernel's own floating-point trait, implemented for `f32` and `f64` only.
//!
//! Arithmetic is plain IEEE 754 (`+ - * /`, no fused multiply-add, no contraction), and
//! every transcendental function goes through [`libm`], so a given input produces the same
//! bits on every target (x86-64, Cortex-M4F, wasm32).

use core::fmt::{Debug, Display};
use core::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// A floating-point scalar the kernel computes in (`f32` or `f64`). Sealed.
pub trait Float:
    sealed::Sealed
    + Copy
    + Default
    + PartialOrd
    + Debug
    + Display
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + 'static
{
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// 2.
    const TWO: Self;
    /// 1/2.
    const HALF: Self;
    /// Largest finite value.
    const MAX: Self;
    /// Machine epsilon.
    const EPSILON: Self;

    /// Nearest value of this type (round to nearest).
    fn from_f64(x: f64) -> Self;
    /// Exact widening (f32) or identity (f64).
    fn to_f64(self) -> f64;
    /// Conversion of a step count (exact below 2^24 for f32, 2^53 for f64).
    fn from_u64(n: u64) -> Self;
    /// Whether `self` and `other` have the same representation (`to_bits`: `-0` is not `+0`,
    /// a NaN is itself): the same input to an exact computation gives the same output.
    fn same(self, other: Self) -> bool;
    /// The low bits of the representation (`to_bits`, at most the pointer's width): for
    /// `KEY_BASE + k` with a small integer `k >= 0`, `k` and the base's last bit.
    fn low_bits(self) -> usize;
    /// `2^52` (f64) or `2^23` (f32): the float whose mantissa's last bit weighs 1, so that
    /// `KEY_BASE + k` holds the integer `k` in its low bits.
    const KEY_BASE: Self;
    /// 16, the weight of one key step in `KEY_BASE + 16 k`.
    const KEY_STEP: Self;
    /// Cosine, through `libm`.
    fn cos(self) -> Self;
    /// Sine, through `libm`.
    fn sin(self) -> Self;
    /// Hyperbolic tangent, through `libm`.
    fn tanh(self) -> Self;
    /// Natural logarithm, through `libm`.
    fn ln(self) -> Self;
    /// `ln(1 + x)`, through `libm`.
    fn ln_1p(self) -> Self;
    /// `exp(x) - 1`, through `libm`.
    fn exp_m1(self) -> Self;
    /// Exponential, through `libm`.
    fn exp(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// Square root, through `libm` (correctly rounded, as IEEE 754 requires).
    fn sqrt(self) -> Self;
    /// `true` unless NaN or infinite.
    fn is_finite(self) -> bool;

    /// Signum with `sgn(0) = 0` as a float: `+-1` with the sign of `self`, `+0` for `+-0`
    /// (and `+-1` by the sign bit for NaN, which no state reaches: the sign step takes it of
    /// finite velocities and their sums, never NaN). Bit operations and one compare
    /// (`copysign(1, x)` where `x != 0`): four instructions per vector of lanes of `F`.
    /// (`(x > 0) - (x < 0)` gives the same values, but compiles to a blend of eight; a clamp
    /// `clamp(x 2^600 2^600, -1, 1)` becomes branches in the unvectorised loops of short
    /// chains.)
    fn unit_sign(self) -> Self;

    /// Signum with `sgn(0) = 0` (the paper's convention), as an integer in {-1, 0, 1}.
    /// NaN maps to 0.
    #[inline(always)]
    fn sgn(self) -> i8 {
        (self > Self::ZERO) as i8 - (self < Self::ZERO) as i8
    }
}

macro_rules! impl_float {
    ($t:ty, $cos:path, $sin:path, $tanh:path, $ln:path, $ln1p:path, $expm1:path, $exp:path, $abs:path, $sqrt:path) => {
        impl Float for $t {
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const TWO: Self = 2.0;
            const HALF: Self = 0.5;
            const MAX: Self = <$t>::MAX;
            const EPSILON: Self = <$t>::EPSILON;
            const KEY_BASE: Self = 1.0 / <$t>::EPSILON;
            const KEY_STEP: Self = 16.0;

            #[inline(always)]
            fn from_f64(x: f64) -> Self {
                x as $t
            }
            #[inline(always)]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline(always)]
            fn from_u64(n: u64) -> Self {
                n as $t
            }
            #[inline(always)]
            fn same(self, other: Self) -> bool {
                self.to_bits() == other.to_bits()
            }
            #[inline(always)]
            fn low_bits(self) -> usize {
                self.to_bits() as usize
            }
            #[inline(always)]
            fn unit_sign(self) -> Self {
                // the sign bit of `self` on 1.0
                let sign = self.to_bits() & (-0.0 as $t).to_bits();
                let one = <$t>::from_bits(sign | (1.0 as $t).to_bits());
                // `!=` (unordered): one compare; `|x| > 0` would take two for NaN
                if self != 0.0 {
                    one
                } else {
                    0.0
                }
            }
            #[inline]
            fn cos(self) -> Self {
                $cos(self)
            }
            #[inline]
            fn sin(self) -> Self {
                $sin(self)
            }
            #[inline]
            fn tanh(self) -> Self {
                $tanh(self)
            }
            #[inline]
            fn ln(self) -> Self {
                $ln(self)
            }
            #[inline]
            fn ln_1p(self) -> Self {
                $ln1p(self)
            }
            #[inline]
            fn exp_m1(self) -> Self {
                $expm1(self)
            }
            #[inline]
            fn exp(self) -> Self {
                $exp(self)
            }
            #[inline(always)]
            fn abs(self) -> Self {
                $abs(self)
            }
            #[inline]
            fn sqrt(self) -> Self {
                $sqrt(self)
            }
            #[inline(always)]
            fn is_finite(self) -> bool {
                <$t>::is_finite(self)
            }
        }
    };
}

impl_float!(
    f64,
    libm::cos,
    libm::sin,
    libm::tanh,
    libm::log,
    libm::log1p,
    libm::expm1,
    libm::exp,
    libm::fabs,
    libm::sqrt
);
impl_float!(
    f32,
    libm::cosf,
    libm::sinf,
    libm::tanhf,
    libm::logf,
    libm::log1pf,
    libm::expm1f,
    libm::expf,
    libm::fabsf,
    libm::sqrtf
);
