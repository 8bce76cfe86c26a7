/* GPAD: accelerated dual gradient projection for small dense QPs (Patrinos & Bemporad,
 * IEEE TAC 2014), as used by the Sixton MPC.
 *
 *     minimise   1/2 w'Hw + c'w      subject to   G w <= b
 *
 * H (n x n) symmetric positive definite, G (m x n); H and G are fixed at setup, c and b change
 * at every solve. All matrices are dense, row-major.
 *
 * Memory: the caller owns every byte. gpad_workspace_size() tells how many bytes a problem of
 * a given size needs; gpad_setup() carves its arrays out of that buffer. Neither setup nor
 * solve allocates, and there is no global state: one buffer per solver, any number of solvers,
 * reentrant.
 *
 * Typical use:
 *     gpad_settings s; gpad_default_settings(&s);
 *     size_t bytes = gpad_workspace_size(n, m);          (caller allocates `bytes`, aligned 16)
 *     gpad_solver *solver;
 *     gpad_setup(&solver, buffer, bytes, n, m, H, G, &s);
 *     every step: gpad_solve(solver, c, b, w, &info);
 */
#ifndef GPAD_H
#define GPAD_H

#include <stddef.h>

#include "gpad_config.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Return codes of every call (gpad_error_message() gives their text) ---------------- */
typedef enum {
    GPAD_OK = 0,
    GPAD_ERR_NULL_ARGUMENT = 1,    /* a required pointer is NULL */
    GPAD_ERR_BAD_SIZE = 2,         /* n < 1, m < 0, or sizes larger than the workspace */
    GPAD_ERR_WORKSPACE_SMALL = 3,  /* buffer smaller than gpad_workspace_size(n, m) */
    GPAD_ERR_NOT_FINITE = 4,       /* NaN or inf in H, G, c or b */
    GPAD_ERR_NOT_POSITIVE_DEFINITE = 5, /* H not symmetric positive definite */
    GPAD_ERR_BAD_SETTINGS = 6,     /* a settings field out of range (see gpad_validate_settings) */
    GPAD_ERR_NOT_SETUP = 7         /* solver handle not initialised by gpad_setup */
} gpad_error;

/* ---- Solve outcome ----------------------------------------------------------------------- */
typedef enum {
    GPAD_SOLVED = 1,              /* both termination tests met, certified in double on the
                                     caller's data: (Gw-b)_i <= eps_g max(1,|b_i|) for every row
                                     and V(w) - d(lambda) <= eps_v max(1, |V*|) with d(lambda) a
                                     lower bound on V* (weak duality), a rounding margin included */
    GPAD_MAX_ITERATIONS = 2,      /* iteration cap: w is the averaged primal iterate */
    GPAD_PRIMAL_INFEASIBLE = 3,   /* dual certificate of infeasibility found; w not meaningful */
    GPAD_INVALID_INPUT = 4,       /* the solve call got invalid data (see the error code) */
    GPAD_SOLVED_INACCURATE = 5    /* the iteration met both tests in working precision
                                     GPAD_UNCERTIFIED_PATIENCE times but the exact certificate
                                     did not hold (rounding, ill-conditioned H): w is the best
                                     such point, info->gap is -1 */
} gpad_status;

/* ---- Settings (defaults: GPAD_DEFAULT_* below, filled by gpad_default_settings) -------- */
typedef struct {
    gpad_int max_iter;          /* iteration cap, >= 1 */
    gpad_real eps_g;            /* row violation tolerance, relative: (Gw-b)_i <= eps_g*max(1,|b_i|) */
    gpad_real eps_v;            /* suboptimality tolerance, relative: V(w)-V* <= eps_v*max(1,|V*|) */
    int warm_start;             /* 1: start from the duals of the previous solve */
    int scale_variables;        /* 1: w = D w~ with D = diag(H)^(-1/2) */
    int scale_rows;             /* 1: every constraint row to unit 2-norm (in scaled variables) */
    int remove_duplicates;      /* 1: merge rows that are positive multiples of each other */
    int jacobi;                 /* 1: dual Jacobi preconditioning, diag(G H^-1 G') = 1 */
    int adaptive_restart;       /* 1: gradient-based momentum restart (O'Donoghue & Candes) */
    gpad_int infeasibility_check_every; /* iterations between infeasibility checks, >= 1 */
    gpad_real eps_infeasible;   /* tolerance of the dual infeasibility certificate, > 0 */
    gpad_real dual_bound;       /* B >= ||y*||_2 of every QP this solver will see, in its scaled,
                                   merged duals (gpad_certify computes it from a Slater point);
                                   > 0: the certified iteration bound is computed and warm starts
                                   are projected into ||y|| <= B; <= 0: neither */
    int exact_finish;           /* 1: the exact finish: the equality-constrained QP on the rows the
                                   duals hold active, solved directly and returned only when the
                                   exact certificate holds (first from the warm start, then once the
                                   active rows held GPAD_EXACT_FINISH_SETTLED iterations, at most
                                   GPAD_EXACT_FINISH_TRIES times); never changes the iteration
                                   itself, so the certified iteration bound stands */
} gpad_settings;

#define GPAD_DEFAULT_MAX_ITER 2000
#ifdef GPAD_FLOAT
#define GPAD_DEFAULT_EPS_G 1e-3f
#define GPAD_DEFAULT_EPS_V 1e-3f
#define GPAD_DEFAULT_EPS_INFEASIBLE 1e-4f
#else
#define GPAD_DEFAULT_EPS_G 1e-3
#define GPAD_DEFAULT_EPS_V 1e-3
#define GPAD_DEFAULT_EPS_INFEASIBLE 1e-6
#endif
#define GPAD_DEFAULT_WARM_START 1
#define GPAD_DEFAULT_SCALE_VARIABLES 1
#define GPAD_DEFAULT_SCALE_ROWS 1
#define GPAD_DEFAULT_REMOVE_DUPLICATES 1
#define GPAD_DEFAULT_JACOBI 1
#define GPAD_DEFAULT_ADAPTIVE_RESTART 1
#define GPAD_DEFAULT_INFEASIBILITY_CHECK_EVERY 10
#define GPAD_DEFAULT_DUAL_BOUND 0
#define GPAD_DEFAULT_EXACT_FINISH 1

/* ---- What a solve reports ---------------------------------------------------------------- */
typedef struct {
    int status;                 /* gpad_status */
    gpad_int iterations;        /* iterations taken */
    gpad_int restarts;          /* momentum restarts taken */
    gpad_int exact_finish_steps; /* working-row changes of the exact finish (settings.exact_finish) */
    gpad_real objective;        /* 1/2 w'Hw + c'w at the returned w */
    gpad_real max_violation;    /* max_i (G w - b)_i of the returned w, >= 0 (original units; in
                                   double on the caller's data when SOLVED) */
    gpad_real gap;              /* V(w) - d(lambda) >= V(w) - V* (the exact certificate's), or -1
                                   if not certified */
    gpad_real dual_norm;        /* ||y||_2 of the duals kept as the next warm start, in the solver's
                                   scaled, merged duals: the quantity settings.dual_bound bounds */
} gpad_info;

/* Opaque solver; lives inside the caller's workspace. */
typedef struct gpad_solver gpad_solver;

/* Fill `settings` with the GPAD_DEFAULT_* values. */
void gpad_default_settings(gpad_settings *settings);

/* GPAD_OK, or GPAD_ERR_BAD_SETTINGS with *bad_field naming the first field out of range. */
int gpad_validate_settings(const gpad_settings *settings, const char **bad_field);

/* Bytes of workspace (aligned to 16) a problem with n variables and m rows needs. */
size_t gpad_workspace_size(gpad_int n, gpad_int m);

/* Check data, factor H, scale, merge duplicate rows, compute L = ||G H^-1 G'||_2 exactly and the
 * iteration bound. On any error *solver is NULL and nothing is left half built. */
int gpad_setup(gpad_solver **solver, void *workspace, size_t workspace_bytes, gpad_int n,
               gpad_int m, const gpad_real *H, const gpad_real *G, const gpad_settings *settings);

/* Solve for the given c (n) and b (m); w (n) receives the primal point. Allocates nothing.
 * Returns GPAD_OK if a solve was attempted (outcome in info->status), else an error code
 * (then info->status = GPAD_INVALID_INPUT and w is left untouched). */
int gpad_solve(gpad_solver *solver, const gpad_real *c, const gpad_real *b, gpad_real *w,
               gpad_info *info);

/* Change settings that need no new setup (tolerances, cap, warm start, restart, checks). */
int gpad_update_settings(gpad_solver *solver, const gpad_settings *settings);

/* Certify the iteration bound for a family of QPs (Patrinos & Bemporad 2014, the Slater bound on
 * the duals). The caller promises: every (c, b) given to gpad_solve from now on has a point w^
 * with b_i - G_i w^ >= row_margin[i] > 0 for every row i (original units) and
 * V(w^) - V* <= gap_bound, V(w) = 1/2 w'Hw + c'w. Then every optimal dual y* satisfies
 * sum_r y*_r s~_r <= gap_bound (s~: the scaled, merged margins), so ||y*||_2 <= gap_bound / min_r s~_r
 * = B. Sets settings.dual_bound = B (also returned in *dual_bound, which may be NULL) and the
 * iteration bound: after that many iterations, cold or warm (warm starts are projected into
 * ||y|| <= B, which can only bring them closer to y*), the averaged primal iterate has every row
 * within eps_g and V - V* <= eps_v, so a cap max_iter = gpad_iteration_bound() is a hard
 * real-time guarantee. The theorem is for the method without adaptive restart: with it on, the
 * dual bound still keeps warm starts in the ball but no iteration bound is reported (0).
 * GPAD_ERR_BAD_SETTINGS if a margin is not > 0 or gap_bound is not >= 0. */
int gpad_certify(gpad_solver *solver, const gpad_real *row_margin, gpad_real gap_bound, gpad_real *dual_bound);

/* Duals of the last solve in the original rows (m), or set them as the next warm start. */
int gpad_get_duals(const gpad_solver *solver, gpad_real *lambda);
int gpad_set_duals(gpad_solver *solver, const gpad_real *lambda);
void gpad_reset_duals(gpad_solver *solver);

/* Facts of the set-up problem. */
gpad_real gpad_lipschitz(const gpad_solver *solver);      /* L of the scaled, merged dual */
gpad_int gpad_reduced_rows(const gpad_solver *solver);    /* rows left after merging */
gpad_int gpad_iteration_bound(const gpad_solver *solver); /* certified bound, 0 if none */
/* gpad_iteration_bound() returns this when the certified bound exceeds it: the theorem then gives
 * no usable real-time guarantee (the iteration cap, far below, is what bounds a solve). */
#define GPAD_ITERATION_BOUND_SATURATED 2000000000
gpad_real gpad_dual_bound(const gpad_solver *solver);     /* settings.dual_bound in force */

/* Text of an error code or a status. */
const char *gpad_error_message(int error);
const char *gpad_status_message(int status);

#ifdef __cplusplus
}
#endif

#endif /* GPAD_H */
