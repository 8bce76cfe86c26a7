/* GPAD setup: the workspace layout, settings and their validation, the setup (input checks,
 * variable and row scaling, merging of duplicate rows, the Lipschitz constant, the tolerances'
 * scales), the certified iteration bound, and the facts and texts of the API (gpad_internal.h
 * names the other files). */
#include "gpad_internal.h"

#define ALIGN_BYTES 16u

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
             align_up(mm * r);                                       /* the exact finish */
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
    s->exact_finish = GPAD_DEFAULT_EXACT_FINISH;
}

static int is_flag(int v) { return v == 0 || v == 1; }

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
    else if (!is_flag(s->exact_finish)) bad = "exact_finish";
    if (bad_field) *bad_field = bad;
    return bad ? GPAD_ERR_BAD_SETTINGS : GPAD_OK;
}

/* ---------------------------------------------------------------------------------------- */
/* Setup                                                                                     */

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
    if (!(s->lam_exact_finish = (gpad_real *)carve(cv, m * r))) return 0;
    return 1;
}

/* Group rows into reduced rows (unit directions u_r stored in g_red, original coordinates). */
static void merge_rows(gpad_solver *s, const gpad_real *G) {
    gpad_int n = s->n, i, j, r;
    for (i = 0; i < s->m; ++i) {
        s->row_alpha[i] = gpad_row_norm(G + (size_t)i * n, n);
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
    if (!gpad_cholesky(l, n)) return GPAD_ERR_NOT_POSITIVE_DEFINITE;
    gpad_inverse(l, s->h_inv, n);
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
        norm = gpad_row_norm(g, n);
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
        gpad_forward(l, tmp, n);
        for (i = 0; i < n; ++i) k[(size_t)i * n + j] = tmp[i];
    }
    for (i = 0; i < n; ++i) { /* rows: k <- k L^-T, i.e. each row times L^-T */
        for (j = 0; j < n; ++j) tmp[j] = k[(size_t)i * n + j];
        gpad_forward(l, tmp, n);
        for (j = 0; j < n; ++j) k[(size_t)i * n + j] = tmp[j];
    }
    for (i = 0; i < n; ++i)
        for (j = 0; j < i; ++j) {
            gpad_real v = 0.5f * (k[(size_t)i * n + j] + k[(size_t)j * n + i]);
            k[(size_t)i * n + j] = k[(size_t)j * n + i] = v;
        }
    s->lipschitz = s->mr > 0 ? gpad_max_eigenvalue(k, n) : 0;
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
    if ((err = gpad_setup_certificate(s, H, G)) != GPAD_OK) return err;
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
/* The certified iteration bound, facts of the set-up problem, texts                          */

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
