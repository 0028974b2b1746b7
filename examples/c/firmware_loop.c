/*
 * A firmware loop in C on gripcore's C API, with the simulated gripper standing in for
 * the hardware: for pd, pid and the critic (two NN variants), build the controller once in
 * static memory, then every tick read the sensors, update the controller, hold the torque
 * for one period. It prints the FNV-1a digest of every tick's measurement and command,
 * which must equal the Rust loop's (`cargo run -p gripcore-digest -- firmware`): the C API
 * computes the core's numbers to the last bit. It also checks the API's refusals.
 *
 * Build (see docs/embedding-c.md):
 *   cargo build -p gripcore-c
 *   gcc -std=c11 -O2 -Wall -Wextra -Werror -I rust/gripcore-c/include \
 *       examples/c/firmware_loop.c target/debug/libgripcore_c.a -lm -lpthread -ldl \
 *       -o firmware_loop_c
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "gripcore.h"

/* FNV-1a (64-bit) over the 8 little-endian bytes of each double. */
static uint64_t digest = 0xcbf29ce484222325ULL;

static void add(const double *x, size_t n) {
    for (size_t i = 0; i < n; i++) {
        uint64_t bits;
        memcpy(&bits, &x[i], sizeof bits);
        for (int b = 0; b < 8; b++) {
            digest ^= (bits >> (8 * b)) & 0xff;
            digest *= 0x100000001b3ULL;
        }
    }
}

static GripcoreController controller; /* static storage: no heap in the loop */
static GripcorePlant plant;

/* One law over the configuration's t_end; 0 on success. */
static int run(uint32_t kind, uint32_t basis, uint32_t squash) {
    char message[256];
    GripcoreConfig cfg;
    gripcore_config_default(&cfg);
    cfg.kind = kind;
    cfg.basis = basis;
    cfg.squash = squash;
    cfg.reference_duration = 2.0;
    cfg.t_end = 3.0;
    GripcoreStatus s = gripcore_controller_init(&controller, &cfg, message, sizeof message);
    if (s != GRIPCORE_STATUS_OK) {
        fprintf(stderr, "controller: %s: %s\n", gripcore_status_name(s), message);
        return 1;
    }
    s = gripcore_plant_init(&plant, &cfg, message, sizeof message);
    if (s != GRIPCORE_STATUS_OK) {
        fprintf(stderr, "plant: %s: %s\n", gripcore_status_name(s), message);
        return 1;
    }
    double period;
    uint64_t ticks;
    gripcore_controller_timing(&controller, &period, &ticks);
    for (uint64_t k = 0; k < ticks; k++) {
        GripcoreMeasurement m;
        GripcoreCommand cmd;
        gripcore_plant_read(&plant, &m);                      /* read the sensors */
        s = gripcore_controller_update(&controller, (double)k * period, &m, &cmd);
        if (s != GRIPCORE_STATUS_OK) {
            fprintf(stderr, "tick %llu: %s\n", (unsigned long long)k, gripcore_status_name(s));
            return 1;
        }
        add(m.q, GRIPCORE_AXES);
        add(m.v, GRIPCORE_AXES);
        add(m.lambda, GRIPCORE_AXES);
        add(cmd.tau, GRIPCORE_AXES);
        add(cmd.pd, GRIPCORE_AXES);
        add(cmd.nn, GRIPCORE_AXES);
        add(cmd.robust, GRIPCORE_AXES);
        add(cmd.force, GRIPCORE_AXES);
        gripcore_plant_step(&plant, cmd.tau, period);         /* write the actuators */
    }
    return 0;
}

static int passed = 0, failed = 0;

static void expect(int ok, const char *what) {
    if (ok) {
        passed++;
    } else {
        failed++;
        fprintf(stderr, "FAILED: %s\n", what);
    }
}

/* The refusals: statuses, not crashes, and messages that name the field. */
static void check_refusals(void) {
    char message[256] = "";
    GripcoreConfig cfg;
    GripcoreMeasurement m = {{0}, {0}, {0}};
    GripcoreCommand cmd;
    static GripcoreController fresh; /* zeroed: never initialised */

    gripcore_config_default(&cfg);
    expect(gripcore_config_validate(&cfg, message, sizeof message) == GRIPCORE_STATUS_OK,
           "the defaults validate");
    cfg.control_rate = -5.0;
    expect(gripcore_config_validate(&cfg, message, sizeof message) == GRIPCORE_STATUS_INVALID_CONFIG,
           "a negative control_rate is an invalid config");
    expect(strstr(message, "sim.control_rate") != NULL, "the message names sim.control_rate");
    char tiny[8];
    gripcore_config_validate(&cfg, tiny, sizeof tiny);
    expect(strlen(tiny) == sizeof tiny - 1, "a message is cut to fit its buffer");

    gripcore_config_default(&cfg);
    cfg.kind = 42;
    expect(gripcore_controller_init(&fresh, &cfg, message, sizeof message) == GRIPCORE_STATUS_INVALID_ARGUMENT,
           "an unknown kind is an invalid argument");
    expect(strstr(message, "kind") != NULL, "the message names kind");
    cfg.kind = GRIPCORE_KIND_EXACT;
    expect(gripcore_controller_init(&fresh, &cfg, message, sizeof message) == GRIPCORE_STATUS_UNSUPPORTED,
           "exact is unsupported from the sensors alone");
    expect(gripcore_controller_update(&fresh, 0.0, &m, &cmd) == GRIPCORE_STATUS_NOT_INITIALISED,
           "a refused init leaves the controller uninitialised");
    expect(gripcore_controller_update(NULL, 0.0, &m, &cmd) == GRIPCORE_STATUS_NULL_POINTER,
           "a null controller is refused");
    expect(gripcore_config_validate(NULL, NULL, 0) == GRIPCORE_STATUS_NULL_POINTER,
           "a null config is refused");

    /* The heap handle: the same controller, and non-finite input refused. */
    GripcoreController *handle = NULL;
    cfg.kind = GRIPCORE_KIND_CRITIC;
    expect(gripcore_controller_new(&handle, &cfg, message, sizeof message) == GRIPCORE_STATUS_OK && handle,
           "a critic handle is built");
    m.q[3] = NAN;
    expect(gripcore_controller_update(handle, 0.0, &m, &cmd) == GRIPCORE_STATUS_INVALID_ARGUMENT,
           "a NaN measurement is refused");
    m.q[3] = 0.0;
    expect(gripcore_controller_update(handle, INFINITY, &m, &cmd) == GRIPCORE_STATUS_INVALID_ARGUMENT,
           "an infinite time is refused");
    expect(gripcore_controller_update(handle, 0.0, &m, &cmd) == GRIPCORE_STATUS_OK,
           "a finite update succeeds");
    expect(gripcore_controller_reset(handle) == GRIPCORE_STATUS_OK, "reset");
    expect(gripcore_controller_free(handle) == GRIPCORE_STATUS_OK, "free");
    double tau[GRIPCORE_AXES] = {0};
    gripcore_plant_init(&plant, &cfg, NULL, 0);
    expect(gripcore_plant_step(&plant, tau, 0.0) == GRIPCORE_STATUS_INVALID_ARGUMENT,
           "a zero plant step is refused");
}

int main(void) {
    check_refusals();
    if (run(GRIPCORE_KIND_PD, GRIPCORE_BASIS_IDENTITY, GRIPCORE_SQUASH_LOGISTIC) ||
        run(GRIPCORE_KIND_PID, GRIPCORE_BASIS_IDENTITY, GRIPCORE_SQUASH_LOGISTIC) ||
        run(GRIPCORE_KIND_CRITIC, GRIPCORE_BASIS_IDENTITY, GRIPCORE_SQUASH_LOGISTIC) ||
        run(GRIPCORE_KIND_CRITIC, GRIPCORE_BASIS_SIGMOID, GRIPCORE_SQUASH_TANH)) {
        return 1;
    }
    fprintf(stderr, "C API checks: %d passed, %d failed\n", passed, failed);
    printf("0x%016llx\n", (unsigned long long)digest);
    return failed != 0;
}
