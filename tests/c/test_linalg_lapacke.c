/* The linalg kernels against LAPACKE (dsyev, dgesvd, dgetrf/dgecon, dgeevx) on thousands of seeded
 * random matrices of every size up to the maximum, and on hard cases: repeated and nearly repeated
 * eigenvalues, defective (Jordan) and zero matrices, graded scales (1e-8..1e8), the gP3P
 * companion-like structure with exact zero eigenvalues, NaN input.
 * Eigenvalues are compared as matched sets, eigenvectors by residual and by angle, singular values
 * relative to s_max, null spaces by subspace angle. The worst errors are printed. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <lapacke.h>

#include "testutil.h"

/* The optional LAPACKE backend (src/lapacke/, library cpose_lapacke) is linked into this test. */
#include <cpose/linalg_lapacke.h>

#define EPS DBL_EPSILON

void openblas_set_num_threads(int num_threads); /* OpenBLAS extension: keep the oracle single-threaded */

/* ---- helpers --------------------------------------------------------------------- */

/* max_j ||A v_j - w_j v_j|| / ||A||_F, A scaled first so nothing overflows */
static double residual(const double *A, int n, const double *w, const double *wi, const double *V, int ldv)
{
    double m = tu_maxabs(A, n * n), nA = tu_fro(A, n * n), worst = 0.0;
    if (m == 0.0) m = nA = 1.0;
    for (int j = 0; j < n; ++j) {
        if (wi && wi[j] != 0.0) continue;
        double r = 0.0;
        for (int i = 0; i < n; ++i) {
            double s = -(w[j] / m) * V[i * ldv + j];
            for (int k = 0; k < n; ++k) s += (A[i * n + k] / m) * V[k * ldv + j];
            r += s * s;
        }
        worst = fmax(worst, sqrt(r) * m / nA);
    }
    return worst;
}

/* angle between the unit vectors column a of X and column b of Y, up to sign: the chord
 * min(|x - y|, |x + y|) (accurate for tiny angles, unlike sqrt(1 - (x.y)^2)) */
static double vec_angle(const double *X, int ldx, int a, const double *Y, int ldy, int b, int n)
{
    double dm = 0.0, dp = 0.0;
    for (int i = 0; i < n; ++i) {
        double x = X[i * ldx + a], y = Y[i * ldy + b];
        dm += (x - y) * (x - y);
        dp += (x + y) * (x + y);
    }
    return sqrt(fmin(dm, dp));
}

/* sin of the largest principal angle between span(X) and span(Y), both n x k orthonormal:
 * ||(I - Y Y^T) X||_F bounds it (equal for k = 1). */
static double subspace_angle(const double *X, int ldx, const double *Y, int ldy, int n, int k)
{
    double s2 = 0.0;
    for (int a = 0; a < k; ++a) {
        double c[16];
        for (int b = 0; b < k; ++b) {
            c[b] = 0.0;
            for (int i = 0; i < n; ++i) c[b] += Y[i * ldy + b] * X[i * ldx + a];
        }
        for (int i = 0; i < n; ++i) {
            double r = X[i * ldx + a];
            for (int b = 0; b < k; ++b) r -= Y[i * ldy + b] * c[b];
            s2 += r * r;
        }
    }
    return sqrt(s2);
}

/* Greedy matching of two eigenvalue sets; err[j] = distance of reference eigenvalue j to its match. */
static void match(const double *wr, const double *wi, const double *lr, const double *li, int n, double *err)
{
    int used[16] = { 0 };
    for (int j = 0; j < n; ++j) err[j] = INFINITY;
    /* repeatedly take the globally closest unmatched pair (robust for clusters) */
    int usedl[16] = { 0 };
    for (int step = 0; step < n; ++step) {
        double bd = INFINITY;
        int bi = -1, bj = -1;
        for (int i = 0; i < n; ++i) {
            if (used[i]) continue;
            for (int j = 0; j < n; ++j) {
                if (usedl[j]) continue;
                double d = hypot(wr[i] - lr[j], wi[i] - li[j]);
                if (d < bd || bi < 0) { bd = d; bi = i; bj = j; }
            }
        }
        used[bi] = 1;
        usedl[bj] = 1;
        err[bj] = bd;
    }
}

/* ---- symmetric 3x3 vs dsyev --------------------------------------------------------- */

START_TEST(test_sym3_vs_dsyev)
{
    tu_rng g;
    tu_seed(&g, 101);
    tu_worst ww = { "sym3_eig vs dsyev |w - w_lapack| / ||A||", 0, 0 };
    tu_worst wres = { "sym3_eig residual / ||A|| (cpose)", 0, 0 };
    tu_worst wresl = { "sym3_eig residual / ||A|| (dsyev, for scale)", 0, 0 };
    tu_worst wo = { "sym3_eig |V^T V - I|", 0, 0 };
    tu_worst wang = { "sym3_eig eigvec angle vs dsyev * gap/||A||", 0, 0 };
    for (int t = 0, nt = tu_trials(40000); t < nt; ++t) {
        double A[9], L[9], w[3], wl[3], V[9], R[9], d[3];
        int kind = t % 8;
        if (kind == 0) {
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j <= i; ++j) A[3 * i + j] = A[3 * j + i] = tu_normal(&g);
        } else {
            tu_rotation(&g, R);
            for (int i = 0; i < 3; ++i) d[i] = tu_normal(&g);
            if (kind == 1) d[1] = d[0];
            if (kind == 2) { d[0] = 1; d[1] = 1; d[2] = 1 + 1e-12; }
            if (kind == 3) { d[1] = d[0] * (1 + 1e-10); d[2] = d[0] * (1 - 1e-10); }
            if (kind == 4) { d[0] *= 1e-8; d[2] *= 1e8; }
            if (kind == 5) { d[0] = 0; d[1] = 0; d[2] = 0; }
            if (kind == 6) d[2] = 0;
            double Q[9];
            memcpy(Q, R, sizeof Q);
            tu_sym_from(Q, d, 3, A);
        }
        memcpy(L, A, sizeof L);
        ck_assert_int_eq(cpose_sym3_eig(A, w, V), CPOSE_OK);
        ck_assert_int_eq(LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'V', 'L', 3, L, 3, wl), 0);
        double nA = fmax(tu_fro(A, 9), DBL_MIN);
        for (int i = 0; i < 3; ++i) {
            double e = fabs(w[i] - wl[i]) / nA;
            tu_worst_update(&ww, e);
            ck_assert_msg(e < 4e-15, "sym3 vs dsyev eigenvalue %g kind %d", e, kind);
        }
        double r = residual(A, 3, w, NULL, V, 3), rl = residual(A, 3, wl, NULL, L, 3), o = tu_orth_err(V, 3, 3, 3);
        tu_worst_update(&wres, r);
        tu_worst_update(&wresl, rl);
        tu_worst_update(&wo, o);
        ck_assert_msg(r < 2e-15 && r < 4 * rl + 4 * EPS, "sym3 residual %g (lapack %g)", r, rl);
        ck_assert_msg(o < 3e-15, "sym3 orth %g", o);
        ck_assert(cpose_mat3_det(V) > 0);
        /* eigenvectors of separated eigenvalues agree to eps ||A|| / gap */
        for (int i = 0; i < 3; ++i) {
            double gap = INFINITY;
            for (int j = 0; j < 3; ++j)
                if (j != i) gap = fmin(gap, fabs(wl[i] - wl[j]));
            if (gap < 1e-6 * nA) continue;
            double a = vec_angle(V, 3, i, L, 3, i, 3) * gap / nA;
            tu_worst_update(&wang, a);
            ck_assert_msg(a < 1e-14, "sym3 eigvec angle*gap %g", a);
        }
    }
    tu_worst_report(&ww);
    tu_worst_report(&wres);
    tu_worst_report(&wresl);
    tu_worst_report(&wo);
    tu_worst_report(&wang);
}
END_TEST

/* ---- symmetric n x n vs dsyev --------------------------------------------------------- */

START_TEST(test_sym_eig_vs_dsyev)
{
    tu_rng g;
    tu_seed(&g, 102);
    tu_worst ww = { "sym_eig vs dsyev |w - w_lapack| / ||A||_F", 0, 0 };
    tu_worst wres = { "sym_eig residual / ||A||_F (cpose)", 0, 0 };
    tu_worst wresl = { "sym_eig residual / ||A||_F (dsyev, for scale)", 0, 0 };
    tu_worst wo = { "sym_eig |V^T V - I| (cpose)", 0, 0 };
    tu_worst wol = { "sym_eig |V^T V - I| (dsyev, for scale)", 0, 0 };
    tu_worst wang = { "sym_eig eigvec angle vs dsyev * gap/||A||", 0, 0 };
    static double A[1024], L[1024], V[1024], Q[1024];
    double w[32], wl[32], d[32];
    for (int t = 0, nt = tu_trials(4000); t < nt; ++t) {
        int n = 1 + t % 32, kind = (t / 32) % 6;
        if (kind == 0) {
            for (int i = 0; i < n; ++i)
                for (int j = 0; j <= i; ++j) A[i * n + j] = A[j * n + i] = tu_normal(&g);
        } else {
            tu_rand_orth(&g, n, Q);
            for (int i = 0; i < n; ++i) d[i] = tu_normal(&g);
            if (kind == 1)
                for (int i = 0; i < n; ++i) d[i] = (i < n / 2) ? 1.0 : 1.0 + 1e-12 * i; /* cluster */
            if (kind == 2)
                for (int i = 0; i < n; ++i) d[i] = pow(10.0, tu_range(&g, -8, 8));   /* graded */
            if (kind == 3)
                for (int i = 0; i < n; ++i) d[i] = (double)(i % 2);                  /* repeated */
            if (kind == 4)
                for (int i = 0; i < n; ++i) d[i] = 0.0;                              /* zero */
            tu_sym_from(Q, d, n, A);
            if (kind == 5) /* graded entries (not only eigenvalues) */
                for (int i = 0; i < n; ++i)
                    for (int j = 0; j < n; ++j) A[i * n + j] *= pow(10.0, 4.0 * (i + j) / (2.0 * n) - 2.0) * 1e2;
        }
        memcpy(L, A, sizeof(double) * n * n);
        ck_assert_int_eq(cpose_sym_eig(A, n, w, V), CPOSE_OK);
        ck_assert_int_eq(LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'V', 'L', n, L, n, wl), 0);
        double nA = fmax(tu_fro(A, n * n), DBL_MIN);
        for (int i = 0; i < n; ++i) {
            double e = fabs(w[i] - wl[i]) / nA;
            tu_worst_update(&ww, e);
            ck_assert_msg(e < 1e-14, "sym_eig vs dsyev %g n %d kind %d", e, n, kind);
        }
        double r = residual(A, n, w, NULL, V, n), rl = residual(A, n, wl, NULL, L, n);
        double o = tu_orth_err(V, n, n, n), ol = tu_orth_err(L, n, n, n);
        tu_worst_update(&wres, r);
        tu_worst_update(&wresl, rl);
        tu_worst_update(&wo, o);
        tu_worst_update(&wol, ol);
        ck_assert_msg(r < 4 * rl + 8 * EPS && r < 1e-14, "sym_eig residual %g (lapack %g)", r, rl);
        ck_assert_msg(o < 4 * ol + 16 * EPS, "sym_eig orth %g (lapack %g)", o, ol);
        for (int i = 0; i < n; ++i) {
            double gap = INFINITY;
            for (int j = 0; j < n; ++j)
                if (j != i) gap = fmin(gap, fabs(wl[i] - wl[j]));
            if (n == 1 || gap < 1e-6 * nA) continue;
            double a = vec_angle(V, n, i, L, n, i, n) * gap / nA;
            tu_worst_update(&wang, a);
            ck_assert_msg(a < 1e-13, "sym_eig eigvec angle*gap %g", a);
        }
    }
    tu_worst_report(&ww);
    tu_worst_report(&wres);
    tu_worst_report(&wresl);
    tu_worst_report(&wo);
    tu_worst_report(&wol);
    tu_worst_report(&wang);
    /* NaN input gives a status */
    A[0] = NAN;
    ck_assert_int_eq(cpose_sym_eig(A, 4, w, V), CPOSE_ERR_NONFINITE);
    ck_assert_int_eq(cpose_sym3_eig(A, w, V), CPOSE_ERR_NONFINITE);
}
END_TEST

/* ---- SVD / null space vs dgesvd --------------------------------------------------------- */

START_TEST(test_svd_vs_dgesvd)
{
    tu_rng g;
    tu_seed(&g, 103);
    tu_worst ws = { "svd_jacobi vs dgesvd |s - s_lapack| / s_max", 0, 0 };
    tu_worst wo = { "svd_jacobi |V^T V - I| (cpose)", 0, 0 };
    tu_worst wol = { "svd_jacobi |V^T V - I| (dgesvd, for scale)", 0, 0 };
    tu_worst wang = { "svd_jacobi right sing. vector angle * gap/s_max", 0, 0 };
    tu_worst wnull = { "nullspace subspace angle vs dgesvd (rank-deficient)", 0, 0 };
    tu_worst wn9 = { "nullspace 9x10 subspace angle vs dgesvd (rank 6)", 0, 0 };
    static double A[512], L[512], U[1024], VT[256], V[256], B[512], C[512], N[256];
    double s[16], sl[32], sup[32];
    for (int t = 0, nt = tu_trials(8000); t < nt; ++t) {
        int m, n, rank;
        int kind = t % 4;
        if (kind == 3) { m = 9; n = 10; rank = 6; }
        else {
            m = 1 + (int)(tu_next(&g) % 32);
            n = 1 + (int)(tu_next(&g) % 16);
            rank = m < n ? m : n;
            if (kind == 1 && rank > 1) rank -= 1 + (int)(tu_next(&g) % (unsigned)(rank - 1 > 3 ? 3 : rank - 1));
        }
        if (kind == 0 || rank == (m < n ? m : n)) {
            for (int i = 0; i < m * n; ++i) A[i] = tu_normal(&g);
            if (t % 8 == 4) /* graded columns 1e-8..1e8 */
                for (int i = 0; i < m; ++i)
                    for (int j = 0; j < n; ++j) A[i * n + j] *= pow(10.0, -8.0 + 16.0 * j / (n > 1 ? n - 1 : 1));
        } else { /* A = B C with B m x rank, C rank x n */
            for (int i = 0; i < m * rank; ++i) B[i] = tu_normal(&g);
            for (int i = 0; i < rank * n; ++i) C[i] = tu_normal(&g) * ((t % 8 == 3) ? pow(10.0, tu_range(&g, -3, 3)) : 1.0);
            for (int i = 0; i < m; ++i)
                for (int j = 0; j < n; ++j) {
                    double x = 0.0;
                    for (int k = 0; k < rank; ++k) x += B[i * rank + k] * C[k * n + j];
                    A[i * n + j] = x;
                }
        }
        memcpy(L, A, sizeof(double) * m * n);
        ck_assert_int_eq(cpose_svd_jacobi(A, m, n, s, V), CPOSE_OK);
        ck_assert_int_eq(LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'N', 'A', m, n, L, n, sl, U, 1, VT, n, sup), 0);
        int mn = m < n ? m : n;
        double smax = fmax(sl[0], DBL_MIN);
        for (int i = 0; i < n; ++i) {
            double e = fabs(s[i] - (i < mn ? sl[i] : 0.0)) / smax;
            tu_worst_update(&ws, e);
            ck_assert_msg(e < 1e-14, "singular value vs dgesvd %g (m %d n %d)", e, m, n);
        }
        /* LAPACK's V = VT^T */
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) N[i * n + j] = VT[j * n + i];
        double o = tu_orth_err(V, n, n, n), ol = tu_orth_err(N, n, n, n);
        tu_worst_update(&wo, o);
        tu_worst_update(&wol, ol);
        ck_assert_msg(o < 2e-14, "V orth %g (lapack %g)", o, ol);
        for (int i = 0; i < mn; ++i) {
            double gap = INFINITY;
            for (int j = 0; j < n; ++j)
                if (j != i) gap = fmin(gap, fabs(sl[i] - (j < mn ? sl[j] : 0.0)));
            if (n == 1 || gap < 1e-6 * smax) continue;
            double a = vec_angle(V, n, i, N, n, i, n) * gap / smax;
            tu_worst_update(&wang, a);
            ck_assert_msg(a < 1e-13, "right singular vector angle*gap %g", a);
        }
        /* null space of dimension k = n - rank */
        int k = n - rank;
        if (k > 0 && (kind == 1 || kind == 3 || m < n)) {
            double basis[256], sv[16];
            ck_assert_int_eq(cpose_nullspace(A, m, n, k, basis, sv), CPOSE_OK);
            ck_assert(tu_orth_err(basis, n, k, k) < 2e-14);
            /* LAPACK null basis: the last k columns of V */
            double a = subspace_angle(basis, k, N + (n - k), n, n, k);
            /* the gap s_rank / s_max controls the angle: eps / (s_rank / s_max) */
            double gap = sl[rank - 1] / smax;
            tu_worst_update(kind == 3 ? &wn9 : &wnull, a * gap);
            ck_assert_msg(a * gap < 1e-13, "null subspace angle %g (gap %g, m %d n %d)", a, gap, m, n);
        }
    }
    tu_worst_report(&ws);
    tu_worst_report(&wo);
    tu_worst_report(&wol);
    tu_worst_report(&wang);
    tu_worst_report(&wnull);
    tu_worst_report(&wn9);
    A[1] = NAN;
    ck_assert_int_eq(cpose_svd_jacobi(A, 9, 10, s, V), CPOSE_ERR_NONFINITE);
    ck_assert_int_eq(cpose_nullspace(A, 9, 10, 1, N, s), CPOSE_ERR_NONFINITE);
}
END_TEST

/* ---- LU vs dgetrf / dgecon ------------------------------------------------------------ */

START_TEST(test_lu_vs_dgetrf)
{
    tu_rng g;
    tu_seed(&g, 104);
    tu_worst wx = { "lu_solve vs dgetrs |x - x_lapack|/|x| * rcond", 0, 0 };
    tu_worst wpiv = { "lu factors vs dgetrf |LU - LU_lapack| / max|LU| * rcond", 0, 0 };
    double lo = 1e300, hi = 0.0;
    double A[256], F[256], L[256], b[16], x[16], xl[16];
    int piv[16], lp[16];
    int agree_singular = 0, total = 0;
    for (int t = 0, nt = tu_trials(8000); t < nt; ++t) {
        int n = 1 + t % 16, kind = (t / 16) % 4;
        for (int i = 0; i < n * n; ++i) A[i] = tu_normal(&g);
        if (kind == 1) /* graded 1e-8..1e8 */
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) A[i * n + j] *= pow(10.0, tu_range(&g, -8, 8));
        if (kind == 2 && n > 1) /* nearly singular: last row = combination of others + tiny */
            for (int j = 0; j < n; ++j) A[(n - 1) * n + j] = A[j] + A[n + (j % n)] * 0.0 + 1e-9 * tu_normal(&g);
        if (kind == 3 && n > 2) /* exactly rank deficient in exact arithmetic */
            for (int j = 0; j < n; ++j) A[(n - 1) * n + j] = A[j] + 2.0 * A[n + j];
        for (int i = 0; i < n; ++i) b[i] = x[i] = xl[i] = tu_normal(&g);
        memcpy(F, A, sizeof(double) * n * n);
        memcpy(L, A, sizeof(double) * n * n);
        double rc = -1, rcl = -1;
        int st = cpose_lu_factor(F, n, piv, &rc);
        double anorm = LAPACKE_dlange(LAPACK_ROW_MAJOR, '1', n, n, A, n);
        int info = LAPACKE_dgetrf(LAPACK_ROW_MAJOR, n, n, L, n, lp);
        if (info == 0) LAPACKE_dgecon(LAPACK_ROW_MAJOR, '1', n, L, n, anorm, &rcl);
        else rcl = 0.0;
        ++total;
        /* the same pivoting and arithmetic order up to rounding: identical factors */
        if (info == 0 && rcl > 1e-12) {
            int samepiv = 1;
            for (int i = 0; i < n; ++i) samepiv &= (piv[i] + 1 == lp[i]);
            if (samepiv) {
                double mf = tu_maxabs(L, n * n), e = 0.0;
                for (int i = 0; i < n * n; ++i) e = fmax(e, fabs(F[i] - L[i]));
                tu_worst_update(&wpiv, e / mf * rcl);
                ck_assert_msg(e <= 1e-12 * mf / rcl, "LU factors differ %g", e / mf);
            }
        }
        if (st == CPOSE_ERR_SINGULAR || rcl < EPS) {
            /* both call it singular to working precision (estimates may straddle eps) */
            ck_assert_msg(rcl < 100 * EPS || st == CPOSE_OK, "cpose singular, LAPACK rcond %g", rcl);
            ck_assert_msg(rc < 100 * EPS || st == CPOSE_OK, "LAPACK singular, cpose rcond %g", rc);
            ++agree_singular;
            continue;
        }
        ck_assert_int_eq(st, CPOSE_OK);
        double ratio = rc / rcl;
        lo = fmin(lo, ratio);
        hi = fmax(hi, ratio);
        ck_assert_msg(ratio > 0.1 && ratio < 10.0, "rcond estimate %g vs dgecon %g", rc, rcl);
        ck_assert_int_eq(cpose_lu_solve(F, n, piv, x, 1), CPOSE_OK);
        ck_assert_int_eq(LAPACKE_dgetrs(LAPACK_ROW_MAJOR, 'N', n, 1, L, n, lp, xl, 1), 0);
        double e = 0.0, nx = tu_maxabs(xl, n);
        for (int i = 0; i < n; ++i) e = fmax(e, fabs(x[i] - xl[i]));
        e = e / nx * rcl;
        tu_worst_update(&wx, e);
        ck_assert_msg(e < 64 * n * EPS, "lu solution vs dgetrs %g", e);
        (void)b;
    }
    tu_worst_report(&wx);
    tu_worst_report(&wpiv);
    printf("lu rcond estimate / dgecon in [%.3f, %.3f]; %d of %d cases singular to working precision\n", lo, hi,
           agree_singular, total);
    A[0] = INFINITY;
    ck_assert_int_eq(cpose_lu_factor(A, 3, piv, NULL), CPOSE_ERR_NONFINITE);
}
END_TEST

/* ---- non-symmetric eigenproblem vs dgeevx --------------------------------------------- */

/* 14x14 with the structure of the gP3P action matrix: 8 dense graded rows (6 zero columns, hence
 * 6 exact zero eigenvalues) stacked on 6 unit rows (the shift/selection part of a companion form). */
static void gp3p_like(tu_rng *g, double *A)
{
    const int n = 14;
    memset(A, 0, sizeof(double) * n * n);
    int zero_col[14] = { 0 };
    for (int c = 0; c < 6; ++c) {
        int j;
        do j = (int)(tu_next(g) % 14); while (zero_col[j]);
        zero_col[j] = 1;
    }
    double colscale[14];
    for (int j = 0; j < n; ++j) colscale[j] = pow(10.0, tu_range(g, -6, 6));
    for (int i = 0; i < 8; ++i)
        for (int j = 0; j < n; ++j)
            A[i * n + j] = zero_col[j] ? 0.0 : tu_normal(g) * colscale[j] * pow(10.0, -0.5 * i);
    for (int i = 8; i < n; ++i) A[i * n + (i - 8)] = 1.0;
}

START_TEST(test_eig_vs_dgeev)
{
    tu_rng g;
    tu_seed(&g, 105);
    tu_worst wev = { "eig vs dgeevx |lambda - lambda_lapack| * rcond_e / ||A||", 0, 0 };
    tu_worst wres = { "eig residual / ||A||_F (cpose)", 0, 0 };
    tu_worst wresl = { "eig residual / ||A||_F (dgeev, for scale)", 0, 0 };
    tu_worst wang = { "eig real eigvec angle * sep/||A|| vs dgeevx", 0, 0 };
    tu_worst wg = { "eig gP3P-like 14x14: |lambda - lambda_lapack| * rcond_e / ||A||", 0, 0 };
    tu_worst wgr = { "eig gP3P-like 14x14: residual / ||A||_F", 0, 0 };
    tu_worst wj = { "eig Jordan J_k |lambda - lambda_true| / (eps|J|)^(1/k)", 0, 0 };
    static double A[256], L[256], V[256], VL[256], VR[256], VB[256];
    double wr[16], wi[16], lr[16], li[16], scale[16], rconde[16], rcondv[16], err[16], abnrm;
    lapack_int ilo, ihi;
    for (int t = 0, nt = tu_trials(8000); t < nt; ++t) {
        int n = 1 + t % 16, kind = (t / 16) % 6;
        if (kind == 5) n = 14;
        for (int i = 0; i < n * n; ++i) A[i] = tu_normal(&g);
        if (kind == 1) /* graded entries 1e-8..1e8 */
            for (int i = 0; i < n * n; ++i) A[i] *= pow(10.0, tu_range(&g, -8, 8));
        if (kind == 2) { /* companion matrix of a random polynomial */
            memset(A, 0, sizeof(double) * n * n);
            for (int j = 0; j < n; ++j) A[j] = tu_normal(&g);
            for (int i = 1; i < n; ++i) A[i * n + i - 1] = 1.0;
        }
        if (kind == 3) /* symmetric: all real eigenvalues, many close */
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < i; ++j) A[j * n + i] = A[i * n + j];
        if (kind == 4) /* sparse integer: repeated eigenvalues, exact zeros */
            for (int i = 0; i < n * n; ++i) A[i] = (tu_uniform(&g) < 0.7) ? 0.0 : (double)(tu_next(&g) % 3);
        if (kind == 5) gp3p_like(&g, A);
        memcpy(L, A, sizeof(double) * n * n);
        ck_assert_int_eq(cpose_eig(A, n, wr, wi, V), CPOSE_OK);
        /* reference residuals from the balanced driver (what dgeev does by default) ... */
        ck_assert_int_eq(LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'V', n, L, n, lr, li, VL, n, VB, n), 0);
        double rl = residual(A, n, lr, li, VB, n);
        /* ... and eigenvalues with condition numbers of the original (unbalanced) matrix: dgeevx
         * reports the conditions of the matrix it works on, so no balancing here. */
        memcpy(L, A, sizeof(double) * n * n);
        ck_assert_int_eq(LAPACKE_dgeevx(LAPACK_ROW_MAJOR, 'N', 'V', 'V', 'B', n, L, n, lr, li, VL, n, VR, n, &ilo,
                                        &ihi, scale, &abnrm, rconde, rcondv), 0);
        for (int k = 0; k < n; ++k)
            if (wi[k] > 0.0) ck_assert(k + 1 < n && wi[k + 1] == -wi[k] && wr[k + 1] == wr[k]);
        {   /* values only (active-window updates, no Z): the very same eigenvalues */
            double wr2[16], wi2[16];
            ck_assert_int_eq(cpose_eig(A, n, wr2, wi2, NULL), CPOSE_OK);
            for (int k = 0; k < n; ++k) ck_assert(wr2[k] == wr[k] && wi2[k] == wi[k]);
        }
        double nA = fmax(tu_fro(A, n * n), DBL_MIN);
        match(wr, wi, lr, li, n, err);
        for (int j = 0; j < n; ++j) {
            /* first-order bound: |d lambda| <= ||E|| / rcond_e with ||E|| ~ n eps ||A|| for both codes */
            double e = err[j] / nA * fmax(rconde[j], 1e-300);
            tu_worst_update(kind == 5 ? &wg : &wev, e);
            if (rconde[j] > 1e-6) /* beyond that the first-order bound does not hold */
                ck_assert_msg(e < 200 * n * EPS, "eig vs dgeevx %g (n %d kind %d rcond %g)", e, n, kind, rconde[j]);
        }
        double r = residual(A, n, wr, wi, V, n);
        tu_worst_update(kind == 5 ? &wgr : &wres, r);
        tu_worst_update(&wresl, rl);
        if (!(r < 10 * rl + 100 * n * EPS)) {
            for (int i = 0; i < n * n; ++i) printf("%.17g,", A[i]);
            printf("\n");
        }
        ck_assert_msg(r < 10 * rl + 100 * n * EPS, "eig residual %g (lapack %g) n %d kind %d", r, rl, n, kind);
        /* unit eigenvectors; complex columns zero */
        for (int k = 0; k < n; ++k) {
            double s = 0.0;
            for (int i = 0; i < n; ++i) s += V[i * n + k] * V[i * n + k];
            ck_assert(wi[k] != 0.0 ? s == 0.0 : fabs(s - 1.0) < 1e-14);
        }
        /* well-conditioned, well-separated real eigenvalues: same eigenvector as LAPACK */
        for (int j = 0; j < n; ++j) {
            double sep = rcondv[j] / nA; /* dgeevx's separation, relative to ||A|| */
            double gap = INFINITY;
            for (int i = 0; i < n; ++i)
                if (i != j) gap = fmin(gap, hypot(lr[i] - lr[j], li[i] - li[j]));
            if (li[j] != 0.0 || sep < 1e-3 || rconde[j] < 1e-3 || gap < 1e-3 * nA) continue;
            int k = -1;
            for (int i = 0; i < n; ++i)
                if (wi[i] == 0.0 && (k < 0 || fabs(wr[i] - lr[j]) < fabs(wr[k] - lr[j]))) k = i;
            ck_assert(k >= 0);
            double a = vec_angle(V, n, k, VR, n, j, n);
            tu_worst_update(&wang, a * sep);
            ck_assert_msg(a * sep < 1000 * n * EPS, "eigvec angle %g (sep %g)", a, sep);
        }
    }
    /* Jordan blocks J_k(lambda) (defective): eigenvalue error ~ (eps ||J||)^(1/k) */
    for (int t = 0, nt = tu_trials(200); t < nt; ++t) {
        int k = 1 + t % 16;
        double lam = tu_normal(&g);
        memset(A, 0, sizeof(double) * k * k);
        for (int i = 0; i < k; ++i) {
            A[i * k + i] = lam;
            if (i + 1 < k) A[i * k + i + 1] = 1.0;
        }
        if (t % 2) { /* similarity by a random orthogonal matrix */
            double Q[256], T[256];
            tu_rand_orth(&g, k, Q);
            for (int i = 0; i < k; ++i)
                for (int j = 0; j < k; ++j) {
                    double s = 0;
                    for (int l = 0; l < k; ++l) s += A[i * k + l] * Q[l * k + j];
                    T[i * k + j] = s;
                }
            for (int i = 0; i < k; ++i)
                for (int j = 0; j < k; ++j) {
                    double s = 0;
                    for (int l = 0; l < k; ++l) s += Q[l * k + i] * T[l * k + j];
                    A[i * k + j] = s;
                }
        }
        memcpy(L, A, sizeof(double) * k * k);
        ck_assert_int_eq(cpose_eig(A, k, wr, wi, V), CPOSE_OK);
        ck_assert_int_eq(LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', k, L, k, lr, li, VL, k, VR, k), 0);
        double nA = tu_fro(A, k * k), bound = pow(EPS * nA, 1.0 / k) * fmax(1.0, pow(nA, 1.0 - 1.0 / k));
        double ours = 0.0, theirs = 0.0;
        for (int i = 0; i < k; ++i) {
            ours = fmax(ours, hypot(wr[i] - lam, wi[i]));
            theirs = fmax(theirs, hypot(lr[i] - lam, li[i]));
        }
        tu_worst_update(&wj, ours / bound);
        ck_assert_msg(ours < 4 * bound, "Jordan k %d: err %g (lapack %g, bound %g)", k, ours, theirs, bound);
        double r = residual(A, k, wr, wi, V, k);
        ck_assert_msg(r < 1e-12, "Jordan residual %g", r);
    }
    tu_worst_report(&wev);
    tu_worst_report(&wres);
    tu_worst_report(&wresl);
    tu_worst_report(&wang);
    tu_worst_report(&wg);
    tu_worst_report(&wgr);
    tu_worst_report(&wj);
    /* zero matrix; NaN */
    memset(A, 0, sizeof(double) * 256);
    ck_assert_int_eq(cpose_eig(A, 16, wr, wi, V), CPOSE_OK);
    for (int i = 0; i < 16; ++i) ck_assert(wr[i] == 0.0 && wi[i] == 0.0);
    ck_assert(residual(A, 16, wr, wi, V, 16) == 0.0);
    A[17] = NAN;
    ck_assert_int_eq(cpose_eig(A, 16, wr, wi, V), CPOSE_ERR_NONFINITE);
}
END_TEST

/* ---- cpose_eig on the structured family of fuzz finding 18 vs dgeev ------------------------ */

/* sigma_min(A - (a + ib) I) through the real 2n x 2n embedding [[A - a, b], [-b, A - a]] (whose
 * singular values are those of A - lambda I, each twice): the backward error of lambda alone, also
 * for a defective eigenvalue, whose error to the exact one is ~ eps^(1/k) */
static double eig_backward_error(const double *A, int n, double a, double b)
{
    static double M[32 * 32];
    double s[32], sup[32];
    const int m = 2 * n;
    memset(M, 0, sizeof(double) * m * m);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) M[i * m + j] = M[(i + n) * m + j + n] = A[i * n + j];
    for (int i = 0; i < n; ++i) {
        M[i * m + i] -= a;
        M[(i + n) * m + i + n] -= a;
        M[i * m + i + n] = b;
        M[(i + n) * m + i] = -b;
    }
    ck_assert_int_eq(LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'N', 'N', m, m, M, m, s, NULL, 1, NULL, 1, sup), 0);
    return s[m - 1];
}

/* Random members of the family (tu_fuzz18_matrix; trial 0 is the fuzz input's own pattern). The
 * previous deflation test gave wrong eigenvalues (backward error up to 2e13 n eps ||A||) on 7% of
 * these, and NO_CONVERGENCE (eigenvector) on 5%. */
START_TEST(test_eig_structured_family_vs_dgeev)
{
    enum { N = 16 };
    tu_rng g;
    tu_seed(&g, 1169101);
    tu_worst wbe = { "eig structured 16x16: sigma_min(A - lambda I) / (n eps ||A||_F)", 0, 0 };
    tu_worst wev = { "eig structured 16x16 vs dgeevx: |lambda - lambda_lapack| rcond_e / (n eps ||A||_F)", 0, 0 };
    tu_worst wres = { "eig structured 16x16: residual / ||A||_F (cpose)", 0, 0 };
    tu_worst wresl = { "eig structured 16x16: residual / ||A||_F (dgeev, for scale)", 0, 0 };
    static double A[N * N], L[N * N], V[N * N], VL[N * N], VR[N * N];
    double wr[N], wi[N], wr2[N], wi2[N], lr[N], li[N], scale[N], rconde[N], rcondv[N], err[N], abnrm;
    lapack_int ilo, ihi;
    for (int t = 0, nt = tu_trials(1500); t < nt; ++t) {
        tu_fuzz18_matrix(&g, t > 0, A);
        ck_assert_int_eq(cpose_eig(A, N, wr, wi, V), CPOSE_OK);
        ck_assert_int_eq(cpose_eig(A, N, wr2, wi2, NULL), CPOSE_OK);
        for (int k = 0; k < N; ++k) ck_assert(wr2[k] == wr[k] && wi2[k] == wi[k]);
        const double nA = tu_fro(A, N * N);
        /* every eigenvalue, the defective ones included, is exact for some A + E, ||E|| ~ n eps ||A|| */
        for (int k = 0; k < N; ++k) {
            double be = eig_backward_error(A, N, wr[k], wi[k]) / (N * EPS * nA);
            tu_worst_update(&wbe, be);
            ck_assert_msg(be < 10.0, "trial %d: eigenvalue %d (%g%+gi) has backward error %g n eps ||A||", t, k, wr[k],
                          wi[k], be);
        }
        /* the same multiset as dgeevx where the first-order bound holds (conditions of A itself) */
        memcpy(L, A, sizeof L);
        ck_assert_int_eq(LAPACKE_dgeevx(LAPACK_ROW_MAJOR, 'N', 'V', 'V', 'B', N, L, N, lr, li, VL, N, VR, N, &ilo,
                                        &ihi, scale, &abnrm, rconde, rcondv), 0);
        match(wr, wi, lr, li, N, err);
        for (int j = 0; j < N; ++j) {
            if (rconde[j] <= 1e-6) continue; /* the defective cluster: covered by the backward error */
            double e = err[j] * rconde[j] / (N * EPS * nA);
            tu_worst_update(&wev, e);
            ck_assert_msg(e < 200.0, "trial %d: eigenvalue %g%+gi off dgeevx by %g (rcond %g)", t, lr[j], li[j],
                          err[j], rconde[j]);
        }
        /* eigenvectors: unit, and the residual bound of linalg.h */
        double r = residual(A, N, wr, wi, V, N);
        tu_worst_update(&wres, r);
        ck_assert_msg(r <= 4e-14, "trial %d: eigenvector residual %g ||A||_F", t, r);
        for (int k = 0; k < N; ++k) {
            double s = 0.0;
            for (int i = 0; i < N; ++i) s += V[i * N + k] * V[i * N + k];
            ck_assert(wi[k] != 0.0 ? s == 0.0 : fabs(s - 1.0) < 1e-14);
        }
        memcpy(L, A, sizeof L);
        ck_assert_int_eq(LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'V', N, L, N, lr, li, VL, N, VR, N), 0);
        tu_worst_update(&wresl, residual(A, N, lr, li, VR, N));
    }
    tu_worst_report(&wbe);
    tu_worst_report(&wev);
    tu_worst_report(&wres);
    tu_worst_report(&wresl);
}
END_TEST

/* ---- the LAPACKE backend of sym_eig agrees with the core kernel ------------------------ */

START_TEST(test_sym_eig_lapacke_backend)
{
    tu_rng g;
    tu_seed(&g, 106);
    tu_worst ww = { "sym_eig_lapacke vs cpose_sym_eig |w - w'| / ||A||_F", 0, 0 };
    static double A[1024], V[1024], V2[1024];
    double w[32], w2[32];
    for (int t = 0, nt = tu_trials(500); t < nt; ++t) {
        int n = 1 + t % 32;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j <= i; ++j) A[i * n + j] = A[j * n + i] = tu_normal(&g);
        ck_assert_int_eq(cpose_sym_eig_lapacke(A, n, w, V), CPOSE_OK);
        ck_assert_int_eq(cpose_sym_eig(A, n, w2, V2), CPOSE_OK);
        double nA = tu_fro(A, n * n);
        for (int i = 0; i < n; ++i) {
            tu_worst_update(&ww, fabs(w[i] - w2[i]) / nA);
            ck_assert(fabs(w[i] - w2[i]) < 1e-14 * nA);
        }
        ck_assert(residual(A, n, w, NULL, V, n) < 1e-14);
        ck_assert_int_eq(cpose_sym_eig_lapacke(A, n, w, NULL), CPOSE_OK);
    }
    tu_worst_report(&ww);
    ck_assert_int_eq(cpose_sym_eig_lapacke(A, 33, w, V), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_sym_eig_lapacke(NULL, 3, w, V), CPOSE_ERR_INVALID_ARG);
    A[0] = NAN;
    ck_assert_int_eq(cpose_sym_eig_lapacke(A, 3, w, V), CPOSE_ERR_NONFINITE);
}
END_TEST

static Suite *linalg_lapacke_suite(void)
{
    Suite *s = suite_create("linalg_lapacke");
    TCase *tc = tcase_create("oracle");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_sym3_vs_dsyev);
    tcase_add_test(tc, test_sym_eig_vs_dsyev);
    tcase_add_test(tc, test_svd_vs_dgesvd);
    tcase_add_test(tc, test_lu_vs_dgetrf);
    tcase_add_test(tc, test_eig_vs_dgeev);
    tcase_add_test(tc, test_eig_structured_family_vs_dgeev);
    tcase_add_test(tc, test_sym_eig_lapacke_backend);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    openblas_set_num_threads(1);
    return tu_run_suite(linalg_lapacke_suite());
}
