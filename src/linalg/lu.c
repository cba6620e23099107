/* LU factorisation with partial pivoting (n <= CPOSE_LU_MAX_N), solve, and a 1-norm condition
 * estimate (Hager's method with Higham's refinements, as in LAPACK dgecon/dlacn2, written anew).
 *
 * P A = L U with unit lower L, stored in place (row-major); piv[k] is the row swapped with row k
 * at step k (0-based, LAPACK order). Backward stable in practice: ||P A - L U|| ~ n eps ||L|| ||U||.
 * The estimate rcond ~ 1 / (||A||_1 ||A^{-1}||_1) is usually within a factor 3 of the truth and
 * never larger than the true reciprocal condition number by more than rounding. */
#include <float.h>
#include <math.h>

#include "linalg_internal.h"

enum { NMAX = CPOSE_LU_MAX_N };

/* x <- A^{-1} x using the factors */
static void solve_vec(const double *LU, int n, const int *piv, double *x)
{
    for (int k = 0; k < n; ++k)
        if (piv[k] != k) { double t = x[k]; x[k] = x[piv[k]]; x[piv[k]] = t; }
    for (int i = 1; i < n; ++i) {
        double s = x[i];
        for (int j = 0; j < i; ++j) s -= LU[i * n + j] * x[j];
        x[i] = s;
    }
    for (int i = n - 1; i >= 0; --i) {
        double s = x[i];
        for (int j = i + 1; j < n; ++j) s -= LU[i * n + j] * x[j];
        x[i] = s / LU[i * n + i];
    }
}

/* x <- A^{-T} x: A^T = U^T L^T P, so solve U^T, then L^T, then undo the swaps in reverse. */
static void solve_vec_t(const double *LU, int n, const int *piv, double *x)
{
    for (int i = 0; i < n; ++i) {
        double s = x[i];
        for (int j = 0; j < i; ++j) s -= LU[j * n + i] * x[j];
        x[i] = s / LU[i * n + i];
    }
    for (int i = n - 2; i >= 0; --i) {
        double s = x[i];
        for (int j = i + 1; j < n; ++j) s -= LU[j * n + i] * x[j];
        x[i] = s;
    }
    for (int k = n - 1; k >= 0; --k)
        if (piv[k] != k) { double t = x[k]; x[k] = x[piv[k]]; x[piv[k]] = t; }
}

static double norm1(const double *x, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; ++i) s += fabs(x[i]);
    return s;
}

/* Estimate of ||A^{-1}||_1 from the factors (Hager 1984; Higham 1988, ACM TOMS 14 Alg. 674). */
static double inv_norm1_estimate(const double *LU, int n, const int *piv)
{
    double x[NMAX], xi[NMAX], z[NMAX];
    for (int i = 0; i < n; ++i) x[i] = 1.0 / n;
    solve_vec(LU, n, piv, x);
    double est = norm1(x, n);
    if (n == 1) return est;
    for (int i = 0; i < n; ++i) xi[i] = (x[i] >= 0.0) ? 1.0 : -1.0;
    int jlast = -1;
    for (int iter = 0; iter < 5; ++iter) {
        for (int i = 0; i < n; ++i) z[i] = xi[i];
        solve_vec_t(LU, n, piv, z); /* subgradient direction */
        int j = 0;
        for (int i = 1; i < n; ++i)
            if (fabs(z[i]) > fabs(z[j])) j = i;
        if (iter > 0 && j == jlast) break; /* no better vertex */
        jlast = j;
        for (int i = 0; i < n; ++i) x[i] = (i == j) ? 1.0 : 0.0;
        solve_vec(LU, n, piv, x);
        double e = norm1(x, n);
        if (e <= est) break;
        est = e;
        int same = 1;
        for (int i = 0; i < n; ++i) {
            double sg = (x[i] >= 0.0) ? 1.0 : -1.0;
            if (sg != xi[i]) same = 0;
            xi[i] = sg;
        }
        if (same) break; /* sign vector repeated: converged */
    }
    /* Higham's alternating vector guards against the rare cases where the iteration stalls. */
    for (int i = 0; i < n; ++i) x[i] = ((i % 2) ? -1.0 : 1.0) * (1.0 + (double)i / (n - 1));
    solve_vec(LU, n, piv, x);
    double alt = 2.0 * norm1(x, n) / (3.0 * n);
    return alt > est ? alt : est;
}

int cpose_lu_factor(double *A, int n, int *piv, double *rcond)
{
    if (!A || !piv || n < 1 || n > NMAX) return CPOSE_ERR_INVALID_ARG;
    if (rcond) *rcond = 0.0;
    if (!cpose__all_finite(A, n * n)) return CPOSE_ERR_NONFINITE;
    double anorm = 0.0; /* ||A||_1: max column sum */
    for (int j = 0; j < n; ++j) {
        double s = 0.0;
        for (int i = 0; i < n; ++i) s += fabs(A[i * n + j]);
        if (s > anorm) anorm = s;
    }
    int zero_pivot = 0;
    for (int k = 0; k < n; ++k) {
        int p = k;
        for (int i = k + 1; i < n; ++i)
            if (fabs(A[i * n + k]) > fabs(A[p * n + k])) p = i;
        piv[k] = p;
        if (p != k)
            for (int j = 0; j < n; ++j) { double t = A[k * n + j]; A[k * n + j] = A[p * n + j]; A[p * n + j] = t; }
        double d = A[k * n + k];
        if (d == 0.0) { /* column already eliminated: keep going so the factors are complete */
            zero_pivot = 1;
            continue;
        }
        for (int i = k + 1; i < n; ++i) {
            double l = A[i * n + k] / d;
            A[i * n + k] = l;
            if (l != 0.0)
                for (int j = k + 1; j < n; ++j) A[i * n + j] -= l * A[k * n + j];
        }
    }
    if (zero_pivot) return CPOSE_ERR_SINGULAR;
    if (!cpose__all_finite(A, n * n)) return CPOSE_ERR_NONFINITE; /* overflow in elimination */
    double ainv = inv_norm1_estimate(A, n, piv);
    double rc = (ainv > 0.0 && anorm > 0.0 && ainv <= DBL_MAX) ? (1.0 / ainv) / anorm : 0.0;
    /* ||A^-1|| >= 1 / ||A|| always: an estimate (a lower bound) below that is rounding; rcond <= 1 */
    if (rc > 1.0) rc = 1.0;
    if (rcond) *rcond = rc;
    /* Singular to working precision (the MATLAB/LAPACK-users' threshold): a solve would return
     * digits-free garbage. The factors and rcond are still written. */
    if (!(rc >= DBL_EPSILON)) return CPOSE_ERR_SINGULAR;
    return CPOSE_OK;
}

int cpose_lu_solve(const double *LU, int n, const int *piv, double *B, int nrhs)
{
    if (!LU || !piv || !B || n < 1 || n > NMAX || nrhs < 1) return CPOSE_ERR_INVALID_ARG;
    for (int k = 0; k < n; ++k) {
        if (piv[k] < k || piv[k] >= n) return CPOSE_ERR_INVALID_ARG;
        if (LU[k * n + k] == 0.0) return CPOSE_ERR_SINGULAR;
    }
    if (!cpose__all_finite(B, n * nrhs)) return CPOSE_ERR_NONFINITE;
    double x[NMAX];
    for (int c = 0; c < nrhs; ++c) {
        for (int i = 0; i < n; ++i) x[i] = B[i * nrhs + c];
        solve_vec(LU, n, piv, x);
        for (int i = 0; i < n; ++i) B[i * nrhs + c] = x[i];
    }
    return CPOSE_OK;
}
