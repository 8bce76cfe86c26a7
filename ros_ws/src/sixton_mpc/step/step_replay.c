/* Replays recorded step inputs through the generated MPC step (scripts/bench_codegen.py).
 *
 *     step_replay IN OUT PASSES
 *
 * IN: per step 18 + 8 SIXTON_MPC_PLAN_STEPS doubles (native byte order): x[8] r[8], the battery
 * voltage [V], 1 if the step had the reference plan (0: sixton_mpc_step without it), the plan's
 * values and its rates (each SIXTON_MPC_PLAN_STEPS x 4, row-major; the tilt_preview law's). OUT: per step
 * mv[6], iterations, solver status, failsafe, the fastest of PASSES timings of the whole step
 * [ns], and the exact finish's row changes (exact_finish_steps) (each pass replays the sequence from sixton_mpc_init, so every pass sees the same
 * warm starts). PASSES 0: one pass, no clock read (under qemu: the instruction counts come from
 * qemu's log, split at step_boundary(), which runs before sixton_mpc_init and before each step:
 * the first part is the set-up, then one per step). */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "sixton_mpc_step.h"

#define IN_DOUBLES (18 + 8 * SIXTON_MPC_PLAN_STEPS)
#define OUT_DOUBLES 11

/* An out-of-line call between steps: its name in qemu's execution log splits the log into steps
 * (noipa: GCC treats its body as unknown, so it neither inlines nor drops the call). */
#if defined(__GNUC__)
__attribute__((noipa))
#endif
void step_boundary(long step);
void step_boundary(long step) { (void)step; }

static double now_ns(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e9 + (double)t.tv_nsec;
}

int main(int argc, char **argv) {
    static sixton_mpc_context ctx;
    FILE *in, *out;
    double *inputs, *outputs;
    long steps, k;
    int pass, passes, timed;
    if (argc != 4 || (passes = atoi(argv[3])) < 0) {
        fprintf(stderr, "usage: step_replay IN OUT PASSES\n");
        return 2;
    }
    if (!(in = fopen(argv[1], "rb"))) {
        fprintf(stderr, "step_replay: cannot read %s\n", argv[1]);
        return 2;
    }
    fseek(in, 0, SEEK_END);
    steps = ftell(in) / (long)(IN_DOUBLES * sizeof(double));
    fseek(in, 0, SEEK_SET);
    inputs = malloc((size_t)steps * IN_DOUBLES * sizeof(double));
    outputs = malloc((size_t)steps * OUT_DOUBLES * sizeof(double));
    if (!inputs || !outputs || fread(inputs, sizeof(double) * IN_DOUBLES, (size_t)steps, in) != (size_t)steps) {
        fprintf(stderr, "step_replay: %s holds no whole steps\n", argv[1]);
        fclose(in);
        return 2;
    }
    fclose(in);
    timed = passes > 0;
    if (!timed) passes = 1;
    for (pass = 0; pass < passes; ++pass) {
        int err;
        step_boundary(-1); /* the set-up's instructions: from here to step 0's marker */
        err = sixton_mpc_init(&ctx);
        if (err != GPAD_OK) {
            fprintf(stderr, "step_replay: sixton_mpc_init: %s\n", gpad_error_message(err));
            return 1;
        }
        for (k = 0; k < steps; ++k) {
            const double *x = inputs + k * IN_DOUBLES;
            double *o = outputs + k * OUT_DOUBLES;
            sixton_mpc_info info;
            double t0 = 0, t1 = 0;
            step_boundary(k);
            if (timed) t0 = now_ns();
            if (x[17] != 0)
                sixton_mpc_step_planned(&ctx, x, x + 8, x[16], x + 18, x + 18 + 4 * SIXTON_MPC_PLAN_STEPS,
                                        SIXTON_MPC_PLAN_STEPS, o, &info);
            else
                sixton_mpc_step(&ctx, x, x + 8, x[16], o, &info);
            if (timed) t1 = now_ns();
            o[6] = info.iterations;
            o[7] = info.solver_status;
            o[8] = info.failsafe;
            if (pass == 0 || t1 - t0 < o[9]) o[9] = t1 - t0;
            o[10] = info.exact_finish_steps;
        }
    }
    step_boundary(steps);
    if (!(out = fopen(argv[2], "wb")) || fwrite(outputs, sizeof(double) * OUT_DOUBLES, (size_t)steps, out) != (size_t)steps) {
        fprintf(stderr, "step_replay: cannot write %s\n", argv[2]);
        return 2;
    }
    fclose(out);
    free(inputs);
    free(outputs);
    return 0;
}
