/* Pure-C timing loop of the GPAD solver (no Python in the way), for scripts/bench_solvers.py.
 *
 *   gpad_bench set SETFILE REPEATS EPS [SOLVER]
 *                                            independent QPs (the test's set format), each solved
 *                                            REPEATS times from a cold start; prints per QP:
 *                                            "qp <k> n <n> m <m> iterations <i> seconds <mean>"
 *   gpad_bench seq SEQFILE EPS WARM [SWITCHES [PASSES [SOLVER]]]
 *                                            one H, G and a sequence of (c, b) of a closed loop,
 *                                            solved in order (WARM 1: warm-started duals);
 *                                            SWITCHES: the speed-ups on (letters, see bench_seq);
 *                                            PASSES: times the sequence is replayed (default 1);
 *                                            SOLVER: gpad, or daqp (built with GPAD_BENCH_DAQP);
 *                                            prints per step: "step <k> iterations <i> seconds <t>
 *                                            status <s> best <fastest pass> w <n values>"
 * SEQFILE: n m, H (n*n), G (m*n), count, then per step c (n) and b (m).
 */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "gpad.h"
#ifdef GPAD_BENCH_DAQP
#include "api.h"   /* DAQP's C API (bench/sixton_bench/c_peers.py fetches its source distribution) */
#include "utils.h" /* daqp_update_ldp, as daqp.Model calls it */
#include "auxiliary.h" /* daqp_deactivate_constraints: a cold start */
#endif

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int read_reals(FILE *f, gpad_real *dst, long count) {
    long i;
    for (i = 0; i < count; ++i) {
        double v;
        if (fscanf(f, "%lf", &v) != 1) return 0;
        dst[i] = (gpad_real)v;
    }
    return 1;
}

static void *must_alloc(size_t bytes) { /* the bench's own buffers; the solver never allocates */
    void *p = malloc(bytes ? bytes : 1);
    if (!p) {
        fprintf(stderr, "out of memory\n");
        exit(2);
    }
    return p;
}

/* ---- the solvers both modes time, behind one interface --------------------------------- */
/* setup once per QP or pass (untimed), then solve per step; cold forgets the last solve's duals
 * or working set (the set mode's cold starts). */
typedef struct {
    int (*setup)(void *self, int n, int m, gpad_real *H, gpad_real *G, gpad_real *c0, gpad_real *b0);
    int (*solve)(void *self, gpad_real *c, gpad_real *b, gpad_real *w, int *iterations, int *status);
    void (*cold)(void *self);
    void (*teardown)(void *self);
} seq_solver;

typedef struct {
    gpad_settings settings;
    void *ws;
    gpad_solver *solver;
} gpad_peer;

/* The interface passes mutable arrays: DAQP's adapter hands them to DAQP's non-const qp fields. */
/* cppcheck-suppress [constParameterCallback] */
static int gpad_peer_setup(void *self, int n, int m, gpad_real *H, gpad_real *G, gpad_real *c0, gpad_real *b0) {
    gpad_peer *p = self;
    size_t bytes = gpad_workspace_size(n, m);
    (void)c0;
    (void)b0;
    p->ws = must_alloc(bytes);
    return gpad_setup(&p->solver, p->ws, bytes, n, m, H, G, &p->settings) == GPAD_OK ? 0 : 3;
}

/* cppcheck-suppress [constParameterCallback] */
static int gpad_peer_solve(void *self, gpad_real *c, gpad_real *b, gpad_real *w, int *iterations, int *status) {
    gpad_peer *p = self;
    gpad_info info;
    int rc = gpad_solve(p->solver, c, b, w, &info);
    *iterations = (int)info.iterations;
    *status = info.status == GPAD_SOLVED ? 1 : info.status + 10; /* 1: solved; else 10 + gpad_status */
    return rc;
}

static void gpad_peer_cold(void *self) { gpad_reset_duals(((gpad_peer *)self)->solver); }

static void gpad_peer_teardown(void *self) { free(((gpad_peer *)self)->ws); }

#ifdef GPAD_BENCH_DAQP
/* DAQP through its own C API, warm-started as daqp.Model does it: the working set of the
 * previous solve kept, f and bupper updated (daqp_update_ldp), then daqp_solve. Built with
 * DAQP_SINGLE_PRECISION in the float bench, so both solvers work in the same precision. */
typedef struct {
    DAQPWorkspace work;
    DAQPProblem qp;
    c_float *lower, *lam;
    int *sense;
} daqp_peer;

static int daqp_peer_setup(void *self, int n, int m, gpad_real *H, gpad_real *G, gpad_real *c0, gpad_real *b0) {
    daqp_peer *p = self;
    int i;
    c_float setup_time = 0;
    memset(p, 0, sizeof *p);
    p->lower = must_alloc(sizeof(c_float) * (size_t)m);
    p->lam = must_alloc(sizeof(c_float) * (size_t)m);
    p->sense = must_alloc(sizeof(int) * (size_t)m);
    for (i = 0; i < m; ++i) p->lower[i] = -DAQP_INF, p->sense[i] = 0;
    p->qp.n = n, p->qp.m = m, p->qp.ms = 0;
    p->qp.H = H, p->qp.f = c0, p->qp.A = G, p->qp.bupper = b0, p->qp.blower = p->lower, p->qp.sense = p->sense;
    return setup_daqp(&p->qp, &p->work, &setup_time) < 0 ? 3 : 0;
}

static int daqp_peer_solve(void *self, gpad_real *c, gpad_real *b, gpad_real *w, int *iterations, int *status) {
    daqp_peer *p = self;
    DAQPResult res;
    memset(&res, 0, sizeof res);
    res.x = w, res.lam = p->lam;
    p->qp.f = c, p->qp.bupper = b;
    if (daqp_update_ldp(DAQP_UPDATE_v | DAQP_UPDATE_d, &p->work, &p->qp) < 0) return 5;
    daqp_solve(&res, &p->work);
    *iterations = res.iter;
    *status = res.exitflag == DAQP_EXIT_OPTIMAL ? 1 : 20 + res.exitflag; /* 1: optimal; else 20 + exitflag */
    return 0;
}

static void daqp_peer_cold(void *self) { daqp_deactivate_constraints(&((daqp_peer *)self)->work); }

static void daqp_peer_teardown(void *self) {
    daqp_peer *p = self;
    free_daqp_workspace(&p->work);
    free_daqp_ldp(&p->work);
    free(p->lower), free(p->lam), free(p->sense);
}
#endif

/* The solver named `which` ("gpad", or "daqp" in a bench built with DAQP): 1 if known. */
typedef struct {
    gpad_peer gpad;
#ifdef GPAD_BENCH_DAQP
    daqp_peer daqp;
#endif
} peers;

static int pick_solver(const char *which, peers *all, const seq_solver **ops, void **self) {
    static const seq_solver gpad_ops = {gpad_peer_setup, gpad_peer_solve, gpad_peer_cold, gpad_peer_teardown};
#ifdef GPAD_BENCH_DAQP
    static const seq_solver daqp_ops = {daqp_peer_setup, daqp_peer_solve, daqp_peer_cold, daqp_peer_teardown};
    if (strcmp(which, "daqp") == 0) {
        *ops = &daqp_ops, *self = &all->daqp;
        return 1;
    }
#endif
    if (strcmp(which, "gpad") == 0) {
        *ops = &gpad_ops, *self = &all->gpad;
        return 1;
    }
    return 0;
}

/* Independent QPs, each solved `repeats` times from a cold start (GPAD with its defaults). */
static int bench_set(FILE *f, int repeats, double eps, const char *which) {
    int count, k;
    peers all;
    const seq_solver *ops;
    void *self;
    if (!pick_solver(which, &all, &ops, &self) || repeats < 1) return 2;
    gpad_default_settings(&all.gpad.settings);
    all.gpad.settings.eps_g = all.gpad.settings.eps_v = (gpad_real)eps;
    all.gpad.settings.max_iter = 200000;
    all.gpad.settings.warm_start = 0;
    if (fscanf(f, "%d", &count) != 1) return 2;
    for (k = 0; k < count; ++k) {
        int n, m, r, iterations = 0, status = 0;
        double f_star, t0, elapsed;
        gpad_real *H, *c, *G, *b, *w;
        if (fscanf(f, "%d %d", &n, &m) != 2) return 2;
        H = must_alloc(sizeof(gpad_real) * (size_t)n * n);
        c = must_alloc(sizeof(gpad_real) * (size_t)n);
        G = must_alloc(sizeof(gpad_real) * (size_t)m * n);
        b = must_alloc(sizeof(gpad_real) * (size_t)m);
        w = must_alloc(sizeof(gpad_real) * (size_t)n);
        if (!read_reals(f, H, (long)n * n) || !read_reals(f, c, n) || !read_reals(f, G, (long)m * n) ||
            !read_reals(f, b, m) || fscanf(f, "%lf", &f_star) != 1)
            return 2;
        if (ops->setup(self, n, m, H, G, c, b)) return 3;
        t0 = now();
        for (r = 0; r < repeats; ++r) {
            ops->cold(self);
            if (ops->solve(self, c, b, w, &iterations, &status)) return 5;
        }
        elapsed = (now() - t0) / repeats;
        ops->teardown(self);
        printf("qp %d n %d m %d iterations %d seconds %.9g status %d\n", k, n, m, iterations, elapsed, status);
        free(H), free(c), free(G), free(b), free(w);
    }
    return 0;
}

/* switches: GPAD's speed-ups in force, one letter each (v scale variables, r scale rows, d
 * remove duplicate rows, j Jacobi, a adaptive restart, p the exact finish: its letter from when it
 * was called polish, kept so that recorded switch strings (bench_out/solvers.json) read the same);
 * "-" for none. The whole sequence is solved `passes` times from the same start (so every pass
 * takes the same iterations): "seconds" is the first pass, "best" the fastest pass of that step
 * (what the step costs without the host's interruptions); "w" the first pass's solution. */
static int bench_seq(FILE *f, double eps, int warm, const char *switches, int passes, const char *which) {
    int n, m, count, k, pass, j;
    gpad_real *H, *G, *cb, *w;
    double *first, *best;
    int *iterations, *status;
    peers all;
    gpad_peer *gp = &all.gpad;
    const seq_solver *ops;
    void *self;
    if (!pick_solver(which, &all, &ops, &self) || passes < 1) return 2;
    if (fscanf(f, "%d %d", &n, &m) != 2) return 2;
    H = must_alloc(sizeof(gpad_real) * (size_t)n * n);
    G = must_alloc(sizeof(gpad_real) * (size_t)m * n);
    if (!read_reals(f, H, (long)n * n) || !read_reals(f, G, (long)m * n) || fscanf(f, "%d", &count) != 1 ||
        count < 1)
        return 2;
    cb = must_alloc(sizeof(gpad_real) * (size_t)(n + m) * (size_t)count);
    w = must_alloc(sizeof(gpad_real) * (size_t)n * (size_t)count);
    first = must_alloc(sizeof(double) * (size_t)count);
    best = must_alloc(sizeof(double) * (size_t)count);
    iterations = must_alloc(sizeof(int) * (size_t)count);
    status = must_alloc(sizeof(int) * (size_t)count);
    for (k = 0; k < count; ++k)
        if (!read_reals(f, cb + (size_t)k * (n + m), n + m)) return 2;
    gpad_default_settings(&gp->settings);
    gp->settings.eps_g = gp->settings.eps_v = (gpad_real)eps;
    gp->settings.max_iter = 20000;
    gp->settings.warm_start = warm;
    gp->settings.scale_variables = strchr(switches, 'v') != NULL;
    gp->settings.scale_rows = strchr(switches, 'r') != NULL;
    gp->settings.remove_duplicates = strchr(switches, 'd') != NULL;
    gp->settings.jacobi = strchr(switches, 'j') != NULL;
    gp->settings.adaptive_restart = strchr(switches, 'a') != NULL;
    gp->settings.exact_finish = strchr(switches, 'p') != NULL;
    for (pass = 0; pass < passes; ++pass) {
        if (ops->setup(self, n, m, H, G, cb, cb + n)) return 3;
        for (k = 0; k < count; ++k) {
            gpad_real *c = cb + (size_t)k * (n + m), *wk = w + (size_t)k * n;
            int it = 0, st = 0;
            double t0 = now(), t;
            if (ops->solve(self, c, c + n, wk, &it, &st)) return 5;
            t = now() - t0;
            if (pass == 0) {
                first[k] = best[k] = t;
                iterations[k] = it;
                status[k] = st;
            } else {
                if (iterations[k] != it) return 4; /* a pass must repeat the first */
                if (t < best[k]) best[k] = t;
            }
        }
        ops->teardown(self);
    }
    for (k = 0; k < count; ++k) {
        printf("step %d iterations %d seconds %.9g status %d best %.9g w", k, iterations[k], first[k], status[k],
               best[k]);
        for (j = 0; j < n; ++j) printf(" %.17g", (double)w[(size_t)k * n + j]);
        printf("\n");
    }
    free(H), free(G), free(cb), free(w), free(first), free(best), free(iterations), free(status);
    return 0;
}

int main(int argc, char **argv) {
    FILE *f;
    int rc;
    if (argc < 4) {
        fprintf(stderr, "usage: %s set FILE REPEATS EPS [SOLVER] | seq FILE EPS WARM [SWITCHES: any of vrdjap, - for none;"
                " default vrdjap] [PASSES: default 1] [SOLVER: gpad (default), daqp in a bench built with DAQP]\n", argv[0]);
        return 2;
    }
    f = fopen(argv[2], "r");
    if (!f) {
        fprintf(stderr, "cannot open %s\n", argv[2]);
        return 2;
    }
    if (strcmp(argv[1], "set") == 0 && argc >= 5) rc = bench_set(f, atoi(argv[3]), atof(argv[4]), argc > 5 ? argv[5] : "gpad");
    else if (strcmp(argv[1], "seq") == 0 && argc >= 5)
        rc = bench_seq(f, atof(argv[3]), atoi(argv[4]), argc > 5 ? argv[5] : "vrdjap", argc > 6 ? atoi(argv[6]) : 1,
                       argc > 7 ? argv[7] : "gpad");
    else rc = 2;
    fclose(f);
    if (rc) fprintf(stderr, "bad input (%d)\n", rc);
    return rc;
}
