/* The Sixton MPC step, freestanding C99: the product's MPC law (sixton_mpc/controller.py runs it through
 * ctypes; its Python test oracle is test/python_law.py, PythonMpcLaw.step)
 * in one function, with every matrix generated from a configured controller (sixton_mpc/codegen.py
 * writes sixton_mpc_config.h and sixton_mpc_data.h beside this file).
 *
 * Per step: the landed phase and the yaw reference limiter, the lift-limited tilt and the target
 * calculation, the rigid-body terms of the "body" kinematics, the disturbance observer, c and b of
 * the condensed QP, the GPAD solve (gpad.h, in the build's precision), the command clipped to the
 * hard rotor limits, and the failsafe rules. The step's own arithmetic is double in both builds (as
 * the oracle's, so that GPAD gets the same QP data); GPAD_FLOAT switches the solver to float.
 *
 * Memory: the caller owns the context (static, stack or heap); nothing is allocated, there is no
 * global mutable state, and any number of contexts can run side by side.
 *
 *     sixton_mpc_context ctx;
 *     sixton_mpc_init(&ctx);                        once: GPAD's setup from the generated H, G
 *     every period: sixton_mpc_step(&ctx, x, r, voltage_v, mv, &info);
 *     or, with the shaper's plan: sixton_mpc_step_planned(&ctx, x, r, voltage_v, values, rates, M, mv, &info);
 */
#ifndef SIXTON_MPC_STEP_H
#define SIXTON_MPC_STEP_H

#include <stddef.h>

#include "gpad.h"
#include "sixton_mpc_config.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SIXTON_MPC_N_STATE 8  /* phi, phi_dot, theta, theta_dot, psi, psi_dot, h, h_dot [rad, rad/s, m, m/s] */
#define SIXTON_MPC_N_MV 6     /* rotor commands [(RPS)^2] */
#define SIXTON_MPC_N_AUG 12   /* observer state: x and the 4 acceleration disturbances */

/* Why a step ended in the failsafe command (info.failsafe); 0: it did not. */
typedef enum {
    SIXTON_MPC_FAILSAFE_NONE = 0,
    SIXTON_MPC_FAILSAFE_STATE_NOT_FINITE = 1,     /* NaN/inf in the measured state */
    SIXTON_MPC_FAILSAFE_REFERENCE_NOT_FINITE = 2, /* NaN/inf in the reference */
    SIXTON_MPC_FAILSAFE_INFEASIBLE = 3,           /* GPAD found the QP primal infeasible */
    SIXTON_MPC_FAILSAFE_SOLVER_FAILED = 4,        /* GPAD rejected the data, or w not finite */
    SIXTON_MPC_FAILSAFE_PLAN_NOT_FINITE = 5       /* NaN/inf in the reference plan's roll or pitch */
} sixton_mpc_failsafe;

/* What a step reports (sixton_core.control_result.ControlResult). */
typedef struct {
    int failsafe;               /* sixton_mpc_failsafe */
    int solver_status;          /* gpad_status of the solve, 0 if none was made */
    int iterations;             /* GPAD iterations */
    int exact_finish_steps;     /* working-row changes of GPAD's exact finish */
    int saturated;              /* 1: a command was clipped to a hard rotor limit */
    double gap;                 /* certified suboptimality bound, -1 if none */
    double cost;                /* 1/2 w'Hw + c'w at the returned w */
    double violation;           /* max(0, max_i (G w - b)_i) */
    double slack_stage;         /* eps1 >= 0 [rad or m] */
    double slack_terminal;      /* eps2 >= 0 [m] */
    double disturbance[4];      /* d the prediction carried: roll, pitch, yaw [rad/s^2], vertical [m/s^2] */
    double state_used[SIXTON_MPC_N_STATE];     /* x as the QP saw it (yaw unwrapped, body rates) */
    double reference_used[SIXTON_MPC_N_STATE]; /* r as the QP saw it (target calculation applied) */
} sixton_mpc_info;

/* The caller's context: GPAD's workspace and the law's state between steps. */
typedef struct {
    union {                     /* GPAD carves its arrays out of this (aligned for any type) */
        double align_double;
        void *align_pointer;
        unsigned char bytes[SIXTON_MPC_WORKSPACE_BYTES];
    } workspace;
    gpad_solver *solver;
    double u_prev[SIXTON_MPC_N_MV];  /* normalised command applied in the last step */
    double xa[SIXTON_MPC_N_AUG];     /* observer estimate [x; d] */
    int xa_valid;                    /* 0: the next step starts the observer at the measured state */
    double rotor_speed[SIXTON_MPC_N_MV]; /* the observer's rotor model: speeds [sqrt(MV)] */
    double known[4];                 /* eq. 4's acceleration drift of the last step */
    double angle_drift[3];           /* and its angle drift [rad/s] */
    double released_tilt[2];         /* tilt references returning after lift-off [rad] */
    int released_valid;
    double yaw_value, yaw_rate;      /* the yaw reference limiter [rad, rad/s] */
    double yaw_target;               /* and the heading it moves to [rad] (the preview) */
    int yaw_valid;
    double yaw_reference;            /* the last step's reference heading, continuous [rad] */
    int yaw_reference_valid;
    double cos_min_voltage, cos_min_value; /* the lift-limited tilt's last (voltage [V], cos_min) */
    gpad_real c[SIXTON_MPC_N_VAR];   /* the last QP's data and solution */
    gpad_real b[SIXTON_MPC_N_CON];
    gpad_real w[SIXTON_MPC_N_VAR];
    unsigned magic;
} sixton_mpc_context;

/* GPAD_OK, or a gpad_error (the generated H or G rejected, workspace too small). */
int sixton_mpc_init(sixton_mpc_context *ctx);

/* Motor command mv_out [(RPS)^2] for the measured state x and the shaped reference r (both in the
 * state order above) at battery_voltage_v [V] (NaN or <= 0: the design voltage). Returns GPAD_OK,
 * or GPAD_ERR_NULL_ARGUMENT / GPAD_ERR_NOT_SETUP (then nothing is written). A failsafe step
 * writes the documented safe command and says why in info->failsafe. */
int sixton_mpc_step(sixton_mpc_context *ctx, const double x[SIXTON_MPC_N_STATE],
                    const double r[SIXTON_MPC_N_STATE], double battery_voltage_v,
                    double mv_out[SIXTON_MPC_N_MV], sixton_mpc_info *info);

/* sixton_mpc_step with the shaped reference's plan (ReferenceShaper.plan, FlightReference's plan_*
 * fields): plan_values and plan_rates, row-major plan_len x 4 (roll, pitch, yaw, altitude [rad,
 * m] and their rates [rad/s, m/s]) after 1..plan_len more periods. Read when the law was generated
 * with tilt_preview (SIXTON_MPC_PLAN_STEPS > 0): roll and pitch as the stage references; then
 * plan_len < SIXTON_MPC_PLAN_STEPS returns GPAD_ERR_BAD_SIZE (nothing written) and a NaN/inf in
 * the rows read is the PLAN_NOT_FINITE failsafe. NULL plan: as sixton_mpc_step. */
int sixton_mpc_step_planned(sixton_mpc_context *ctx, const double x[SIXTON_MPC_N_STATE],
                            const double r[SIXTON_MPC_N_STATE], double battery_voltage_v,
                            const double *plan_values, const double *plan_rates, int plan_len,
                            double mv_out[SIXTON_MPC_N_MV], sixton_mpc_info *info);

/* The plant's last command was another controller's (hot standby): predict with it. */
void sixton_mpc_track(sixton_mpc_context *ctx, const double mv[SIXTON_MPC_N_MV]);

/* Forget the observer, the previous input, the reference filters and GPAD's warm start. */
void sixton_mpc_reset(sixton_mpc_context *ctx);

/* sizeof(sixton_mpc_context), for callers that allocate it opaquely (the Python wrapper). */
size_t sixton_mpc_context_size(void);

/* The last step's QP data and solution, in GPAD's precision (for tests). */
const gpad_real *sixton_mpc_last_c(const sixton_mpc_context *ctx);
const gpad_real *sixton_mpc_last_b(const sixton_mpc_context *ctx);

#ifdef __cplusplus
}
#endif

#endif /* SIXTON_MPC_STEP_H */
