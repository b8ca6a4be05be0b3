//! The interface's return codes: 0 on success, negative otherwise; each names the parameter
//! or the physics that failed. The same numbers are `#define`d in `include/rollchain.h`
//! (`tests/header.rs` checks the two agree).

/// Success.
pub const ROLLCHAIN_OK: i32 = 0;
/// A NULL pointer.
pub const ROLLCHAIN_ERR_NULL: i32 = -1;
/// Storage not aligned to `rollchain_chain_align()`.
pub const ROLLCHAIN_ERR_ALIGN: i32 = -2;
/// A chain never initialised (or whose `init` failed).
pub const ROLLCHAIN_ERR_UNINITIALISED: i32 = -3;
/// An output buffer shorter than the number of cylinders.
pub const ROLLCHAIN_ERR_LENGTH: i32 = -4;
/// `cylinders` outside `1..=rollchain_capacity()`.
pub const ROLLCHAIN_ERR_CYLINDERS: i32 = -5;
/// `mu` refused (negative or not finite).
pub const ROLLCHAIN_ERR_MU: i32 = -6;
/// `mu_plane` refused (negative, not finite, or `mu mu_plane >= 1`).
pub const ROLLCHAIN_ERR_MU_PLANE: i32 = -7;
/// `mu_wall` refused (negative, not finite, or `mu_wall mu_plane >= 1`).
pub const ROLLCHAIN_ERR_MU_WALL: i32 = -8;
/// `control` is neither `ROLLCHAIN_TOTAL` nor `ROLLCHAIN_LEFT`.
pub const ROLLCHAIN_ERR_CONTROL: i32 = -9;
/// `compression` not finite.
pub const ROLLCHAIN_ERR_COMPRESSION: i32 = -10;
/// `dt` not positive or not finite.
pub const ROLLCHAIN_ERR_DT: i32 = -11;
/// `stepper` is neither `ROLLCHAIN_SIGN` nor `ROLLCHAIN_IMPLICIT`.
pub const ROLLCHAIN_ERR_STEPPER: i32 = -12;
/// The drive's amplitude not finite.
pub const ROLLCHAIN_ERR_AMPLITUDE: i32 = -13;
/// The drive's angular frequency negative or not finite.
pub const ROLLCHAIN_ERR_FREQUENCY: i32 = -14;
/// A step refused: a normal force `N_k` would be negative (the chain opens at contact `k`).
pub const ROLLCHAIN_ERR_CHAIN_OPENS: i32 = -15;
/// A step refused: a plane reaction `R_i` would be negative (cylinder `i` lifts off).
pub const ROLLCHAIN_ERR_LIFTS_OFF: i32 = -16;
/// A step refused: a force, velocity, angle or the time would be NaN or infinite.
pub const ROLLCHAIN_ERR_NOT_FINITE: i32 = -17;
/// A step refused: the stepper found no consistent contact states.
pub const ROLLCHAIN_ERR_NO_CONVERGENCE: i32 = -18;

/// Confinement: `N_0 + N_L = C`.
pub const ROLLCHAIN_TOTAL: i32 = 0;
/// Confinement: `N_0 = C`.
pub const ROLLCHAIN_LEFT: i32 = 1;
/// The paper's explicit sign-ansatz step.
pub const ROLLCHAIN_SIGN: i32 = 0;
/// The stick-capturing implicit step.
pub const ROLLCHAIN_IMPLICIT: i32 = 1;

/// Every code with its message (NUL-terminated, static).
pub const MESSAGES: [(i32, &core::ffi::CStr); 19] = [
    (ROLLCHAIN_OK, c"ok"),
    (ROLLCHAIN_ERR_NULL, c"a pointer is NULL"),
    (
        ROLLCHAIN_ERR_ALIGN,
        c"storage not aligned to rollchain_chain_align()",
    ),
    (
        ROLLCHAIN_ERR_UNINITIALISED,
        c"chain not initialised (or its init failed)",
    ),
    (
        ROLLCHAIN_ERR_LENGTH,
        c"output buffer shorter than the number of cylinders",
    ),
    (
        ROLLCHAIN_ERR_CYLINDERS,
        c"cylinders must be between 1 and rollchain_capacity()",
    ),
    (ROLLCHAIN_ERR_MU, c"mu must be finite and non-negative"),
    (
        ROLLCHAIN_ERR_MU_PLANE,
        c"mu_plane must be finite, non-negative, with mu * mu_plane < 1",
    ),
    (
        ROLLCHAIN_ERR_MU_WALL,
        c"mu_wall must be finite, non-negative, with mu_wall * mu_plane < 1",
    ),
    (
        ROLLCHAIN_ERR_CONTROL,
        c"control must be ROLLCHAIN_TOTAL or ROLLCHAIN_LEFT",
    ),
    (ROLLCHAIN_ERR_COMPRESSION, c"compression must be finite"),
    (ROLLCHAIN_ERR_DT, c"dt must be finite and positive"),
    (
        ROLLCHAIN_ERR_STEPPER,
        c"stepper must be ROLLCHAIN_SIGN or ROLLCHAIN_IMPLICIT",
    ),
    (ROLLCHAIN_ERR_AMPLITUDE, c"drive amplitude must be finite"),
    (
        ROLLCHAIN_ERR_FREQUENCY,
        c"drive angular frequency must be finite and non-negative",
    ),
    (
        ROLLCHAIN_ERR_CHAIN_OPENS,
        c"step refused: a normal force would be negative (the chain opens)",
    ),
    (
        ROLLCHAIN_ERR_LIFTS_OFF,
        c"step refused: a plane reaction would be negative (a cylinder lifts off)",
    ),
    (
        ROLLCHAIN_ERR_NOT_FINITE,
        c"step refused: a value would be NaN or infinite",
    ),
    (
        ROLLCHAIN_ERR_NO_CONVERGENCE,
        c"step refused: no consistent contact states found",
    ),
];

/// The message of `code`.
pub fn message(code: i32) -> &'static core::ffi::CStr {
    MESSAGES
        .iter()
        .find(|(c, _)| *c == code)
        .map_or(c"unknown rollchain error code", |(_, m)| m)
}
