/* Real non-symmetric eigenproblem for n <= CPOSE_EIG_MAX_N.
 *
 * 1. Scale by max|a_ij|, isolate eigenvalues by permutation and balance by exact powers of two
 *    (Parlett & Reinsch 1969, as LAPACK dgebal 'B'): D^{-1} P^T A P D with row and column
 *    off-diagonal 1-norms brought within a factor 2.
 * 2. Householder reduction to upper Hessenberg form H = Z^T B Z, B = D^{-1} P^T A P D (Golub & Van Loan 7.4).
 * 3. Francis implicit double-shift QR (Golub & Van Loan Alg. 7.5.1/7.5.2) on the whole matrix, so
 *    the result is the real Schur form T = Z^T B Z with Z accumulated (only the active window
 *    when no eigenvectors are wanted); a subdiagonal entry is dropped when it is below eps times
 *    its local neighbourhood (never a global norm, see negligible_subdiag); exceptional shifts
 *    every 10 iterations without deflation.
 *    Real 2x2 blocks are split by a rotation, so T is upper triangular except for 2x2 blocks of
 *    complex pairs.
 * 4. Real eigenvalue lambda = T_kk: back-substitution (T - lambda I) x = 0 with x_k = 1 on the
 *    quasi-triangular T (2x2 solves across complex blocks, a tiny perturbation eps |T| of zero
 *    pivots for repeated eigenvalues, rescaling against overflow), then v = D Z x, normalised to unit
 *    2-norm with its largest-magnitude component positive; if its residual in the original
 *    coordinates exceeds ~n eps |A| (balancing of graded matrices can do that), a few steps of
 *    inverse iteration on A - lambda I restore it.
 * All work is on A / max|a_ij| with scaled reflectors and rotations, so any finite input is safe;
 * eigenvalues of a matrix with subnormal entries are only as precise as the subnormal grid.
 * Backward stable like LAPACK dgeev: the eigenvalues are exact for A + E with ||E|| ~ n eps ||A||;
 * residuals ||A v - lambda v|| ~ eps ||A|| (tests/c/test_linalg_lapacke.c). */
#include <float.h>
#include <math.h>

#include "linalg_internal.h"

enum { NMAX = CPOSE_EIG_MAX_N };

/* ---- balancing --------------------------------------------------------- */
static void swap_rc(double h[NMAX][NMAX], int n, int i, int j, int *perm)
{
    if (i == j) return;
    for (int c = 0; c < n; ++c) { double t = h[i][c]; h[i][c] = h[j][c]; h[j][c] = t; }
    for (int r = 0; r < n; ++r) { double t = h[r][i]; h[r][i] = h[r][j]; h[r][j] = t; }
    int t = perm[i]; perm[i] = perm[j]; perm[j] = t;
}

/* Permute (as dgebal 'P') so that eigenvalues isolated by zero rows/columns (e.g. the exact zero
 * eigenvalues of the gP3P action matrix) sit in triangular corners [0, lo) and (hi, n), where they
 * are exact; then scale rows/columns lo..hi by powers of two (dgebal 'S'). B = D^-1 P^T A P D;
 * entry i of B's coordinates is entry perm[i] of A's. */
static void balance(double h[NMAX][NMAX], int n, double *dscale, int *perm)
{
    int lo = 0, hi = n - 1;
    for (int i = 0; i < n; ++i) { dscale[i] = 1.0; perm[i] = i; }
    for (int found = 1; found && hi > lo;) { /* rows with zero off-diagonal entries in lo..hi -> bottom */
        found = 0;
        for (int j = hi; j >= lo; --j) {
            int zero = 1;
            for (int c = lo; c <= hi && zero; ++c)
                if (c != j && h[j][c] != 0.0) zero = 0;
            if (zero) {
                swap_rc(h, n, j, hi, perm);
                --hi;
                found = 1;
                break;
            }
        }
    }
    for (int found = 1; found && hi > lo;) { /* columns likewise -> top */
        found = 0;
        for (int j = lo; j <= hi; ++j) {
            int zero = 1;
            for (int r = lo; r <= hi && zero; ++r)
                if (r != j && h[r][j] != 0.0) zero = 0;
            if (zero) {
                swap_rc(h, n, j, lo, perm);
                ++lo;
                found = 1;
                break;
            }
        }
    }
    for (int pass = 0; pass < 64 && hi > lo; ++pass) {
        int changed = 0;
        for (int i = lo; i <= hi; ++i) {
            double c = 0.0, r = 0.0;
            for (int j = lo; j <= hi; ++j) {
                if (j == i) continue;
                c += fabs(h[j][i]);
                r += fabs(h[i][j]);
            }
            if (c == 0.0 || r == 0.0) continue;
            /* f = 2^e with c f ~ r / f, i.e. e ~ log2(r / c) / 2 */
            int ex;
            frexp(r / c, &ex);
            int e = ex / 2;
            if (e == 0) continue;
            double f = ldexp(1.0, e);
            if (c * f + r / f >= 0.95 * (c + r)) continue; /* not worth it */
            changed = 1;
            dscale[i] *= f;
            for (int j = 0; j < n; ++j) {
                h[i][j] /= f; /* row i of D^{-1} A */
                h[j][i] *= f; /* column i of A D */
            }
        }
        if (!changed) break;
    }
}

/* ---- Hessenberg reduction ---------------------------------------------- */
static void hessenberg(double h[NMAX][NMAX], int n, double z[NMAX][NMAX])
{
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) z[i][j] = (i == j) ? 1.0 : 0.0;
    double v[NMAX];
    for (int k = 0; k + 2 < n; ++k) {
        /* reflector from x / max|x_i| (squares of tiny entries would underflow and spoil orthogonality) */
        double mx = 0.0;
        for (int i = k + 2; i < n; ++i)
            if (fabs(h[i][k]) > mx) mx = fabs(h[i][k]);
        if (mx == 0.0) continue;
        if (fabs(h[k + 1][k]) > mx) mx = fabs(h[k + 1][k]);
        double sigma = 0.0;
        for (int i = k + 2; i < n; ++i) {
            v[i] = h[i][k] / mx;
            sigma += v[i] * v[i];
        }
        double x0 = h[k + 1][k] / mx;
        double alpha = sqrt(x0 * x0 + sigma);
        if (x0 > 0.0) alpha = -alpha;
        v[k + 1] = x0 - alpha;
        double beta = -1.0 / (alpha * v[k + 1]); /* 2 / (v^T v) */
        alpha *= mx;
        /* left: rows k+1..n-1, columns k..n-1 */
        for (int j = k; j < n; ++j) {
            double s = 0.0;
            for (int i = k + 1; i < n; ++i) s += v[i] * h[i][j];
            s *= beta;
            for (int i = k + 1; i < n; ++i) h[i][j] -= s * v[i];
        }
        /* right: all rows, columns k+1..n-1; and Z <- Z P */
        for (int i = 0; i < n; ++i) {
            double s = 0.0, t = 0.0;
            for (int j = k + 1; j < n; ++j) {
                s += h[i][j] * v[j];
                t += z[i][j] * v[j];
            }
            s *= beta;
            t *= beta;
            for (int j = k + 1; j < n; ++j) {
                h[i][j] -= s * v[j];
                z[i][j] -= t * v[j];
            }
        }
        h[k + 1][k] = alpha;
        for (int i = k + 2; i < n; ++i) h[i][k] = 0.0;
    }
}

/* ---- small reflectors ---------------------------------------------------- */
/* Householder P = I - beta v v^T (len 2 or 3) with P x = (alpha, 0, 0); returns 0 if x = 0. */
static int reflector(const double *x, int len, double *v, double *beta, double *alpha)
{
    double m = 0.0;
    for (int i = 0; i < len; ++i)
        if (fabs(x[i]) > m) m = fabs(x[i]);
    if (m == 0.0) return 0;
    double s = 0.0;
    for (int i = 0; i < len; ++i) {
        v[i] = x[i] / m;
        s += v[i] * v[i];
    }
    double a = sqrt(s);
    if (v[0] > 0.0) a = -a;
    v[0] -= a;
    *beta = -1.0 / (a * v[0]);
    *alpha = a * m;
    return 1;
}

static void apply_rows(double h[NMAX][NMAX], int r0, int len, const double *v, double beta, int c0, int c1)
{
    for (int j = c0; j <= c1; ++j) {
        double s = 0.0;
        for (int i = 0; i < len; ++i) s += v[i] * h[r0 + i][j];
        s *= beta;
        for (int i = 0; i < len; ++i) h[r0 + i][j] -= s * v[i];
    }
}

static void apply_cols(double h[NMAX][NMAX], int c0, int len, const double *v, double beta, int r0, int r1)
{
    for (int i = r0; i <= r1; ++i) {
        double s = 0.0;
        for (int j = 0; j < len; ++j) s += h[i][c0 + j] * v[j];
        s *= beta;
        for (int j = 0; j < len; ++j) h[i][c0 + j] -= s * v[j];
    }
}

/* Split a real 2x2 diagonal block at rows/cols p, p+1 into upper-triangular form, or return
 * its complex pair. want: keep the whole Schur form T and Z up to date (else only the window from lo). */
static void block2(double h[NMAX][NMAX], double z[NMAX][NMAX], int n, int p, int lo, int want, double *wr, double *wi)
{
    int q = p + 1;
    double a = h[p][p], b = h[p][q], c = h[q][p], d = h[q][q];
    double half = 0.5 * (a - d);
    double disc = half * half + b * c;
    if (disc >= 0.0) {
        double zz = half + (half >= 0.0 ? sqrt(disc) : -sqrt(disc)); /* no cancellation */
        /* eigenvector of lambda1 = d + zz is (zz, c) */
        double mz = fabs(zz) > fabs(c) ? fabs(zz) : fabs(c);
        if (mz > 0.0 && c != 0.0) {
            /* scaled so that cs^2 + sn^2 = 1 also for denormal entries */
            double zs = zz / mz, cc = c / mz, tau = sqrt(zs * zs + cc * cc);
            double cs = zs / tau, sn = cc / tau;
            for (int j = p; j < (want ? n : q + 1); ++j) {
                double x = h[p][j], y = h[q][j];
                h[p][j] = cs * x + sn * y;
                h[q][j] = -sn * x + cs * y;
            }
            for (int i = (want ? 0 : lo); i <= q; ++i) {
                double x = h[i][p], y = h[i][q];
                h[i][p] = cs * x + sn * y;
                h[i][q] = -sn * x + cs * y;
            }
            for (int i = 0; i < (want ? n : 0); ++i) {
                double x = z[i][p], y = z[i][q];
                z[i][p] = cs * x + sn * y;
                z[i][q] = -sn * x + cs * y;
            }
        }
        h[q][p] = 0.0;
        wr[p] = h[p][p];
        wr[q] = h[q][q];
        wi[p] = wi[q] = 0.0;
    } else {
        double re = d + half; /* (a + d) / 2 */
        double im = sqrt(-disc);
        wr[p] = wr[q] = re;
        wi[p] = im;
        wi[q] = -im;
    }
}

/* ---- Francis double-shift QR to real Schur form ---------------------------- */
/* Can the subdiagonal entry h[l][l-1] of the active window (rows ..hi) be set to zero? The yardstick
 * is local, |h[l-1][l-1]| + |h[l][l]|, and where both diagonal entries are zero (nilpotent and
 * companion-like windows) the neighbouring subdiagonals, as LAPACK dlahqr; never a norm of the
 * whole matrix: the balancing scales the rows and columns of the blocks it isolated outside
 * [lo, hi] without bound, so |H| says nothing about the window (fuzz finding 18: entries of 3e19
 * outside a window of size 0.1 made eps |H| = 2e4, and the subdiagonal 0.1 between two zero
 * diagonal entries was dropped, turning -1.17, 0.23 +- 0.14i into -1.41, 0.71, 0). Setting the
 * entry to zero moves H by at most eps times its neighbourhood, a backward-stable perturbation. */
static int negligible_subdiag(double h[NMAX][NMAX], int l, int hi)
{
    double tst = fabs(h[l - 1][l - 1]) + fabs(h[l][l]);
    if (tst == 0.0) {
        if (l >= 2) tst += fabs(h[l - 1][l - 2]);
        if (l + 1 <= hi) tst += fabs(h[l + 1][l]);
    }
    return fabs(h[l][l - 1]) <= DBL_EPSILON * tst;
}

/* First column x of (H - s1 I)(H - s2 I) = H^2 - s H + t I for the window l..hi of H scaled by sc
 * (only its direction matters): s1, s2 the eigenvalues of the trailing 2x2 (sum s, product t), or
 * the exceptional shifts every 10 iterations without deflation. */
static inline void shift_column(double h[NMAX][NMAX], int l, int hi, int iter, double sc, double x[3])
{
    double s, t;
    if (iter % 10 == 0) {
        double w = (fabs(h[hi][hi - 1]) + fabs(h[hi - 1][hi - 2])) * sc;
        double y = h[hi][hi] * sc + 0.75 * w;
        s = 2.0 * y;
        t = y * y + 0.4375 * w * w;
    } else {
        double a = h[hi - 1][hi - 1] * sc, b = h[hi - 1][hi] * sc, c = h[hi][hi - 1] * sc, d = h[hi][hi] * sc;
        s = a + d;
        t = a * d - b * c;
    }
    double a = h[l][l] * sc, b = h[l][l + 1] * sc, c = h[l + 1][l] * sc, d = h[l + 1][l + 1] * sc;
    x[0] = a * a + b * c - s * a + t;
    x[1] = c * (a + d - s);
    x[2] = c * (h[l + 2][l + 1] * sc);
}

static int francis_qr(double h[NMAX][NMAX], double z[NMAX][NMAX], int n, int want, double *wr, double *wi)
{
    double hnorm = 0.0;
    for (int i = 0; i < n; ++i)
        for (int j = (i > 0 ? i - 1 : 0); j < n; ++j) hnorm += fabs(h[i][j]);
    if (hnorm == 0.0) {
        for (int i = 0; i < n; ++i) wr[i] = wi[i] = 0.0;
        return CPOSE_OK;
    }
    int hi = n - 1, iter = 0, total = 0;
    const int total_max = 30 * (n > 10 ? n : 10);
    while (hi >= 0) {
        /* look for a negligible subdiagonal entry in the active window */
        int l = hi;
        while (l > 0) {
            if (negligible_subdiag(h, l, hi)) {
                h[l][l - 1] = 0.0;
                break;
            }
            --l;
        }
        if (l == hi) { /* one real eigenvalue */
            wr[hi] = h[hi][hi];
            wi[hi] = 0.0;
            --hi;
            iter = 0;
            continue;
        }
        if (l == hi - 1) { /* 2x2 block */
            block2(h, z, n, hi - 1, l, want, wr, wi);
            hi -= 2;
            iter = 0;
            continue;
        }
        if (++total > total_max) return CPOSE_ERR_NO_CONVERGENCE;
        ++iter;
        double x[3];
        shift_column(h, l, hi, iter, 1.0, x);
        if (!(fabs(x[0]) + fabs(x[1]) + fabs(x[2]) >= 0x1p-900)) {
            /* A window of entries below ~1e-154 (graded or nearly rank-deficient matrices, e.g.
             * all rows equal): the products underflow, the bulge is lost and the sweep does
             * nothing (fuzz: NO_CONVERGENCE). Redo it on the window scaled by a power of two,
             * which is exact, so x only changes direction where the unscaled one underflowed. */
            double m = 0.0;
            for (int i = l; i <= hi; ++i)
                for (int j = i - 1; j <= hi; ++j)
                    if (j >= l && fabs(h[i][j]) > m) m = fabs(h[i][j]);
            int e;
            frexp(m, &e);
            shift_column(h, l, hi, iter, ldexp(1.0, e < -1000 ? 1000 : -e), x); /* 2^-e overflows past 2^1023 */
        }
        for (int k = l; k <= hi - 2; ++k) {
            double v[3], beta, alpha;
            if (reflector(x, 3, v, &beta, &alpha)) {
                int q = (k > l) ? k - 1 : l;
                int r = (k + 3 < hi) ? k + 3 : hi;
                /* whole rows/columns for the Schur form T and Z; the active window only for values */
                apply_rows(h, k, 3, v, beta, q, want ? n - 1 : hi);
                apply_cols(h, k, 3, v, beta, want ? 0 : l, r);
                if (want) apply_cols(z, k, 3, v, beta, 0, n - 1);
                if (k > l) { /* the bulge column is now (alpha, 0, 0) exactly */
                    h[k][k - 1] = alpha;
                    h[k + 1][k - 1] = 0.0;
                    h[k + 2][k - 1] = 0.0;
                }
            }
            x[0] = h[k + 1][k];
            x[1] = h[k + 2][k];
            x[2] = (k + 3 <= hi) ? h[k + 3][k] : 0.0;
        }
        {
            double v[2], beta, alpha;
            int k = hi - 1;
            if (reflector(x, 2, v, &beta, &alpha)) {
                apply_rows(h, k, 2, v, beta, k - 1, want ? n - 1 : hi);
                apply_cols(h, k, 2, v, beta, want ? 0 : l, hi);
                if (want) apply_cols(z, k, 2, v, beta, 0, n - 1);
                h[k][k - 1] = alpha;
                h[k + 1][k - 1] = 0.0;
            }
        }
    }
    return CPOSE_OK;
}

/* ---- eigenvectors of the real eigenvalues ----------------------------------- */
static void real_eigvec(double h[NMAX][NMAX], double z[NMAX][NMAX], int n, int k, const double *dscale,
                        const int *perm, double tnorm, double *out /* n, column k of V */)
{
    double x[NMAX];
    const double lambda = h[k][k];
    const double small = DBL_EPSILON * tnorm;
    for (int i = 0; i < n; ++i) x[i] = 0.0;
    x[k] = 1.0;
    int i = k - 1;
    while (i >= 0) {
        if (i > 0 && h[i][i - 1] != 0.0) { /* complex 2x2 block at rows i-1, i */
            double r0 = 0.0, r1 = 0.0;
            for (int j = i + 1; j <= k; ++j) {
                r0 += h[i - 1][j] * x[j];
                r1 += h[i][j] * x[j];
            }
            double a = h[i - 1][i - 1] - lambda, b = h[i - 1][i];
            double c = h[i][i - 1], d = h[i][i] - lambda;
            double det = a * d - b * c;
            if (det == 0.0) det = small;
            x[i - 1] = (-r0 * d + r1 * b) / det;
            x[i] = (-r1 * a + r0 * c) / det;
            i -= 2;
        } else {
            double r = 0.0;
            for (int j = i + 1; j <= k; ++j) r += h[i][j] * x[j];
            double d = h[i][i] - lambda;
            if (fabs(d) < small) d = (d < 0.0) ? -small : small; /* repeated eigenvalue */
            x[i] = -r / d;
            i -= 1;
        }
        /* keep the partial vector bounded (defective or nearly defective matrices) */
        double mx = 0.0;
        for (int j = i + 1; j <= k; ++j)
            if (fabs(x[j]) > mx) mx = fabs(x[j]);
        if (mx > 1e100)
            for (int j = 0; j <= k; ++j) x[j] /= mx;
    }
    double nrm = 0.0, big = 0.0;
    for (int r = 0; r < n; ++r) {
        double s = 0.0;
        for (int j = 0; j <= k; ++j) s += z[r][j] * x[j];
        s *= dscale[r];
        out[perm[r]] = s;
        if (fabs(s) > fabs(big)) big = s;
    }
    /* normalise by the largest entry first so the 2-norm cannot overflow */
    for (int r = 0; r < n; ++r) out[r] /= big;
    for (int r = 0; r < n; ++r) nrm += out[r] * out[r];
    nrm = sqrt(nrm);
    for (int r = 0; r < n; ++r) out[r] /= nrm;
}

/* ||B v - lambda v||_2 for the (scaled, unbalanced) matrix b */
static double residual_norm(double b[NMAX][NMAX], int n, double lambda, const double *v)
{
    double r2 = 0.0;
    for (int i = 0; i < n; ++i) {
        double s = -lambda * v[i];
        for (int j = 0; j < n; ++j) s += b[i][j] * v[j];
        r2 += s * s;
    }
    return sqrt(r2);
}

/* Balancing can hurt the eigenvector of a graded matrix: v = D y amplifies the rounding in the
 * small components of y by max(D)/min(D). When the residual in the original coordinates exceeds
 * the backward-stable level, refine by inverse iteration on B - lambda I (LU with partial pivoting,
 * zero pivots replaced by eps |B|); each step makes the residual ~ eps |B| |v|. If v is nearly
 * orthogonal to the true eigenvector (extreme grading), restart (see the starts below). */
static double refine_eigvec(double b[NMAX][NMAX], int n, double bnorm, double lambda, double *v)
{
    const double target = 4.0 * n * DBL_EPSILON * bnorm;
    double res = residual_norm(b, n, lambda, v);
    if (res <= target) return res;
    double m[NMAX][NMAX];
    int piv[NMAX];
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) m[i][j] = b[i][j];
        m[i][i] -= lambda;
    }
    for (int k = 0; k < n; ++k) {
        int p = k;
        for (int i = k + 1; i < n; ++i)
            if (fabs(m[i][k]) > fabs(m[p][k])) p = i;
        piv[k] = p;
        if (p != k)
            for (int j = 0; j < n; ++j) { double t = m[k][j]; m[k][j] = m[p][j]; m[p][j] = t; }
        if (fabs(m[k][k]) < DBL_EPSILON * bnorm) m[k][k] = (m[k][k] < 0.0 ? -DBL_EPSILON : DBL_EPSILON) * bnorm;
        for (int i = k + 1; i < n; ++i) {
            double l = m[i][k] / m[k][k];
            m[i][k] = l;
            for (int j = k + 1; j < n; ++j) m[i][j] -= l * m[k][j];
        }
    }
    double z[NMAX];
    /* Starts: the Schur vector; then z = U^-1 e, e = (1, ..., 1) (the first step skips P and L, as
     * dlaein): B - lambda I = P^T L U is singular to working precision, so U has a pivot ~ eps |B|
     * and |(B - lambda I) z|_inf = |L e|_inf <= n while |z| ~ 1 / pivot, whatever the angle between the
     * left and right eigenvectors (an ill-conditioned eigenvalue next to a Jordan block, where
     * iterating from the Schur vector stalls at ~300 n eps |B|: fuzz finding 18's family); last a
     * generic vector. */
    for (int start = 0; start < 3 && !(res <= target); ++start) {
        if (start == 0)
            for (int i = 0; i < n; ++i) z[i] = v[i];
        else if (start == 1)
            for (int i = 0; i < n; ++i) z[i] = 1.0;
        else /* generic start: no special relation to the coordinate axes */
            for (int i = 0; i < n; ++i) z[i] = 1.0 + 0.61803398874989485 * i - (double)((i * 7) % 5) / 3.0;
        for (int it = 0; it < 3; ++it) {
            if (start != 1 || it > 0) {
                for (int k = 0; k < n; ++k)
                    if (piv[k] != k) { double t = z[k]; z[k] = z[piv[k]]; z[piv[k]] = t; }
                for (int i = 1; i < n; ++i)
                    for (int j = 0; j < i; ++j) z[i] -= m[i][j] * z[j];
            }
            for (int i = n - 1; i >= 0; --i) {
                for (int j = i + 1; j < n; ++j) z[i] -= m[i][j] * z[j];
                z[i] /= m[i][i];
            }
            double big = 0.0;
            for (int i = 0; i < n; ++i)
                if (fabs(z[i]) > fabs(big)) big = z[i];
            if (!(big != 0.0) || !(fabs(big) <= DBL_MAX)) break;
            double nz = 0.0;
            for (int i = 0; i < n; ++i) {
                z[i] /= big;
                nz += z[i] * z[i];
            }
            nz = sqrt(nz);
            for (int i = 0; i < n; ++i) z[i] /= nz;
            double rz = residual_norm(b, n, lambda, z);
            if (rz < res || !(res == res)) {
                res = rz;
                for (int i = 0; i < n; ++i) v[i] = z[i];
            }
            if (res <= target) break;
        }
    }
    return res;
}

int cpose_eig(const double *A, int n, double *wr, double *wi, double *V)
{
    if (!A || !wr || !wi || n < 1 || n > NMAX) return CPOSE_ERR_INVALID_ARG;
    if (!cpose__all_finite(A, n * n)) return CPOSE_ERR_NONFINITE;
    double scale = cpose__max_abs(A, n * n);
    if (scale == 0.0) scale = 1.0;
    double h[NMAX][NMAX], z[NMAX][NMAX], b[NMAX][NMAX], dscale[NMAX];
    int perm[NMAX];
    double bnorm = 0.0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            double a = A[i * n + j] / scale;
            /* Entries below eps^2 max|a_ij| are zero to the backward error (n^2 of them move A by
             * < n eps^2 |A|); left in, they steer the balancing to scalings of 2^+-500 (fuzz finding
             * 17: O(1) matrices with entries of 1e-300 and subnormals). What went wrong there was
             * the old deflation test, which those scalings defeated (negligible_subdiag, finding
             * 18); the cutoff stays, a free backward-stable step that keeps such scalings out. */
            if (fabs(a) < DBL_EPSILON * DBL_EPSILON) a = 0.0;
            b[i][j] = h[i][j] = a;
            bnorm += b[i][j] * b[i][j];
        }
    bnorm = sqrt(bnorm);
    balance(h, n, dscale, perm);
    hessenberg(h, n, z);
    int st = francis_qr(h, z, n, V != NULL, wr, wi);
    if (st < 0) return st;
    if (V) {
        double tnorm = 0.0;
        for (int i = 0; i < n; ++i)
            for (int j = (i > 0 ? i - 1 : 0); j < n; ++j)
                if (fabs(h[i][j]) > tnorm) tnorm = fabs(h[i][j]);
        if (tnorm == 0.0) tnorm = 1.0;
        double col[NMAX];
        for (int k = 0; k < n; ++k) {
            if (wi[k] != 0.0) {
                for (int r = 0; r < n; ++r) V[r * n + k] = 0.0;
                continue;
            }
            real_eigvec(h, z, n, k, dscale, perm, tnorm, col);
            /* Backstop, not reached by any known input: the residual is the backward error of the
             * pair (lambda, v), and inverse iteration brings it to ~n eps |B| for any lambda that is
             * an eigenvalue of a nearby matrix, defective ones included (measured <= 1.5e-14 |B|);
             * a residual above 1e-9 n |B| would mean lambda itself is wrong, as it was before the
             * local deflation test (fuzz finding 18: 0.13 |A|): a status rather than a wrong vector. */
            if (!(refine_eigvec(b, n, bnorm, h[k][k], col) <= 1e-9 * n * bnorm)) return CPOSE_ERR_NO_CONVERGENCE;
            /* sign convention: largest-magnitude component positive */
            int im = 0;
            for (int r = 1; r < n; ++r)
                if (fabs(col[r]) > fabs(col[im])) im = r;
            if (col[im] < 0.0)
                for (int r = 0; r < n; ++r) col[r] = -col[r];
            for (int r = 0; r < n; ++r) V[r * n + k] = col[r];
        }
    }
    for (int i = 0; i < n; ++i) {
        wr[i] *= scale;
        wi[i] *= scale;
    }
    /* eigenvalues of a matrix with entries near DBL_MAX can overflow */
    if (!cpose__all_finite(wr, n) || !cpose__all_finite(wi, n)) return CPOSE_ERR_NONFINITE;
    return CPOSE_OK;
}
