/* Internals of the GPAD core shared by its files (gpad.h is the public API).
 *
 * Internally the solver works on a scaled, merged copy of the problem:
 *   variables   w = D w~,  D = diag(H)^(-1/2) (or I)        H~ = D H D, c~ = D c
 *   rows        every original row i is alpha_i * u_i with ||u_i|| = 1; rows with the same u
 *               (positive multiples of each other) share one reduced row r, whose bound is the
 *               tightest member's: b~_r = s_r * min_i b_i / alpha_i; s_r is the row scale
 *               (unit norm in w~ and/or Jacobi, diag(G~ H~^-1 G~') = 1).
 * The iteration needs only P = -H~^-1 G~' and G~ (two n x m products per iteration) and never
 * forms the m x m dual Hessian.
 *
 * The files, one concern each:
 *   gpad_setup.c          workspace layout, settings and their validation, setup (checks,
 *                         scaling, row merging, the Lipschitz constant), the certified iteration
 *                         bound, facts of the set-up problem, error and status texts
 *   gpad_iterate.c        gpad_solve: the accelerated dual projected gradient iteration, its
 *                         termination and infeasibility tests; the duals (warm start)
 *   gpad_certificate.c    the exact certificate behind GPAD_SOLVED and behind an infeasibility
 *                         ray, in gpad_cert_real on the caller's data
 *   gpad_exact_finish.c   the exact finish: the equality-constrained QP on the active rows
 *   gpad_linalg.c (.h)    small dense linear algebra
 * Every name shared between files starts with gpad_ (the core is linked beside other C code:
 * the generated MPC step); what one file alone uses is static.
 */
#ifndef GPAD_INTERNAL_H
#define GPAD_INTERNAL_H

#include "gpad.h"
#include "gpad_linalg.h"

#define GPAD_MAGIC 0x47504144u /* "GPAD": marks a handle made by gpad_setup */

struct gpad_solver {
    unsigned magic;
    gpad_int n, m, mr;          /* variables, original rows, reduced rows */
    gpad_settings settings;
    gpad_real lipschitz;        /* ||G~ H~^-1 G~'||_2 (scaled, merged) */
    gpad_real inv_lipschitz;
    gpad_real g_norm;           /* max_r ||G~_r||_inf, scale of the infeasibility test */
    gpad_real tol_row_floor;    /* min_r s_r min_i 1/alpha_i: converts eps_g to a scaled floor */
    gpad_int iteration_bound;
    int has_duals;              /* duals of a previous solve are in lam */
    /* n-sized */
    gpad_real *d;               /* variable scaling D (n) */
    gpad_real *h_scaled;        /* H~ (n x n) */
    gpad_real *h_inv;           /* H~^-1 (n x n) */
    gpad_real *c_scaled, *w0, *w_hat, *w_bar, *w_z;
    /* original rows */
    gpad_int *row_group;        /* reduced row of original row i, -1 for a zero row */
    gpad_int *row_tight;        /* per reduced row: the original row whose bound is tightest */
    gpad_int *members;          /* original rows grouped by reduced row (m), zero rows last */
    gpad_int *member_start;     /* reduced row r's members: members[member_start[r] .. [r+1]) (m+1) */
    gpad_real *row_alpha;       /* ||G_i||_2 */
    gpad_real *row_inv_alpha;   /* 1 / ||G_i||_2 (0 for a zero row): the tolerances without a division */
    /* reduced rows */
    gpad_real *g_red;           /* G~ (mr x n) */
    gpad_real *g_red_t;         /* G~' (n x mr): the residual passes run down its columns, one
                                   independent sum per row, which the compiler vectorises */
    gpad_real *p_t;             /* P' = -(H~^-1 G~')' (mr x n): row r is column r of P */
    gpad_real *row_scale;       /* s_r */
    gpad_real *b_red, *tol_red;
    gpad_real *lam, *lam_prev, *lam_next, *lam_check, *y, *res_hat, *res_bar, *res_z;
    /* the exact certificate (gpad_cert_real, double in both builds): the caller's H (symmetrised)
     * and G, H's Cholesky factor, a bound on its condition number, scratch */
    gpad_cert_real *cert_h, *cert_l, *cert_g, *cert_q, *cert_y;
    gpad_cert_real *cert_g_l1;  /* ||G_i||_1: bounds each row's rounding without a second sum */
    gpad_cert_real *cert_ut;    /* the merged rows' unit directions u_r in double, transposed
                                   (n x mr): the row pass computes u_r . w once per merged row */
    gpad_cert_real *cert_a;     /* per original row: a_i = G_i . u_r (m) */
    gpad_cert_real *cert_dev;   /* per original row: >= ||G_i - a_i u_r||_1, its rounding included (m) */
    gpad_cert_real *cert_hinv;  /* H^-1 (n x n) from cert_l: the dual bound's y = H^-1 q as one
                                   matrix-vector product (the bound is exact for any y: see
                                   gpad_certify_exact), not two chains of triangular solves */
    gpad_cert_real *cert_res;   /* u_r . w per merged row (m) */
    gpad_real *w_cert;          /* a candidate in original variables (n) */
    /* the exact finish (settings.exact_finish): the working rows, their dual Hessian and duals */
    gpad_int *act;              /* reduced rows held as equalities (n at most) */
    gpad_real *kkt;             /* M_AA = G~_A H~^-1 G~_A' (n x n), factored in place */
    gpad_real *kkt_inv;         /* its inverse (n x n), formed when the factor is: a kept factor
                                   then costs one matrix-vector product per solve */
    gpad_real *kkt_rhs;         /* G~_A w0 - b~_A (n) */
    gpad_real *kkt_y;           /* duals of the working rows (n) */
    gpad_real *lam_exact_finish; /* the duals of the exact finish's point in all reduced rows (m) */
    gpad_int *kkt_rows;         /* the rows kkt holds the factor of (n), kkt_count of them; -1: none */
    gpad_int kkt_count;
};

/* res <- G~ w - b~, column by column of G~' (mr independent sums: vectorised) */
static inline void row_residuals(const gpad_solver *s, const gpad_real *w, gpad_real *res) {
    gpad_int mr = s->mr, r, j;
    for (r = 0; r < mr; ++r) res[r] = -s->b_red[r];
    for (j = 0; j < s->n; ++j) {
        const gpad_real *gt = s->g_red_t + (size_t)j * mr;
        gpad_real wj = w[j];
        for (r = 0; r < mr; ++r) res[r] += gt[r] * wj;
    }
}

/* gpad_certificate.c: the exact certificate's data from the caller's H and G (setup's last
 * phase); GPAD_OK or GPAD_ERR_NOT_POSITIVE_DEFINITE. */
int gpad_setup_certificate(gpad_solver *s, const gpad_real *H, const gpad_real *G);

/* gpad_certificate.c: does w (original variables) meet both tolerances for the caller's c and
 * b with the duals lam (reduced rows) as the witness? 1 if so; *gap, *violation and *value set
 * either way (see the definition). */
int gpad_certify_exact(const gpad_solver *s, const gpad_real *w, const gpad_real *c, const gpad_real *b,
                       const gpad_real *lam, gpad_cert_real *gap, gpad_cert_real *violation, gpad_cert_real *value);

/* gpad_certificate.c: does the dual ray lam - lam_check, found infeasible in working precision,
 * prove the caller's QP (G, b) infeasible in gpad_cert_real too? */
int gpad_infeasibility_certified(const gpad_solver *s, const gpad_real *b);

/* gpad_exact_finish.c: one try of the exact finish from the rows `seed` holds active; 1 when it
 * returned a certified point (w, info set), else 0 with the iteration's state untouched. */
int gpad_exact_finish(gpad_solver *s, const gpad_real *seed, const gpad_real *c, const gpad_real *b, gpad_real *w,
                      gpad_info *info);

#endif /* GPAD_INTERNAL_H */
