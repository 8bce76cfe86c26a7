/* Small dense linear algebra of the GPAD core (internal; gpad.h is the public API).
 *
 * Row-major n x n or m x n arrays, no allocation. The kernels every solve runs (is_finite,
 * all_finite, dot, objective, matvec) are static inline here, so every file of the core inlines
 * them as the single-file core did; the factorisations and the eigenvalue (setup, and the exact
 * finish when its working rows change) are defined once in gpad_linalg.c. Each routine exists for the
 * iteration's gpad_real and, where the exact certificate needs it, for gpad_cert_real (suffix
 * _cert; double in both builds).
 */
#ifndef GPAD_LINALG_H
#define GPAD_LINALG_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "gpad_config.h"

/* NaN and inf fail. Bit test, not v == v: the paper's -ffast-math lets GCC assume no NaN. */
static inline int is_finite(gpad_real v) {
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

/* NaN and inf of the certificate's type fail (bit test, as is_finite). */
static inline int is_finite_cert(gpad_cert_real v) {
    uint64_t u;
    memcpy(&u, &v, sizeof u);
    return (u & 0x7ff0000000000000ull) != 0x7ff0000000000000ull;
}

/* 1 if every one of v[0 .. count) is finite. */
static inline int all_finite(const gpad_real *v, size_t count) {
    size_t i;
    for (i = 0; i < count; ++i)
        if (!is_finite(v[i])) return 0;
    return 1;
}

static inline gpad_real dot(const gpad_real *a, const gpad_real *b, gpad_int n) {
    gpad_real s = 0;
    gpad_int j;
    for (j = 0; j < n; ++j) s += a[j] * b[j];
    return s;
}

/* 1/2 w'Hw + c'w */
static inline gpad_real objective(const gpad_real *h, const gpad_real *c, const gpad_real *w, gpad_int n) {
    gpad_real v = 0;
    gpad_int i;
    for (i = 0; i < n; ++i) v += w[i] * (0.5f * dot(h + (size_t)i * n, w, n) + c[i]);
    return v;
}

/* out <- a x, a dense n x n (row-major): n independent sums, no chain of divisions */
#define GPAD_DEFINE_MATVEC(suffix, real)                                                            \
    static inline void matvec##suffix(const real *a, const real *x, real *out, gpad_int n) {        \
        gpad_int i, j;                                                                              \
        for (i = 0; i < n; ++i) {                                                                   \
            real t = 0;                                                                             \
            for (j = 0; j < n; ++j) t += a[(size_t)i * n + j] * x[j];                               \
            out[i] = t;                                                                             \
        }                                                                                           \
    }
GPAD_DEFINE_MATVEC(, gpad_real)
GPAD_DEFINE_MATVEC(_cert, gpad_cert_real)


/* In-place Cholesky A = L L' (lower triangle of a, its diagonal stored as 1 / L_jj; 0 if not
 * positive definite), x <- L^-1 x (forward), x <- L'^-1 x (backward) and inv <- A^-1 (inverse,
 * column by column; A symmetric, so rows too). */
int gpad_cholesky(gpad_real *a, gpad_int n);
void gpad_forward(const gpad_real *l, gpad_real *x, gpad_int n);
void gpad_backward(const gpad_real *l, gpad_real *x, gpad_int n);
void gpad_inverse(const gpad_real *l, gpad_real *inv, gpad_int n);
int gpad_cholesky_cert(gpad_cert_real *a, gpad_int n);
void gpad_forward_cert(const gpad_cert_real *l, gpad_cert_real *x, gpad_int n);
void gpad_backward_cert(const gpad_cert_real *l, gpad_cert_real *x, gpad_int n);
void gpad_inverse_cert(const gpad_cert_real *l, gpad_cert_real *inv, gpad_int n);

/* Largest eigenvalue of a symmetric matrix a (n x n, destroyed), cyclic Jacobi rotations. */
gpad_real gpad_max_eigenvalue(gpad_real *a, gpad_int n);

/* ||g||_2 without underflow or overflow of the squares (rows may be 1e-20 or 1e20 in float) */
gpad_real gpad_row_norm(const gpad_real *g, gpad_int n);

#endif /* GPAD_LINALG_H */
