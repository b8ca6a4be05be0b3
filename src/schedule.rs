//! A compression schedule chosen at run time: the kernel's schedules of scalar parameters in
//! one enum, `C(t')` in units of m g against reduced time `t' = t g / v_p`. Each arm forwards
//! to its schedule, so a chain driven by a [`Schedule`] computes the bits of one driven by the
//! schedule itself (the stick-capturing stepper's exact steps under the linear-between-knots
//! random drive included). A host that reads its drive from a command line, a C call or a web
//! form holds one chain type for every drive.
//!
//! The table ([`crate::PiecewiseLinear`]) is not an arm: its number of knots is a type
//! parameter, so a host that tabulates its drive names that type.

use crate::drives::{Compression, Constant, Libm, Oscillating, Trig};
use crate::float::Float;
use crate::fluctuating::Fluctuating;

/// A compression schedule chosen at run time.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Schedule<F, T = Libm> {
    /// `C(t') = C` ([`Constant`]).
    Constant(Constant<F>),
    /// `C(t') = C + A cos(w t')` ([`Oscillating`], cosine and sine from `T`).
    Cosine(Oscillating<F, T>),
    /// A stationary random compression about `C` ([`Fluctuating`]).
    Random(Fluctuating<F>),
}

impl<F: Float, T: Trig<F>> Schedule<F, T> {
    /// The mean compression `C` (units of m g).
    pub fn mean(&self) -> F {
        match self {
            Schedule::Constant(c) => c.value(),
            Schedule::Cosine(o) => o.mean(),
            Schedule::Random(r) => r.mean(),
        }
    }
}

impl<F: Float, T: Trig<F>> Compression<F> for Schedule<F, T> {
    #[inline]
    fn at(&self, t: F) -> F {
        match self {
            Schedule::Constant(c) => c.at(t),
            Schedule::Cosine(o) => o.at(t),
            Schedule::Random(r) => r.at(t),
        }
    }
    #[inline]
    fn mean_over(&self, t0: F, t1: F) -> F {
        match self {
            Schedule::Constant(c) => c.mean_over(t0, t1),
            Schedule::Cosine(o) => o.mean_over(t0, t1),
            Schedule::Random(r) => r.mean_over(t0, t1),
        }
    }
    #[inline]
    fn linear_until(&self, t: F) -> Option<F> {
        match self {
            Schedule::Constant(c) => c.linear_until(t),
            Schedule::Cosine(o) => o.linear_until(t),
            Schedule::Random(r) => r.linear_until(t),
        }
    }
}

impl<F, T> From<Constant<F>> for Schedule<F, T> {
    fn from(c: Constant<F>) -> Self {
        Schedule::Constant(c)
    }
}

impl<F, T> From<Oscillating<F, T>> for Schedule<F, T> {
    fn from(o: Oscillating<F, T>) -> Self {
        Schedule::Cosine(o)
    }
}

impl<F, T> From<Fluctuating<F>> for Schedule<F, T> {
    fn from(r: Fluctuating<F>) -> Self {
        Schedule::Random(r)
    }
}
