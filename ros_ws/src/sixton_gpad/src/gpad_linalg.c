/* Small dense linear algebra of the GPAD core: the routines gpad_linalg.h declares (its static
 * inline kernels live there). */
#include "gpad_linalg.h"

#include <math.h>

/* Cholesky, forward and backward substitution and the inverse (gpad_linalg.h) for one real
 * type: defined once for the iteration's gpad_real and once for the certificate's gpad_cert_real. */
#define GPAD_DEFINE_CHOLESKY(suffix, real, root, finite)                                            \
    int gpad_cholesky##suffix(real *a, gpad_int n) {                                                \
        gpad_int i, j, k;                                                                           \
        for (j = 0; j < n; ++j) {                                                                   \
            real diag = a[(size_t)j * n + j];                                                       \
            for (k = 0; k < j; ++k) diag -= a[(size_t)j * n + k] * a[(size_t)j * n + k];            \
            if (!(diag > 0) || !finite(diag)) return 0;                                             \
            diag = 1 / root(diag);                                                                  \
            a[(size_t)j * n + j] = diag; /* the diagonal holds 1 / L_jj: no division per solve */   \
            for (i = j + 1; i < n; ++i) {                                                           \
                real t = a[(size_t)i * n + j];                                                      \
                for (k = 0; k < j; ++k) t -= a[(size_t)i * n + k] * a[(size_t)j * n + k];           \
                a[(size_t)i * n + j] = t * diag;                                                    \
            }                                                                                       \
        }                                                                                           \
        return 1;                                                                                   \
    }                                                                                               \
    void gpad_forward##suffix(const real *l, real *x, gpad_int n) {                                 \
        gpad_int i, k;                                                                              \
        for (i = 0; i < n; ++i) {                                                                   \
            real t = x[i];                                                                          \
            for (k = 0; k < i; ++k) t -= l[(size_t)i * n + k] * x[k];                               \
            x[i] = t * l[(size_t)i * n + i];                                                        \
        }                                                                                           \
    }                                                                                               \
    void gpad_backward##suffix(const real *l, real *x, gpad_int n) {                                \
        gpad_int i, k;                                                                              \
        for (i = n - 1; i >= 0; --i) {                                                              \
            real t = x[i];                                                                          \
            for (k = i + 1; k < n; ++k) t -= l[(size_t)k * n + i] * x[k];                           \
            x[i] = t * l[(size_t)i * n + i];                                                        \
        }                                                                                           \
    }                                                                                               \
    void gpad_inverse##suffix(const real *l, real *inv, gpad_int n) {                               \
        gpad_int i, j;                                                                              \
        for (i = 0; i < n; ++i) {                                                                   \
            real *col = inv + (size_t)i * n;                                                        \
            for (j = 0; j < n; ++j) col[j] = 0;                                                     \
            col[i] = 1;                                                                             \
            gpad_forward##suffix(l, col, n);                                                        \
            gpad_backward##suffix(l, col, n);                                                       \
        }                                                                                           \
    }

GPAD_DEFINE_CHOLESKY(, gpad_real, GPAD_SQRT, is_finite)
GPAD_DEFINE_CHOLESKY(_cert, gpad_cert_real, sqrt, is_finite_cert)

/* Cyclic Jacobi rotations until the off-diagonal mass is rounding-level (60 sweeps at most). */
gpad_real gpad_max_eigenvalue(gpad_real *a, gpad_int n) {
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

/* Scaled by the largest entry first. */
gpad_real gpad_row_norm(const gpad_real *g, gpad_int n) {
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
