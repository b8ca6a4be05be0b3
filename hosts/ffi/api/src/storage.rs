//! The caller's storage: a tag that says whether it holds a chain, the record of its last
//! error, and the chain. The only `unsafe` of the crate is here: turning the caller's
//! pointers into references once they are checked (not NULL, aligned, tagged as initialised).
//! A storage that was never initialised is detected by its tag, wherever its bytes do not
//! happen to spell it (a 1 in 2^64 chance for random bytes).

use core::mem::MaybeUninit;

use rollchain::{ParamError, StepError};

use crate::codes::*;
use crate::{RollchainChain, State, Stepped};

/// Tag of a storage that holds a chain ("rollchn" + 1).
const LIVE: u64 = 0x726f_6c6c_6368_6e01;
/// Tag of a storage whose `init` failed: it holds only the record of why.
const FAILED: u64 = 0x726f_6c6c_6368_6e00;

/// The details of the last error (`code` 0: none).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Record {
    pub(crate) code: i32,
    /// Cylinder or contact index, or an array parameter's index (0 if none).
    pub(crate) index: u32,
    /// The value named: a refused parameter, a negative force.
    pub(crate) value: f64,
    /// Reduced time of a refused step (NaN for a parameter).
    pub(crate) time: f64,
}

impl Record {
    const NONE: Record = Record {
        code: ROLLCHAIN_OK,
        index: 0,
        value: f64::NAN,
        time: f64::NAN,
    };
    pub(crate) fn value(value: f64) -> Self {
        Record {
            value,
            ..Self::NONE
        }
    }
    pub(crate) fn param(e: &ParamError) -> Self {
        let index = e.index.unwrap_or(0) as u32;
        Record {
            index,
            ..Self::value(e.value)
        }
    }
    pub(crate) fn step(e: &StepError) -> Self {
        let at = |index: usize, value: f64, time: f64| Record {
            code: ROLLCHAIN_OK,
            index: index as u32,
            value,
            time,
        };
        match *e {
            StepError::ChainOpens {
                contact,
                normal,
                time,
            } => at(contact, normal, time),
            StepError::LiftsOff {
                cylinder,
                reaction,
                time,
            }
            | StepError::ChatterLiftOff {
                cylinder,
                reaction,
                time,
            } => at(cylinder, reaction, time),
            StepError::NotFinite { index, time, .. } => at(index, f64::NAN, time),
            StepError::NoConvergence { iterations, time }
            | StepError::NewtonFails { iterations, time } => at(0, iterations as f64, time),
            StepError::Degenerate { cylinder, time } => at(cylinder, f64::NAN, time),
            StepError::Unstable { dt, time, .. } => at(0, dt, time),
            // an error of a later kernel: its code says what it is, with no details
            _ => at(0, f64::NAN, f64::NAN),
        }
    }
    /// Records the error `code` with `record`'s details and returns `code`.
    pub(crate) fn fail(&mut self, code: i32, record: Record) -> i32 {
        *self = Record { code, ..record };
        code
    }
}

/// The layout of the caller's storage.
#[repr(C)]
struct Slot {
    tag: u64,
    last: Record,
    state: MaybeUninit<State>,
}

/// Bytes of one chain's storage.
pub const SIZE: usize = core::mem::size_of::<Slot>();
/// Its alignment.
pub const ALIGN: usize = core::mem::align_of::<Slot>();

/// The slot behind `p`, if `p` is not NULL and aligned.
fn slot(p: *const RollchainChain) -> Result<*const Slot, i32> {
    if p.is_null() {
        Err(ROLLCHAIN_ERR_NULL)
    } else if !(p as usize).is_multiple_of(ALIGN) {
        Err(ROLLCHAIN_ERR_ALIGN)
    } else {
        Ok(p.cast())
    }
}

/// The tag of the slot `s`.
///
/// # Safety
/// `s` points to `SIZE` readable bytes, aligned.
unsafe fn tag(s: *const Slot) -> u64 {
    // SAFETY: `s` points to `SIZE` readable, aligned bytes (the contract above). Volatile: the
    // bytes of a storage never initialised are whatever the caller left there.
    unsafe { core::ptr::addr_of!((*s).tag).read_volatile() }
}

/// Writes a chain (or the record of why there is none) into the storage behind `p`.
///
/// # Safety
/// `p` is NULL or points to `SIZE` writable bytes.
pub unsafe fn init(p: *mut RollchainChain, built: Result<Stepped, (i32, Record)>) -> i32 {
    let s = match slot(p) {
        Ok(s) => s.cast_mut(),
        Err(code) => return code,
    };
    // Written field by field in place: the chain is large (its steppers' work spaces), and a
    // `Slot` assembled first would be one more copy of it on the stack.
    let (tag, last, code) = match built {
        Ok(chain) => {
            // SAFETY: `s` is aligned and points to SIZE writable bytes (checked, and the
            // caller's contract); nothing there is read or dropped.
            unsafe {
                let state = core::ptr::addr_of_mut!((*s).state).cast::<State>();
                state.write(State {
                    chain,
                    last: Record::NONE,
                });
            }
            (LIVE, Record::NONE, ROLLCHAIN_OK)
        }
        Err((code, record)) => (FAILED, Record { code, ..record }, code),
    };
    // SAFETY: as above.
    unsafe {
        core::ptr::addr_of_mut!((*s).last).write(last);
        core::ptr::addr_of_mut!((*s).tag).write(tag);
    }
    code
}

/// The chain's state behind `p`.
///
/// # Safety
/// `p` is NULL or points to storage given to [`init`], not aliased for the lifetime `'a`.
pub unsafe fn chain_mut<'a>(p: *mut RollchainChain) -> Result<&'a mut State, i32> {
    let s = slot(p)?.cast_mut();
    // SAFETY: aligned, SIZE bytes (the caller's contract); the tag says the state is written.
    unsafe {
        if tag(s) != LIVE {
            return Err(ROLLCHAIN_ERR_UNINITIALISED);
        }
        Ok((*s).state.assume_init_mut())
    }
}

/// The chain's state behind `p`, shared.
///
/// # Safety
/// As [`chain_mut`], not mutated for the lifetime `'a`.
pub unsafe fn chain_ref<'a>(p: *const RollchainChain) -> Result<&'a State, i32> {
    let s = slot(p)?;
    // SAFETY: as in `chain_mut`.
    unsafe {
        if tag(s) != LIVE {
            return Err(ROLLCHAIN_ERR_UNINITIALISED);
        }
        Ok((*s).state.assume_init_ref())
    }
}

/// The record of the last error of the storage behind `p` (a live chain's own, or that of a
/// failed `init`).
///
/// # Safety
/// `p` is NULL or points to storage given to [`init`].
pub unsafe fn record(p: *const RollchainChain) -> Result<Record, i32> {
    let s = slot(p)?;
    // SAFETY: aligned, SIZE bytes; the tag says which record is written.
    unsafe {
        match tag(s) {
            LIVE => Ok((*s).state.assume_init_ref().last),
            FAILED => Ok((*s).last),
            _ => Err(ROLLCHAIN_ERR_UNINITIALISED),
        }
    }
}

/// Writes the record's value, index and time where the pointers are not NULL.
///
/// # Safety
/// Each pointer is NULL or writable and aligned.
pub unsafe fn report(r: &Record, value: *mut f64, index: *mut u32, time: *mut f64) {
    // SAFETY: the caller's contract.
    unsafe {
        if !value.is_null() {
            value.write(r.value);
        }
        if !index.is_null() {
            index.write(r.index);
        }
        if !time.is_null() {
            time.write(r.time);
        }
    }
}

/// Writes `values` to `out` in order.
///
/// # Safety
/// `out` holds as many writable doubles as `values` yields.
pub unsafe fn write_doubles<'a>(out: *mut f64, values: impl Iterator<Item = &'a f64>) {
    for (k, v) in values.enumerate() {
        // SAFETY: k is below the count the caller guaranteed.
        unsafe { out.add(k).write(*v) };
    }
}
