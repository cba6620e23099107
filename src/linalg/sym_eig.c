/* Symmetric eigenproblem for n <= CPOSE_SYMEIG_MAX_N: Householder tridiagonalisation followed by
 * the implicit symmetric QR iteration with Wilkinson shifts (Golub & Van Loan, Alg. 8.3.1-8.3.3).
 *
 * Backward stable: the computed w, V are exact for A + E with ||E|| ~ n eps ||A||, so
 * ||A V - V diag(w)|| ~ 1e-15 ||A|| and ||V^T V - I|| ~ 1e-15 (see tests/c/test_linalg*.c).
 * Only the lower triangle of A is read. The matrix is scaled by max|a_ij| first, so neither
 * overflow nor underflow occurs for any finite input. */
#include <float.h>
#include <math.h>

#include "linalg_internal.h"

enum { NMAX = CPOSE_SYMEIG_MAX_N };

/* Reduce the symmetric a (full storage, n x n) to tridiagonal d, e (e[i] = T[i][i+1]);
 * Householder vectors are left in the columns of a below the subdiagonal, their scalars in beta. */
static void tridiagonalise(double a[NMAX][NMAX], int n, double *d, double *e, double *beta)
{
    for (int k = 0; k + 2 < n; ++k) {
        /* Work with x / max|x_i|: the squares of tiny entries would underflow and leave a reflector
         * that is not orthogonal. H = I - b v v^T is unchanged by scaling v. */
        double mx = 0.0;
        for (int i = k + 2; i < n; ++i)
            if (fabs(a[i][k]) > mx) mx = fabs(a[i][k]);
        if (mx == 0.0) { /* already tridiagonal in this column */
            beta[k] = 0.0;
            e[k] = a[k + 1][k];
            continue;
        }
        if (fabs(a[k + 1][k]) > mx) mx = fabs(a[k + 1][k]);
        if (mx > 1e-300) { /* any scaling works (H depends on the direction of v only): multiply */
            const double inv = 1.0 / mx;
            for (int i = k + 1; i < n; ++i) a[i][k] *= inv;
        } else { /* 1 / mx would overflow */
            for (int i = k + 1; i < n; ++i) a[i][k] /= mx;
        }
        double x0 = a[k + 1][k], sigma = 0.0;
        for (int i = k + 2; i < n; ++i) sigma += a[i][k] * a[i][k];
        double alpha = sqrt(x0 * x0 + sigma);
        if (x0 > 0.0) alpha = -alpha; /* v0 = x0 - alpha without cancellation */
        double v0 = x0 - alpha;
        double b = -1.0 / (alpha * v0); /* 2 / (v^T v) */
        a[k + 1][k] = v0;               /* v = (v0, x_1, ..., x_L) stored in column k */
        beta[k] = b;
        e[k] = alpha * mx;
        /* A22 <- H A22 H with H = I - b v v^T:  p = b A22 v,  w = p - (b/2)(v.p) v,  A22 -= v w^T + w v^T.
         * v is copied contiguous and the full square is updated: both loops vectorise. */
        double v[NMAX], p[NMAX], vp = 0.0;
        for (int i = k + 1; i < n; ++i) v[i] = a[i][k];
        for (int i = k + 1; i < n; ++i) {
            double t = 0.0;
            for (int j = k + 1; j < n; ++j) t += a[i][j] * v[j];
            p[i] = b * t;
            vp += v[i] * p[i];
        }
        double K = 0.5 * b * vp;
        for (int i = k + 1; i < n; ++i) p[i] -= K * v[i];
        for (int i = k + 1; i < n; ++i) {
            double vi = v[i], pi = p[i];
            for (int j = k + 1; j < n; ++j) a[i][j] -= vi * p[j] + pi * v[j];
        }
    }
    for (int i = 0; i < n; ++i) d[i] = a[i][i];
    if (n >= 2) e[n - 2] = a[n - 1][n - 2];
}

/* Q = H_0 H_1 ... H_{n-3} accumulated backwards, Q <- H_k Q, written transposed (Qt <- Qt H_k,
 * Qt[j*n + i] = Q[i][j]) so that every update is a contiguous dot product and axpy. H_k touches
 * indices k+1..n-1 only, and rows j <= k of Qt are still e_j there. */
static void form_qt(double a[NMAX][NMAX], int n, const double *beta, double *Qt)
{
    for (int i = 0; i < n * n; ++i) Qt[i] = 0.0;
    for (int i = 0; i < n; ++i) Qt[i * n + i] = 1.0;
    double v[NMAX];
    for (int k = n - 3; k >= 0; --k) {
        double b = beta[k];
        if (b == 0.0) continue;
        for (int i = k + 1; i < n; ++i) v[i] = a[i][k];
        for (int j = k + 1; j < n; ++j) {
            double *q = Qt + j * n, s = 0.0;
            for (int i = k + 1; i < n; ++i) s += q[i] * v[i];
            s *= b;
            for (int i = k + 1; i < n; ++i) q[i] -= s * v[i];
        }
    }
}

/* sqrt(x^2 + y^2): the matrix is scaled to max|a_ij| = 1, so the squares cannot overflow; hypot()
 * (several times slower) only where they could underflow. */
static double pyth(double x, double y)
{
    double r2 = x * x + y * y;
    return (r2 > 1e-280) ? sqrt(r2) : hypot(x, y);
}

/* Givens rotation c x + s z = r, -s x + c z = 0 with c^2 + s^2 = 1 to rounding also when x, z are
 * denormal (x / hypot(x, z) is not: hypot rounds to a few denormal ulps). */
static void givens(double x, double z, double *c, double *s, double *r)
{
    double ax = fabs(x), az = fabs(z), m = ax > az ? ax : az; /* not fmax(): a libm call */
    if (m == 0.0) {
        *c = 1.0;
        *s = 0.0;
        *r = 0.0;
        return;
    }
    if (m > 1e-140) { /* squares are normal numbers */
        double t = sqrt(x * x + z * z);
        *c = x / t;
        *s = z / t;
        *r = t;
        return;
    }
    double xs = x / m, zs = z / m, t = sqrt(xs * xs + zs * zs);
    *c = xs / t;
    *s = zs / t;
    *r = t * m;
}

/* Implicit symmetric QR on the tridiagonal (d, e), rotating the columns of Q if Qt != NULL
 * (Qt = Q^T, so each rotation touches two contiguous rows and vectorises). */
static int tridiagonal_qr(double *d, double *e, int n, double *Qt)
{
    int budget = 30 * n;
    int h = n - 1;
    while (h > 0) {
        /* bottom-most unreduced block [l..h]: deflate negligible off-diagonals from the bottom up */
        int l = h;
        while (l > 0) {
            double t = fabs(e[l - 1]);
            if (t <= DBL_EPSILON * (fabs(d[l - 1]) + fabs(d[l])) || t < DBL_MIN / DBL_EPSILON) {
                e[l - 1] = 0.0;
                break;
            }
            --l;
        }
        if (l == h) {
            --h;
            continue;
        }
        if (budget-- <= 0) return CPOSE_ERR_NO_CONVERGENCE;
        /* Wilkinson shift from the trailing 2x2 of the active block [l..h] */
        double delta = 0.5 * (d[h - 1] - d[h]);
        double eh = e[h - 1];
        double den = fabs(delta) + pyth(delta, eh);
        double mu = d[h] - (delta >= 0.0 ? eh * (eh / den) : -eh * (eh / den));
        double x = d[l] - mu, z = e[l];
        for (int k = l; k < h; ++k) {
            double c, s, r;
            givens(x, z, &c, &s, &r);
            if (k > l) e[k - 1] = r;
            double ak = d[k], bk = e[k], ak1 = d[k + 1];
            double cs = c * s;
            d[k] = c * c * ak + 2.0 * cs * bk + s * s * ak1;
            d[k + 1] = s * s * ak - 2.0 * cs * bk + c * c * ak1;
            e[k] = cs * (ak1 - ak) + (c * c - s * s) * bk;
            if (k + 1 < h) { /* bulge moves to (k+2, k) */
                x = e[k];
                z = s * e[k + 1];
                e[k + 1] *= c;
            }
            if (Qt) { /* columns k, k+1 of Q are the contiguous rows k, k+1 of Qt */
                double *qk = Qt + k * n, *qk1 = Qt + (k + 1) * n;
                for (int i = 0; i < n; ++i) {
                    double x0 = qk[i], x1 = qk1[i];
                    qk[i] = c * x0 + s * x1;
                    qk1[i] = -s * x0 + c * x1;
                }
            }
        }
    }
    return CPOSE_OK;
}

int cpose_sym_eig(const double *A, int n, double *w, double *V)
{
    if (!A || !w || n < 1 || n > NMAX) return CPOSE_ERR_INVALID_ARG;
    double a[NMAX][NMAX];
    double m = 0.0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j <= i; ++j) {
            double v = A[i * n + j];
            if (!(v - v == 0.0)) return CPOSE_ERR_NONFINITE;
            if (fabs(v) > m) m = fabs(v);
        }
    if (m == 0.0) m = 1.0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j <= i; ++j) a[i][j] = a[j][i] = A[i * n + j] / m;
    double d[NMAX], e[NMAX], beta[NMAX], Qt[NMAX * NMAX];
    e[n - 1] = 0.0;
    tridiagonalise(a, n, d, e, beta);
    if (V) form_qt(a, n, beta, Qt);
    int st = tridiagonal_qr(d, e, n, V ? Qt : NULL);
    if (st < 0) return st;
    /* ascending order (selection sort, n <= 32), then V = Qt^T with the columns permuted */
    int idx[NMAX];
    for (int i = 0; i < n; ++i) idx[i] = i;
    for (int i = 0; i < n - 1; ++i) {
        int k = i;
        for (int j = i + 1; j < n; ++j)
            if (d[idx[j]] < d[idx[k]]) k = j;
        int t = idx[i]; idx[i] = idx[k]; idx[k] = t;
    }
    if (V)
        for (int j = 0; j < n; ++j) {
            const double *q = Qt + idx[j] * n;
            for (int i = 0; i < n; ++i) V[i * n + j] = q[i];
        }
    double ds[NMAX];
    for (int i = 0; i < n; ++i) ds[i] = d[idx[i]];
    for (int i = 0; i < n; ++i) d[i] = ds[i];
    for (int i = 0; i < n; ++i) w[i] = d[i] * m;
    /* eigenvalues of a matrix with entries near DBL_MAX can overflow */
    for (int i = 0; i < n; ++i)
        if (!(w[i] - w[i] == 0.0)) return CPOSE_ERR_NONFINITE;
    return CPOSE_OK;
}
