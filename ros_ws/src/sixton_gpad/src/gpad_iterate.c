/* The GPAD iteration (gpad_solve): accelerated dual projected gradient on the scaled, merged
 * problem (gpad_internal.h), with the exact finish tried from the warm start and once the active
 * rows settle (gpad_exact_finish.c), termination certified exactly (gpad_certificate.c), the
 * infeasibility test, and the duals kept between solves (the warm start). */
#include "gpad_internal.h"

#include <string.h>

/* --- the iteration's kernels ---------------------------------------------------------- */

/* w_out <- w0 + P y ; res <- G~ w_out - b~ */
static void primal_from_duals(const gpad_solver *s, const gpad_real *y, gpad_real *w_out, gpad_real *res) {
    gpad_int n = s->n, r, j;
    memcpy(w_out, s->w0, (size_t)n * sizeof(gpad_real));
    for (r = 0; r < s->mr; ++r) {
        const gpad_real *p = s->p_t + (size_t)r * n;
        gpad_real yr = y[r];
        if (yr == 0) continue;
        for (j = 0; j < n; ++j) w_out[j] += p[j] * yr;
    }
    row_residuals(s, w_out, res);
}

/* max_r (res_r - tol_r): <= 0 means every row is within tolerance */
static gpad_real excess_violation(const gpad_solver *s, const gpad_real *res) {
    gpad_real worst = -1;
    gpad_int r;
    for (r = 0; r < s->mr; ++r)
        if (res[r] - s->tol_red[r] > worst) worst = res[r] - s->tol_red[r];
    return worst;
}

/* eps_v * max(1, |V*|) using only what is known: lower <= V* <= upper */
static gpad_real gap_tolerance(gpad_real eps_v, gpad_real lower, gpad_real upper) {
    gpad_real smallest = 0;
    if (lower > 0) smallest = lower;
    else if (upper < 0) smallest = -upper;
    return eps_v * (smallest > 1 ? smallest : 1);
}

/* The result in the caller's variables and rows: w = D w~, and returns max_i (G_i w - b_i) from
 * the scaled residuals res (>= 0). */
static gpad_real unscale_solution(const gpad_solver *s, const gpad_real *w_scaled, const gpad_real *res,
                                  const gpad_real *b, gpad_real *w) {
    gpad_int i, r;
    gpad_real worst = 0;
    for (i = 0; i < s->n; ++i) w[i] = s->d[i] * w_scaled[i];
    for (i = 0; i < s->m; ++i) {
        gpad_real v;
        r = s->row_group[i];
        v = r < 0 ? -b[i] : s->row_alpha[i] / s->row_scale[r] * (res[r] + s->b_red[r]) - b[i];
        if (v > worst) worst = v;
    }
    return worst;
}

/* --- solve, phase by phase ------------------------------------------------------------ */

/* Phase 1: per-solve data: c~, w0 = -H~^-1 c~, merged bounds and row tolerances (scaled). Returns
 * 0, or 1 when a row without variables is already violated (then the QP is infeasible). */
static int solve_prepare(gpad_solver *s, const gpad_real *c, const gpad_real *b, gpad_real eps_g) {
    gpad_int n = s->n, mr = s->mr, i, r, k;
    for (i = 0; i < n; ++i) s->c_scaled[i] = s->d[i] * c[i];
    for (i = 0; i < n; ++i) s->w0[i] = -dot(s->h_inv + (size_t)i * n, s->c_scaled, n);
    for (k = s->member_start[mr]; k < s->m; ++k) { /* zero rows say 0 <= b_i: they may be violated */
        i = s->members[k];
        if (b[i] < -eps_g * (GPAD_FABS(b[i]) > 1 ? GPAD_FABS(b[i]) : 1)) return 1;
    }
    for (r = 0; r < mr; ++r) { /* the tightest member's bound, the smallest member's tolerance */
        gpad_int end = s->member_start[r + 1], tight;
        gpad_real bound, tol;
        k = s->member_start[r];
        tight = i = s->members[k];
        /* the bound by a division, not a stored reciprocal: in float that 1-ulp difference flipped
         * one of test_gpad.py's mixed-scale QPs from solved to the 200000-iteration cap (the
         * tolerance's reciprocal did not) */
        bound = b[i] / s->row_alpha[i];
        tol = (GPAD_FABS(b[i]) > 1 ? GPAD_FABS(b[i]) : 1) * s->row_inv_alpha[i];
        for (++k; k < end; ++k) {
            gpad_real bi, ti;
            i = s->members[k];
            bi = b[i] / s->row_alpha[i];
            ti = (GPAD_FABS(b[i]) > 1 ? GPAD_FABS(b[i]) : 1) * s->row_inv_alpha[i];
            if (bi < bound) bound = bi, tight = i;
            tol = ti < tol ? ti : tol;
        }
        s->b_red[r] = bound;
        s->tol_red[r] = tol;
        s->row_tight[r] = tight;
    }
    for (r = 0; r < mr; ++r) {
        s->b_red[r] *= s->row_scale[r];
        s->tol_red[r] *= eps_g * s->row_scale[r];
    }
    return 0;
}

/* Phase 2: the tests run in gpad_real on scaled data: aim a little inside both tolerances, by the
 * size of their rounding, so the returned point meets them in exact arithmetic too (without it
 * float solves stopped at violations just above eps_v). Returns the eps_v aimed at. */
static gpad_real solve_aim_inside(gpad_solver *s, gpad_real eps_g, gpad_real eps_v) {
    gpad_int r;
    gpad_real inside_g = 1 - 8 * s->n * GPAD_EPS_MACHINE / eps_g, inside_v = 1 - 8 * s->n * GPAD_EPS_MACHINE / eps_v;
    inside_g = inside_g > 0.5f ? inside_g : 0.5f;
    for (r = 0; r < s->mr; ++r) s->tol_red[r] *= inside_g;
    return eps_v * (inside_v > 0.5f ? inside_v : 0.5f);
}

/* Phase 3: the starting duals: zero, or the last solve's, projected into ||y|| <= B (where every
 * optimal y lies, so the certified bound still holds); the averages reset. */
static void solve_start_duals(gpad_solver *s) {
    gpad_int mr = s->mr, r;
    if (!s->settings.warm_start || !s->has_duals) memset(s->lam, 0, (size_t)mr * sizeof(gpad_real));
    else if (s->settings.dual_bound > 0) {
        gpad_real norm = GPAD_SQRT(dot(s->lam, s->lam, mr));
        if (norm > s->settings.dual_bound)
            for (r = 0; r < mr; ++r) s->lam[r] *= s->settings.dual_bound / norm;
    }
    memcpy(s->lam_prev, s->lam, (size_t)mr * sizeof(gpad_real));
    memcpy(s->lam_check, s->lam, (size_t)mr * sizeof(gpad_real));
    memset(s->w_bar, 0, (size_t)s->n * sizeof(gpad_real));
    memset(s->res_bar, 0, (size_t)mr * sizeof(gpad_real));
}

/* Phase 4 (each iteration): the accelerated dual step from lam and lam_prev to lam_next, with the
 * primal points w^ (of the extrapolated duals) and their running average w_bar. */
static void solve_dual_step(gpad_solver *s, gpad_real theta, gpad_real theta_prev) {
    gpad_int n = s->n, mr = s->mr, j, r;
    gpad_real beta = theta * (1 / theta_prev - 1);
    for (r = 0; r < mr; ++r) s->y[r] = s->lam[r] + beta * (s->lam[r] - s->lam_prev[r]);
    primal_from_duals(s, s->y, s->w_hat, s->res_hat);
    for (j = 0; j < n; ++j) s->w_bar[j] = (1 - theta) * s->w_bar[j] + theta * s->w_hat[j];
    for (r = 0; r < mr; ++r) s->res_bar[r] = (1 - theta) * s->res_bar[r] + theta * s->res_hat[r];
    for (r = 0; r < mr; ++r) {
        gpad_real next = s->y[r] + s->inv_lipschitz * s->res_hat[r];
        s->lam_next[r] = next > 0 ? next : 0;
    }
}

/* Phase 5 (each iteration): termination. A cheap trigger on (w^, y); then a pass with the
 * projected duals lam+ >= 0: the candidates z, w^ and w_bar that meet both tolerances in working
 * precision, best objective first, each put to the exact certificate (gpad_certify_exact) with
 * lam+ as its witness; the first that holds is returned (1) into w, SOLVED. Returns 2 when some
 * candidate met the working-precision tests but none the exact certificate; with give_up set
 * that candidate is returned SOLVED_INACCURATE (1). 0: not yet. */
static int solve_terminate(gpad_solver *s, gpad_real eps_v, const gpad_real *c, const gpad_real *b, gpad_real *w,
                           gpad_info *info, int give_up) {
    gpad_int n = s->n, mr = s->mr, i;
    gpad_real v_hat = objective(s->h_scaled, s->c_scaled, s->w_hat, n), gap_hat = -dot(s->y, s->res_hat, mr);
    const gpad_real *cand[3], *cres[3];
    gpad_real cv[3], v_z, lower;
    gpad_cert_real gap = 0, violation = 0, value = 0;
    int q, order[3], passed = 0, k, t;
    if (!((excess_violation(s, s->res_hat) <= 0 || excess_violation(s, s->res_bar) <= 0) &&
          gap_hat <= gap_tolerance(eps_v, v_hat - gap_hat, v_hat)))
        return 0;
    primal_from_duals(s, s->lam_next, s->w_z, s->res_z);
    v_z = objective(s->h_scaled, s->c_scaled, s->w_z, n);
    lower = v_z + dot(s->lam_next, s->res_z, mr);
    cand[0] = s->w_z, cand[1] = s->w_hat, cand[2] = s->w_bar;
    cres[0] = s->res_z, cres[1] = s->res_hat, cres[2] = s->res_bar;
    cv[0] = v_z, cv[1] = v_hat, cv[2] = objective(s->h_scaled, s->c_scaled, s->w_bar, n);
    for (q = 0; q < 3; ++q) /* the candidates meeting the working-precision tests, lowest V first */
        if (excess_violation(s, cres[q]) <= 0 && cv[q] - lower <= gap_tolerance(eps_v, lower, cv[q])) {
            for (k = passed; k > 0 && cv[order[k - 1]] > cv[q]; --k) order[k] = order[k - 1];
            order[k] = q;
            ++passed;
        }
    if (!passed) return 0;
    for (k = 0; k < passed; ++k) {
        q = order[k];
        for (i = 0; i < n; ++i) s->w_cert[i] = s->d[i] * cand[q][i];
        if (gpad_certify_exact(s, s->w_cert, c, b, s->lam_next, &gap, &violation, &value)) break;
    }
    if (k == passed && !give_up) return 2;
    t = k < passed ? q : order[0];
    memcpy(s->lam, s->lam_next, (size_t)mr * sizeof(gpad_real));
    s->has_duals = 1;
    info->status = k < passed ? GPAD_SOLVED : GPAD_SOLVED_INACCURATE;
    info->objective = cv[t];
    info->gap = k < passed ? (gpad_real)gap : -1;
    info->max_violation = unscale_solution(s, cand[t], cres[t], b, w);
    if (k < passed) info->max_violation = (gpad_real)violation;
    info->dual_norm = GPAD_SQRT(dot(s->lam, s->lam, mr));
    return 1;
}

/* Phase 6 (each iteration): accept lam_next; the momentum sequence theta, restarted (with the
 * primal average) when the step undid part of the momentum and adaptive_restart is on. */
static void solve_advance(gpad_solver *s, gpad_real *theta, gpad_real *theta_prev, gpad_info *info) {
    gpad_int mr = s->mr, r;
    gpad_real restart_test = 0;
    if (s->settings.adaptive_restart)
        for (r = 0; r < mr; ++r) restart_test += (s->y[r] - s->lam_next[r]) * (s->lam_next[r] - s->lam[r]);
    memcpy(s->lam_prev, s->lam, (size_t)mr * sizeof(gpad_real));
    memcpy(s->lam, s->lam_next, (size_t)mr * sizeof(gpad_real));
    if (restart_test > 0) {
        *theta = *theta_prev = 1;
        memcpy(s->lam_prev, s->lam, (size_t)mr * sizeof(gpad_real));
        ++info->restarts;
    } else {
        gpad_real t2 = *theta * *theta;
        *theta_prev = *theta;
        *theta = (GPAD_SQRT(t2 * t2 + 4 * t2) - t2) / 2;
    }
}

/* Phase 7 (every infeasibility_check_every iterations): duals growing along d >= 0 with G~'d ~ 0
 * and b~'d < 0 prove the QP infeasible (Farkas). The ray found in working precision is checked
 * again on the caller's data (gpad_infeasibility_certified). Returns 1 then. */
static int solve_infeasible(gpad_solver *s, const gpad_real *b) {
    gpad_int n = s->n, mr = s->mr, j, r;
    gpad_real dmax = 0, bdf = 0, gd_maxf = 0;
    gpad_real *gdf = s->w_z; /* n scratch */
    int found;
    memset(gdf, 0, (size_t)n * sizeof(gpad_real));
    for (r = 0; r < mr; ++r) {
        gpad_real dr = s->lam[r] - s->lam_check[r];
        if (dr <= 0) continue;
        if (dr > dmax) dmax = dr;
        bdf += s->b_red[r] * dr;
        for (j = 0; j < n; ++j) gdf[j] += s->g_red[(size_t)r * n + j] * dr;
    }
    for (j = 0; j < n; ++j)
        if (GPAD_FABS(gdf[j]) > gd_maxf) gd_maxf = GPAD_FABS(gdf[j]);
    found = dmax > 0 && gd_maxf <= s->settings.eps_infeasible * dmax * s->g_norm && bdf < -s->settings.eps_infeasible * dmax;
    if (found) found = gpad_infeasibility_certified(s, b);
    memcpy(s->lam_check, s->lam, (size_t)mr * sizeof(gpad_real));
    return found;
}

/* Do a and b hold the same rows active (> 0)? */
static int same_active_rows(const gpad_real *a, const gpad_real *b, gpad_int mr) {
    gpad_int r;
    for (r = 0; r < mr; ++r)
        if ((a[r] > 0) != (b[r] > 0)) return 0;
    return 1;
}

int gpad_solve(gpad_solver *s, const gpad_real *c, const gpad_real *b, gpad_real *w, gpad_info *info) {
    gpad_int it, uncertified = 0; /* passes of the working-precision tests the exact certificate refused */
    gpad_int stable = 0, finish_tries = 0; /* iterations the active rows held; exact finishes tried */
    gpad_real theta = 1, theta_prev = 1, eps_v;
    gpad_info local;
    if (!info) info = &local;
    memset(info, 0, sizeof *info);
    info->status = GPAD_INVALID_INPUT;
    info->gap = -1;
    if (!s || !c || (!b && s->m > 0) || !w) return GPAD_ERR_NULL_ARGUMENT;
    if (s->magic != GPAD_MAGIC) return GPAD_ERR_NOT_SETUP;
    if (!all_finite(c, (size_t)s->n) || !all_finite(b, (size_t)s->m)) return GPAD_ERR_NOT_FINITE;
    if (solve_prepare(s, c, b, s->settings.eps_g)) {
        info->status = GPAD_PRIMAL_INFEASIBLE;
        return GPAD_OK;
    }
    eps_v = solve_aim_inside(s, s->settings.eps_g, s->settings.eps_v);
    solve_start_duals(s);
    /* the exact finish first from the warm start's rows (zero iterations when they still hold) */
    if (s->settings.exact_finish && gpad_exact_finish(s, s->lam, c, b, w, info)) return GPAD_OK;
    for (it = 0; it < s->settings.max_iter; ++it) {
        int outcome;
        solve_dual_step(s, theta, theta_prev);
        info->iterations = it + 1;
        outcome = solve_terminate(s, eps_v, c, b, w, info, uncertified + 1 >= GPAD_UNCERTIFIED_PATIENCE);
        if (outcome == 1) return GPAD_OK;
        uncertified += outcome == 2;
        /* and again once the iteration's active rows have settled */
        stable = same_active_rows(s->lam_next, s->lam, s->mr) ? stable + 1 : 0;
        if (s->settings.exact_finish && stable >= GPAD_EXACT_FINISH_SETTLED && finish_tries < GPAD_EXACT_FINISH_TRIES) {
            ++finish_tries;
            stable = 0;
            if (gpad_exact_finish(s, s->lam_next, c, b, w, info)) return GPAD_OK;
        }
        solve_advance(s, &theta, &theta_prev, info);
        if ((it + 1) % s->settings.infeasibility_check_every == 0 && s->mr > 0 && solve_infeasible(s, b)) {
            info->status = GPAD_PRIMAL_INFEASIBLE;
            s->has_duals = 0; /* diverging duals are no warm start */
            return GPAD_OK;
        }
    }
    /* cap reached: the averaged primal point, with its violation */
    s->has_duals = 1;
    info->status = GPAD_MAX_ITERATIONS;
    info->objective = objective(s->h_scaled, s->c_scaled, s->w_bar, s->n);
    info->max_violation = unscale_solution(s, s->w_bar, s->res_bar, b, w);
    info->dual_norm = GPAD_SQRT(dot(s->lam, s->lam, s->mr));
    return GPAD_OK;
}

/* ---------------------------------------------------------------------------------------- */
/* Duals (the warm start)                                                                    */

void gpad_reset_duals(gpad_solver *s) {
    if (!s || s->magic != GPAD_MAGIC) return;
    memset(s->lam, 0, (size_t)s->m * sizeof(gpad_real));
    s->has_duals = 0;
}

int gpad_get_duals(const gpad_solver *s, gpad_real *lambda) {
    gpad_int i, r;
    if (!s || !lambda) return GPAD_ERR_NULL_ARGUMENT;
    if (s->magic != GPAD_MAGIC) return GPAD_ERR_NOT_SETUP;
    /* a merged row's multiplier belongs to its tightest member in the last solve */
    for (i = 0; i < s->m; ++i) lambda[i] = 0;
    for (r = 0; r < s->mr; ++r) {
        i = s->row_tight[r];
        lambda[i] = s->lam[r] * s->row_scale[r] / s->row_alpha[i];
    }
    return GPAD_OK;
}

int gpad_set_duals(gpad_solver *s, const gpad_real *lambda) {
    gpad_int i, r;
    if (!s || !lambda) return GPAD_ERR_NULL_ARGUMENT;
    if (s->magic != GPAD_MAGIC) return GPAD_ERR_NOT_SETUP;
    if (!all_finite(lambda, (size_t)s->m)) return GPAD_ERR_NOT_FINITE;
    memset(s->lam, 0, (size_t)s->mr * sizeof(gpad_real));
    for (i = 0; i < s->m; ++i) {
        r = s->row_group[i];
        if (r >= 0 && lambda[i] > 0) s->lam[r] += lambda[i] * s->row_alpha[i] / s->row_scale[r];
    }
    s->has_duals = 1;
    return GPAD_OK;
}
