/* GPAD solver core. See include/gpad.h for the problem, the API and the memory rules.
 *
 * Internally the solver works on a scaled, merged copy of the problem:
 *   variables   w = D w~,  D = diag(H)^(-1/2) (or I)        H~ = D H D, c~ = D c
 *   rows        every original row i is alpha_i * u_i with ||u_i|| = 1; rows with the same u
 *               (positive multiples of each other) share one reduced row r, whose bound is the
 *               tightest member's: b~_r = s_r * min_i b_i / alpha_i; s_r is the row scale
 *               (unit norm in w~ and/or Jacobi, diag(G~ H~^-1 G~') = 1).
 * The iteration needs only P = -H~^-1 G~' and G~ (two n x m products per iteration) and never
 * forms the m x m dual Hessian.
 */
#include "gpad.h"

#include <stdint.h>
#include <string.h>

#define GPAD_MAGIC 0x47504144u /* "GPAD": marks a handle made by gpad_setup */
#define ALIGN_BYTES 16u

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
                                   certify_exact), not two chains of triangular solves */
    gpad_cert_real *cert_res;   /* u_r . w per merged row (m) */
    gpad_real *w_cert;          /* a candidate in original variables (n) */
    /* the exact finish (settings.polish): the working rows, their dual Hessian and duals */
    gpad_int *act;              /* reduced rows held as equalities (n at most) */
    gpad_real *kkt;             /* M_AA = G~_A H~^-1 G~_A' (n x n), factored in place */
    gpad_real *kkt_inv;         /* its inverse (n x n), formed when the factor is: a kept factor
                                   then costs one matrix-vector product per solve */
    gpad_real *kkt_rhs;         /* G~_A w0 - b~_A (n) */
    gpad_real *kkt_y;           /* duals of the working rows (n) */
    gpad_real *lam_polish;      /* the duals of a polished point in all reduced rows (m) */
    gpad_int *kkt_rows;         /* the rows kkt holds the factor of (n), kkt_count of them; -1: none */
    gpad_int kkt_count;
};

/* ---------------------------------------------------------------------------------------- */
/* Workspace carving                                                                         */

static size_t align_up(size_t bytes) { return (bytes + ALIGN_BYTES - 1u) / ALIGN_BYTES * ALIGN_BYTES; }

typedef struct {
    unsigned char *next;
    size_t left;
} carver;

static void *carve(carver *cv, size_t bytes) {
    void *p;
    bytes = align_up(bytes);
    if (bytes > cv->left) return NULL;
    p = cv->next;
    cv->next += bytes;
    cv->left -= bytes;
    return p;
}

static size_t layout_bytes(gpad_int n, gpad_int m) {
    size_t nn = (size_t)n, mm = (size_t)m, r = sizeof(gpad_real);
    size_t total = align_up(sizeof(struct gpad_solver)) + ALIGN_BYTES; /* + alignment slack */
    total += align_up(nn * r) * 6u + align_up(nn * nn * r) * 4u;      /* n arrays, H~, H~^-1, 2 scratch */
    total += align_up(mm * sizeof(gpad_int)) * 2u + align_up(mm * r) * 2u; /* row_group, row_tight, alpha, 1/alpha */
    total += align_up(mm * sizeof(gpad_int)) + align_up((mm + 1) * sizeof(gpad_int)); /* members */
    total += align_up(mm * nn * r) * 3u;                             /* G~, G~', P' */
    total += align_up(mm * r) * 11u;                                 /* per reduced row */
    total += align_up(nn * nn * sizeof(gpad_cert_real)) * 2u + align_up(mm * nn * sizeof(gpad_cert_real)) +
             align_up(nn * sizeof(gpad_cert_real)) * 3u + align_up(nn * r) +
             align_up(mm * sizeof(gpad_cert_real)) * 4u + align_up(mm * nn * sizeof(gpad_cert_real)); /* the exact certificate */
    total += align_up(nn * sizeof(gpad_int)) * 2u + align_up(nn * nn * r) * 2u + align_up(nn * r) * 2u +
             align_up(mm * r);                                       /* polish */
    total += align_up(nn * nn * sizeof(gpad_cert_real));             /* cert_hinv */
    return total;
}

size_t gpad_workspace_size(gpad_int n, gpad_int m) {
    if (n < 1 || m < 0) return 0;
    return layout_bytes(n, m);
}

/* ---------------------------------------------------------------------------------------- */
/* Settings                                                                                  */

void gpad_default_settings(gpad_settings *s) {
    if (!s) return;
    s->max_iter = GPAD_DEFAULT_MAX_ITER;
    s->eps_g = GPAD_DEFAULT_EPS_G;
    s->eps_v = GPAD_DEFAULT_EPS_V;
    s->warm_start = GPAD_DEFAULT_WARM_START;
    s->scale_variables = GPAD_DEFAULT_SCALE_VARIABLES;
    s->scale_rows = GPAD_DEFAULT_SCALE_ROWS;
    s->remove_duplicates = GPAD_DEFAULT_REMOVE_DUPLICATES;
    s->jacobi = GPAD_DEFAULT_JACOBI;
    s->adaptive_restart = GPAD_DEFAULT_ADAPTIVE_RESTART;
    s->infeasibility_check_every = GPAD_DEFAULT_INFEASIBILITY_CHECK_EVERY;
    s->eps_infeasible = GPAD_DEFAULT_EPS_INFEASIBLE;
    s->dual_bound = GPAD_DEFAULT_DUAL_BOUND;
    s->polish = GPAD_DEFAULT_POLISH;
}

static int is_flag(int v) { return v == 0 || v == 1; }
/* NaN and inf fail. Bit test, not v == v: the paper's -ffast-math lets GCC assume no NaN. */
static int is_finite(gpad_real v) {
#ifdef GPAD_FLOAT
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    return (u & 0x7f800000u) != 0x7f800000u;
#else
    uint64_t u;
    memcpy(&u, &v, sizeof u);
    return (u & 0x7ff0000000000000ull) != 0x7ff0000000000000ull;
#endif
}

int gpad_validate_settings(const gpad_settings *s, const char **bad_field) {
    const char *bad = NULL;
    if (!s) bad = "settings";
    else if (s->max_iter < 1) bad = "max_iter";
    else if (!(s->eps_g > 0) || !is_finite(s->eps_g)) bad = "eps_g";
    else if (!(s->eps_v > 0) || !is_finite(s->eps_v)) bad = "eps_v";
    else if (!is_flag(s->warm_start)) bad = "warm_start";
    else if (!is_flag(s->scale_variables)) bad = "scale_variables";
    else if (!is_flag(s->scale_rows)) bad = "scale_rows";
    else if (!is_flag(s->remove_duplicates)) bad = "remove_duplicates";
    else if (!is_flag(s->jacobi)) bad = "jacobi";
    else if (!is_flag(s->adaptive_restart)) bad = "adaptive_restart";
    else if (s->infeasibility_check_every < 1) bad = "infeasibility_check_every";
    else if (!(s->eps_infeasible > 0) || !is_finite(s->eps_infeasible)) bad = "eps_infeasible";
    else if (!is_finite(s->dual_bound)) bad = "dual_bound";
    else if (!is_flag(s->polish)) bad = "polish";
    if (bad_field) *bad_field = bad;
    return bad ? GPAD_ERR_BAD_SETTINGS : GPAD_OK;
}

/* ---------------------------------------------------------------------------------------- */
/* Small dense linear algebra                                                                */

static gpad_real dot(const gpad_real *a, const gpad_real *b, gpad_int n) {
    gpad_real s = 0;
    gpad_int j;
    for (j = 0; j < n; ++j) s += a[j] * b[j];
    return s;
}

/* 1/2 w'Hw + c'w */
static gpad_real objective(const gpad_real *h, const gpad_real *c, const gpad_real *w, gpad_int n) {
    gpad_real v = 0;
    gpad_int i;
    for (i = 0; i < n; ++i) v += w[i] * (0.5f * dot(h + (size_t)i * n, w, n) + c[i]);
    return v;
}

/* NaN and inf of the certificate's type fail (bit test, as is_finite). */
static int is_finite_cert(gpad_cert_real v) {
    uint64_t u;
    memcpy(&u, &v, sizeof u);
    return (u & 0x7ff0000000000000ull) != 0x7ff0000000000000ull;
}

/* In-place Cholesky A = L L' (lower triangle of a, its diagonal stored as 1 / L_jj; 0 if not
 * positive definite), x <- L^-1 x (forward), x <- L'^-1 x (backward) and inv <- A^-1 (inverse,
 * column by column; A symmetric, so rows too), for one real type: defined once for the
 * iteration's gpad_real and once for the certificate's gpad_cert_real. */
#define GPAD_DEFINE_CHOLESKY(suffix, real, root, finite)                                             \
    static int cholesky##suffix(real *a, gpad_int n) {                                               \
        gpad_int i, j, k;                                                                            \
        for (j = 0; j < n; ++j) {                                                                    \
            real diag = a[(size_t)j * n + j];                                                        \
            for (k = 0; k < j; ++k) diag -= a[(size_t)j * n + k] * a[(size_t)j * n + k];             \
            if (!(diag > 0) || !finite(diag)) return 0;                                              \
            diag = 1 / root(diag);                                                                   \
            a[(size_t)j * n + j] = diag; /* the diagonal holds 1 / L_jj: no division per solve */   \
            for (i = j + 1; i < n; ++i) {                                                            \
                real t = a[(size_t)i * n + j];                                                       \
                for (k = 0; k < j; ++k) t -= a[(size_t)i * n + k] * a[(size_t)j * n + k];            \
                a[(size_t)i * n + j] = t * diag;                                                     \
            }                                                                                        \
        }                                                                                            \
        return 1;                                                                                    \
    }                                                                                                \
    static void forward##suffix(const real *l, real *x, gpad_int n) {                                \
        gpad_int i, k;                                                                               \
        for (i = 0; i < n; ++i) {                                                                    \
            real t = x[i];                                                                           \
            for (k = 0; k < i; ++k) t -= l[(size_t)i * n + k] * x[k];                                \
            x[i] = t * l[(size_t)i * n + i];                                                         \
        }                                                                                            \
    }                                                                                                \
    static void backward##suffix(const real *l, real *x, gpad_int n) {                               \
        gpad_int i, k;                                                                               \
        for (i = n - 1; i >= 0; --i) {                                                               \
            real t = x[i];                                                                           \
            for (k = i + 1; k < n; ++k) t -= l[(size_t)k * n + i] * x[k];                            \
            x[i] = t * l[(size_t)i * n + i];                                                         \
        }                                                                                            \
    }                                                                                                \
    static void inverse##suffix(const real *l, real *inv, gpad_int n) {                              \
        gpad_int i, j;                                                                               \
        for (i = 0; i < n; ++i) {                                                                    \
            real *col = inv + (size_t)i * n;                                                         \
            for (j = 0; j < n; ++j) col[j] = 0;                                                      \
            col[i] = 1;                                                                              \
            forward##suffix(l, col, n);                                                              \
            backward##suffix(l, col, n);                                                             \
        }                                                                                            \
    }

GPAD_DEFINE_CHOLESKY(, gpad_real, GPAD_SQRT, is_finite)
GPAD_DEFINE_CHOLESKY(_cert, gpad_cert_real, sqrt, is_finite_cert)

/* Largest eigenvalue of a symmetric matrix a (n x n, destroyed), cyclic Jacobi rotations. */
static gpad_real max_eigenvalue(gpad_real *a, gpad_int n) {
    gpad_int sweep, p, q, k;
    gpad_real best;
    for (sweep = 0; sweep < 60; ++sweep) {
        gpad_real off = 0, total = 0;
        for (p = 0; p < n; ++p)
            for (q = 0; q < n; ++q) {
                gpad_real v = a[(size_t)p * n + q] * a[(size_t)p * n + q];
                total += v;
                if (p != q) off += v;
            }
        if (off <= GPAD_EPS_MACHINE * GPAD_EPS_MACHINE * total) break;
        for (p = 0; p < n - 1; ++p)
            for (q = p + 1; q < n; ++q) {
                gpad_real apq = a[(size_t)p * n + q], app, aqq, theta, t, cs, sn;
                if (apq == 0) continue;
                app = a[(size_t)p * n + p];
                aqq = a[(size_t)q * n + q];
                theta = (aqq - app) / (2 * apq);
                t = (theta >= 0 ? 1 : -1) / (GPAD_FABS(theta) + GPAD_SQRT(theta * theta + 1));
                cs = 1 / GPAD_SQRT(t * t + 1);
                sn = t * cs;
                for (k = 0; k < n; ++k) { /* columns p, q */
                    gpad_real akp = a[(size_t)k * n + p], akq = a[(size_t)k * n + q];
                    a[(size_t)k * n + p] = cs * akp - sn * akq;
                    a[(size_t)k * n + q] = sn * akp + cs * akq;
                }
                for (k = 0; k < n; ++k) { /* rows p, q */
                    gpad_real apk = a[(size_t)p * n + k], aqk = a[(size_t)q * n + k];
                    a[(size_t)p * n + k] = cs * apk - sn * aqk;
                    a[(size_t)q * n + k] = sn * apk + cs * aqk;
                }
            }
    }
    best = a[0];
    for (p = 1; p < n; ++p)
        if (a[(size_t)p * n + p] > best) best = a[(size_t)p * n + p];
    return best;
}

/* ---------------------------------------------------------------------------------------- */
/* Setup                                                                                     */

static int all_finite(const gpad_real *v, size_t count) {
    size_t i;
    for (i = 0; i < count; ++i)
        if (!is_finite(v[i])) return 0;
    return 1;
}

static int carve_all(gpad_solver *s, carver *cv) {
    size_t n = (size_t)s->n, m = (size_t)s->m, r = sizeof(gpad_real);
    gpad_real **nvec[] = {&s->d, &s->c_scaled, &s->w0, &s->w_hat, &s->w_bar, &s->w_z};
    gpad_real **mvec[] = {&s->row_scale, &s->b_red, &s->tol_red, &s->lam, &s->lam_prev, &s->lam_next,
                          &s->lam_check, &s->y, &s->res_hat, &s->res_bar, &s->res_z};
    size_t i;
    for (i = 0; i < sizeof nvec / sizeof nvec[0]; ++i)
        if (!(*nvec[i] = (gpad_real *)carve(cv, n * r))) return 0;
    if (!(s->h_scaled = (gpad_real *)carve(cv, n * n * r))) return 0;
    if (!(s->h_inv = (gpad_real *)carve(cv, n * n * r))) return 0;
    if (!(s->row_group = (gpad_int *)carve(cv, m * sizeof(gpad_int)))) return 0;
    if (!(s->row_tight = (gpad_int *)carve(cv, m * sizeof(gpad_int)))) return 0;
    if (!(s->members = (gpad_int *)carve(cv, m * sizeof(gpad_int)))) return 0;
    if (!(s->member_start = (gpad_int *)carve(cv, (m + 1) * sizeof(gpad_int)))) return 0;
    if (!(s->row_alpha = (gpad_real *)carve(cv, m * r))) return 0;
    if (!(s->row_inv_alpha = (gpad_real *)carve(cv, m * r))) return 0;
    if (!(s->g_red = (gpad_real *)carve(cv, m * n * r))) return 0;
    if (!(s->g_red_t = (gpad_real *)carve(cv, m * n * r))) return 0;
    if (!(s->p_t = (gpad_real *)carve(cv, m * n * r))) return 0;
    for (i = 0; i < sizeof mvec / sizeof mvec[0]; ++i)
        if (!(*mvec[i] = (gpad_real *)carve(cv, m * r))) return 0;
    if (!(s->cert_h = (gpad_cert_real *)carve(cv, n * n * sizeof(gpad_cert_real)))) return 0;
    if (!(s->cert_l = (gpad_cert_real *)carve(cv, n * n * sizeof(gpad_cert_real)))) return 0;
    if (!(s->cert_g = (gpad_cert_real *)carve(cv, m * n * sizeof(gpad_cert_real)))) return 0;
    if (!(s->cert_q = (gpad_cert_real *)carve(cv, n * sizeof(gpad_cert_real)))) return 0;
    if (!(s->cert_g_l1 = (gpad_cert_real *)carve(cv, m * sizeof(gpad_cert_real)))) return 0;
    if (!(s->cert_ut = (gpad_cert_real *)carve(cv, m * n * sizeof(gpad_cert_real)))) return 0;
    if (!(s->cert_a = (gpad_cert_real *)carve(cv, m * sizeof(gpad_cert_real)))) return 0;
    if (!(s->cert_dev = (gpad_cert_real *)carve(cv, m * sizeof(gpad_cert_real)))) return 0;
    if (!(s->cert_res = (gpad_cert_real *)carve(cv, m * sizeof(gpad_cert_real)))) return 0;
    if (!(s->cert_y = (gpad_cert_real *)carve(cv, 2 * n * sizeof(gpad_cert_real)))) return 0;
    if (!(s->w_cert = (gpad_real *)carve(cv, n * r))) return 0;
    if (!(s->act = (gpad_int *)carve(cv, n * sizeof(gpad_int)))) return 0;
    if (!(s->kkt_rows = (gpad_int *)carve(cv, n * sizeof(gpad_int)))) return 0;
    s->kkt_count = -1;
    if (!(s->kkt = (gpad_real *)carve(cv, n * n * r))) return 0;
    if (!(s->kkt_y = (gpad_real *)carve(cv, n * r))) return 0;
    if (!(s->kkt_inv = (gpad_real *)carve(cv, n * n * r))) return 0;
    if (!(s->kkt_rhs = (gpad_real *)carve(cv, n * r))) return 0;
    if (!(s->cert_hinv = (gpad_cert_real *)carve(cv, n * n * sizeof(gpad_cert_real)))) return 0;
    if (!(s->lam_polish = (gpad_real *)carve(cv, m * r))) return 0;
    return 1;
}

/* ||g||_2 without underflow or overflow of the squares (rows may be 1e-20 or 1e20 in float) */
static gpad_real row_norm(const gpad_real *g, gpad_int n) {
    gpad_real biggest = 0, sum = 0;
    gpad_int j;
    for (j = 0; j < n; ++j)
        if (GPAD_FABS(g[j]) > biggest) biggest = GPAD_FABS(g[j]);
    if (biggest == 0) return 0;
    for (j = 0; j < n; ++j) {
        gpad_real t = g[j] / biggest;
        sum += t * t;
    }
    return biggest * GPAD_SQRT(sum);
}

/* Group rows into reduced rows (unit directions u_r stored in g_red, original coordinates). */
static void merge_rows(gpad_solver *s, const gpad_real *G) {
    gpad_int n = s->n, i, j, r;
    for (i = 0; i < s->m; ++i) {
        s->row_alpha[i] = row_norm(G + (size_t)i * n, n);
        s->row_inv_alpha[i] = s->row_alpha[i] > 0 ? 1 / s->row_alpha[i] : 0;
    }
    s->mr = 0;
    for (i = 0; i < s->m; ++i) {
        const gpad_real *gi = G + (size_t)i * n;
        gpad_real alpha = s->row_alpha[i];
        gpad_real *u = s->g_red + (size_t)s->mr * n;
        /* only an all-zero row carries no direction: it says 0 <= b_i. A row that is merely small
         * beside the others is a constraint like any other (its own units): it is kept. */
        if (!(alpha > 0)) {
            s->row_group[i] = -1;
            continue;
        }
        for (j = 0; j < n; ++j) u[j] = gi[j] / alpha;
        s->row_group[i] = s->mr;
        if (s->settings.remove_duplicates) {
            for (r = 0; r < s->mr; ++r) {
                const gpad_real *ur = s->g_red + (size_t)r * n;
                for (j = 0; j < n; ++j)
                    if (GPAD_FABS(ur[j] - u[j]) > 64 * GPAD_EPS_MACHINE) break;
                if (j == n) break;
            }
            s->row_group[i] = r;
            if (r < s->mr) continue;
        }
        ++s->mr;
    }
    /* without merging or row scaling a reduced row keeps its original size */
    for (i = s->m - 1; i >= 0; --i) {
        r = s->row_group[i];
        if (r < 0) continue;
        s->row_scale[r] = s->settings.scale_rows ? 1 : s->row_alpha[i];
        s->row_tight[r] = i;
    }
}

/* --- setup, phase by phase ------------------------------------------------------------ */

/* Phase 1: the arguments (sizes, workspace, settings, finite and symmetric H). */
static int setup_check_inputs(size_t bytes, gpad_int n, gpad_int m, const gpad_real *H, const gpad_real *G,
                              const gpad_settings *settings) {
    gpad_real hmax = 0;
    gpad_int i, j;
    int err;
    if (n < 1 || m < 0) return GPAD_ERR_BAD_SIZE;
    if (bytes < layout_bytes(n, m)) return GPAD_ERR_WORKSPACE_SMALL;
    if ((err = gpad_validate_settings(settings, NULL)) != GPAD_OK) return err;
    if (!all_finite(H, (size_t)n * n) || !all_finite(G, (size_t)m * n)) return GPAD_ERR_NOT_FINITE;
    for (i = 0; i < n * n; ++i)
        if (GPAD_FABS(H[i]) > hmax) hmax = GPAD_FABS(H[i]);
    for (i = 0; i < n; ++i)
        for (j = 0; j < i; ++j)
            if (GPAD_FABS(H[(size_t)i * n + j] - H[(size_t)j * n + i]) > 100 * GPAD_EPS_MACHINE * hmax)
                return GPAD_ERR_NOT_POSITIVE_DEFINITE;
    return GPAD_OK;
}

/* Phase 2: the solver and its arrays carved from the caller's workspace, plus the setup scratch
 * (the Cholesky factor l and the n x n eigenproblem k). NULL if the workspace is too small. */
static gpad_solver *setup_carve(void *workspace, size_t bytes, gpad_int n, gpad_int m, const gpad_settings *settings,
                                gpad_real **l, gpad_real **k) {
    carver cv;
    gpad_solver *s;
    uintptr_t addr = (uintptr_t)workspace;
    cv.next = (unsigned char *)workspace + (align_up(addr) - addr);
    cv.left = bytes - (align_up(addr) - addr);
    s = (gpad_solver *)carve(&cv, sizeof *s);
    if (!s) return NULL;
    memset(s, 0, sizeof *s);
    s->n = n;
    s->m = m;
    s->settings = *settings;
    if (!carve_all(s, &cv)) return NULL;
    *l = (gpad_real *)carve(&cv, (size_t)n * n * sizeof(gpad_real));
    *k = (gpad_real *)carve(&cv, (size_t)n * n * sizeof(gpad_real));
    return *l && *k ? s : NULL;
}

/* Phase 3: variable scaling D, H~ = D H D (symmetrised), its Cholesky factor l and H~^-1. */
static int setup_hessian(gpad_solver *s, const gpad_real *H, gpad_real *l) {
    gpad_int n = s->n, i, j;
    for (i = 0; i < n; ++i) {
        gpad_real hii = H[(size_t)i * n + i];
        if (!(hii > 0)) return GPAD_ERR_NOT_POSITIVE_DEFINITE;
        s->d[i] = s->settings.scale_variables ? 1 / GPAD_SQRT(hii) : 1;
    }
    for (i = 0; i < n; ++i)
        for (j = 0; j < n; ++j) {
            /* symmetrise: phase 1 allowed rounding-level asymmetry */
            gpad_real hij = 0.5f * (H[(size_t)i * n + j] + H[(size_t)j * n + i]);
            s->h_scaled[(size_t)i * n + j] = s->d[i] * hij * s->d[j];
        }
    memcpy(l, s->h_scaled, (size_t)n * n * sizeof(gpad_real));
    if (!cholesky(l, n)) return GPAD_ERR_NOT_POSITIVE_DEFINITE;
    inverse(l, s->h_inv, n);
    return GPAD_OK;
}

/* Phase 4: merged rows scaled, G~_r = s_r u_r D (unit 2-norm in w~ with scale_rows), and the dual
 * directions P' rows -H~^-1 G~_r' (Jacobi scaling makes M_rr = -G~_r . P_r equal to 1). */
static void setup_rows(gpad_solver *s, const gpad_real *G) {
    gpad_int n = s->n, i, j, r, k = 0;
    merge_rows(s, G);
    for (r = 0; r < s->mr; ++r) { /* each reduced row's members in order, then the zero rows */
        s->member_start[r] = k;
        for (i = 0; i < s->m; ++i)
            if (s->row_group[i] == r) s->members[k++] = i;
    }
    s->member_start[s->mr] = k;
    for (i = 0; i < s->m; ++i)
        if (s->row_group[i] < 0) s->members[k++] = i;
    for (r = 0; r < s->mr; ++r) {
        gpad_real *g = s->g_red + (size_t)r * n, norm;
        for (j = 0; j < n; ++j) g[j] *= s->d[j];
        norm = row_norm(g, n);
        if (s->settings.scale_rows) s->row_scale[r] = 1 / norm;
        for (j = 0; j < n; ++j) g[j] *= s->row_scale[r];
    }
    for (r = 0; r < s->mr; ++r) {
        gpad_real *g = s->g_red + (size_t)r * n, *p = s->p_t + (size_t)r * n;
        for (i = 0; i < n; ++i) p[i] = -dot(s->h_inv + (size_t)i * n, g, n);
        if (s->settings.jacobi) {
            gpad_real f = 1 / GPAD_SQRT(-dot(g, p, n));
            for (j = 0; j < n; ++j) {
                g[j] *= f;
                p[j] *= f;
            }
            s->row_scale[r] *= f;
        }
    }
    for (r = 0; r < s->mr; ++r)
        for (j = 0; j < n; ++j) s->g_red_t[(size_t)j * s->mr + r] = s->g_red[(size_t)r * n + j];
}

/* Phase 5: L = ||G~ H~^-1 G~'||_2 = lambda_max(L^-1 G~'G~ L^-T), an n x n eigenproblem, taken a
 * little larger so that 1/L stays a safe step against rounding in the eigenvalue. */
static void setup_lipschitz(gpad_solver *s, const gpad_real *l, gpad_real *k) {
    gpad_int n = s->n, i, j, r;
    gpad_real *tmp = s->w_z; /* n scratch */
    memset(k, 0, (size_t)n * n * sizeof(gpad_real));
    for (r = 0; r < s->mr; ++r) {
        const gpad_real *g = s->g_red + (size_t)r * n;
        for (i = 0; i < n; ++i)
            for (j = 0; j < n; ++j) k[(size_t)i * n + j] += g[i] * g[j];
    }
    for (j = 0; j < n; ++j) {
        for (i = 0; i < n; ++i) tmp[i] = k[(size_t)i * n + j];
        forward(l, tmp, n);
        for (i = 0; i < n; ++i) k[(size_t)i * n + j] = tmp[i];
    }
    for (i = 0; i < n; ++i) { /* rows: k <- k L^-T, i.e. each row times L^-T */
        for (j = 0; j < n; ++j) tmp[j] = k[(size_t)i * n + j];
        forward(l, tmp, n);
        for (j = 0; j < n; ++j) k[(size_t)i * n + j] = tmp[j];
    }
    for (i = 0; i < n; ++i)
        for (j = 0; j < i; ++j) {
            gpad_real v = 0.5f * (k[(size_t)i * n + j] + k[(size_t)j * n + i]);
            k[(size_t)i * n + j] = k[(size_t)j * n + i] = v;
        }
    s->lipschitz = s->mr > 0 ? max_eigenvalue(k, n) : 0;
    s->lipschitz *= 1 + 16 * n * GPAD_EPS_MACHINE;
    s->inv_lipschitz = s->lipschitz > 0 ? 1 / s->lipschitz : 0;
}

/* Phase 6: the scales the termination and infeasibility tests measure against. */
static void setup_tolerances(gpad_solver *s) {
    gpad_int n = s->n, i, j, r;
    s->g_norm = 0;
    for (r = 0; r < s->mr; ++r)
        for (j = 0; j < n; ++j)
            if (GPAD_FABS(s->g_red[(size_t)r * n + j]) > s->g_norm) s->g_norm = GPAD_FABS(s->g_red[(size_t)r * n + j]);
    s->tol_row_floor = 0;
    for (i = 0; i < s->m; ++i) {
        gpad_real f;
        if ((r = s->row_group[i]) < 0) continue;
        f = s->row_scale[r] / s->row_alpha[i];
        if (s->tol_row_floor == 0 || f < s->tol_row_floor) s->tol_row_floor = f;
    }
}

/* out <- a x, a dense n x n (row-major): n independent sums, no chain of divisions */
#define GPAD_DEFINE_MATVEC(suffix, real)                                                             \
    static void matvec##suffix(const real *a, const real *x, real *out, gpad_int n) {                \
        gpad_int i, j;                                                                               \
        for (i = 0; i < n; ++i) {                                                                    \
            real t = 0;                                                                              \
            for (j = 0; j < n; ++j) t += a[(size_t)i * n + j] * x[j];                                \
            out[i] = t;                                                                              \
        }                                                                                            \
    }
GPAD_DEFINE_MATVEC(, gpad_real)
GPAD_DEFINE_MATVEC(_cert, gpad_cert_real)

/* Phase 7: the exact certificate's data: the caller's H (symmetrised as phase 3 does) and G in
 * gpad_cert_real, and H's Cholesky factor in it. */
static int setup_certificate(gpad_solver *s, const gpad_real *H, const gpad_real *G) {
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
    if (!cholesky_cert(a, n)) return GPAD_ERR_NOT_POSITIVE_DEFINITE;
    inverse_cert(a, s->cert_hinv, n);
    return GPAD_OK;
}

int gpad_setup(gpad_solver **out, void *workspace, size_t bytes, gpad_int n, gpad_int m,
               const gpad_real *H, const gpad_real *G, const gpad_settings *settings) {
    gpad_solver *s;
    gpad_real *l, *k;
    int err;

    if (!out) return GPAD_ERR_NULL_ARGUMENT;
    *out = NULL; /* one exit for every failure: no half-built solver is handed out */
    if (!workspace || !H || (m > 0 && !G) || !settings) return GPAD_ERR_NULL_ARGUMENT;
    if ((err = setup_check_inputs(bytes, n, m, H, G, settings)) != GPAD_OK) return err;
    if (!(s = setup_carve(workspace, bytes, n, m, settings, &l, &k))) return GPAD_ERR_WORKSPACE_SMALL;
    if ((err = setup_hessian(s, H, l)) != GPAD_OK) return err;
    setup_rows(s, G);
    setup_lipschitz(s, l, k);
    setup_tolerances(s);
    if ((err = setup_certificate(s, H, G)) != GPAD_OK) return err;
    s->magic = GPAD_MAGIC;
    gpad_update_settings(s, settings); /* computes the iteration bound */
    gpad_reset_duals(s);
    *out = s;
    return GPAD_OK;
}

int gpad_update_settings(gpad_solver *s, const gpad_settings *settings) {
    int err;
    if (!s || !settings) return GPAD_ERR_NULL_ARGUMENT;
    if (s->magic != GPAD_MAGIC) return GPAD_ERR_NOT_SETUP;
    if ((err = gpad_validate_settings(settings, NULL)) != GPAD_OK) return err;
    /* the scaling switches are fixed by setup; the rest may change */
    {
        gpad_settings keep = s->settings;
        s->settings = *settings;
        s->settings.scale_variables = keep.scale_variables;
        s->settings.scale_rows = keep.scale_rows;
        s->settings.remove_duplicates = keep.remove_duplicates;
        s->settings.jacobi = keep.jacobi;
    }
    /* Certified bound for the averaged iterate (Patrinos & Bemporad 2014): z_bar_nu, the average
     * after nu + 1 primal iterates, has ||[g(z_bar)]_+|| <= 8 L D / (nu+2)^2 and
     * V(z_bar) - V* <= 2 L D^2 / (nu+2)^2, D >= ||y* - y0||: D = B from a cold start, 2B from a
     * warm start projected into ||y|| <= B. The tolerances are taken at their tightest scaled
     * value (eps_g times the smallest row factor; eps_v absolute, <= eps_v max(1, |V*|)).
     * Adaptive restart voids it (a restart begins a new average from duals the theorem does not
     * bound): then no bound is reported. */
    s->iteration_bound = 0;
    if (s->settings.dual_bound > 0 && s->lipschitz > 0 && s->tol_row_floor > 0 && !s->settings.adaptive_restart) {
        double dual = (s->settings.warm_start ? 2.0 : 1.0) * s->settings.dual_bound, lip = s->lipschitz;
        double eg = (double)s->settings.eps_g * s->tol_row_floor, ev = s->settings.eps_v;
        double need_g = 8.0 * lip * dual / eg, need_v = 2.0 * lip * dual * dual / ev;
        double need = need_g > need_v ? need_g : need_v;
        double iterations = ceil(sqrt(need)) - 1; /* nu + 1 iterates with (nu + 2)^2 >= need */
        s->iteration_bound = iterations < 1 ? 1 : iterations > (double)GPAD_ITERATION_BOUND_SATURATED
            ? GPAD_ITERATION_BOUND_SATURATED : (gpad_int)iterations;
    }
    return GPAD_OK;
}

/* ---------------------------------------------------------------------------------------- */
/* Solve                                                                                     */

void gpad_reset_duals(gpad_solver *s) {
    if (!s || s->magic != GPAD_MAGIC) return;
    memset(s->lam, 0, (size_t)s->m * sizeof(gpad_real));
    s->has_duals = 0;
}

/* res <- G~ w - b~, column by column of G~' (mr independent sums: vectorised) */
static void row_residuals(const gpad_solver *s, const gpad_real *w, gpad_real *res) {
    gpad_int mr = s->mr, r, j;
    for (r = 0; r < mr; ++r) res[r] = -s->b_red[r];
    for (j = 0; j < s->n; ++j) {
        const gpad_real *gt = s->g_red_t + (size_t)j * mr;
        gpad_real wj = w[j];
        for (r = 0; r < mr; ++r) res[r] += gt[r] * wj;
    }
}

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

/* original-row view of the result: w = D w~ and max_i (G_i w - b_i) */
static gpad_real finish(const gpad_solver *s, const gpad_real *w_scaled, const gpad_real *res,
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


/* --- the exact certificate ------------------------------------------------------------- */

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
static int certify_exact(const gpad_solver *s, const gpad_real *w, const gpad_real *c, const gpad_real *b,
                         const gpad_real *lam, gpad_cert_real *gap, gpad_cert_real *violation,
                         gpad_cert_real *value) {
    gpad_int n = s->n, i, j, r;
    gpad_cert_real *q = s->cert_q, *y = s->cert_y, *res = s->cert_y + n, *rows = s->cert_res;
    gpad_cert_real eps_g = s->settings.eps_g, eps_v = s->settings.eps_v, worst = 0, v = 0, v_mag = 0;
    gpad_cert_real lb = 0, lb_mag = 0, q_err = 0, yhy = 0, yhy_mag = 0, yr = 0, yr_mag = 0, corr = 0, lower, margin;
    gpad_cert_real gamma = 2.0 * (gpad_cert_real)(n + s->m + 4) * GPAD_CERT_EPS_MACHINE, smallest = 0;
    int rows_ok = 1;
    gpad_cert_real w_max = 0;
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
    for (i = 0; i < n; ++i) { /* V(w) = sum_i w_i (1/2 (Hw)_i + c_i) */
        const gpad_cert_real *h = s->cert_h + (size_t)i * n;
        gpad_cert_real hw = 0, hw_mag = 0, wi = w[i];
        for (j = 0; j < n; ++j) {
            gpad_cert_real hwj = h[j] * (gpad_cert_real)w[j];
            hw += hwj;
            hw_mag += fabs(hwj);
        }
        v += wi * (0.5 * hw + (gpad_cert_real)c[i]);
        v_mag += fabs(wi) * (0.5 * hw_mag + fabs((gpad_cert_real)c[i]));
    }
    for (j = 0; j < n; ++j) q[j] = c[j];
    for (r = 0; r < s->mr; ++r) { /* q = c + G'lambda, lambda on each reduced row's tightest member */
        gpad_cert_real li;
        i = s->row_tight[r];
        if (!(lam[r] > 0)) continue;
        li = (gpad_cert_real)lam[r] * (gpad_cert_real)s->row_scale[r] / (gpad_cert_real)s->row_alpha[i];
        for (j = 0; j < n; ++j) {
            gpad_cert_real lg = li * s->cert_g[(size_t)i * n + j];
            q[j] += lg;
            q_err += fabs(lg);
        }
        lb += li * (gpad_cert_real)b[i];
        lb_mag += fabs(li * (gpad_cert_real)b[i]);
    }
    for (j = 0; j < n; ++j) q_err += fabs((gpad_cert_real)c[j]);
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
        yhy_mag += fabs(y[i]) * hy_mag;
    }
    for (i = 0; i < n; ++i) {
        yr += y[i] * res[i];
        yr_mag += fabs(y[i] * res[i]);
    }
    matvec_cert(s->cert_hinv, res, q, n); /* H^-1 r: r is tiny, its own rounding does not matter */
    for (i = 0; i < n; ++i) corr += res[i] * q[i];
    lower = -0.5 * (yhy - 2 * yr + (corr > 0 ? corr : 0)) - lb;
    /* q's own rounding moves q'H^-1 q by about 2 |dq| |y| (|dq| <= gamma x q's magnitudes) */
    margin = gamma * (v_mag + 0.5 * yhy_mag + yr_mag + lb_mag);
    for (j = 0; j < n; ++j) margin += 2 * gamma * q_err * fabs(y[j]);
    *gap = v - lower;
    *value = v;
    if (lower > 0) smallest = lower;
    else if (v < 0) smallest = -v;
    return rows_ok && *gap + margin <= eps_v * (smallest > 1 ? smallest : 1);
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
 * size of their rounding, so the returned point meets them in exact arithmetic too (float at
 * 1e-3: 0.4 % inside; without it float solves stopped at violations up to 1.0002e-3; double:
 * 1e-10). Returns the eps_v aimed at. */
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
 * precision, best objective first, each put to the exact certificate (certify_exact) with lam+ as
 * its witness; the first that holds is returned (1) into w, SOLVED. Returns 2 when some candidate
 * met the working-precision tests but none the exact certificate; with give_up set that candidate
 * is returned SOLVED_INACCURATE (1). 0: not yet. */
static int solve_certify(gpad_solver *s, gpad_real eps_v, const gpad_real *c, const gpad_real *b, gpad_real *w,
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
        if (certify_exact(s, s->w_cert, c, b, s->lam_next, &gap, &violation, &value)) break;
    }
    if (k == passed && !give_up) return 2;
    t = k < passed ? q : order[0];
    memcpy(s->lam, s->lam_next, (size_t)mr * sizeof(gpad_real));
    s->has_duals = 1;
    info->status = k < passed ? GPAD_SOLVED : GPAD_SOLVED_INACCURATE;
    info->objective = cv[t];
    info->gap = k < passed ? (gpad_real)gap : -1;
    info->max_violation = finish(s, cand[t], cres[t], b, w);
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
 * again on the caller's G and b in gpad_cert_real (mapped to the original rows, relative to its
 * own magnitudes): in float, badly scaled feasible QPs passed the scaled test (69 of 200 MPC QPs
 * in raw (RPS)^2 units without variable scaling; test_gpad.py). Returns 1 then. */
static int solve_infeasible(gpad_solver *s, const gpad_real *b) {
    gpad_int n = s->n, mr = s->mr, i, j, r;
    gpad_real dmax = 0, bdf = 0, gd_maxf = 0;
    gpad_real *gdf = s->w_z; /* n scratch */
    gpad_cert_real *gd = s->cert_q, bd = 0, gd_max = 0, d_mag = 0, b_mag = 0;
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
    if (found) { /* the same ray in the original rows, on the caller's data, in gpad_cert_real */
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
        found = gd_max <= s->settings.eps_infeasible * d_mag && bd < -s->settings.eps_infeasible * b_mag;
    }
    memcpy(s->lam_check, s->lam, (size_t)mr * sizeof(gpad_real));
    return found;
}

/* The exact finish's candidate w_z with the working rows' duals kkt_y: returned (1) only if the
 * exact certificate holds, y then kept as the next warm start. */
static int polish_accept(gpad_solver *s, const gpad_real *c, const gpad_real *b, gpad_real *w, gpad_info *info) {
    gpad_int n = s->n, mr = s->mr, i;
    gpad_cert_real gap = 0, violation = 0, value = 0;
    memset(s->lam_polish, 0, (size_t)mr * sizeof(gpad_real));
    for (i = 0; i < s->kkt_count; ++i) s->lam_polish[s->kkt_rows[i]] = s->kkt_y[i];
    for (i = 0; i < n; ++i) s->w_cert[i] = s->d[i] * s->w_z[i];
    if (!certify_exact(s, s->w_cert, c, b, s->lam_polish, &gap, &violation, &value)) return 0;
    memcpy(w, s->w_cert, (size_t)n * sizeof(gpad_real));
    memcpy(s->lam, s->lam_polish, (size_t)mr * sizeof(gpad_real));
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
static gpad_int polish_dependent_leaver(gpad_solver *s, gpad_int na) {
    gpad_int n = s->n, i, best = -1;
    gpad_real alpha_max = 0, best_ratio = 0;
    const gpad_real *p_new = s->p_t + (size_t)s->act[na - 1] * n;
    for (i = 0; i + 1 < na; ++i) s->kkt_rhs[i] = -dot(s->g_red + (size_t)s->act[i] * n, p_new, n);
    matvec(s->kkt_inv, s->kkt_rhs, s->w_z, na - 1);
    for (i = 0; i + 1 < na; ++i)
        if (s->w_z[i] > alpha_max) alpha_max = s->w_z[i];
    for (i = 0; i + 1 < na; ++i)
        if (s->w_z[i] > (gpad_real)GPAD_POLISH_DEPENDENT_TOL * alpha_max) {
            gpad_real ratio = s->kkt_y[i] / s->w_z[i];
            if (best < 0 || ratio < best_ratio) best = i, best_ratio = ratio;
        }
    return best;
}

/* Phase 8 (the exact finish, settings.polish): the rows that `seed` holds active (duals > 0)
 * taken as equalities: the equality-constrained QP's duals solve M_AA y = G~_A w0 - b~_A
 * (M = G~ H~^-1 G~', at most n x n, its factor and inverse kept while the rows stay the same),
 * w = w0 + P_A y (a degenerate seed, more than n rows or dependent ones, starts the try again
 * from no rows, once). A negative dual leaves the working rows, else the most violated row joins
 * them (one change per step, at most GPAD_POLISH_STEPS_PER_VARIABLE x n steps, each O(mr n));
 * a joining row that depends on the working rows takes the place of one of them
 * (polish_dependent_leaver);
 * a point with every dual >= 0 goes to the exact certificate (polish_accept: first, when the
 * rows held before; else once no row is violated) and is returned only if that holds. Returns
 * 1 then (w, info set, y kept as the next warm start), else 0 and leaves the iteration's state
 * untouched (scratch: w_z, res_z, the polish arrays). */
static int solve_polish(gpad_solver *s, const gpad_real *seed, const gpad_real *c, const gpad_real *b,
                        gpad_real *w, gpad_info *info) {
    gpad_int n = s->n, mr = s->mr, na = 0, r, i, k, j, step;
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
    for (step = 0; step < GPAD_POLISH_STEPS_PER_VARIABLE * n; ++step) {
        gpad_real worst = 0, dual_min = 0;
        gpad_int worst_row = -1, dual_min_at = -1;
        int kept = 1; /* the factor of these rows was kept: they are likely the optimal ones */
        ++info->polish_steps;
        /* M_AA's factor: kept from the last step or solve while the working rows are the same
         * (in a steady flight they are: the factor is then no work at all) */
        if (na != s->kkt_count || memcmp(s->act, s->kkt_rows, (size_t)na * sizeof(gpad_int)) != 0) {
            int grew = joined && s->kkt_count == na - 1; /* kkt_inv, kkt_y: the rows before the new one */
            joined = 0;
            s->kkt_count = -1;
            kept = 0;
            for (i = 0; i < na; ++i) {
                const gpad_real *gi = s->g_red + (size_t)s->act[i] * n;
                for (k = 0; k <= i; ++k)
                    s->kkt[(size_t)i * na + k] = s->kkt[(size_t)k * na + i] = -dot(gi, s->p_t + (size_t)s->act[k] * n, n);
            }
            if (na > 0 && !cholesky(s->kkt, na)) {
                gpad_int leaver = grew ? polish_dependent_leaver(s, na) : -1;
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
            inverse(s->kkt, s->kkt_inv, na);
            memcpy(s->kkt_rows, s->act, (size_t)na * sizeof(gpad_int));
            s->kkt_count = na;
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
        if (!kept || !polish_accept(s, c, b, w, info)) {
            row_residuals(s, s->w_z, s->res_z);
            for (r = 0; r < mr; ++r)
                if (s->res_z[r] - s->tol_red[r] > worst) worst = s->res_z[r] - s->tol_red[r], worst_row = r;
            if (worst_row < 0) return kept ? 0 : polish_accept(s, c, b, w, info);
            if (na == n) return 0; /* no room for another row */
        } else
            return 1;
        s->act[na++] = worst_row; /* the most violated row joins */
        joined = 1;
    }
    return 0;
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
    gpad_int stable = 0, polish_tries = 0; /* iterations the active rows held; exact finishes tried */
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
    if (s->settings.polish && solve_polish(s, s->lam, c, b, w, info)) return GPAD_OK;
    for (it = 0; it < s->settings.max_iter; ++it) {
        int outcome;
        solve_dual_step(s, theta, theta_prev);
        info->iterations = it + 1;
        outcome = solve_certify(s, eps_v, c, b, w, info, uncertified + 1 >= GPAD_UNCERTIFIED_PATIENCE);
        if (outcome == 1) return GPAD_OK;
        uncertified += outcome == 2;
        /* and again once the iteration's active rows have settled */
        stable = same_active_rows(s->lam_next, s->lam, s->mr) ? stable + 1 : 0;
        if (s->settings.polish && stable >= GPAD_POLISH_SETTLED && polish_tries < GPAD_POLISH_TRIES) {
            ++polish_tries;
            stable = 0;
            if (solve_polish(s, s->lam_next, c, b, w, info)) return GPAD_OK;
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
    info->max_violation = finish(s, s->w_bar, s->res_bar, b, w);
    info->dual_norm = GPAD_SQRT(dot(s->lam, s->lam, s->mr));
    return GPAD_OK;
}

/* ---------------------------------------------------------------------------------------- */
/* Duals and facts                                                                           */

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

int gpad_certify(gpad_solver *s, const gpad_real *row_margin, gpad_real gap_bound, gpad_real *dual_bound) {
    gpad_real smallest = 0;
    gpad_int i, r;
    gpad_settings settings;
    if (!s || !row_margin) return GPAD_ERR_NULL_ARGUMENT;
    if (s->magic != GPAD_MAGIC) return GPAD_ERR_NOT_SETUP;
    if (!(gap_bound >= 0) || !is_finite(gap_bound)) return GPAD_ERR_BAD_SETTINGS;
    for (i = 0; i < s->m; ++i) {
        gpad_real scaled;
        if (!(row_margin[i] > 0) || !is_finite(row_margin[i])) return GPAD_ERR_BAD_SETTINGS;
        if ((r = s->row_group[i]) < 0) continue; /* a zero row has no dual */
        /* s~_r = s_r min over the merged members of margin_i / alpha_i */
        scaled = s->row_scale[r] * row_margin[i] / s->row_alpha[i];
        if (smallest == 0 || scaled < smallest) smallest = scaled;
    }
    settings = s->settings;
    /* no row: the dual is empty; a tiny positive B keeps the bound defined (1 iteration) */
    settings.dual_bound = smallest > 0 ? gap_bound / smallest : 0;
    if (settings.dual_bound <= 0) settings.dual_bound = GPAD_EPS_MACHINE;
    if (dual_bound) *dual_bound = settings.dual_bound;
    return gpad_update_settings(s, &settings);
}

gpad_real gpad_dual_bound(const gpad_solver *s) { return s && s->magic == GPAD_MAGIC ? s->settings.dual_bound : 0; }
gpad_real gpad_lipschitz(const gpad_solver *s) { return s && s->magic == GPAD_MAGIC ? s->lipschitz : 0; }
gpad_int gpad_reduced_rows(const gpad_solver *s) { return s && s->magic == GPAD_MAGIC ? s->mr : 0; }
gpad_int gpad_iteration_bound(const gpad_solver *s) {
    return s && s->magic == GPAD_MAGIC ? s->iteration_bound : 0;
}

const char *gpad_error_message(int error) {
    switch (error) {
    case GPAD_OK: return "ok";
    case GPAD_ERR_NULL_ARGUMENT: return "a required pointer argument is NULL";
    case GPAD_ERR_BAD_SIZE: return "bad problem size (need n >= 1, m >= 0)";
    case GPAD_ERR_WORKSPACE_SMALL: return "workspace smaller than gpad_workspace_size(n, m)";
    case GPAD_ERR_NOT_FINITE: return "NaN or inf in the problem data";
    case GPAD_ERR_NOT_POSITIVE_DEFINITE: return "H is not symmetric positive definite";
    case GPAD_ERR_BAD_SETTINGS: return "a settings field is out of range";
    case GPAD_ERR_NOT_SETUP: return "solver not set up by gpad_setup";
    default: return "unknown error code";
    }
}

const char *gpad_status_message(int status) {
    switch (status) {
    case GPAD_SOLVED: return "solved";
    case GPAD_MAX_ITERATIONS: return "iteration cap reached";
    case GPAD_PRIMAL_INFEASIBLE: return "primal infeasible";
    case GPAD_INVALID_INPUT: return "invalid input";
    case GPAD_SOLVED_INACCURATE: return "solved in working precision only (not certified)";
    default: return "unknown status";
    }
}
