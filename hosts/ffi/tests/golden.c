/* The C test of rollchain-ffi: links the static library, runs the golden scenes (the fixed
 * scenes of rollchain-golden that the C interface can express) and prints the digest of
 * each run, FNV-1a over the bits of omega' and theta' of every state; .ci/run compares them
 * with the native digests of the same cases. Then checks that bad arguments give their codes
 * and that a failing step leaves the chain as it was. Exits 1 on any failure.
 *
 *   cc -std=c11 -Wall -Wextra -Werror -O2 -I hosts/ffi/include hosts/ffi/tests/golden.c \
 *      hosts/ffi/target/release/librollchain_ffi.a -o golden && ./golden */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "rollchain.h"

/* Storage the way firmware keeps it: static, aligned. */
static _Alignas(64) unsigned char storage[1 << 18];
static rollchain_chain *const chain = (rollchain_chain *)storage;

static int failures = 0;

static void check(int ok, const char *what) {
    printf("check %-58s %s\n", what, ok ? "ok" : "FAILED");
    failures += !ok;
}

static uint64_t fnv(uint64_t h, double x) {
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    for (int k = 0; k < 8; k++) {
        h ^= (bits >> (8 * k)) & 0xff;
        h *= 0x00000100000001b3ULL;
    }
    return h;
}

/* One golden scene: digest of every state, 0 if a call fails. */
struct scene {
    int id; /* the case of rollchain-golden */
    uint32_t cylinders;
    double mu, mu_plane, mu_wall;
    int control;
    double compression, amplitude, angular_frequency, dt;
    int stepper;
    uint64_t steps;
};

static uint64_t digest(const struct scene *s) {
    static double omega[ROLLCHAIN_CAPACITY], theta[ROLLCHAIN_CAPACITY];
    if (rollchain_chain_init(chain, s->cylinders, s->mu, s->mu_plane, s->mu_wall, s->control,
                             s->compression, s->dt, s->stepper) != ROLLCHAIN_OK ||
        rollchain_chain_drive(chain, s->amplitude, s->angular_frequency) != ROLLCHAIN_OK)
        return 0;
    uint64_t h = 0xcbf29ce484222325ULL;
    for (uint64_t k = 0; k < s->steps; k++) {
        if (rollchain_chain_step(chain, 1) != ROLLCHAIN_OK ||
            rollchain_chain_omega(chain, omega, ROLLCHAIN_CAPACITY) != ROLLCHAIN_OK ||
            rollchain_chain_theta(chain, theta, ROLLCHAIN_CAPACITY) != ROLLCHAIN_OK)
            return 0;
        for (uint32_t j = 0; j < s->cylinders; j++) h = fnv(h, omega[j]);
        for (uint32_t j = 0; j < s->cylinders; j++) h = fnv(h, theta[j]);
    }
    return h;
}

static void golden(void) {
    const struct scene scenes[] = {
        /* 0: Fig. 7 at C = 1.4 */
        {0, 4, 0.4, 0.3, 0.0, ROLLCHAIN_TOTAL, 1.4, 0.0, 0.0, 0.01, ROLLCHAIN_SIGN, 6000},
        /* 1: Fig. 8, 1.58 + 0.2 cos(0.2 t') */
        {1, 4, 0.4, 0.3, 0.0, ROLLCHAIN_TOTAL, 1.58, 0.2, 0.2, 0.015, ROLLCHAIN_SIGN, 20000},
        /* 3: L = 16, wall friction, left control */
        {3, 16, 0.1, 0.2, 0.1, ROLLCHAIN_LEFT, 0.5, 0.0, 0.0, 0.01, ROLLCHAIN_SIGN, 3000},
        /* 4: case 1 with the implicit stepper */
        {4, 4, 0.4, 0.3, 0.0, ROLLCHAIN_TOTAL, 1.58, 0.2, 0.2, 0.015, ROLLCHAIN_IMPLICIT, 20000},
    };
    for (size_t k = 0; k < sizeof scenes / sizeof scenes[0]; k++)
        printf("digest %d %llu\n", scenes[k].id, (unsigned long long)digest(&scenes[k]));
}

/* init's code for one bad argument, and the value the record names. */
static void refused(int code, double value, const char *what, uint32_t n, double mu,
                    double mu_wall, int control, double c, double dt, int stepper) {
    double v = 0.0;
    int got = rollchain_chain_init(chain, n, mu, 0.3, mu_wall, control, c, dt, stepper);
    int last = rollchain_chain_last_error(chain, &v, NULL, NULL);
    int same = isnan(value) ? isnan(v) : v == value;
    check(got == code && last == code && same && rollchain_chain_step(chain, 1) ==
          ROLLCHAIN_ERR_UNINITIALISED, what);
}

static void arguments(void) {
    double out[ROLLCHAIN_CAPACITY];
    check(rollchain_chain_size() <= sizeof storage && rollchain_chain_align() <= 64 &&
          rollchain_capacity() == ROLLCHAIN_CAPACITY, "storage fits the static buffer");
    memset(storage, 0, sizeof storage);
    check(rollchain_chain_step(chain, 1) == ROLLCHAIN_ERR_UNINITIALISED,
          "step on storage never initialised");
    check(rollchain_chain_omega(chain, out, 4) == ROLLCHAIN_ERR_UNINITIALISED,
          "omega of storage never initialised");
    check(isnan(rollchain_chain_time(chain)), "time of storage never initialised is NaN");
    check(rollchain_chain_init(NULL, 4, 0.4, 0.3, 0, 0, 1.4, 0.01, 0) == ROLLCHAIN_ERR_NULL,
          "init(NULL)");
    check(rollchain_chain_step(NULL, 1) == ROLLCHAIN_ERR_NULL, "step(NULL)");
    check(isnan(rollchain_chain_time(NULL)) && rollchain_chain_cylinders(NULL) == 0,
          "time(NULL) is NaN, cylinders(NULL) is 0");
    rollchain_chain *odd = (rollchain_chain *)(storage + 1);
    check(rollchain_chain_init(odd, 4, 0.4, 0.3, 0, 0, 1.4, 0.01, 0) == ROLLCHAIN_ERR_ALIGN,
          "init on misaligned storage");
    refused(ROLLCHAIN_ERR_CYLINDERS, 0, "cylinders = 0", 0, 0.4, 0, 0, 1.4, 0.01, 0);
    uint32_t over = rollchain_capacity() + 1;
    refused(ROLLCHAIN_ERR_CYLINDERS, over, "cylinders = capacity + 1", over, 0.4, 0, 0, 1.4, 0.01,
            0);
    refused(ROLLCHAIN_ERR_MU, -1, "mu = -1", 4, -1, 0, 0, 1.4, 0.01, 0);
    refused(ROLLCHAIN_ERR_MU_WALL, NAN, "mu_wall = NaN", 4, 0.4, NAN, 0, 1.4, 0.01, 0);
    /* mu mu' = 2 x 0.3 = 0.6 is fine; mu_wall mu' = 4 x 0.3 = 1.2 makes the solve singular */
    refused(ROLLCHAIN_ERR_MU_WALL, 4.0 * 0.3, "mu_wall * mu_plane >= 1", 4, 2.0, 4.0, 0, 1.4, 0.01,
            0);
    refused(ROLLCHAIN_ERR_MU_PLANE, 4.0 * 0.3, "mu * mu_plane >= 1", 4, 4.0, 0, 0, 1.4, 0.01, 0);
    refused(ROLLCHAIN_ERR_CONTROL, 7, "control = 7", 4, 0.4, 0, 7, 1.4, 0.01, 0);
    refused(ROLLCHAIN_ERR_COMPRESSION, INFINITY, "compression = inf", 4, 0.4, 0, 0, INFINITY,
            0.01, 0);
    refused(ROLLCHAIN_ERR_DT, 0, "dt = 0", 4, 0.4, 0, 0, 1.4, 0.0, 0);
    refused(ROLLCHAIN_ERR_STEPPER, 9, "stepper = 9", 4, 0.4, 0, 0, 1.4, 0.01, 9);

    check(rollchain_chain_init(chain, 5, 0.4, 0.3, 0, 0, 1.4, 0.01, 0) == ROLLCHAIN_OK &&
          rollchain_chain_cylinders(chain) == 5, "init of 5 cylinders");
    check(rollchain_chain_omega(chain, NULL, 5) == ROLLCHAIN_ERR_NULL, "omega into NULL");
    check(rollchain_chain_omega(chain, out, 4) == ROLLCHAIN_ERR_LENGTH, "omega into 4 < 5");
    check(rollchain_chain_theta(chain, out, 5) == ROLLCHAIN_OK, "theta into 5");
    check(rollchain_chain_drive(chain, NAN, 0.2) == ROLLCHAIN_ERR_AMPLITUDE &&
          rollchain_chain_drive(chain, 0.1, -1) == ROLLCHAIN_ERR_FREQUENCY,
          "drive: amplitude NaN, angular frequency -1");
    for (int code = 1; code >= -30; code--)
        if (rollchain_error_message(code) == NULL) check(0, "a message for every code");
    check(strcmp(rollchain_error_message(-999), "unknown rollchain error code") == 0,
          "the message of an unknown code");
}

/* C = 2 + 1.5 cos(0.5 t') falls from 3.5 to 0.5 by t' = 2 pi. With every plane contact sliding
 * forward, the plane pushes the chain with sum S_i = mu' sum R_i = 4 mu' = 1.2 (the walls
 * frictionless, so sum R_i = L), and N_0 = (C - 1.2) / 2 turns negative where C = 1.2, at
 * t* = 2 acos(-0.8 / 1.5) = 4.2669. The implicit step uses the mean of C over the step, so the
 * first step refused is the first whose midpoint is past t*: t'_n = 4.27 for dt = 0.01. The
 * refused step leaves omega', theta' and the time as they were. */
static void failing_step(void) {
    double before[4], after[4], theta0[4], theta1[4];
    rollchain_chain_init(chain, 4, 0.4, 0.3, 0.0, ROLLCHAIN_TOTAL, 2.0, 0.01, ROLLCHAIN_IMPLICIT);
    rollchain_chain_drive(chain, 1.5, 0.5);
    int code = ROLLCHAIN_OK;
    double t0 = 0;
    while (code == ROLLCHAIN_OK && rollchain_chain_time(chain) < 100) {
        rollchain_chain_omega(chain, before, 4);
        rollchain_chain_theta(chain, theta0, 4);
        t0 = rollchain_chain_time(chain);
        code = rollchain_chain_step(chain, 1);
    }
    rollchain_chain_omega(chain, after, 4);
    rollchain_chain_theta(chain, theta1, 4);
    double normal = 0, time = 0;
    uint32_t contact = 99;
    int last = rollchain_chain_last_error(chain, &normal, &contact, &time);
    printf("failing step: %s at t' = %.6f (contact %u, N = %.3g)\n", rollchain_error_message(code),
           time, contact, normal);
    double t_star = 2.0 * acos((1.2 - 2.0) / 1.5), dt = 0.01;
    double expected = ceil((t_star - 0.5 * dt) / dt) * dt;
    check(code == ROLLCHAIN_ERR_CHAIN_OPENS && last == code && normal < 0 && contact == 0,
          "the chain opens at the left wall");
    /* 1e-9: the round-off of t' = n dt, not a tolerance on the physics */
    check(fabs(t0 - expected) < 1e-9 && time == t0, "at the step past C = 4 mu' (t* = 4.2669)");
    check(memcmp(before, after, sizeof before) == 0 && memcmp(theta0, theta1, sizeof theta0) == 0
          && rollchain_chain_time(chain) == t0, "a failing step leaves the chain unchanged");
}

int main(void) {
    golden();
    arguments();
    failing_step();
    printf("%s\n", failures ? "FAILED" : "ok");
    return failures ? 1 : 0;
}
