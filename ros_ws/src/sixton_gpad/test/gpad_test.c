/* C test of the GPAD core: solves every QP of a set file, checks each against its reference
 * objective, proves the solve path allocates nothing, and prints one result line per QP so
 * that builds (x86 double/float, ARM under qemu) can be compared.
 *
 * Set file (text): count, then per QP: n m, H (n*n), c (n), G (m*n), b (m), f_star.
 * Output per QP:   "qp <k> status <s> iterations <i> objective <f> violation <v> w <w_1..w_n>"
 * Exit code 0 only if every QP is solved within tolerance and no allocation happened.
 *
 * Usage: gpad_test_{double,float} SETFILE [EPS]
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gpad.h"

/* ---- allocation counter: the Makefile links with -Wl,--wrap=malloc,... ------------------ */
static long allocations = 0;
void *__real_malloc(size_t size);
void *__real_calloc(size_t count, size_t size);
void *__real_realloc(void *p, size_t size);
void __real_free(void *p);
void *__wrap_malloc(size_t size) { ++allocations; return __real_malloc(size); }
void *__wrap_calloc(size_t count, size_t size) { ++allocations; return __real_calloc(count, size); }
void *__wrap_realloc(void *p, size_t size) { ++allocations; return __real_realloc(p, size); }
void __wrap_free(void *p) { ++allocations; __real_free(p); }

#define MAX_N 64
#define MAX_M 256

static double H[MAX_N * MAX_N], c[MAX_N], G[MAX_M * MAX_N], b[MAX_M];
static gpad_real Hr[MAX_N * MAX_N], cr[MAX_N], Gr[MAX_M * MAX_N], br[MAX_M], w[MAX_N];
/* workspace on static storage: the caller owns it, the core never allocates */
static double workspace_storage[(MAX_N * MAX_N * 8 + MAX_M * MAX_N * 2 + MAX_M * 16 + MAX_N * 16 + 4096) / 1];

static int read_values(FILE *f, double *dst, long count) {
    long i;
    for (i = 0; i < count; ++i)
        if (fscanf(f, "%lf", &dst[i]) != 1) return 0;
    return 1;
}

/* The allocation counter is live (the wrapper linked), or "no allocation" below proves nothing. */
static int allocation_counter_live(void) {
    /* through volatile pointers, so that the compiler cannot drop the pair */
    void *(*volatile alloc_fn)(size_t) = malloc;
    void (*volatile free_fn)(void *) = free;
    long start = allocations; /* a static libc may have allocated before main */
    void *probe = alloc_fn(8);
    free_fn(probe);
    allocations -= start;
    return allocations == 2;
}

/* max_i (G w - b)_i / max(1, |b_i|) and the objective at w, in double, against the reference, as
 * the Python tests measure them. */
static void accuracy(int n, int m, double *violation, double *objective) {
    int i, j;
    double fw = 0, viol = 0;
    for (i = 0; i < n; ++i) {
        double hw = 0;
        for (j = 0; j < n; ++j) hw += H[i * n + j] * (double)w[j];
        fw += (double)w[i] * (0.5 * hw + c[i]);
    }
    for (i = 0; i < m; ++i) {
        double gw = 0, v, mag;
        for (j = 0; j < n; ++j) gw += G[i * n + j] * (double)w[j];
        mag = b[i] > 1 || b[i] < -1 ? (b[i] > 0 ? b[i] : -b[i]) : 1;
        v = (gw - b[i]) / mag;
        if (v > viol) viol = v;
    }
    *violation = viol;
    *objective = fw;
}

/* QP k of the set file: read, set up, solve, check, print its line. 0: solved within eps; 1: not
 * (or a GPAD error); -1: setup or solve allocated; -2: bad input. */
static int test_qp(FILE *f, int k, const char *path, double eps, const gpad_settings *settings) {
    int n, m, i, err;
    double f_star, fw, viol, mag;
    gpad_solver *solver;
    gpad_info info;
    long before;
    if (fscanf(f, "%d %d", &n, &m) != 2 || n > MAX_N || m > MAX_M || !read_values(f, H, (long)n * n) ||
        !read_values(f, c, n) || !read_values(f, G, (long)m * n) || !read_values(f, b, m) ||
        !read_values(f, &f_star, 1)) {
        fprintf(stderr, "bad QP %d in %s\n", k, path);
        return -2;
    }
    for (i = 0; i < n * n; ++i) Hr[i] = (gpad_real)H[i];
    for (i = 0; i < m * n; ++i) Gr[i] = (gpad_real)G[i];
    for (i = 0; i < n; ++i) cr[i] = (gpad_real)c[i];
    for (i = 0; i < m; ++i) br[i] = (gpad_real)b[i];
    if (gpad_workspace_size(n, m) > sizeof workspace_storage) {
        fprintf(stderr, "QP %d too large for the test's workspace\n", k);
        return -2;
    }
    before = allocations;
    err = gpad_setup(&solver, workspace_storage, sizeof workspace_storage, n, m, Hr, Gr, settings);
    if (err == GPAD_OK) err = gpad_solve(solver, cr, br, w, &info);
    if (allocations != before) {
        fprintf(stderr, "QP %d: %ld allocation calls in setup/solve\n", k, allocations - before);
        return -1;
    }
    if (err != GPAD_OK) {
        fprintf(stderr, "QP %d: %s\n", k, gpad_error_message(err));
        return 1;
    }
    accuracy(n, m, &viol, &fw);
    mag = f_star > 1 || f_star < -1 ? (f_star > 0 ? f_star : -f_star) : 1;
    printf("qp %d status %d iterations %d objective %.9g violation %.3g w", k, info.status,
           (int)info.iterations, fw, viol);
    for (i = 0; i < n; ++i) printf(" %.9g", (double)w[i]);
    printf("\n");
    return info.status != GPAD_SOLVED || viol > eps || (fw - f_star) / mag > eps;
}

int main(int argc, char **argv) {
    FILE *f;
    int count, k, failures = 0;
    double eps;
    gpad_settings settings;
    if (argc < 2) {
        fprintf(stderr, "usage: %s SETFILE [EPS]\n", argv[0]);
        return 2;
    }
    eps = argc > 2 ? atof(argv[2]) : 1e-3;
    if (!allocation_counter_live()) {
        fprintf(stderr, "allocation wrapper not linked (count %ld)\n", allocations);
        return 2;
    }
    f = fopen(argv[1], "r");
    if (!f || fscanf(f, "%d", &count) != 1) {
        fprintf(stderr, "cannot read %s\n", argv[1]);
        return 2;
    }
    gpad_default_settings(&settings);
    settings.eps_g = (gpad_real)eps;
    settings.eps_v = (gpad_real)eps;
    settings.max_iter = 200000;
    for (k = 0; k < count; ++k) {
        int outcome = test_qp(f, k, argv[1], eps, &settings);
        if (outcome < 0) return outcome == -1 ? 1 : 2;
        failures += outcome;
    }
    fclose(f);
    printf("precision %s failures %d of %d\n", GPAD_PRECISION_NAME, failures, count);
    return failures ? 1 : 0;
}
