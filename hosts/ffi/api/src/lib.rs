//! rollchain behind a C interface (`include/rollchain.h`): a confined chain of
//! `1 <= n <= 256` cylinders on the moving plane (f64, reduced units: `omega' = omega R / v_p`,
//! `t' = t g / v_p`, forces in units of `m g`), in storage that the caller provides.
//!
//! One kernel instantiation of capacity [`CAPACITY`] serves every length: the chain's length is
//! chosen at run time ([`rollchain::Runtime`]), and a chain of `n` cylinders computes the bits
//! of the kernel's `Chain<f64, n>`.
//!
//! Every function checks its pointers (NULL, misaligned, a chain never initialised) and its
//! lengths, and returns a negative code rather than crash; nothing panics or unwinds across the
//! boundary. `unsafe` is confined to [`storage`], which turns the caller's pointers into
//! references after those checks.
#![no_std]

use rollchain::{CosineDrive, Friction};
mod codes;
mod storage;

pub use codes::*;
use rollchain::{
    Angles, Chain, Constant, Control, Implicit, Model, Oscillating, ParamError, Params, Runtime,
    Schedule, Sign, StepError, Stepper, WallFriction,
};
use storage::{chain_mut, chain_ref, Record};

/// The largest chain: the capacity of every chain's storage (64 with the feature
/// `capacity-64`).
#[cfg(not(feature = "capacity-64"))]
pub const CAPACITY: usize = 256;
/// The largest chain (the feature `capacity-64`).
#[cfg(feature = "capacity-64")]
pub const CAPACITY: usize = 64;

/// The drive: the compression `C(t')` (m g), constant or `C + A cos(w t')`, as the kernel's
/// run-time [`Schedule`] (each arm the kernel's schedule, so the bits are those of
/// [`Constant`] and [`Oscillating`]).
type Drive = Schedule<f64>;

type Base<M> = Chain<f64, CAPACITY, Drive, WallFriction<f64>, Angles<f64, CAPACITY>, M, Runtime>;

/// The chain with its stepper, chosen at run time (in place, not boxed: there is no heap; the
/// two differ by the implicit stepper's contact states, 8 % of the chain).
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)]
pub(crate) enum Stepped {
    Sign(Base<Sign>),
    Implicit(Base<Implicit<CAPACITY>>),
}

/// What one chain's storage holds: the chain and the details of its last error.
#[derive(Clone, Debug)]
pub struct State {
    pub(crate) chain: Stepped,
    pub(crate) last: Record,
}

/// Opaque for C (`rollchain_chain`): the caller's storage, [`rollchain_chain_size`] bytes
/// aligned to [`rollchain_chain_align`].
#[repr(C)]
pub struct RollchainChain {
    _private: [u8; 0],
}

macro_rules! with_chain {
    ($stepped:expr, $c:ident => $body:expr) => {
        match $stepped {
            Stepped::Sign($c) => $body,
            Stepped::Implicit($c) => $body,
        }
    };
}

/// Bytes of storage for one chain.
#[no_mangle]
pub extern "C" fn rollchain_chain_size() -> usize {
    storage::SIZE
}

/// The largest number of cylinders of a chain (256, or 64 with the feature `capacity-64`).
#[no_mangle]
pub extern "C" fn rollchain_capacity() -> u32 {
    CAPACITY as u32
}

/// Alignment of that storage, in bytes.
#[no_mangle]
pub extern "C" fn rollchain_chain_align() -> usize {
    storage::ALIGN
}

/// The kernel's parameter error as this interface's code.
fn param_code(e: &ParamError) -> i32 {
    match e.name {
        "mu" => ROLLCHAIN_ERR_MU,
        "mu_plane" | "mu * mu_plane" => ROLLCHAIN_ERR_MU_PLANE,
        "dt" => ROLLCHAIN_ERR_DT,
        "cylinders" => ROLLCHAIN_ERR_CYLINDERS,
        "amplitude" => ROLLCHAIN_ERR_AMPLITUDE,
        "angular_frequency" => ROLLCHAIN_ERR_FREQUENCY,
        "mu_wall" | "mu_wall * mu_plane" => ROLLCHAIN_ERR_MU_WALL,
        // "compression": the only other parameter of `init` and `drive`
        _ => ROLLCHAIN_ERR_COMPRESSION,
    }
}

/// The chain of an `init`, or the code and the record of what the kernel refused.
#[allow(clippy::too_many_arguments)]
fn build(
    cylinders: u32,
    (mu, mu_plane, mu_wall): (f64, f64, f64),
    control: i32,
    compression: f64,
    dt: f64,
    stepper: i32,
) -> Result<Stepped, (i32, Record)> {
    let refused = |e: ParamError| (param_code(&e), Record::param(&e));
    let control = match control {
        ROLLCHAIN_TOTAL => Control::Total,
        ROLLCHAIN_LEFT => Control::Left,
        c => return Err((ROLLCHAIN_ERR_CONTROL, Record::value(c as f64))),
    };
    let n = cylinders as usize;
    let params = Params::with_wall_friction(Friction { mu, mu_plane }, mu_wall).map_err(refused)?;
    let drive = Schedule::Constant(Constant::new(compression).map_err(refused)?);
    let chain = Chain::new(params, control, drive, dt).map_err(refused)?;
    let chain = chain.with_length(n).map_err(refused)?.with_angles();
    match stepper {
        ROLLCHAIN_SIGN => Ok(Stepped::Sign(chain)),
        // the default budget of a chain of length n
        ROLLCHAIN_IMPLICIT => Ok(Stepped::Implicit(
            chain.with_stepper(Implicit::new(8 + 4 * n as u16)),
        )),
        s => Err((ROLLCHAIN_ERR_STEPPER, Record::value(s as f64))),
    }
}

/// Initialises `chain` (storage of [`rollchain_chain_size`] bytes aligned to
/// [`rollchain_chain_align`]): `cylinders` in `1..=`[`rollchain_capacity`] at rest at `t' = 0`, friction
/// coefficients `mu` (between cylinders), `mu_plane` (on the plane), `mu_wall` (at the walls),
/// `control` ([`ROLLCHAIN_TOTAL`]: `N_0 + N_L = C`, [`ROLLCHAIN_LEFT`]: `N_0 = C`), constant
/// compression `C` (m g), reduced time step `dt > 0`, `stepper` ([`ROLLCHAIN_SIGN`],
/// [`ROLLCHAIN_IMPLICIT`]). On error the storage holds no chain (other calls return
/// [`ROLLCHAIN_ERR_UNINITIALISED`]) but keeps the error's details
/// ([`rollchain_chain_last_error`]).
///
/// # Safety
/// `chain` is NULL or points to `rollchain_chain_size()` writable bytes.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn rollchain_chain_init(
    chain: *mut RollchainChain,
    cylinders: u32,
    mu: f64,
    mu_plane: f64,
    mu_wall: f64,
    control: i32,
    compression: f64,
    dt: f64,
    stepper: i32,
) -> i32 {
    let built = build(
        cylinders,
        (mu, mu_plane, mu_wall),
        control,
        compression,
        dt,
        stepper,
    );
    // SAFETY: the caller's contract above.
    unsafe { storage::init(chain, built) }
}

/// Replaces the drive by `C + A cos(w t')` (`C` the compression given to `init`, `amplitude`
/// `A` in m g, `angular_frequency` `w` in reduced units), or by the constant `C` for
/// `amplitude = 0`. The time and the state go on. On error the chain is unchanged.
///
/// # Safety
/// `chain` is NULL or a pointer given to [`rollchain_chain_init`].
#[no_mangle]
pub unsafe extern "C" fn rollchain_chain_drive(
    chain: *mut RollchainChain,
    amplitude: f64,
    angular_frequency: f64,
) -> i32 {
    // SAFETY: the caller's contract above.
    let s = match unsafe { chain_mut(chain) } {
        Ok(s) => s,
        Err(code) => return code,
    };
    let mean = with_chain!(&s.chain, c => c.schedule().mean());
    let drive = if amplitude == 0.0 {
        Constant::new(mean).map(Schedule::Constant)
    } else {
        Oscillating::new(CosineDrive {
            mean,
            amplitude,
            angular_frequency,
        })
        .map(Schedule::Cosine)
    };
    let drive = match drive {
        Ok(d) => d,
        Err(e) => return s.last.fail(param_code(&e), Record::param(&e)),
    };
    match with_chain!(&mut s.chain, c => redrive(c, drive)) {
        Ok(()) => ROLLCHAIN_OK,
        Err(e) => s.last.fail(param_code(&e), Record::param(&e)),
    }
}

/// The chain `c` with the drive `drive` from now on.
fn redrive<M: Stepper<f64, CAPACITY>>(c: &mut Base<M>, drive: Drive) -> Result<(), ParamError> {
    let model = Model::new(*c.params(), c.control(), drive, c.dt())?;
    *c = Chain::from_parts(model, c.state().clone());
    Ok(())
}

/// The kernel's step error as this interface's code and record.
fn step_code(e: &StepError) -> (i32, Record) {
    let r = Record::step(e);
    let code = match e {
        StepError::ChainOpens { .. } => ROLLCHAIN_ERR_CHAIN_OPENS,
        StepError::LiftsOff { .. } | StepError::ChatterLiftOff { .. } => ROLLCHAIN_ERR_LIFTS_OFF,
        StepError::NotFinite { .. } => ROLLCHAIN_ERR_NOT_FINITE,
        _ => ROLLCHAIN_ERR_NO_CONVERGENCE,
    };
    (code, r)
}

/// `steps` steps, stopping at the first that fails: the chain is then in the state before
/// that step, and the code says why ([`rollchain_chain_last_error`] gives the details).
///
/// # Safety
/// `chain` is NULL or a pointer given to [`rollchain_chain_init`].
#[no_mangle]
pub unsafe extern "C" fn rollchain_chain_step(chain: *mut RollchainChain, steps: u64) -> i32 {
    // SAFETY: the caller's contract above.
    let s = match unsafe { chain_mut(chain) } {
        Ok(s) => s,
        Err(code) => return code,
    };
    match with_chain!(&mut s.chain, c => run(c, steps)) {
        Ok(()) => ROLLCHAIN_OK,
        Err(e) => {
            let (code, record) = step_code(&e);
            s.last.fail(code, record)
        }
    }
}

/// `steps` steps of one stepper's chain, in a frame of its own: the implicit stepper's work
/// arrays would otherwise widen the sign stepper's stack too.
#[inline(never)]
fn run<M: Stepper<f64, CAPACITY>>(c: &mut Base<M>, steps: u64) -> Result<(), StepError> {
    c.run(steps)
}

/// Copies `n` values (the chain's cylinders) into `out`, which holds `len >= n`.
fn copy_out(values: &[f64], n: usize, out: *mut f64, len: u32) -> i32 {
    if out.is_null() {
        return ROLLCHAIN_ERR_NULL;
    }
    if (len as usize) < n {
        return ROLLCHAIN_ERR_LENGTH;
    }
    // SAFETY: `out` is non-NULL and holds `len >= n` doubles (the caller's contract).
    unsafe { storage::write_doubles(out, values.iter().take(n)) };
    ROLLCHAIN_OK
}

/// Writes the reduced angular velocities `omega'_i` (`i = 1..=n`, index `i - 1`) into `out`,
/// which holds `len` doubles (at least the number of cylinders).
///
/// # Safety
/// `chain` is NULL or a pointer given to [`rollchain_chain_init`]; `out` is NULL or holds
/// `len` doubles.
#[no_mangle]
pub unsafe extern "C" fn rollchain_chain_omega(
    chain: *const RollchainChain,
    out: *mut f64,
    len: u32,
) -> i32 {
    // SAFETY: the caller's contract above.
    match unsafe { chain_ref(chain) } {
        Ok(s) => with_chain!(&s.chain, c => copy_out(c.omega(), c.cylinders(), out, len)),
        Err(code) => code,
    }
}

/// Writes the reduced rotation angles `theta'_i` (multiply by `v_p^2 / (g R)` for radians)
/// into `out`, which holds `len` doubles (at least the number of cylinders).
///
/// # Safety
/// As [`rollchain_chain_omega`].
#[no_mangle]
pub unsafe extern "C" fn rollchain_chain_theta(
    chain: *const RollchainChain,
    out: *mut f64,
    len: u32,
) -> i32 {
    // SAFETY: the caller's contract above.
    match unsafe { chain_ref(chain) } {
        Ok(s) => with_chain!(&s.chain, c => copy_out(&c.angles(), c.cylinders(), out, len)),
        Err(code) => code,
    }
}

/// The reduced time `t' = n dt'`; NaN for a NULL or uninitialised chain.
///
/// # Safety
/// `chain` is NULL or a pointer given to [`rollchain_chain_init`].
#[no_mangle]
pub unsafe extern "C" fn rollchain_chain_time(chain: *const RollchainChain) -> f64 {
    // SAFETY: the caller's contract above.
    match unsafe { chain_ref(chain) } {
        Ok(s) => with_chain!(&s.chain, c => c.time()),
        Err(_) => f64::NAN,
    }
}

/// The number of cylinders; 0 for a NULL or uninitialised chain.
///
/// # Safety
/// `chain` is NULL or a pointer given to [`rollchain_chain_init`].
#[no_mangle]
pub unsafe extern "C" fn rollchain_chain_cylinders(chain: *const RollchainChain) -> u32 {
    // SAFETY: the caller's contract above.
    match unsafe { chain_ref(chain) } {
        Ok(s) => with_chain!(&s.chain, c => c.cylinders() as u32),
        Err(_) => 0,
    }
}

/// The last error of this storage (of `init`, `drive` or `step`; [`ROLLCHAIN_OK`] if none):
/// its code is returned, and where the pointers are not NULL, the value it names (the refused
/// parameter, the negative force), the index (cylinder or contact, 0 if none) and the reduced
/// time (NaN for a parameter).
///
/// # Safety
/// `chain` is NULL or a pointer given to [`rollchain_chain_init`] (whether or not it
/// succeeded); each of `value`, `index`, `time` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn rollchain_chain_last_error(
    chain: *const RollchainChain,
    value: *mut f64,
    index: *mut u32,
    time: *mut f64,
) -> i32 {
    // SAFETY: the caller's contract above.
    match unsafe { storage::record(chain) } {
        Ok(r) => {
            // SAFETY: each pointer is NULL (skipped) or writable (the caller's contract).
            unsafe { storage::report(&r, value, index, time) };
            r.code
        }
        Err(code) => code,
    }
}

/// A static, NUL-terminated description of `code`; never NULL (unknown codes have one too).
#[no_mangle]
pub extern "C" fn rollchain_error_message(code: i32) -> *const core::ffi::c_char {
    codes::message(code).as_ptr()
}
