/* The exact certificate of the GPAD core: what GPAD_SOLVED means, checked in gpad_cert_real
 * (double in both builds) on the caller's own H, G, c and b, whatever the rounding of the
 * iteration (or of the exact finish) that found the point; and the same check of an
 * infeasibility ray found in working precision. */
#include "gpad_internal.h"

#include <math.h>
#include <string.h>

/* Setup's phase 7 (after gpad_setup.c's six): the exact certificate's data: the caller's H
 * (symmetrised as phase 3 does) and G in gpad_cert_real, and H's Cholesky factor and inverse in
 * it. */
int gpad_setup_certificate(gpad_solver *s, const gpad_real *H, const gpad_real *G) {
    gpad_int n = s->n, i, j, r, k;
    gpad_cert_real *a = s->cert_l;
    for (i = 0; i < n; ++i)
        for (j = 0; j < n; ++j)
            s->cert_h[(size_t)i * n + j] = 0.5 * ((gpad_cert_real)H[(size_t)i * n + j] + (gpad_cert_real)H[(size_t)j * n + i]);
    for (i = 0; i < s->m * n; ++i) s->cert_g[i] = (gpad_cert_real)G[i];
    for (i = 0; i < s->m; ++i) {
        s->cert_g_l1[i] = 0;
        for (j = 0; j < n; ++j) s->cert_g_l1[i] += fabs(s->cert_g[(size_t)i * n + j]);
    }
    /* each merged row's direction u_r = G_f / ||G_f|| (f its first member) in double; every member
     * i is G_i = a_i u_r + e_i with ||e_i||_1 <= dev_i, so G_i w = a_i (u_r . w) + e_i . w exactly:
     * the row pass costs one product per merged row, not per original row */
    for (r = 0; r < s->mr; ++r) {
        const gpad_cert_real *gf = s->cert_g + (size_t)s->members[s->member_start[r]] * n;
        gpad_cert_real norm = 0, *u = s->cert_q; /* scratch at setup */
        for (j = 0; j < n; ++j) norm += gf[j] * gf[j];
        norm = sqrt(norm);
        for (j = 0; j < n; ++j) u[j] = s->cert_ut[(size_t)j * s->mr + r] = gf[j] / norm;
        for (k = s->member_start[r]; k < s->member_start[r + 1]; ++k) {
            const gpad_cert_real *gi = s->cert_g + (size_t)s->members[k] * n;
            gpad_cert_real ai = 0, dev = 0;
            i = s->members[k];
            for (j = 0; j < n; ++j) ai += gi[j] * u[j];
            for (j = 0; j < n; ++j) dev += fabs(gi[j] - ai * u[j]);
            s->cert_a[i] = ai;
            /* dev's own rounding, and u's: a few n eps of the row's size, taken 16 times over */
            s->cert_dev[i] = dev + 16.0 * (gpad_cert_real)(n + 2) * GPAD_CERT_EPS_MACHINE * s->cert_g_l1[i];
        }
    }
    for (k = s->member_start[s->mr]; k < s->m; ++k) { /* zero rows */
        s->cert_a[s->members[k]] = 0;
        s->cert_dev[s->members[k]] = 0;
    }
    memcpy(a, s->cert_h, (size_t)n * n * sizeof(gpad_cert_real));
    if (!gpad_cholesky_cert(a, n)) return GPAD_ERR_NOT_POSITIVE_DEFINITE;
    gpad_inverse_cert(a, s->cert_hinv, n);
    return GPAD_OK;
}

/* --- the check -------------------------------------------------------------------------- */

/* The rows' half of the certificate: (G w - b)_i <= eps_g max(1, |b_i|) for every i after the
 * rounding of its sum (gamma x its magnitudes) and the deviation of G_i from a_i u_r. Returns 1
 * if every row holds; *violation = max(0, max_i (Gw-b)_i). Scratch: cert_q (w in the
 * certificate's type), cert_res (u_r . w per merged row). */
static int certificate_rows(const gpad_solver *s, const gpad_real *w, const gpad_real *b, gpad_cert_real gamma,
                            gpad_cert_real *violation) {
    gpad_int n = s->n, i, j, r;
    gpad_cert_real *q = s->cert_q, *rows = s->cert_res;
    gpad_cert_real eps_g = s->settings.eps_g, worst = 0, w_max = 0;
    int rows_ok = 1;
    for (j = 0; j < n; ++j) {
        q[j] = w[j]; /* w in the certificate's type, once */
        if (fabs(q[j]) > w_max) w_max = fabs(q[j]);
    }
    for (r = 0; r < s->mr; ++r) rows[r] = 0;
    for (j = 0; j < n; ++j) { /* u_r . w down the columns of U' (vectorised, as row_residuals) */
        const gpad_cert_real *ut = s->cert_ut + (size_t)j * s->mr;
        gpad_cert_real wj = q[j];
        for (r = 0; r < s->mr; ++r) rows[r] += ut[r] * wj;
    }
    for (i = 0; i < s->m; ++i) {
        gpad_cert_real bi = fabs((gpad_cert_real)b[i]);
        r = s->row_group[i];
        /* (G w - b)_i = a_i (u_r . w) - b_i + e_i . w, |e_i . w| <= dev_i ||w||_inf */
        gpad_cert_real t = (r < 0 ? 0 : s->cert_a[i] * rows[r]) - (gpad_cert_real)b[i];
        /* the sums' magnitudes, bounded without a second sum: |b_i| + ||G_i||_1 ||w||_inf */
        gpad_cert_real mag = bi + (s->cert_g_l1[i] + fabs(s->cert_a[i])) * w_max;
        worst = t > worst ? t : worst;
        /* the row within its tolerance after its own rounding and its deviation from a_i u_r */
        rows_ok &= t + s->cert_dev[i] * w_max + gamma * mag <= eps_g * (bi > 1 ? bi : 1);
    }
    *violation = worst;
    return rows_ok;
}

/* V(w) = sum_i w_i (1/2 (Hw)_i + c_i) on the caller's H and c, and its sum of magnitudes. */
static gpad_cert_real certificate_value(const gpad_solver *s, const gpad_real *w, const gpad_real *c,
                                        gpad_cert_real *v_mag) {
    gpad_int n = s->n, i, j;
    gpad_cert_real v = 0, mag = 0;
    for (i = 0; i < n; ++i) {
        const gpad_cert_real *h = s->cert_h + (size_t)i * n;
        gpad_cert_real hw = 0, hw_mag = 0, wi = w[i];
        for (j = 0; j < n; ++j) {
            gpad_cert_real hwj = h[j] * (gpad_cert_real)w[j];
            hw += hwj;
            hw_mag += fabs(hwj);
        }
        v += wi * (0.5 * hw + (gpad_cert_real)c[i]);
        mag += fabs(wi) * (0.5 * hw_mag + fabs((gpad_cert_real)c[i]));
    }
    *v_mag = mag;
    return v;
}

/* The dual function at lam and the magnitudes of its sums (for the rounding margin). */
typedef struct {
    gpad_cert_real lower;   /* d = -1/2 q'H^-1 q - lambda'b <= V* */
    gpad_cert_real yhy_mag, yr_mag, lb_mag, q_err;
} dual_lower_bound;

/* d(lambda) with q = c + G'lambda (lambda on each reduced row's tightest member, in the original
 * rows) and q'H^-1 q = y'Hy - 2 y'r + r'H^-1 r, y = H^-1 q, r = H y - q: one refinement step, so
 * the Cholesky's rounding enters only squared. Leaves y in cert_y (scratch: cert_q, cert_y + n). */
static dual_lower_bound certificate_dual(const gpad_solver *s, const gpad_real *c, const gpad_real *b,
                                         const gpad_real *lam) {
    gpad_int n = s->n, i, j, r;
    gpad_cert_real *q = s->cert_q, *y = s->cert_y, *res = s->cert_y + n;
    gpad_cert_real lb = 0, yhy = 0, yr = 0, corr = 0;
    dual_lower_bound d = {0, 0, 0, 0, 0};
    for (j = 0; j < n; ++j) q[j] = c[j];
    for (r = 0; r < s->mr; ++r) { /* q = c + G'lambda, lambda on each reduced row's tightest member */
        gpad_cert_real li;
        i = s->row_tight[r];
        if (!(lam[r] > 0)) continue;
        li = (gpad_cert_real)lam[r] * (gpad_cert_real)s->row_scale[r] / (gpad_cert_real)s->row_alpha[i];
        for (j = 0; j < n; ++j) {
            gpad_cert_real lg = li * s->cert_g[(size_t)i * n + j];
            q[j] += lg;
            d.q_err += fabs(lg);
        }
        lb += li * (gpad_cert_real)b[i];
        d.lb_mag += fabs(li * (gpad_cert_real)b[i]);
    }
    for (j = 0; j < n; ++j) d.q_err += fabs((gpad_cert_real)c[j]);
    matvec_cert(s->cert_hinv, q, y, n); /* y ~ H^-1 q; the refinement below makes the bound exact */
    for (i = 0; i < n; ++i) { /* r = H y - q; y'Hy; y'r */
        const gpad_cert_real *h = s->cert_h + (size_t)i * n;
        gpad_cert_real hy = 0, hy_mag = 0;
        for (j = 0; j < n; ++j) {
            gpad_cert_real hyj = h[j] * y[j];
            hy += hyj;
            hy_mag += fabs(hyj);
        }
        res[i] = hy - q[i];
        yhy += y[i] * hy;
        d.yhy_mag += fabs(y[i]) * hy_mag;
    }
    for (i = 0; i < n; ++i) {
        yr += y[i] * res[i];
        d.yr_mag += fabs(y[i] * res[i]);
    }
    matvec_cert(s->cert_hinv, res, q, n); /* H^-1 r: r is tiny, its own rounding does not matter */
    for (i = 0; i < n; ++i) corr += res[i] * q[i];
    d.lower = -0.5 * (yhy - 2 * yr + (corr > 0 ? corr : 0)) - lb;
    return d;
}


/* Does w (original variables, as returned) meet both tolerances for the caller's c and b, with
 * the duals lam (reduced rows, >= 0) as the witness? In gpad_cert_real on the caller's data:
 *   rows  (G w - b)_i <= eps_g max(1, |b_i|) for every i;
 *   gap   V(w) - d <= eps_v max(1, |V*|) (bounded with lower d <= V* <= V(w)), where
 *         d = -1/2 q'H^-1 q - lambda'b, q = c + G'lambda, is the dual function at the duals lambda
 *         mapped to the original rows: a lower bound on V* for any lambda >= 0 (weak duality),
 *         whatever the rounding of the iteration that found it. q'H^-1 q = y'Hy - 2 y'r + r'H^-1 r
 *         with y = H^-1 q and r = H y - q: one refinement step, so the Cholesky's rounding enters
 *         only squared. What is left of the double rounding (each sum within (terms) x its size
 *         of magnitudes x eps) is added to the gap before it is compared.
 * Returns 1 if both hold; *gap, *violation (max(0, max_i (Gw-b)_i)) and *value (V(w)) are set
 * either way. */
int gpad_certify_exact(const gpad_solver *s, const gpad_real *w, const gpad_real *c, const gpad_real *b,
                       const gpad_real *lam, gpad_cert_real *gap, gpad_cert_real *violation, gpad_cert_real *value) {
    gpad_int n = s->n, j;
    const gpad_cert_real *y = s->cert_y;
    gpad_cert_real eps_v = s->settings.eps_v, v, v_mag, margin, smallest = 0;
    gpad_cert_real gamma = 2.0 * (gpad_cert_real)(n + s->m + 4) * GPAD_CERT_EPS_MACHINE;
    int rows_ok = certificate_rows(s, w, b, gamma, violation);
    dual_lower_bound d;
    v = certificate_value(s, w, c, &v_mag);
    d = certificate_dual(s, c, b, lam);
    /* q's own rounding moves q'H^-1 q by about 2 |dq| |y| (|dq| <= gamma x q's magnitudes) */
    margin = gamma * (v_mag + 0.5 * d.yhy_mag + d.yr_mag + d.lb_mag);
    for (j = 0; j < n; ++j) margin += 2 * gamma * d.q_err * fabs(y[j]);
    *gap = v - d.lower;
    *value = v;
    if (d.lower > 0) smallest = d.lower;
    else if (v < 0) smallest = -v;
    return rows_ok && *gap + margin <= eps_v * (smallest > 1 ? smallest : 1);
}

/* The ray d = lam - lam_check (> 0 parts) that the iteration found in working precision, mapped
 * to the original rows (on each reduced row's tightest member) and checked again on the caller's
 * G and b in gpad_cert_real, relative to its own magnitudes: G'd ~ 0 and b'd < 0 (Farkas). In
 * float, badly scaled feasible QPs passed the scaled test alone (69 of 200 MPC QPs in raw (RPS)^2
 * units without variable scaling; test_gpad_mpc_qps.py). Scratch: cert_q. */
int gpad_infeasibility_certified(const gpad_solver *s, const gpad_real *b) {
    gpad_int n = s->n, mr = s->mr, i, j, r;
    gpad_cert_real *gd = s->cert_q, bd = 0, gd_max = 0, d_mag = 0, b_mag = 0;
    for (j = 0; j < n; ++j) gd[j] = 0;
    for (r = 0; r < mr; ++r) {
        gpad_cert_real dr = (gpad_cert_real)s->lam[r] - (gpad_cert_real)s->lam_check[r], di, gi_max = 0;
        if (dr <= 0) continue;
        i = s->row_tight[r];
        di = dr * (gpad_cert_real)s->row_scale[r] / (gpad_cert_real)s->row_alpha[i];
        for (j = 0; j < n; ++j) {
            gd[j] += di * s->cert_g[(size_t)i * n + j];
            if (fabs(s->cert_g[(size_t)i * n + j]) > gi_max) gi_max = fabs(s->cert_g[(size_t)i * n + j]);
        }
        bd += di * (gpad_cert_real)b[i];
        d_mag += di * gi_max;
        b_mag += di * (fabs((gpad_cert_real)b[i]) > 1 ? fabs((gpad_cert_real)b[i]) : 1);
    }
    for (j = 0; j < n; ++j)
        if (fabs(gd[j]) > gd_max) gd_max = fabs(gd[j]);
    return gd_max <= s->settings.eps_infeasible * d_mag && bd < -s->settings.eps_infeasible * b_mag;
}
