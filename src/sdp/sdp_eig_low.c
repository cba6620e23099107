/* The low end of the spectrum of a symmetric matrix: the eigenpairs below a threshold, for the
 * projection onto {W >= delta I} of the first-order certificate (sdp_frame.c), which only changes the
 * eigenvalues below delta (typically a few of 28). A full decomposition (cpose_sym_eig) spends most of
 * its time accumulating all 28 eigenvectors; here: Householder tridiagonalisation (reflectors kept),
 * Sturm-sequence bisection for the k eigenvalues below the threshold, inverse iteration on the
 * tridiagonal for their vectors (reorthogonalised within clusters, as LAPACK's dstein), and the
 * reflectors applied to those k vectors only. A cheap orthonormality and residual check falls back to
 * cpose_sym_eig if the vectors are not accurate. */
#include <float.h>
#include <math.h>

#include <cpose/linalg.h>

#include "sdp/sdp_internal.h"

enum { NMAX = CPOSE_SYMEIG_MAX_N };

/* Number of eigenvalues of the tridiagonal (d, e) below x (Sturm count, LDL^T pivots). */
static int sturm_count(const double *d, const double *e2, int n, double x, double pivmin)
{
    int cnt = 0;
    double q = d[0] - x;
    if (fabs(q) < pivmin) q = -pivmin;
    if (q < 0.0) ++cnt;
    for (int i = 1; i < n; ++i) {
        q = d[i] - x - e2[i - 1] / q;
        if (fabs(q) < pivmin) q = -pivmin;
        if (q < 0.0) ++cnt;
    }
    return cnt;
}

/* LU factorisation with partial pivoting of T - lambda I for the tridiagonal T (d, e) (LAPACK
 * dlagtf-like): rows a (diagonal), b, c (two superdiagonals), multipliers f, swaps sw; tiny pivots
 * replaced by pert (the matrix is singular to working precision by design). ia = 1 / a. */
typedef struct {
    double ia[NMAX], b[NMAX], c[NMAX], f[NMAX];
    unsigned char sw[NMAX];
} tri_lu;

static void tri_factor(const double *d, const double *e, int n, double lambda, double pert, tri_lu *F)
{
    double a[NMAX];
    for (int i = 0; i < n; ++i) {
        a[i] = d[i] - lambda;
        F->b[i] = i + 1 < n ? e[i] : 0.0;
        F->c[i] = 0.0;
    }
    for (int i = 0; i + 1 < n; ++i) {
        const double sub = e[i], a1 = a[i + 1], b1 = F->b[i + 1]; /* row i+1: (sub, a1, b1) */
        F->sw[i] = fabs(sub) > fabs(a[i]);
        if (F->sw[i]) {
            double ta = a[i], tb = F->b[i];
            a[i] = sub; F->b[i] = a1; F->c[i] = b1;
            F->f[i] = ta / sub;
            a[i + 1] = tb - F->f[i] * a1;
            F->b[i + 1] = -F->f[i] * b1;
        } else {
            if (fabs(a[i]) < pert) a[i] = a[i] < 0.0 ? -pert : pert;
            F->f[i] = sub / a[i];
            a[i + 1] = a1 - F->f[i] * F->b[i];
        }
    }
    if (fabs(a[n - 1]) < pert) a[n - 1] = a[n - 1] < 0.0 ? -pert : pert;
    for (int i = 0; i < n; ++i) F->ia[i] = 1.0 / a[i];
}

static void tri_solve(const tri_lu *F, int n, double *x)
{
    for (int i = 0; i + 1 < n; ++i) {
        if (F->sw[i]) { double t = x[i]; x[i] = x[i + 1]; x[i + 1] = t - F->f[i] * x[i]; }
        else x[i + 1] -= F->f[i] * x[i];
    }
    x[n - 1] *= F->ia[n - 1];
    if (n > 1) x[n - 2] = (x[n - 2] - F->b[n - 2] * x[n - 1]) * F->ia[n - 2];
    for (int i = n - 3; i >= 0; --i) x[i] = (x[i] - F->b[i] * x[i + 1] - F->c[i] * x[i + 2]) * F->ia[i];
}

static int full_fallback(const double *A, int n, double thresh, double *w, double *V, int *k)
{
    double wf[NMAX], Vf[NMAX * NMAX];
    int st = cpose_sym_eig(A, n, wf, Vf);
    if (st < 0) return st;
    int m = 0;
    while (m < n && wf[m] < thresh) ++m;
    for (int j = 0; j < m; ++j) {
        w[j] = wf[j];
        for (int i = 0; i < n; ++i) V[n * i + j] = Vf[n * i + j];
    }
    *k = m;
    return CPOSE_OK;
}

int cpose__sdp_eig_below(const double *A, int n, double thresh, double *w, double *V, int *k)
{
    *k = 0;
    if (n < 2 || n > NMAX) return CPOSE_ERR_INVALID_ARG;
    double H[NMAX * NMAX], tau[NMAX], d[NMAX], e[NMAX], e2[NMAX];
    for (int i = 0; i < n * n; ++i) H[i] = A[i];
    double anorm = 0.0;
    for (int i = 0; i < n * n; ++i) {
        double v = fabs(A[i]);
        anorm = v > anorm ? v : anorm; /* NaN fails both: caught below through the sum */
        if (v != v) anorm = v;
    }
    if (!isfinite(anorm)) return CPOSE_ERR_NONFINITE;
    if (anorm == 0.0) anorm = 1.0;
    /* Householder tridiagonalisation: step j maps H[j+1.., j] to e[j] e_1 with I - tau_j v_j v_j^T;
     * v_j (entries j+1..n-1) kept contiguous in Rf[j] for the back-transformation. */
    double Rf[NMAX][NMAX];
    for (int j = 0; j + 2 < n; ++j) {
        double *v = Rf[j];
        double alpha = 0.0;
        for (int i = j + 1; i < n; ++i) {
            v[i] = H[n * i + j];
            alpha += v[i] * v[i];
        }
        alpha = sqrt(alpha);
        if (alpha == 0.0) { tau[j] = 0.0; e[j] = 0.0; continue; }
        if (v[j + 1] > 0.0) alpha = -alpha;
        v[j + 1] -= alpha; /* v = x - alpha e1, tau = 2 / v^T v */
        double vv = 0.0;
        for (int i = j + 1; i < n; ++i) vv += v[i] * v[i];
        tau[j] = 2.0 / vv;
        e[j] = alpha;
        /* trailing block B: p = tau B v, p -= (tau/2)(p.v) v, B -= v p^T + p v^T (both triangles) */
        double p[NMAX], pv = 0.0;
        for (int i = j + 1; i < n; ++i) {
            const double *hi = H + n * i;
            double s0 = 0.0;
            for (int l = j + 1; l < n; ++l) s0 += hi[l] * v[l];
            p[i] = tau[j] * s0;
        }
        for (int i = j + 1; i < n; ++i) pv += p[i] * v[i];
        pv *= 0.5 * tau[j];
        for (int i = j + 1; i < n; ++i) p[i] -= pv * v[i];
        for (int i = j + 1; i < n; ++i) {
            double *hi = H + n * i;
            const double vi = v[i], pi = p[i];
            for (int l = j + 1; l < n; ++l) hi[l] -= vi * p[l] + pi * v[l];
        }
    }
    for (int i = 0; i < n; ++i) d[i] = H[(n + 1) * i];
    e[n - 2] = H[n * (n - 1) + n - 2];
    tau[n - 2] = 0.0;
    double tnorm = 0.0;
    for (int i = 0; i < n; ++i) {
        double r = fabs(d[i]) + (i > 0 ? fabs(e[i - 1]) : 0.0) + (i + 1 < n ? fabs(e[i]) : 0.0);
        tnorm = r > tnorm ? r : tnorm; /* (not fmax: a libm call in this loop) */
    }
    for (int i = 0; i + 1 < n; ++i) e2[i] = e[i] * e[i];
    const double pivmin = DBL_MIN / DBL_EPSILON * fmax(1.0, tnorm * tnorm);
    double lo = -tnorm, hi = tnorm;
    int m = sturm_count(d, e2, n, thresh, pivmin);
    if (m == 0) return CPOSE_OK;
    /* bisection for eigenvalue j (0-based ascending): the smallest x with count(x) > j. The m
     * bisections run interleaved: the Sturm recurrence is a chain of dependent divisions, so
     * independent chains side by side run at the division throughput instead of its latency. */
    {
        double a[NMAX], b[NMAX], x[NMAX], q[NMAX];
        int cnt[NMAX];
        const double b0 = fmin(thresh, hi) + DBL_EPSILON * tnorm;
        const double width = fmax(4.0 * DBL_EPSILON * tnorm, DBL_MIN);
        /* lower bracket: the wanted eigenvalues are usually tiny against |T| (~1e8 here), so step
         * down geometrically from the threshold instead of bisecting from the Gershgorin bound */
        double a0 = lo;
        for (double step = fmax(1.0, fabs(thresh)); thresh - step > lo; step *= 16.0)
            if (sturm_count(d, e2, n, thresh - step, pivmin) == 0) { a0 = thresh - step; break; }
        for (int j = 0; j < m; ++j) { a[j] = a0; b[j] = b0; }
        for (int it = 0; it < 100; ++it) {
            int active = 0;
            for (int j = 0; j < m; ++j) {
                x[j] = 0.5 * (a[j] + b[j]);
                q[j] = d[0] - x[j];
                if (fabs(q[j]) < pivmin) q[j] = -pivmin;
                cnt[j] = q[j] < 0.0;
                active |= b[j] - a[j] > width;
            }
            if (!active) break;
            for (int i = 1; i < n; ++i)
                for (int j = 0; j < m; ++j) {
                    double v = d[i] - x[j] - e2[i - 1] / q[j];
                    if (fabs(v) < pivmin) v = -pivmin;
                    q[j] = v;
                    cnt[j] += v < 0.0;
                }
            for (int j = 0; j < m; ++j) {
                if (!(b[j] - a[j] > width)) continue;
                if (cnt[j] > j) b[j] = x[j];
                else a[j] = x[j];
            }
        }
        for (int j = 0; j < m; ++j) w[j] = 0.5 * (a[j] + b[j]);
    }
    /* inverse iteration on the tridiagonal, reorthogonalised against the cluster (gap 1e-3 |T|) */
    double X[NMAX * NMAX]; /* row j: tridiagonal eigenvector j */
    const double pert = DBL_EPSILON * tnorm, cluster = 1e-3 * tnorm;
    int c0 = 0;
    for (int j = 0; j < m; ++j) {
        if (j > 0 && w[j] - w[j - 1] > cluster) c0 = j;
        double *x = X + NMAX * j;
        for (int i = 0; i < n; ++i) x[i] = 1.0 + 0.1 * (double)((i * 7 + j * 3) % 11) / 11.0;
        double lam = w[j];
        if (j > c0 && w[j] - w[j - 1] < 10.0 * pert) lam = w[j - 1] + 10.0 * pert; /* separate ties */
        tri_lu F;
        tri_factor(d, e, n, lam, pert, &F);
        for (int it = 0; it < 3; ++it) {
            tri_solve(&F, n, x);
            for (int q = c0; q < j; ++q) {
                const double *y = X + NMAX * q;
                double s = 0.0;
                for (int i = 0; i < n; ++i) s += x[i] * y[i];
                for (int i = 0; i < n; ++i) x[i] -= s * y[i];
            }
            double nx = 0.0;
            for (int i = 0; i < n; ++i) nx += x[i] * x[i];
            nx = sqrt(nx);
            if (!(nx > 0.0) || !isfinite(nx)) return full_fallback(A, n, thresh, w, V, k);
            for (int i = 0; i < n; ++i) x[i] /= nx;
        }
    }
    /* check: |T x - w x| small and orthonormal within clusters, else the full decomposition */
    for (int j = 0; j < m; ++j) {
        const double *x = X + NMAX * j;
        double r = 0.0;
        for (int i = 0; i < n; ++i) {
            double s = (d[i] - w[j]) * x[i];
            if (i > 0) s += e[i - 1] * x[i - 1];
            if (i + 1 < n) s += e[i] * x[i + 1];
            s = fabs(s);
            r = s > r ? s : r;
        }
        if (!(r <= 1e-10 * tnorm)) return full_fallback(A, n, thresh, w, V, k);
        for (int q = 0; q < j; ++q) {
            const double *y = X + NMAX * q;
            double s = 0.0;
            for (int i = 0; i < n; ++i) s += x[i] * y[i];
            if (!(fabs(s) <= 1e-9)) return full_fallback(A, n, thresh, w, V, k);
        }
    }
    /* back-transform: v = H_0 H_1 ... H_{n-3} x */
    for (int j = 0; j < m; ++j) {
        double v[NMAX];
        for (int i = 0; i < n; ++i) v[i] = X[NMAX * j + i];
        for (int h = n - 3; h >= 0; --h) {
            if (tau[h] == 0.0) continue;
            const double *r = Rf[h];
            double s = 0.0;
            for (int i = h + 1; i < n; ++i) s += r[i] * v[i];
            s *= tau[h];
            for (int i = h + 1; i < n; ++i) v[i] -= s * r[i];
        }
        for (int i = 0; i < n; ++i) V[n * i + j] = v[i];
    }
    *k = m;
    (void)anorm;
    return CPOSE_OK;
}
