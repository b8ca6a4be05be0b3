//! The drive of a chain behind the C interface: the compression `C(t')` (m g), constant or
//! `C + A cos(w t')`, chosen at run time. Each arm forwards to the kernel's schedule, so the
//! bits are those of [`Constant`] and [`Oscillating`] (the implicit stepper's exact steps
//! under a constant drive included).

use rollchain::{Compression, Constant, Oscillating};

/// A drive chosen at run time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Drive {
    /// `C` (m g).
    Constant(Constant<f64>),
    /// `C + A cos(w t')`.
    Cosine(Oscillating<f64>),
}

impl Drive {
    /// The mean `C`.
    pub fn mean(&self) -> f64 {
        match self {
            Drive::Constant(c) => c.value(),
            Drive::Cosine(c) => c.mean(),
        }
    }
}

impl Compression<f64> for Drive {
    #[inline]
    fn at(&self, t: f64) -> f64 {
        match self {
            Drive::Constant(c) => c.at(t),
            Drive::Cosine(c) => c.at(t),
        }
    }
    #[inline]
    fn mean_over(&self, t0: f64, t1: f64) -> f64 {
        match self {
            Drive::Constant(c) => c.mean_over(t0, t1),
            Drive::Cosine(c) => c.mean_over(t0, t1),
        }
    }
    #[inline]
    fn linear_until(&self, t: f64) -> Option<f64> {
        match self {
            Drive::Constant(c) => c.linear_until(t),
            Drive::Cosine(c) => c.linear_until(t),
        }
    }
}
