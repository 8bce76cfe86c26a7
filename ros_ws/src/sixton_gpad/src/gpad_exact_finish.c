/* The exact finish of the GPAD core (settings.exact_finish): the equality-constrained QP on the
 * rows the duals hold active, solved directly, its working rows changed one at a time, its point
 * returned only when the exact certificate (gpad_certificate.c) holds. It reads the iteration's
 * data and never changes the iteration's state, so the certified iteration bound stands. */
#include "gpad_internal.h"

#include <string.h>

/* The exact finish's candidate w_z with the working rows' duals kkt_y: returned (1) only if the
 * exact certificate holds, y then kept as the next warm start. */
static int exact_finish_accept(gpad_solver *s, const gpad_real *c, const gpad_real *b, gpad_real *w, gpad_info *info) {
    gpad_int n = s->n, mr = s->mr, i;
    gpad_cert_real gap = 0, violation = 0, value = 0;
    memset(s->lam_exact_finish, 0, (size_t)mr * sizeof(gpad_real));
    for (i = 0; i < s->kkt_count; ++i) s->lam_exact_finish[s->kkt_rows[i]] = s->kkt_y[i];
    for (i = 0; i < n; ++i) s->w_cert[i] = s->d[i] * s->w_z[i];
    if (!gpad_certify_exact(s, s->w_cert, c, b, s->lam_exact_finish, &gap, &violation, &value)) return 0;
    memcpy(w, s->w_cert, (size_t)n * sizeof(gpad_real));
    memcpy(s->lam, s->lam_exact_finish, (size_t)mr * sizeof(gpad_real));
    s->has_duals = 1;
    info->status = GPAD_SOLVED;
    info->objective = (gpad_real)value; /* V(w), the certificate's, in double on the caller's data */
    info->gap = (gpad_real)gap;
    info->max_violation = (gpad_real)(violation > 0 ? violation : 0);
    info->dual_norm = GPAD_SQRT(dot(s->kkt_y, s->kkt_y, s->kkt_count)); /* the only nonzero duals */
    return 1;
}

/* The exact finish's dependent case: the row that joined last (act[na - 1]) depends on the
 * rows before it, whose factor (kkt_inv) and duals (kkt_y) are still the last ones. Its
 * combination alpha = M_AA^-1 M_Ar; the row to leave is the one with the smallest y_i / alpha_i
 * among alpha_i > 0 (the first whose dual the new row's would drive to zero: Goldfarb & Idnani).
 * Returns its position, or -1 if no alpha_i is positive (scratch: kkt_rhs, w_z). */
static gpad_int exact_finish_dependent_leaver(gpad_solver *s, gpad_int na) {
    gpad_int n = s->n, i, best = -1;
    gpad_real alpha_max = 0, best_ratio = 0;
    const gpad_real *p_new = s->p_t + (size_t)s->act[na - 1] * n;
    for (i = 0; i + 1 < na; ++i) s->kkt_rhs[i] = -dot(s->g_red + (size_t)s->act[i] * n, p_new, n);
    matvec(s->kkt_inv, s->kkt_rhs, s->w_z, na - 1);
    for (i = 0; i + 1 < na; ++i)
        if (s->w_z[i] > alpha_max) alpha_max = s->w_z[i];
    for (i = 0; i + 1 < na; ++i)
        if (s->w_z[i] > (gpad_real)GPAD_EXACT_FINISH_DEPENDENT_TOL * alpha_max) {
            gpad_real ratio = s->kkt_y[i] / s->w_z[i];
            if (best < 0 || ratio < best_ratio) best = i, best_ratio = ratio;
        }
    return best;
}

/* M_AA = G~_A H~^-1 G~_A' of the working rows act[0 .. na), factored with its inverse formed: kept
 * from the last step or solve while the working rows are the same (in a steady flight they are:
 * the factor is then no work at all). Returns 1 when kept, 0 when formed anew, -1 when the rows
 * are dependent (M_AA singular; no factor is then held: kkt_count = -1). */
static int exact_finish_factor(gpad_solver *s, gpad_int na) {
    gpad_int n = s->n, i, k;
    if (na == s->kkt_count && memcmp(s->act, s->kkt_rows, (size_t)na * sizeof(gpad_int)) == 0) return 1;
    s->kkt_count = -1;
    for (i = 0; i < na; ++i) {
        const gpad_real *gi = s->g_red + (size_t)s->act[i] * n;
        for (k = 0; k <= i; ++k)
            s->kkt[(size_t)i * na + k] = s->kkt[(size_t)k * na + i] = -dot(gi, s->p_t + (size_t)s->act[k] * n, n);
    }
    if (na > 0 && !gpad_cholesky(s->kkt, na)) return -1;
    gpad_inverse(s->kkt, s->kkt_inv, na);
    memcpy(s->kkt_rows, s->act, (size_t)na * sizeof(gpad_int));
    s->kkt_count = na;
    return 0;
}

/* One try of the exact finish: the rows that `seed` holds active (duals > 0) taken as
 * equalities: the equality-constrained QP's duals solve M_AA y = G~_A w0 - b~_A
 * (M = G~ H~^-1 G~', at most n x n, its factor and inverse kept while the rows stay the same:
 * exact_finish_factor), w = w0 + P_A y (a degenerate seed, more than n rows or dependent ones,
 * starts the try again from no rows, once). A negative dual leaves the working rows, else the
 * most violated row joins them (one change per step, at most GPAD_EXACT_FINISH_STEPS_PER_VARIABLE
 * x n steps, each O(mr n)); a joining row that depends on the working rows takes the place of one
 * of them (exact_finish_dependent_leaver); a point with every dual >= 0 goes to the exact
 * certificate (exact_finish_accept: first, when the rows held before; else once no row is
 * violated) and is returned only if that holds. Returns 1 then (w, info set, y kept as the next
 * warm start), else 0 and leaves the iteration's state untouched (scratch: w_z, res_z, the exact
 * finish's arrays). */
int gpad_exact_finish(gpad_solver *s, const gpad_real *seed, const gpad_real *c, const gpad_real *b, gpad_real *w,
                      gpad_info *info) {
    gpad_int n = s->n, mr = s->mr, na = 0, r, i, j, step;
    int from_none = 0; /* the try started again from no working rows (a degenerate seed) */
    int joined = 0;    /* the last step added act[na - 1] to rows whose factor is kkt_inv */
    for (r = 0; r < mr; ++r)
        if (seed[r] > 0) {
            if (na == n) { /* more than n rows active: degenerate, build the working set from none */
                na = 0;
                from_none = 1;
                break;
            }
            s->act[na++] = r;
        }
    for (step = 0; step < GPAD_EXACT_FINISH_STEPS_PER_VARIABLE * n; ++step) {
        gpad_real worst = 0, dual_min = 0;
        gpad_int worst_row = -1, dual_min_at = -1;
        int grew = joined && s->kkt_count == na - 1; /* kkt_inv, kkt_y: the rows before the new one */
        int factor = exact_finish_factor(s, na);
        int kept = factor == 1; /* the factor of these rows was kept: they are likely the optimal ones */
        ++info->exact_finish_steps;
        if (!kept) joined = 0;
        if (factor < 0) {
            gpad_int leaver = grew ? exact_finish_dependent_leaver(s, na) : -1;
            if (leaver >= 0) { /* it leaves, the new row stays */
                for (i = leaver; i + 1 < na; ++i) s->act[i] = s->act[i + 1];
                --na;
                continue;
            }
            /* dependent working rows (rows that coincide at this point, e.g. one rotor's limit
             * on both moves, held active by the warm start): once per try, start again from
             * none, adding the most violated row at a time; a second time, leave it to the
             * iteration */
            if (from_none) return 0;
            from_none = 1;
            na = 0;
            continue;
        }
        for (i = 0; i < na; ++i)
            s->kkt_rhs[i] = dot(s->g_red + (size_t)s->act[i] * n, s->w0, n) - s->b_red[s->act[i]];
        matvec(s->kkt_inv, s->kkt_rhs, s->kkt_y, na);
        for (i = 0; i < na; ++i)
            if (s->kkt_y[i] < dual_min) dual_min = s->kkt_y[i], dual_min_at = i;
        if (dual_min_at >= 0) { /* the most negative dual's row leaves */
            for (i = dual_min_at; i + 1 < na; ++i) s->act[i] = s->act[i + 1];
            --na;
            continue;
        }
        memcpy(s->w_z, s->w0, (size_t)n * sizeof(gpad_real));
        for (i = 0; i < na; ++i) {
            const gpad_real *p = s->p_t + (size_t)s->act[i] * n;
            for (j = 0; j < n; ++j) s->w_z[j] += p[j] * s->kkt_y[i];
        }
        /* rows that held before go straight to the exact certificate (it checks every row);
         * new ones, or a refusal, first look for the most violated reduced row */
        if (kept && exact_finish_accept(s, c, b, w, info)) return 1;
        row_residuals(s, s->w_z, s->res_z);
        for (r = 0; r < mr; ++r)
            if (s->res_z[r] - s->tol_red[r] > worst) worst = s->res_z[r] - s->tol_red[r], worst_row = r;
        if (worst_row < 0) return kept ? 0 : exact_finish_accept(s, c, b, w, info);
        if (na == n) return 0; /* no room for another row */
        s->act[na++] = worst_row; /* the most violated row joins */
        joined = 1;
    }
    return 0;
}
