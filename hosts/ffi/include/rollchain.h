/* rollchain: a confined chain of rigid cylinders on a moving plane with Coulomb friction
 * (Schliecker, Khidas, Ammi, Messager, Phys. Rev. E 2000), behind a C interface.
 *
 * Reduced units: angular velocities omega' = omega R / v_p, time t' = t g / v_p, forces in
 * units of m g, angles theta' (multiply by v_p^2 / (g R) for radians). f64 throughout.
 *
 * Storage: the caller provides rollchain_chain_size() bytes aligned to rollchain_chain_align()
 * (a static buffer on firmware) and passes them, cast to rollchain_chain *, to
 * rollchain_chain_init. Nothing is allocated. A chain holds 1 to ROLLCHAIN_CAPACITY cylinders,
 * chosen at run time.
 *
 * Errors: every function returning int returns ROLLCHAIN_OK (0) on success and a negative code
 * otherwise (rollchain_error_message(code) describes it; rollchain_chain_last_error gives the
 * value, index and time). A failing step leaves the chain in the state before that step. No
 * function panics or unwinds, whatever its arguments: NULL, a misaligned pointer, an output
 * buffer too short, a chain never initialised give a code wherever they can be detected.
 *
 * Hand-written; hosts/ffi/check_header.py checks it against api/src/ (run by .ci/run). */
#ifndef ROLLCHAIN_H
#define ROLLCHAIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The largest chain: 256, or 64 for a library built with the cargo feature capacity-64 (for
 * firmware with little RAM; define ROLLCHAIN_CAPACITY 64 before including this header then).
 * rollchain_capacity() gives the library's own. */
#ifndef ROLLCHAIN_CAPACITY
#define ROLLCHAIN_CAPACITY 256
#endif

#define ROLLCHAIN_OK 0 /* Success. */
#define ROLLCHAIN_ERR_NULL (-1) /* A NULL pointer. */
#define ROLLCHAIN_ERR_ALIGN (-2) /* Storage not aligned to `rollchain_chain_align()`. */
#define ROLLCHAIN_ERR_UNINITIALISED (-3) /* A chain never initialised (or whose `init` failed). */
#define ROLLCHAIN_ERR_LENGTH (-4) /* An output buffer shorter than the number of cylinders. */
#define ROLLCHAIN_ERR_CYLINDERS (-5) /* `cylinders` outside `1..=rollchain_capacity()`. */
#define ROLLCHAIN_ERR_MU (-6) /* `mu` refused (negative or not finite). */
#define ROLLCHAIN_ERR_MU_PLANE (-7) /* `mu_plane` refused (negative, not finite, or `mu mu_plane >= 1`). */
#define ROLLCHAIN_ERR_MU_WALL (-8) /* `mu_wall` refused (negative, not finite, or `mu_wall mu_plane >= 1`). */
#define ROLLCHAIN_ERR_CONTROL (-9) /* `control` is neither `ROLLCHAIN_TOTAL` nor `ROLLCHAIN_LEFT`. */
#define ROLLCHAIN_ERR_COMPRESSION (-10) /* `compression` not finite. */
#define ROLLCHAIN_ERR_DT (-11) /* `dt` not positive or not finite. */
#define ROLLCHAIN_ERR_STEPPER (-12) /* `stepper` is neither `ROLLCHAIN_SIGN` nor `ROLLCHAIN_IMPLICIT`. */
#define ROLLCHAIN_ERR_AMPLITUDE (-13) /* The drive's amplitude not finite. */
#define ROLLCHAIN_ERR_FREQUENCY (-14) /* The drive's angular frequency negative or not finite. */
#define ROLLCHAIN_ERR_CHAIN_OPENS (-15) /* A step refused: a normal force `N_k` would be negative (the chain opens at contact `k`). */
#define ROLLCHAIN_ERR_LIFTS_OFF (-16) /* A step refused: a plane reaction `R_i` would be negative (cylinder `i` lifts off). */
#define ROLLCHAIN_ERR_NOT_FINITE (-17) /* A step refused: a force, velocity, angle or the time would be NaN or infinite. */
#define ROLLCHAIN_ERR_NO_CONVERGENCE (-18) /* A step refused: the stepper found no consistent contact states. */
#define ROLLCHAIN_TOTAL 0 /* Confinement: `N_0 + N_L = C`. */
#define ROLLCHAIN_LEFT 1 /* Confinement: `N_0 = C`. */
#define ROLLCHAIN_SIGN 0 /* The paper's explicit sign-ansatz step. */
#define ROLLCHAIN_IMPLICIT 1 /* The stick-capturing implicit step. */

typedef struct rollchain_chain rollchain_chain; /* opaque */

/* Bytes of storage for one chain, and its alignment. */
size_t rollchain_chain_size(void);
size_t rollchain_chain_align(void);

/* The largest number of cylinders of a chain (ROLLCHAIN_CAPACITY). */
uint32_t rollchain_capacity(void);

/* A chain of `cylinders` (1..=rollchain_capacity()) at rest at t' = 0: friction coefficients mu (between
 * cylinders), mu_plane (on the plane), mu_wall (at the two walls); control ROLLCHAIN_TOTAL
 * (N_0 + N_L = C) or ROLLCHAIN_LEFT (N_0 = C); constant compression C (m g); reduced time step
 * dt > 0; stepper ROLLCHAIN_SIGN or ROLLCHAIN_IMPLICIT. On error the storage holds no chain
 * (other calls give ROLLCHAIN_ERR_UNINITIALISED) but keeps the error's details. */
int rollchain_chain_init(rollchain_chain *chain, uint32_t cylinders, double mu, double mu_plane,
                         double mu_wall, int control, double compression, double dt, int stepper);

/* The drive from now on: C + amplitude cos(angular_frequency t') (C from init), or the constant C
 * for amplitude 0. On error the chain is unchanged. */
int rollchain_chain_drive(rollchain_chain *chain, double amplitude, double angular_frequency);

/* `steps` steps; stops at the first failing step (the chain is then in the state before it). */
int rollchain_chain_step(rollchain_chain *chain, uint64_t steps);

/* omega'_i and theta'_i, i = 1..n (index i - 1), into `out`, which holds `len` >= n doubles. */
int rollchain_chain_omega(const rollchain_chain *chain, double *out, uint32_t len);
int rollchain_chain_theta(const rollchain_chain *chain, double *out, uint32_t len);

/* The reduced time t' = steps dt' (NaN for a NULL or uninitialised chain). */
double rollchain_chain_time(const rollchain_chain *chain);

/* The number of cylinders n (0 for a NULL or uninitialised chain). */
uint32_t rollchain_chain_cylinders(const rollchain_chain *chain);

/* The last error of this storage (of init, drive or step; ROLLCHAIN_OK if none), with, where
 * the pointers are not NULL, its value (a refused parameter, a negative force), its index
 * (cylinder or contact; 0 if none) and its reduced time (NaN for a parameter). */
int rollchain_chain_last_error(const rollchain_chain *chain, double *value, uint32_t *index,
                               double *time);

/* A static description of `code`; never NULL. */
const char *rollchain_error_message(int code);

#ifdef __cplusplus
}
#endif

#endif /* ROLLCHAIN_H */
