/* One-sided (Hestenes) Jacobi SVD and orthonormal null-space basis.
 *
 * Plane rotations are applied on the right of G = A (m x n) until every pair of columns is
 * orthogonal to working precision, |g_p . g_q| <= m eps |g_p| |g_q|. Then G = U S and
 * A = G V^T with V the accumulated rotations, so s_j = |g_j| and V is orthogonal to ~n eps by
 * construction. This works equally for m < n (at most m columns stay nonzero), which is what the
 * null space of a wide matrix such as the 9x10 matrix N of gP3P needs: the null vectors are the
 * columns of V whose G-columns vanish, and ||A v|| ~ eps ||A||. Singular values are accurate to
 * ~eps s_max (tests/c/test_linalg*.c). The input is scaled by max|a_ij| first (no overflow). */
#include <float.h>
#include <math.h>

#include "linalg_internal.h"

enum { MMAX = CPOSE_SVD_MAX_M, NMAX = CPOSE_SVD_MAX_N };

int cpose_svd_jacobi(const double *A, int m, int n, double *s, double *V)
{
    if (!A || !s || m < 1 || n < 1 || m > MMAX || n > NMAX) return CPOSE_ERR_INVALID_ARG;
    if (!cpose__all_finite(A, m * n)) return CPOSE_ERR_NONFINITE;
    double scale = cpose__max_abs(A, m * n);
    if (scale == 0.0) scale = 1.0;
    double G[NMAX][MMAX]; /* column-major copy: G[j] is column j */
    double W[NMAX][NMAX]; /* W[j] is column j of V */
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < m; ++i) G[j][i] = A[i * n + j] / scale;
        for (int i = 0; i < n; ++i) W[j][i] = (i == j) ? 1.0 : 0.0;
    }
    double nrm2[NMAX];
    for (int j = 0; j < n; ++j) {
        double t = 0.0;
        for (int i = 0; i < m; ++i) t += G[j][i] * G[j][i];
        nrm2[j] = t;
    }
    const double tol = (double)m * DBL_EPSILON;
    /* Two columns that are both at rounding level (|g| <= eps ||A||_F) span part of the numerical
     * null space already; rotating them against each other only accumulates rounding in V. */
    double fro2 = 0.0;
    for (int j = 0; j < n; ++j) fro2 += nrm2[j];
    const double tiny2 = DBL_EPSILON * DBL_EPSILON * fro2;
    int converged = 0;
    for (int sweep = 0; sweep < 60 && !converged; ++sweep) {
        converged = 1;
        for (int p = 0; p < n - 1; ++p)
            for (int q = p + 1; q < n; ++q) {
                double alpha = nrm2[p], beta = nrm2[q];
                if (alpha == 0.0 || beta == 0.0 || (alpha <= tiny2 && beta <= tiny2)) continue;
                double gamma = 0.0;
                for (int i = 0; i < m; ++i) gamma += G[p][i] * G[q][i];
                if (fabs(gamma) <= tol * sqrt(alpha) * sqrt(beta)) continue;
                converged = 0;
                double c, sn, t;
                cpose__jacobi_rot(alpha, beta, gamma, &c, &sn, &t);
                for (int i = 0; i < m; ++i) {
                    double gp = G[p][i], gq = G[q][i];
                    G[p][i] = c * gp - sn * gq;
                    G[q][i] = sn * gp + c * gq;
                }
                for (int i = 0; i < n; ++i) {
                    double vp = W[p][i], vq = W[q][i];
                    W[p][i] = c * vp - sn * vq;
                    W[q][i] = sn * vp + c * vq;
                }
                /* Recompute the norms rather than updating them (alpha - t gamma) so tiny
                 * columns keep their relative accuracy. */
                double ap = 0.0, aq = 0.0;
                for (int i = 0; i < m; ++i) {
                    ap += G[p][i] * G[p][i];
                    aq += G[q][i] * G[q][i];
                }
                nrm2[p] = ap;
                nrm2[q] = aq;
            }
    }
    if (!converged) return CPOSE_ERR_NO_CONVERGENCE;
    /* singular values descending (selection sort, n <= 16) */
    int idx[NMAX];
    for (int j = 0; j < n; ++j) idx[j] = j;
    for (int i = 0; i < n - 1; ++i) {
        int k = i;
        for (int j = i + 1; j < n; ++j)
            if (nrm2[idx[j]] > nrm2[idx[k]]) k = j;
        int t = idx[i]; idx[i] = idx[k]; idx[k] = t;
    }
    for (int j = 0; j < n; ++j) s[j] = (j < m) ? sqrt(nrm2[idx[j]]) * scale : 0.0;
    if (!cpose__all_finite(s, n)) return CPOSE_ERR_NONFINITE; /* s_max overflows (entries near DBL_MAX) */
    if (V)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) V[i * n + j] = W[idx[j]][i];
    return CPOSE_OK;
}

int cpose_nullspace(const double *A, int m, int n, int k, double *basis, double *sv)
{
    if (!A || !basis || m < 1 || n < 1 || m > MMAX || n > NMAX || k < 1 || k > n) return CPOSE_ERR_INVALID_ARG;
    double s[NMAX], V[NMAX * NMAX];
    int st = cpose_svd_jacobi(A, m, n, s, V);
    if (st < 0) return st;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < k; ++j) basis[i * k + j] = V[i * n + (n - k + j)];
    if (sv)
        for (int j = 0; j < n; ++j) sv[j] = s[j];
    return CPOSE_OK;
}
