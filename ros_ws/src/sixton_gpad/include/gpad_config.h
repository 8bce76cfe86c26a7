/* Build switches of the GPAD solver, all in one place.
 *
 * GPAD_FLOAT  defined: single precision (the paper's Cortex-A8 step: its VFP/NEON units are
 *             fast in float only); undefined: double precision.
 *
 * What float can solve depends on the conditioning of the scaled H: the MPC's QPs (normalised
 * MVs) are well inside; ill-conditioned ones end GPAD_SOLVED_INACCURATE or at the cap and say
 * so (never GPAD_SOLVED: the certificate is exact, see below; test_gpad_mpc_qps.py measures the
 * counts over cond(H) 1e2..1e10). Use double for anything badly conditioned.
 */
#ifndef GPAD_CONFIG_H
#define GPAD_CONFIG_H

#include <math.h>

#ifdef GPAD_FLOAT
typedef float gpad_real;
#define GPAD_SQRT sqrtf
#define GPAD_FABS fabsf
#define GPAD_EPS_MACHINE 1.1920929e-07f
#define GPAD_PRECISION_NAME "float"
#else
typedef double gpad_real;
#define GPAD_SQRT sqrt
#define GPAD_FABS fabs
#define GPAD_EPS_MACHINE 2.220446049250313e-16
#define GPAD_PRECISION_NAME "double"
#endif

/* The certificate behind GPAD_SOLVED is evaluated in double in both builds (once per solve that
 * passed the working-precision tests: O(m n + n^2)), on the caller's own H, G, c and b, so that
 * SOLVED means both tolerances hold for that data whatever the rounding of the iteration; a float
 * iterate that keeps passing its own tests without this certificate ends GPAD_SOLVED_INACCURATE
 * after GPAD_UNCERTIFIED_PATIENCE such passes. */
typedef double gpad_cert_real;
#define GPAD_CERT_EPS_MACHINE 2.220446049250313e-16
#define GPAD_UNCERTIFIED_PATIENCE 25

/* The exact finish (settings.exact_finish): working-row changes per try, per variable (a working set
 * holds at most n rows: 2 n changes let each row join and leave once, so a try from the warm
 * start's rows reaches the optimal ones even after a set-point change or from none at all; a
 * fixed 4 left the flight profile's cold start and set-point changes to GPAD's iteration, 222-351
 * iterations: scripts/bench_flight.py's iteration columns), tries per solve after the first, and
 * the iterations the active rows must hold before a try. Worst-case cost of a solve: the
 * certified iterations plus (1 + GPAD_EXACT_FINISH_TRIES) x GPAD_EXACT_FINISH_STEPS_PER_VARIABLE
 * x n row changes, each O(m n + n^3). */
#define GPAD_EXACT_FINISH_STEPS_PER_VARIABLE 2
#define GPAD_EXACT_FINISH_TRIES 3
#define GPAD_EXACT_FINISH_SETTLED 3
/* A joining row that depends on the working rows (G~_r = sum_i alpha_i G~_i in the dual metric):
 * the working row with the smallest y_i / alpha_i among alpha_i > this x max alpha leaves for it
 * (Goldfarb & Idnani's dependent case). Without it the lift-limited corner's QPs (more rows active
 * than their rank) ended every try and fell back to iterating (scripts/bench_campaign.py robustness). */
#define GPAD_EXACT_FINISH_DEPENDENT_TOL 1e-6

/* Index type: QPs of a flight controller are small; int is wide enough and cheap on ARM. */
typedef int gpad_int;

#endif /* GPAD_CONFIG_H */
