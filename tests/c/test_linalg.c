/* Unit tests of the linalg kernels without an external oracle: identities, known answers,
 * hard cases (repeated/nearly repeated eigenvalues, rank deficiency, graded scales), statuses.
 * The LAPACKE comparisons are in test_linalg_lapacke.c. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"

#define EPS DBL_EPSILON
#define M_PI_ 3.14159265358979323846

/* ---- helpers --------------------------------------------------------------- */

/* C = A B (A m x k, B k x n) */
static void matmul(const double *A, const double *B, int m, int k, int n, double *C)
{
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < n; ++j) {
            double s = 0.0;
            for (int l = 0; l < k; ++l) s += A[i * k + l] * B[l * n + j];
            C[i * n + j] = s;
        }
}

/* max_j ||A v_j - w_j v_j|| / ||A||_F (computed on A / max|a_ij| so nothing overflows) */
static double sym_residual(const double *A, int n, const double *w, const double *V)
{
    double worst = 0.0, m = tu_maxabs(A, n * n), nA = tu_fro(A, n * n);
    if (m == 0.0) m = nA = 1.0;
    for (int j = 0; j < n; ++j) {
        double r = 0.0;
        for (int i = 0; i < n; ++i) {
            double s = -(w[j] / m) * V[i * n + j];
            for (int k = 0; k < n; ++k) s += (A[i * n + k] / m) * V[k * n + j];
            r += s * s;
        }
        r = sqrt(r) * (m / nA);
        if (r > worst) worst = r;
    }
    return worst;
}

static void sort_asc(double *d, int n)
{
    for (int i = 1; i < n; ++i)
        for (int j = i; j > 0 && d[j] < d[j - 1]; --j) { double t = d[j]; d[j] = d[j - 1]; d[j - 1] = t; }
}

/* ---- 3x3 helpers ----------------------------------------------------------- */

START_TEST(test_vec3_mat3_known)
{
    double a[3] = { 1, 2, 3 }, b[3] = { -2, 0.5, 4 }, c[3];
    cpose_vec3_cross(a, b, c);
    ck_assert(c[0] == 2 * 4 - 3 * 0.5 && c[1] == 3 * -2 - 1 * 4 && c[2] == 1 * 0.5 - 2 * -2);
    ck_assert(cpose_vec3_dot(a, b) == -2 + 1 + 12);
    double big[3] = { 3e200, 4e200, 0 }, tiny[3] = { 3e-200, 0, 4e-200 };
    ck_assert(fabs(cpose_vec3_norm(big) - 5e200) <= 1e185);
    ck_assert(fabs(cpose_vec3_norm(tiny) - 5e-200) <= 1e-215);
    double S[9], Sb[3];
    cpose_mat3_skew(a, S);
    cpose_mat3_vec(S, b, Sb);
    ck_assert(tu_max_abs_diff(Sb, c, 3) == 0.0);
    /* products against the definition */
    tu_rng g;
    tu_seed(&g, 11);
    double A[9], B[9], C[9], D[9], At[9], Bt[9];
    for (int i = 0; i < 9; ++i) { A[i] = tu_normal(&g); B[i] = tu_normal(&g); }
    cpose_mat3_transpose(A, At);
    cpose_mat3_transpose(B, Bt);
    matmul(A, B, 3, 3, 3, D);
    cpose_mat3_mul(A, B, C);
    ck_assert(tu_max_abs_diff(C, D, 9) < 1e-15 * 10);
    matmul(At, B, 3, 3, 3, D);
    cpose_mat3_mul_tn(A, B, C);
    ck_assert(tu_max_abs_diff(C, D, 9) < 1e-14);
    matmul(A, Bt, 3, 3, 3, D);
    cpose_mat3_mul_nt(A, B, C);
    ck_assert(tu_max_abs_diff(C, D, 9) < 1e-14);
    memcpy(C, A, sizeof C);
    cpose_mat3_transpose(C, C); /* in place */
    ck_assert(tu_max_abs_diff(C, At, 9) == 0.0);
    double x[3] = { 1, -1, 2 }, y[3];
    cpose_mat3_vec(A, x, y);
    for (int i = 0; i < 3; ++i) ck_assert(fabs(y[i] - (A[3 * i] - A[3 * i + 1] + 2 * A[3 * i + 2])) < 1e-14);
    const double M[9] = { 2, 0, 1, 1, 3, 2, 1, 1, 2 };
    ck_assert(fabs(cpose_mat3_det(M) - 6.0) < 1e-14);
}
END_TEST

START_TEST(test_mat3_inv)
{
    tu_worst w = { "mat3_inv |A A^-1 - I| / cond_F(A)", 0, 0 };
    tu_rng g;
    tu_seed(&g, 12);
    for (int t = 0, nt = tu_trials(20000); t < nt; ++t) {
        double A[9], Ai[9], P[9];
        double sc = pow(10.0, tu_range(&g, -100, 100));
        for (int i = 0; i < 9; ++i) A[i] = tu_normal(&g) * sc;
        ck_assert_int_eq(cpose_mat3_inv(A, Ai), CPOSE_OK);
        cpose_mat3_mul(A, Ai, P);
        for (int i = 0; i < 3; ++i) P[4 * i] -= 1.0;
        /* |A A^-1 - I| <= c eps cond(A); compute cond via the inverse itself */
        double cond = tu_fro(A, 9) * tu_fro(Ai, 9);
        tu_worst_update(&w, tu_maxabs(P, 9) / cond);
        ck_assert_msg(tu_maxabs(P, 9) < 20 * EPS * cond, "inverse residual");
    }
    tu_worst_report(&w);
    const double Z[9] = { 1, 2, 3, 2, 4, 6, 1, 0, 1 }; /* rank 2 */
    double Ai[9];
    ck_assert_int_eq(cpose_mat3_inv(Z, Ai), CPOSE_ERR_SINGULAR);
    const double O[9] = { 0 };
    ck_assert_int_eq(cpose_mat3_inv(O, Ai), CPOSE_ERR_SINGULAR);
    double N[9] = { 1, 0, 0, 0, 1, 0, 0, 0, NAN };
    ck_assert_int_eq(cpose_mat3_inv(N, Ai), CPOSE_ERR_NONFINITE);
    N[8] = INFINITY;
    ck_assert_int_eq(cpose_mat3_inv(N, Ai), CPOSE_ERR_NONFINITE);
    ck_assert_int_eq(cpose_mat3_inv(NULL, Ai), CPOSE_ERR_INVALID_ARG);
}
END_TEST

START_TEST(test_rotation_checks)
{
    tu_rng g;
    tu_seed(&g, 13);
    tu_worst wa = { "rotation_angle abs error / max(angle, 1) (1e-12..pi)", 0, 0 };
    for (int t = 0, nt = tu_trials(20000); t < nt; ++t) {
        double R1[9], dR[9], R2[9];
        tu_rotation(&g, R1);
        ck_assert(cpose_mat3_is_rotation(R1, 1e-14));
        double ang = (t % 3 == 0) ? pow(10.0, tu_range(&g, -12, 0)) : tu_range(&g, 0.0, 3.14159);
        tu_rotation_angle(&g, ang, dR);
        cpose_mat3_mul(R1, dR, R2);
        double e = fabs(cpose_rotation_angle(R1, R2) - ang);
        /* absolute error ~ eps (entries of R have absolute error ~eps); relative for tiny angles */
        tu_worst_update(&wa, e / fmax(ang, 1.0));
        ck_assert_msg(e <= 8 * EPS * fmax(ang, 1.0) + 4 * EPS, "angle %g err %g", ang, e);
    }
    tu_worst_report(&wa);
    double R[9], M[9];
    tu_rotation(&g, R);
    for (int i = 0; i < 9; ++i) M[i] = -R[i]; /* det -1 */
    ck_assert(!cpose_mat3_is_rotation(M, 1e-6));
    memcpy(M, R, sizeof M);
    M[0] += 1e-6;
    ck_assert(!cpose_mat3_is_rotation(M, 1e-8));
    ck_assert(cpose_mat3_is_rotation(M, 1e-5));
    M[0] = NAN;
    ck_assert(!cpose_mat3_is_rotation(M, 1.0));
    ck_assert(fabs(cpose_rotation_angle(R, R)) == 0.0);
}
END_TEST

START_TEST(test_nearest_rotation)
{
    tu_rng g;
    tu_seed(&g, 14);
    tu_worst w = { "nearest_rotation(R S) angle to R", 0, 0 };
    for (int t = 0, nt = tu_trials(20000); t < nt; ++t) {
        double R[9], B[9], S[9], M[9], R2[9];
        tu_rotation(&g, R);
        for (int i = 0; i < 9; ++i) B[i] = tu_normal(&g);
        cpose_mat3_mul_tn(B, B, S); /* S symmetric positive semidefinite */
        for (int i = 0; i < 3; ++i) S[4 * i] += 0.1;
        if (t % 4 == 1) { /* rank-2 S: the polar factor is still unique */
            double v[3];
            tu_unit3(&g, v);
            double Ss[9] = { 0 };
            double u[3], x[3];
            cpose_vec3_cross(v, (double[3]){ 1, 0, 0 }, u);
            double nu = cpose_vec3_norm(u);
            for (int k = 0; k < 3; ++k) u[k] /= nu;
            cpose_vec3_cross(v, u, x);
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) Ss[3 * i + j] = 2.0 * u[i] * u[j] + 0.5 * x[i] * x[j];
            memcpy(S, Ss, sizeof S);
        }
        double sc = pow(10.0, tu_range(&g, -150, 150));
        cpose_mat3_mul(R, S, M);
        for (int i = 0; i < 9; ++i) M[i] *= sc;
        ck_assert_int_eq(cpose_mat3_nearest_rotation(M, R2), CPOSE_OK);
        ck_assert(cpose_mat3_is_rotation(R2, 16 * EPS));
        double e = cpose_rotation_angle(R, R2);
        tu_worst_update(&w, e);
        ck_assert_msg(e < 1e-13, "polar angle error %g", e);
    }
    tu_worst_report(&w);
    double R[9];
    const double rank1[9] = { 1, 2, 3, 2, 4, 6, 3, 6, 9 };
    ck_assert_int_eq(cpose_mat3_nearest_rotation(rank1, R), CPOSE_ERR_DEGENERATE);
    const double zero[9] = { 0 };
    ck_assert_int_eq(cpose_mat3_nearest_rotation(zero, R), CPOSE_ERR_DEGENERATE);
    const double nan9[9] = { 1, 0, 0, 0, NAN, 0, 0, 0, 1 };
    ck_assert_int_eq(cpose_mat3_nearest_rotation(nan9, R), CPOSE_ERR_NONFINITE);
    ck_assert_int_eq(cpose_mat3_nearest_rotation(NULL, R), CPOSE_ERR_INVALID_ARG);
    /* a reflection maps to the nearest proper rotation: diag(1,1,-1) -> I, diag(1,2,-3)... */
    const double refl[9] = { 3, 0, 0, 0, 2, 0, 0, 0, -1 };
    ck_assert_int_eq(cpose_mat3_nearest_rotation(refl, R), CPOSE_OK);
    const double I3[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    ck_assert(tu_max_abs_diff(R, I3, 9) < 4 * EPS);
}
END_TEST

START_TEST(test_kabsch)
{
    tu_rng g;
    tu_seed(&g, 15);
    tu_worst wr = { "kabsch rotation angle (exact data, 3..10 pts)", 0, 0 };
    tu_worst wt = { "kabsch |t - t_true| / scene", 0, 0 };
    for (int t = 0, nt = tu_trials(5000); t < nt; ++t) {
        size_t n = 3 + (size_t)(t % 8);
        double P[30], Q[30], R[9], tt[3], R2[9], t2[3];
        tu_rotation(&g, R);
        for (int k = 0; k < 3; ++k) tt[k] = tu_range(&g, -10, 10);
        for (size_t i = 0; i < n; ++i) {
            /* well-spread points: a triangle with angles bounded away from 0 plus extras */
            for (int k = 0; k < 3; ++k) P[3 * i + k] = tu_range(&g, -1, 1);
        }
        if (n == 3) { /* keep the 3-point configuration well conditioned */
            double e1[3], e2[3], c[3];
            for (int k = 0; k < 3; ++k) { e1[k] = P[3 + k] - P[k]; e2[k] = P[6 + k] - P[k]; }
            cpose_vec3_cross(e1, e2, c);
            if (cpose_vec3_norm(c) < 0.3 * cpose_vec3_norm(e1) * cpose_vec3_norm(e2)) { --t; continue; }
        }
        for (size_t i = 0; i < n; ++i) {
            double y[3];
            cpose_mat3_vec(R, P + 3 * i, y);
            for (int k = 0; k < 3; ++k) Q[3 * i + k] = y[k] + tt[k];
        }
        ck_assert_int_eq(cpose_kabsch(P, Q, n, R2, t2), CPOSE_OK);
        ck_assert(cpose_mat3_is_rotation(R2, 16 * EPS));
        double e = cpose_rotation_angle(R, R2);
        tu_worst_update(&wr, e);
        ck_assert_msg(e < 1e-13, "kabsch angle err %g", e);
        double et = 0;
        for (int k = 0; k < 3; ++k) et = fmax(et, fabs(t2[k] - tt[k]));
        tu_worst_update(&wt, et / 10.0);
        ck_assert(et < 1e-12);
    }
    tu_worst_report(&wr);
    tu_worst_report(&wt);
    /* least squares with noise: the residual cannot be beaten by small perturbations of R */
    double P[3 * 6] = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 0, 0.3, 0.2, 0.9 }, Q[18], R[9], tt[3];
    for (int i = 0; i < 18; ++i) Q[i] = P[(i + 3) % 18] * 0.1 + P[i] + 0.01 * tu_normal(&g);
    ck_assert_int_eq(cpose_kabsch(P, Q, 6, R, tt), CPOSE_OK);
    double best = 0;
    for (int i = 0; i < 6; ++i) {
        double y[3];
        cpose_mat3_vec(R, P + 3 * i, y);
        for (int k = 0; k < 3; ++k) best += (Q[3 * i + k] - y[k] - tt[k]) * (Q[3 * i + k] - y[k] - tt[k]);
    }
    for (int trial = 0, ntrial = tu_trials(200); trial < ntrial; ++trial) {
        double dR[9], R2[9], c2 = 0, pc[3] = { 0 }, qc[3] = { 0 }, t2[3];
        tu_rotation_angle(&g, 1e-3, dR);
        cpose_mat3_mul(dR, R, R2);
        for (int i = 0; i < 6; ++i)
            for (int k = 0; k < 3; ++k) { pc[k] += P[3 * i + k] / 6; qc[k] += Q[3 * i + k] / 6; }
        cpose_mat3_vec(R2, pc, t2);
        for (int k = 0; k < 3; ++k) t2[k] = qc[k] - t2[k];
        for (int i = 0; i < 6; ++i) {
            double y[3];
            cpose_mat3_vec(R2, P + 3 * i, y);
            for (int k = 0; k < 3; ++k) c2 += (Q[3 * i + k] - y[k] - t2[k]) * (Q[3 * i + k] - y[k] - t2[k]);
        }
        ck_assert_msg(c2 >= best - 1e-15, "perturbed rotation fits better");
    }
    /* statuses */
    const double col[9] = { 0, 0, 0, 1, 1, 1, 2, 2, 2 };
    ck_assert_int_eq(cpose_kabsch(col, col, 3, R, tt), CPOSE_ERR_DEGENERATE);
    ck_assert_int_eq(cpose_kabsch(P, Q, 2, R, tt), CPOSE_ERR_TOO_FEW_POINTS);
    ck_assert_int_eq(cpose_kabsch(NULL, Q, 3, R, tt), CPOSE_ERR_INVALID_ARG);
    Q[4] = NAN;
    ck_assert_int_eq(cpose_kabsch(P, Q, 6, R, tt), CPOSE_ERR_NONFINITE);
}
END_TEST

/* ---- symmetric 3x3 ------------------------------------------------------------ */

static void check_sym3(const double *A, const double *dtrue, double tol_w, tu_worst *wres, tu_worst *wo, tu_worst *ww)
{
    double w[3], V[9];
    ck_assert_int_eq(cpose_sym3_eig(A, w, V), CPOSE_OK);
    double r = sym_residual(A, 3, w, V), o = tu_orth_err(V, 3, 3, 3);
    tu_worst_update(wres, r);
    tu_worst_update(wo, o);
    ck_assert_msg(r < 4e-15, "sym3 residual %g", r);
    ck_assert_msg(o < 3e-15, "sym3 orthogonality %g", o);
    ck_assert_msg(cpose_mat3_det(V) > 0.0, "V right-handed");
    ck_assert(w[0] <= w[1] && w[1] <= w[2]);
    if (dtrue) {
        double nA = fmax(tu_fro(A, 9), DBL_MIN);
        double d[3] = { dtrue[0], dtrue[1], dtrue[2] };
        sort_asc(d, 3);
        for (int i = 0; i < 3; ++i) {
            double e = fabs(w[i] - d[i]) / nA;
            tu_worst_update(ww, e);
            ck_assert_msg(e < tol_w, "sym3 eigenvalue err %g", e);
        }
    }
    double w2[3];
    ck_assert_int_eq(cpose_sym3_eig(A, w2, NULL), CPOSE_OK); /* V optional, same values */
    ck_assert(tu_max_abs_diff(w, w2, 3) == 0.0);
}

START_TEST(test_sym3_eig)
{
    tu_rng g;
    tu_seed(&g, 21);
    tu_worst wres = { "sym3_eig residual / ||A||", 0, 0 };
    tu_worst wo = { "sym3_eig |V^T V - I|", 0, 0 };
    tu_worst ww = { "sym3_eig |w - w_true| / ||A|| (constructed)", 0, 0 };
    for (int t = 0, nt = tu_trials(60000); t < nt; ++t) {
        double R[9], d[3], A[9];
        tu_rotation(&g, R);
        for (int i = 0; i < 3; ++i) d[i] = tu_normal(&g);
        switch (t % 8) {
        case 1: d[1] = d[0]; break;                                              /* double */
        case 2: d[1] = d[0] * (1 + 1e-12); d[2] = d[0] * (1 - 3e-13); break;     /* nearly triple */
        case 3: d[0] = 1; d[1] = 1; d[2] = 1 + 1e-12; break;                     /* diag(1,1,1+1e-12) */
        case 4: d[0] = 1e-9; d[1] *= 1e8; break;                                 /* graded */
        case 5: d[0] = 0; d[1] = 0; break;                                       /* rank 1 */
        case 6: d[2] = d[1] + 1e-8 * d[1]; break;                                /* nearly double */
        default: break;
        }
        double sc = (t % 16 == 7) ? pow(10.0, tu_range(&g, -200, 200)) : 1.0;
        for (int i = 0; i < 3; ++i) d[i] *= sc;
        tu_sym_from(R, d, 3, A);
        /* w is exact for the rounded A up to ~eps ||A||; the construction adds ~eps ||A|| */
        check_sym3(A, d, 4e-15, &wres, &wo, &ww);
    }
    /* exact cases */
    const double I3[9] = { 2, 0, 0, 0, 2, 0, 0, 0, 2 };
    double w[3], V[9];
    ck_assert_int_eq(cpose_sym3_eig(I3, w, V), CPOSE_OK);
    ck_assert(w[0] == 2 && w[1] == 2 && w[2] == 2);
    ck_assert(tu_orth_err(V, 3, 3, 3) == 0.0);
    const double Z[9] = { 0 };
    ck_assert_int_eq(cpose_sym3_eig(Z, w, V), CPOSE_OK);
    ck_assert(w[0] == 0 && w[2] == 0 && cpose_mat3_det(V) == 1.0);
    const double K[9] = { 2, -1, 0, -1, 2, -1, 0, -1, 2 }; /* eigenvalues 2 - sqrt2, 2, 2 + sqrt2 */
    const double dk[3] = { 2 - sqrt(2.0), 2, 2 + sqrt(2.0) };
    check_sym3(K, dk, 2 * EPS, &wres, &wo, &ww);
    const double Dg[9] = { 3, 0, 0, 0, -1, 0, 0, 0, 1e-300 };
    ck_assert_int_eq(cpose_sym3_eig(Dg, w, V), CPOSE_OK);
    ck_assert(w[0] == -1 && w[1] == 1e-300 && w[2] == 3);
    const double Hg[9] = { 1e300, 1e300, 0, 1e300, 1e300, 0, 0, 0, -1e300 };
    check_sym3(Hg, (const double[3]){ 2e300, 0, -1e300 }, 2 * EPS, &wres, &wo, &ww);
    tu_worst_report(&wres);
    tu_worst_report(&wo);
    tu_worst_report(&ww);
    double N[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    N[4] = NAN;
    ck_assert_int_eq(cpose_sym3_eig(N, w, V), CPOSE_ERR_NONFINITE);
    N[4] = -INFINITY;
    ck_assert_int_eq(cpose_sym3_eig(N, w, V), CPOSE_ERR_NONFINITE);
    ck_assert_int_eq(cpose_sym3_eig(NULL, w, V), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_sym3_eig(I3, NULL, V), CPOSE_ERR_INVALID_ARG);
}
END_TEST

/* ---- symmetric n x n ------------------------------------------------------------ */

START_TEST(test_sym_eig)
{
    tu_rng g;
    tu_seed(&g, 22);
    tu_worst wres = { "sym_eig residual / ||A||_F (n<=32)", 0, 0 };
    tu_worst wo = { "sym_eig |V^T V - I|", 0, 0 };
    tu_worst ww = { "sym_eig |w - w_true| / ||A||_2 (constructed)", 0, 0 };
    double Q[1024], A[1024], V[1024], d[32], w[32];
    for (int t = 0, nt = tu_trials(3000); t < nt; ++t) {
        int n = 1 + t % 32;
        tu_rand_orth(&g, n, Q);
        for (int i = 0; i < n; ++i) d[i] = tu_normal(&g);
        if (t % 5 == 1)
            for (int i = 0; i < n; ++i) d[i] = (double)(i % 3); /* heavily repeated */
        if (t % 5 == 2)
            for (int i = 0; i < n; ++i) d[i] = 1.0 + 1e-12 * (i % 2); /* nearly repeated cluster */
        if (t % 5 == 3)
            for (int i = 0; i < n; ++i) d[i] = pow(10.0, tu_range(&g, -8, 8)) * (i % 2 ? -1 : 1); /* graded */
        tu_sym_from(Q, d, n, A);
        double nA2 = 0.0;
        for (int i = 0; i < n; ++i) nA2 = fmax(nA2, fabs(d[i]));
        /* only the lower triangle is read: poison the upper one */
        double Ap[1024];
        memcpy(Ap, A, sizeof(double) * n * n);
        for (int i = 0; i < n; ++i)
            for (int j = i + 1; j < n; ++j) Ap[i * n + j] = 1e30;
        ck_assert_int_eq(cpose_sym_eig(Ap, n, w, V), CPOSE_OK);
        double r = sym_residual(A, n, w, V), o = tu_orth_err(V, n, n, n);
        tu_worst_update(&wres, r);
        tu_worst_update(&wo, o);
        ck_assert_msg(r < 1e-14, "sym_eig residual %g n %d", r, n);
        ck_assert_msg(o < 2e-14, "sym_eig orthogonality %g n %d", o, n);
        sort_asc(d, n);
        for (int i = 0; i < n; ++i) {
            if (i > 0) ck_assert(w[i] >= w[i - 1]);
            double e = fabs(w[i] - d[i]) / fmax(nA2, DBL_MIN);
            tu_worst_update(&ww, e);
            ck_assert_msg(e < 1e-14, "sym_eig eigenvalue err %g n %d", e, n);
        }
    }
    tu_worst_report(&wres);
    tu_worst_report(&wo);
    tu_worst_report(&ww);
    /* zero and diagonal matrices: exact */
    memset(A, 0, sizeof A);
    ck_assert_int_eq(cpose_sym_eig(A, 32, w, V), CPOSE_OK);
    for (int i = 0; i < 32; ++i) ck_assert(w[i] == 0.0);
    ck_assert(tu_orth_err(V, 32, 32, 32) == 0.0);
    for (int i = 0; i < 5; ++i) A[i * 5 + i] = 5.0 - i;
    ck_assert_int_eq(cpose_sym_eig(A, 5, w, NULL), CPOSE_OK);
    for (int i = 0; i < 5; ++i) ck_assert(w[i] == 1.0 + i);
    /* statuses */
    ck_assert_int_eq(cpose_sym_eig(A, 0, w, V), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_sym_eig(A, 33, w, V), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_sym_eig(NULL, 3, w, V), CPOSE_ERR_INVALID_ARG);
    A[5 * 3 + 1] = NAN;
    ck_assert_int_eq(cpose_sym_eig(A, 5, w, V), CPOSE_ERR_NONFINITE);
}
END_TEST

/* ---- SVD / null space ------------------------------------------------------------ */

START_TEST(test_svd_nullspace)
{
    tu_rng g;
    tu_seed(&g, 23);
    tu_worst ws = { "svd_jacobi |s - s_true| / s_max (constructed)", 0, 0 };
    tu_worst wo = { "svd_jacobi |V^T V - I|", 0, 0 };
    tu_worst wn = { "nullspace ||A N|| / ||A|| (9x10, rank 6..9)", 0, 0 };
    tu_worst wno = { "nullspace |N^T N - I|", 0, 0 };
    double U[1024], W[256], A[512], s[16], V[256], st[16];
    for (int t = 0, nt = tu_trials(4000); t < nt; ++t) {
        int m = 1 + (int)(tu_next(&g) % 32), n = 1 + (int)(tu_next(&g) % 16);
        int r = m < n ? m : n;
        tu_rand_orth(&g, m, U);
        tu_rand_orth(&g, n, W);
        for (int i = 0; i < r; ++i) st[i] = (t % 3 == 0) ? pow(10.0, tu_range(&g, -8, 8)) : tu_uniform(&g) + 0.01;
        if (t % 7 == 1 && r > 2) st[r - 1] = st[r - 2] = 0.0; /* rank deficient */
        /* A = U[:, :r] diag(st) W[:, :r]^T */
        for (int i = 0; i < m; ++i)
            for (int j = 0; j < n; ++j) {
                double x = 0.0;
                for (int k = 0; k < r; ++k) x += U[i * m + k] * st[k] * W[j * n + k];
                A[i * n + j] = x;
            }
        ck_assert_int_eq(cpose_svd_jacobi(A, m, n, s, V), CPOSE_OK);
        double d[16];
        for (int i = 0; i < n; ++i) d[i] = (i < r) ? -st[i] : 0.0;
        sort_asc(d, n);
        double smax = -d[0];
        for (int i = 0; i < n; ++i) {
            if (i > 0) ck_assert(s[i] <= s[i - 1]);
            double e = fabs(s[i] + d[i]) / fmax(smax, DBL_MIN);
            tu_worst_update(&ws, e);
            ck_assert_msg(e < 2e-14, "singular value err %g (m %d n %d)", e, m, n);
        }
        double o = tu_orth_err(V, n, n, n);
        tu_worst_update(&wo, o);
        ck_assert_msg(o < 2e-14, "V orthogonality %g", o);
        /* A v_j = s_j u_j: ||A v_j|| = s_j */
        for (int j = 0; j < n; ++j) {
            double nv = 0.0;
            for (int i = 0; i < m; ++i) {
                double x = 0.0;
                for (int k = 0; k < n; ++k) x += A[i * n + k] * V[k * n + j];
                nv += x * x;
            }
            ck_assert_msg(fabs(sqrt(nv) - s[j]) < 2e-14 * fmax(smax, DBL_MIN), "||A v|| != s");
        }
    }
    /* the gP3P shape: 9 x 10 with a 4-dimensional null space (rank 6) or generic rank 9 */
    for (int t = 0, nt = tu_trials(4000); t < nt; ++t) {
        int rank = 6 + t % 4, k = 10 - rank;
        double B[90], C[100], N[40], sv[10];
        for (int i = 0; i < 9 * rank; ++i) B[i] = tu_normal(&g);
        for (int i = 0; i < rank * 10; ++i) C[i] = tu_normal(&g) * ((t % 2) ? pow(10.0, tu_range(&g, -4, 4)) : 1.0);
        matmul(B, C, 9, rank, 10, A);
        ck_assert_int_eq(cpose_nullspace(A, 9, 10, k, N, sv), CPOSE_OK);
        double nA = tu_fro(A, 90), worst = 0.0;
        for (int j = 0; j < k; ++j) {
            double x2 = 0.0;
            for (int i = 0; i < 9; ++i) {
                double x = 0.0;
                for (int l = 0; l < 10; ++l) x += A[i * 10 + l] * N[l * k + j];
                x2 += x * x;
            }
            worst = fmax(worst, sqrt(x2) / nA);
        }
        tu_worst_update(&wn, worst);
        ck_assert_msg(worst < 1e-14, "null residual %g", worst);
        double o = tu_orth_err(N, 10, k, k);
        tu_worst_update(&wno, o);
        ck_assert(o < 1e-14);
        ck_assert(sv[rank - 1] > 1e3 * sv[rank]); /* gap at the rank */
    }
    tu_worst_report(&ws);
    tu_worst_report(&wo);
    tu_worst_report(&wn);
    tu_worst_report(&wno);
    /* exact: zero matrix, diagonal */
    memset(A, 0, sizeof A);
    ck_assert_int_eq(cpose_svd_jacobi(A, 4, 6, s, V), CPOSE_OK);
    for (int i = 0; i < 6; ++i) ck_assert(s[i] == 0.0);
    const double D[6] = { 1, 0, 0, 0, -3, 0 }; /* 2x3 */
    double N[3];
    ck_assert_int_eq(cpose_nullspace(D, 2, 3, 1, N, s), CPOSE_OK);
    ck_assert(s[0] == 3 && s[1] == 1 && s[2] == 0);
    ck_assert(fabs(fabs(N[2]) - 1.0) < 1e-16 && N[0] == 0 && N[1] == 0);
    /* statuses */
    ck_assert_int_eq(cpose_svd_jacobi(A, 33, 3, s, V), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_svd_jacobi(A, 3, 17, s, V), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_svd_jacobi(A, 0, 3, s, V), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_svd_jacobi(NULL, 3, 3, s, V), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_nullspace(D, 2, 3, 0, N, s), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_nullspace(D, 2, 3, 4, N, s), CPOSE_ERR_INVALID_ARG);
    A[3] = INFINITY;
    ck_assert_int_eq(cpose_svd_jacobi(A, 3, 3, s, V), CPOSE_ERR_NONFINITE);
    ck_assert_int_eq(cpose_nullspace(A, 3, 3, 1, N, s), CPOSE_ERR_NONFINITE);
}
END_TEST

/* ---- LU ---------------------------------------------------------------------------- */

START_TEST(test_lu)
{
    tu_rng g;
    tu_seed(&g, 24);
    tu_worst wr = { "lu_solve backward error |Ax-b|/(|A||x|) (n<=16)", 0, 0 };
    double A[256], LU[256], X[256], Ainv[256];
    int piv[16];
    double min_ratio = 1e300, max_ratio = 0.0;
    for (int t = 0, nt = tu_trials(6000); t < nt; ++t) {
        int n = 1 + t % 16;
        for (int i = 0; i < n * n; ++i) A[i] = tu_normal(&g);
        if (t % 3 == 1) /* graded rows and columns */
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) A[i * n + j] *= pow(10.0, (double)((i + 2 * j) % 5) - 2.0);
        memcpy(LU, A, sizeof(double) * n * n);
        double rc;
        int st = cpose_lu_factor(LU, n, piv, &rc);
        if (st == CPOSE_ERR_SINGULAR) { ck_assert(rc < EPS); continue; }
        ck_assert_int_eq(st, CPOSE_OK);
        /* B = 2 random right-hand sides */
        double B[32], Bs[32];
        for (int i = 0; i < 2 * n; ++i) B[i] = Bs[i] = tu_normal(&g);
        ck_assert_int_eq(cpose_lu_solve(LU, n, piv, Bs, 2), CPOSE_OK);
        double nA = 0.0; /* infinity norm */
        for (int i = 0; i < n; ++i) {
            double s = 0;
            for (int j = 0; j < n; ++j) s += fabs(A[i * n + j]);
            nA = fmax(nA, s);
        }
        for (int c = 0; c < 2; ++c) {
            double res = 0.0, nx = 0.0;
            for (int i = 0; i < n; ++i) {
                double s = -B[i * 2 + c];
                for (int j = 0; j < n; ++j) s += A[i * n + j] * Bs[j * 2 + c];
                res = fmax(res, fabs(s));
                nx = fmax(nx, fabs(Bs[i * 2 + c]));
            }
            double be = res / (nA * nx);
            tu_worst_update(&wr, be);
            ck_assert_msg(be < 64 * n * EPS, "LU backward error %g", be);
        }
        /* true rcond from the explicit inverse */
        for (int i = 0; i < n * n; ++i) X[i] = (i % (n + 1) == 0) ? 1.0 : 0.0;
        ck_assert_int_eq(cpose_lu_solve(LU, n, piv, X, n), CPOSE_OK);
        memcpy(Ainv, X, sizeof(double) * n * n);
        double n1 = 0.0, ni = 0.0;
        for (int j = 0; j < n; ++j) {
            double s = 0, si = 0;
            for (int i = 0; i < n; ++i) { s += fabs(A[i * n + j]); si += fabs(Ainv[i * n + j]); }
            n1 = fmax(n1, s);
            ni = fmax(ni, si);
        }
        double ratio = rc * n1 * ni; /* estimate / truth: >= 1 (a lower bound on ||A^-1||), rarely > 3 */
        min_ratio = fmin(min_ratio, ratio);
        max_ratio = fmax(max_ratio, ratio);
        ck_assert_msg(ratio >= 1.0 - 1e-6, "rcond estimate below the truth's inverse bound: %g", ratio);
        ck_assert_msg(ratio <= 10.0, "rcond estimate far off: %g", ratio);
    }
    tu_worst_report(&wr);
    printf("lu rcond estimate / true rcond in [%.3f, %.3f]\n", min_ratio, max_ratio);
    /* known: singular matrices */
    double S[9] = { 1, 2, 3, 4, 5, 6, 7, 8, 9 }, rc;
    ck_assert_int_eq(cpose_lu_factor(S, 3, piv, &rc), CPOSE_ERR_SINGULAR);
    ck_assert(rc < EPS);
    double Z[4] = { 0, 0, 0, 0 };
    ck_assert_int_eq(cpose_lu_factor(Z, 2, piv, &rc), CPOSE_ERR_SINGULAR);
    ck_assert(rc == 0.0);
    double B2[2] = { 1, 1 };
    ck_assert_int_eq(cpose_lu_solve(Z, 2, piv, B2, 1), CPOSE_ERR_SINGULAR);
    /* known: identity, 1x1, permutation */
    double P3[9] = { 0, 1, 0, 0, 0, 1, 1, 0, 0 }, b3[3] = { 1, 2, 3 };
    ck_assert_int_eq(cpose_lu_factor(P3, 3, piv, &rc), CPOSE_OK);
    ck_assert(rc == 1.0);
    ck_assert_int_eq(cpose_lu_solve(P3, 3, piv, b3, 1), CPOSE_OK);
    ck_assert(b3[0] == 3 && b3[1] == 1 && b3[2] == 2);
    double one[1] = { 4 }, b1[1] = { 2 };
    ck_assert_int_eq(cpose_lu_factor(one, 1, piv, NULL), CPOSE_OK);
    ck_assert_int_eq(cpose_lu_solve(one, 1, piv, b1, 1), CPOSE_OK);
    ck_assert(b1[0] == 0.5);
    /* statuses */
    ck_assert_int_eq(cpose_lu_factor(A, 17, piv, &rc), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_lu_factor(A, 0, piv, &rc), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_lu_factor(NULL, 2, piv, &rc), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_lu_solve(one, 1, piv, b1, 0), CPOSE_ERR_INVALID_ARG);
    double Nn[4] = { 1, NAN, 0, 1 };
    ck_assert_int_eq(cpose_lu_factor(Nn, 2, piv, &rc), CPOSE_ERR_NONFINITE);
    b1[0] = NAN;
    ck_assert_int_eq(cpose_lu_solve(one, 1, piv, b1, 1), CPOSE_ERR_NONFINITE);
}
END_TEST

/* ---- non-symmetric eigenproblem ----------------------------------------------------- */

/* Match computed (wr, wi) to the true set greedily; returns max |lambda - lambda_true|. */
static double match_eigs(const double *wr, const double *wi, const double *tr, const double *ti, int n)
{
    int used[16] = { 0 };
    double worst = 0.0;
    for (int i = 0; i < n; ++i) {
        int best = -1;
        double bd = INFINITY;
        for (int j = 0; j < n; ++j) {
            if (used[j]) continue;
            double d = hypot(wr[i] - tr[j], wi[i] - ti[j]);
            if (d < bd) { bd = d; best = j; }
        }
        used[best] = 1;
        worst = fmax(worst, bd);
    }
    return worst;
}

static double eig_residual(const double *A, int n, const double *wr, const double *wi, const double *V)
{
    double worst = 0.0, nA = fmax(tu_fro(A, n * n), DBL_MIN);
    for (int k = 0; k < n; ++k) {
        if (wi[k] != 0.0) {
            for (int i = 0; i < n; ++i) ck_assert(V[i * n + k] == 0.0);
            continue;
        }
        double r = 0.0, nv = 0.0;
        for (int i = 0; i < n; ++i) {
            double s = -wr[k] * V[i * n + k];
            for (int j = 0; j < n; ++j) s += A[i * n + j] * V[j * n + k];
            r += s * s;
            nv += V[i * n + k] * V[i * n + k];
        }
        ck_assert_msg(fabs(nv - 1.0) < 1e-14, "eigenvector not unit");
        worst = fmax(worst, sqrt(r) / nA);
    }
    return worst;
}

START_TEST(test_eig)
{
    tu_rng g;
    tu_seed(&g, 25);
    tu_worst wres = { "eig real-eigenvector residual / ||A||_F", 0, 0 };
    tu_worst wev = { "eig |lambda - lambda_true| * s / ||A|| (X D X^-1)", 0, 0 };
    double A[256], X[256], Xi[256], D[256], T[256], V[256], wr[16], wi[16], tr[16], ti[16];
    int piv[16];
    for (int t = 0, nt = tu_trials(3000); t < nt; ++t) {
        int n = 1 + t % 16;
        /* A = X D X^-1, D block diagonal with real eigenvalues and complex 2x2 blocks */
        memset(D, 0, sizeof(double) * n * n);
        for (int i = 0; i < n; ++i) {
            if (i + 1 < n && tu_uniform(&g) < 0.3) {
                double re = tu_normal(&g), im = fabs(tu_normal(&g)) + 0.1;
                D[i * n + i] = D[(i + 1) * n + i + 1] = re;
                D[i * n + i + 1] = im;
                D[(i + 1) * n + i] = -im;
                tr[i] = tr[i + 1] = re;
                ti[i] = im;
                ti[i + 1] = -im;
                ++i;
            } else {
                tr[i] = tu_normal(&g);
                ti[i] = 0.0;
                D[i * n + i] = tr[i];
            }
        }
        for (int i = 0; i < n * n; ++i) X[i] = tu_normal(&g) + ((i % (n + 1) == 0) ? 3.0 : 0.0);
        memcpy(Xi, X, sizeof(double) * n * n);
        double rc;
        if (cpose_lu_factor(Xi, n, piv, &rc) != CPOSE_OK || rc < 1e-4) { --t; continue; }
        for (int i = 0; i < n * n; ++i) T[i] = (i % (n + 1) == 0) ? 1.0 : 0.0;
        cpose_lu_solve(Xi, n, piv, T, n);   /* T = X^-1 */
        matmul(X, D, n, n, n, Xi);          /* X D */
        matmul(Xi, T, n, n, n, A);          /* X D X^-1 */
        ck_assert_int_eq(cpose_eig(A, n, wr, wi, V), CPOSE_OK);
        for (int k = 0; k < n; ++k)
            if (wi[k] > 0.0) ck_assert(k + 1 < n && wi[k + 1] == -wi[k] && wr[k + 1] == wr[k]);
        double nA = tu_fro(A, n * n);
        /* eigenvalue condition is at most cond(X) ~ 1/rc; errors are eps ||A|| cond */
        double e = match_eigs(wr, wi, tr, ti, n) / nA * rc;
        tu_worst_update(&wev, e);
        ck_assert_msg(e < 1e-13, "eigenvalue error %g n %d", e, n);
        double r = eig_residual(A, n, wr, wi, V);
        tu_worst_update(&wres, r);
        ck_assert_msg(r < 1e-13, "eig residual %g", r);
    }
    tu_worst_report(&wres);
    tu_worst_report(&wev);
    /* companion matrix of (x-1)(x-2)...(x-n): roots recovered */
    for (int n = 1; n <= 8; ++n) {
        double c[17] = { 1 }; /* monic coefficients, c[0] x^n + ... */
        for (int r = 1; r <= n; ++r)
            for (int k = r; k >= 1; --k) c[k] -= r * c[k - 1];
        memset(A, 0, sizeof A);
        for (int j = 0; j < n; ++j) A[j] = -c[j + 1];
        for (int i = 1; i < n; ++i) A[i * n + i - 1] = 1.0;
        ck_assert_int_eq(cpose_eig(A, n, wr, wi, V), CPOSE_OK);
        for (int i = 0; i < n; ++i) { tr[i] = i + 1; ti[i] = 0; }
        /* the Wilkinson-type polynomial is ill-conditioned: 1e-9 for n = 8 */
        ck_assert_msg(match_eigs(wr, wi, tr, ti, n) < 1e-14 * pow(10.0, n), "companion roots n %d", n);
    }
    /* rotation generator: eigenvalues +-i */
    const double Rg[4] = { 0, -1, 1, 0 };
    ck_assert_int_eq(cpose_eig(Rg, 2, wr, wi, V), CPOSE_OK);
    ck_assert(fabs(wr[0]) < 1e-16 && fabs(wi[0] - 1.0) < 1e-15 && wi[1] == -wi[0]);
    /* Jordan block: defective, eigenvalue 2 of multiplicity n, error ~ eps^(1/n) */
    for (int n = 2; n <= 16; n += 7) {
        memset(A, 0, sizeof A);
        for (int i = 0; i < n; ++i) {
            A[i * n + i] = 2.0;
            if (i + 1 < n) A[i * n + i + 1] = 1.0;
        }
        ck_assert_int_eq(cpose_eig(A, n, wr, wi, V), CPOSE_OK);
        for (int i = 0; i < n; ++i) ck_assert(hypot(wr[i] - 2.0, wi[i]) < 4 * pow(EPS, 1.0 / n));
        for (int k = 0; k < n; ++k)
            if (wi[k] == 0.0) ck_assert(fabs(fabs(V[k]) - 1.0) < 1e-6); /* e_1 (its sign: largest +) */
    }
    /* cyclic permutations: all |lambda| = 1, the classic stall of unshifted/standard-shift QR */
    for (int n = 2; n <= 16; ++n) {
        memset(A, 0, sizeof A);
        for (int i = 0; i < n; ++i) A[((i + 1) % n) * n + i] = 1.0;
        ck_assert_int_eq(cpose_eig(A, n, wr, wi, V), CPOSE_OK);
        for (int i = 0; i < n; ++i) { tr[i] = cos(2 * M_PI_ * i / n); ti[i] = sin(2 * M_PI_ * i / n); }
        ck_assert_msg(match_eigs(wr, wi, tr, ti, n) < 1e-14, "roots of unity n %d", n);
        ck_assert(eig_residual(A, n, wr, wi, V) < 1e-14);
    }
    /* zero matrix and triangular matrix: exact */
    memset(A, 0, sizeof A);
    ck_assert_int_eq(cpose_eig(A, 16, wr, wi, V), CPOSE_OK);
    for (int i = 0; i < 16; ++i) ck_assert(wr[i] == 0.0 && wi[i] == 0.0);
    for (int i = 0; i < 4; ++i)
        for (int j = i; j < 4; ++j) A[i * 4 + j] = (i == j) ? (double)(i + 1) : 0.5;
    ck_assert_int_eq(cpose_eig(A, 4, wr, wi, V), CPOSE_OK);
    for (int i = 0; i < 4; ++i) { tr[i] = i + 1; ti[i] = 0; }
    ck_assert(match_eigs(wr, wi, tr, ti, 4) < 1e-15);
    ck_assert(eig_residual(A, 4, wr, wi, V) < 1e-15);
    /* statuses */
    ck_assert_int_eq(cpose_eig(A, 17, wr, wi, V), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_eig(A, 0, wr, wi, V), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_eig(NULL, 3, wr, wi, V), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_eig(A, 3, NULL, wi, V), CPOSE_ERR_INVALID_ARG);
    A[2] = NAN;
    ck_assert_int_eq(cpose_eig(A, 3, wr, wi, V), CPOSE_ERR_NONFINITE);
    A[2] = INFINITY;
    ck_assert_int_eq(cpose_eig(A, 3, wr, wi, NULL), CPOSE_ERR_NONFINITE);
}
END_TEST

/* Power sums sum_j Re((wr_j + i wi_j) / m)^k against tr(B^k), B = A / m, k = 1..kmax, in units of
 * k n eps ||B||_F^k (the error of any eigenvalue set exact for B + E, ||E|| ~ n eps ||B||_F). */
static double power_sum_err(const double *A, int n, const double *wr, const double *wi, int kmax)
{
    static double B[256], P[256], Q[256];
    const double m = tu_maxabs(A, n * n) > 0.0 ? tu_maxabs(A, n * n) : 1.0;
    for (int i = 0; i < n * n; ++i) B[i] = A[i] / m;
    const double nB = tu_fro(B, n * n) > 0.0 ? tu_fro(B, n * n) : 1.0;
    double worst = 0.0;
    memcpy(P, B, sizeof(double) * n * n); /* P = B^k */
    for (int k = 1; k <= kmax; ++k) {
        if (k > 1) {
            matmul(P, B, n, n, n, Q);
            memcpy(P, Q, sizeof(double) * n * n);
        }
        double tr = 0.0, sum = 0.0;
        for (int i = 0; i < n; ++i) tr += P[i * n + i];
        for (int j = 0; j < n; ++j) {
            double re = 1.0, im = 0.0, a = wr[j] / m, b = wi[j] / m;
            for (int p = 0; p < k; ++p) {
                double s = re * a - im * b;
                im = re * b + im * a;
                re = s;
            }
            sum += re;
        }
        worst = fmax(worst, fabs(sum - tr) / (k * n * EPS * pow(nB, k)));
    }
    return worst;
}

/* Matrices whose rows are all equal (rank 1, eigenvalue sum(r) and 0 of multiplicity n - 1, a
 * well-conditioned problem): a window of the Hessenberg form with entries of 1e-160 ... 1e-190,
 * where the first column of the double-shift polynomial underflowed and the QR sweep did nothing
 * until CPOSE_ERR_NO_CONVERGENCE (fuzz corpus of the finding-18 session: 3 of 371 inputs; about 1
 * in 1000 random such matrices). Two corpus rows verbatim, then random ones. */
START_TEST(test_eig_equal_rows)
{
    static const double row16[16] = {
        -75478.483523664778, 145383.9109059608, -10133.384689186982, 270083.78648710641, -33024.936218814888,
        34962.960417875867, -15237.298552112368, 94028.408238959935, 337791.57941506401, -65311.438693796918,
        171580.95258318042, 139258.55386463777, -63912.938730365408, 45215.14234059344, 134247.49954331751,
        -36147.701259848116};
    static const double row15[15] = {
        1073741801.6216562, 25.280200529086198, 47.407058671821197, 25.346272068090315, 6.2057425227573102,
        -33.223029549394397, -8.2056492956255997, -10.664577161571565, -11.240913503013735, 39.509137304634727,
        3.9080207711951287, -1.3901717904630042, 65561.919335693019, -13.013876901779055, 14.615014016257968};
    tu_rng g;
    tu_seed(&g, 1000);
    tu_worst wps = { "eig equal rows: |sum lambda^k - tr B^k| / (k n eps ||B||_F^k)", 0, 0 };
    tu_worst wres = { "eig equal rows: real-eigenvector residual / ||A||_F", 0, 0 };
    static double A[256], V[256];
    double wr[16], wi[16], wr2[16], wi2[16], r[16];
    for (int t = 0, nt = tu_trials(20000); t < nt; ++t) {
        int n = t == 0 ? 16 : t == 1 ? 15 : 2 + t % 15;
        const double sc = pow(10.0, tu_range(&g, -3, 3));
        for (int j = 0; j < n; ++j) r[j] = t == 0 ? row16[j] : t == 1 ? row15[j] : tu_normal(&g) * sc;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) A[i * n + j] = r[j];
        ck_assert_msg(cpose_eig(A, n, wr, wi, V) == CPOSE_OK, "trial %d (n %d): status", t, n);
        ck_assert_int_eq(cpose_eig(A, n, wr2, wi2, NULL), CPOSE_OK);
        for (int k = 0; k < n; ++k) ck_assert(wr2[k] == wr[k] && wi2[k] == wi[k]);
        double e = power_sum_err(A, n, wr, wi, 3);
        tu_worst_update(&wps, e);
        ck_assert_msg(e < 10.0, "trial %d: power sums off by %g k n eps ||B||^k", t, e);
        double res = eig_residual(A, n, wr, wi, V);
        tu_worst_update(&wres, res);
        ck_assert_msg(res <= 4e-14, "trial %d: eigenvector residual %g ||A||_F", t, res);
    }
    tu_worst_report(&wps);
    tu_worst_report(&wres);
}
END_TEST

/* Structured 16x16 matrices of fuzz finding 18 (support of regressions/linalg/eig-structured-*:
 * 'x' O(1), 't' small, '.' zero; eigenvalue 0 of multiplicity 11 with 4 eigenvectors, zero diagonal
 * entries in the Hessenberg form, balancing that isolates 9 eigenvalues). The deflation test that
 * fell back on eps |H| (whole matrix) returned wrong eigenvalues with success on 7% of them. Oracle
 * without LAPACK: the power sums sum_j lambda_j^k = tr(B^k), B = A / max|a_ij|, k = 1..4, which any
 * eigenvalue set exact for B + E, ||E|| ~ n eps ||B||_F, meets to ~k n eps ||B||_F^k, defective
 * eigenvalues included. The dgeev comparison is in test_linalg_lapacke.c. */
START_TEST(test_eig_structured_power_sums)
{
    enum { N = 16 };
    tu_rng g;
    tu_seed(&g, 18);
    tu_worst wps = { "eig structured 16x16: |sum lambda^k - tr B^k| / (k n eps ||B||_F^k)", 0, 0 };
    tu_worst wres = { "eig structured 16x16: real-eigenvector residual / ||A||_F", 0, 0 };
    static double A[N * N], V[N * N];
    double wr[N], wi[N], wr2[N], wi2[N];
    for (int t = 0, nt = tu_trials(2000); t < nt; ++t) {
        tu_fuzz18_matrix(&g, 1, A);
        ck_assert_int_eq(cpose_eig(A, N, wr, wi, V), CPOSE_OK);
        ck_assert_int_eq(cpose_eig(A, N, wr2, wi2, NULL), CPOSE_OK);
        for (int k = 0; k < N; ++k) ck_assert(wr2[k] == wr[k] && wi2[k] == wi[k]);
        double e = power_sum_err(A, N, wr, wi, 4);
        tu_worst_update(&wps, e);
        ck_assert_msg(e < 10.0, "trial %d: power sums off by %g k n eps ||B||^k", t, e);
        double r = eig_residual(A, N, wr, wi, V);
        tu_worst_update(&wres, r);
        ck_assert_msg(r <= 4e-14, "trial %d: eigenvector residual %g ||A||_F", t, r);
    }
    tu_worst_report(&wps);
    tu_worst_report(&wres);
}
END_TEST

static Suite *linalg_suite(void)
{
    Suite *s = suite_create("linalg");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_vec3_mat3_known);
    tcase_add_test(tc, test_mat3_inv);
    tcase_add_test(tc, test_rotation_checks);
    tcase_add_test(tc, test_nearest_rotation);
    tcase_add_test(tc, test_kabsch);
    tcase_add_test(tc, test_sym3_eig);
    tcase_add_test(tc, test_sym_eig);
    tcase_add_test(tc, test_svd_nullspace);
    tcase_add_test(tc, test_lu);
    tcase_add_test(tc, test_eig);
    tcase_add_test(tc, test_eig_structured_power_sums);
    tcase_add_test(tc, test_eig_equal_rows);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run_suite(linalg_suite()); }
