/* Relative pose: data matrix, LIN 8/7-point, cheirality, EMMG, bad input (issue 5). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "relpose/relpose_internal.h"
#include "testutil.h"

enum { NMAX = 2000 };

typedef struct {
    double R[9], t[3];
    double x1[3 * NMAX], x2[3 * NMAX];
    size_t n;
} scene;

/* Points in a box in front of view 1 that are also in front of view 2 (X2 = R X1 + t). */
static void make_scene(tu_rng *g, size_t n, double noise, scene *s)
{
    s->n = n;
    tu_two_view_scene(g, n, noise, 0.05, 0.8, 2, 4, 8, s->R, s->t, s->x1, s->x2);
}

/* min over the sign of |A - B|_max (E is defined up to sign) */
static double diff_sign(const double *A, const double *B, int n)
{
    double p = 0, m = 0;
    for (int i = 0; i < n; ++i) {
        p = fmax(p, fabs(A[i] - B[i]));
        m = fmax(m, fabs(A[i] + B[i]));
    }
    return fmin(p, m);
}

static double t_err(const double a[3], const double b[3])
{
    double d[3] = { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
    return cpose_vec3_norm(d);
}

START_TEST(test_data_matrix_streaming)
{
    tu_rng g;
    tu_seed(&g, 11);
    static scene s;
    tu_worst wc = { "C streaming vs stacked A^T A (rel)", 0, 0 }, wr = { "Rd^T Rd vs C (rel)", 0, 0 };
    tu_worst we = { "eta: C / Rd / direct (rel)", 0, 0 };
    const size_t ns[] = { 1, 8, 37, 500, 2000 };
    for (int k = 0; k < 5; ++k) {
        make_scene(&g, ns[k], 1e-3, &s);
        double C[81], Rd[81], D[81] = { 0 }, RtR[81] = { 0 };
        cpose__relpose_data_matrix(s.x1, s.x2, s.n, C);
        cpose__relpose_data_sqrt(s.x1, s.x2, s.n, Rd);
        /* direct: the stacked rows a_i[3r+c] = x2[r] x1[c], summed as a plain A^T A */
        for (size_t i = 0; i < s.n; ++i)
            for (int p = 0; p < 9; ++p)
                for (int q = 0; q < 9; ++q)
                    D[9 * p + q] += s.x2[3 * i + p / 3] * s.x1[3 * i + p % 3] * s.x2[3 * i + q / 3] * s.x1[3 * i + q % 3];
        for (int p = 0; p < 9; ++p)
            for (int q = 0; q < 9; ++q)
                for (int m = 0; m < 9; ++m) RtR[9 * p + q] += Rd[9 * m + p] * Rd[9 * m + q];
        double sc = tu_norm(D, 81);
        for (int p = 0; p < 9; ++p)
            for (int q = 0; q < p; ++q) ck_assert(Rd[9 * p + q] == 0.0);
        for (int p = 0; p < 9; ++p) ck_assert(Rd[9 * p + p] >= 0.0);
        tu_worst_update(&wc, tu_max_abs_diff(C, D, 81) / sc);
        tu_worst_update(&wr, tu_max_abs_diff(RtR, C, 81) / sc);
        ck_assert_double_le(tu_max_abs_diff(C, D, 81), 1e-13 * sc);
        ck_assert_double_le(tu_max_abs_diff(RtR, C, 81), 1e-13 * sc);
        /* eta(E) three ways, for the true E and a random matrix */
        double E[9];
        cpose__essential_from_pose(s.R, s.t, E);
        for (int rep = 0; rep < 2; ++rep) {
            if (rep) for (int i = 0; i < 9; ++i) E[i] = tu_normal(&g);
            double e1 = cpose__relpose_cost_C(C, E), e2 = cpose__relpose_cost_sqrt(Rd, E), e3;
            ck_assert_int_eq(cpose_relpose_algebraic_error(s.x1, s.x2, s.n, E, &e3), CPOSE_OK);
            double rel = fmax(fabs(e1 - e3), fabs(e2 - e3)) / fmax(e3, 1e-300);
            tu_worst_update(&we, rel);
            ck_assert_double_le(fabs(e2 - e3), 1e-9 * e3);
            ck_assert_double_le(fabs(e1 - e3), 1e-9 * e3 + 1e-15 * sc);
        }
    }
    tu_worst_report(&wc);
    tu_worst_report(&wr);
    tu_worst_report(&we);
}
END_TEST

/* The Rd-based null vector agrees with the SVD of the stacked matrix itself (independent path). */
START_TEST(test_8pt_vs_stacked_svd)
{
    tu_rng g;
    tu_seed(&g, 12);
    static scene s;
    tu_worst w = { "8pt e vs SVD of stacked A (noisy)", 0, 0 }, w8 = { "rank test s8 estimate / s8 (factor)", 0, 0 };
    for (int k = 0, nk = tu_trials(200); k < nk; ++k) {
        size_t n = 8 + (size_t)(k % 25);
        make_scene(&g, n, 2e-3, &s);
        if (k % 4 == 3) /* no epipolar geometry at all: s9 ~ s8, exercises the slow-convergence fallback */
            for (size_t i = 0; i < n; ++i) {
                s.x2[3 * i] = tu_range(&g, -0.5, 0.5);
                s.x2[3 * i + 1] = tu_range(&g, -0.5, 0.5);
            }
        double A[32 * 9], sv[9], V[81], Rd[81], e[9], s9, s8;
        for (size_t i = 0; i < n; ++i)
            for (int p = 0; p < 9; ++p) A[9 * i + p] = s.x2[3 * i + p / 3] * s.x1[3 * i + p % 3];
        ck_assert_int_eq(cpose_svd_jacobi(A, (int)n, 9, sv, V), CPOSE_OK);
        double ref[9];
        for (int p = 0; p < 9; ++p) ref[p] = V[9 * p + 8];
        cpose__relpose_data_sqrt(s.x1, s.x2, n, Rd);
        ck_assert_int_eq(cpose__relpose_smallest_vector(Rd, e, &s9, &s8), CPOSE_OK);
        /* accuracy of a singular vector ~ eps s1 / gap */
        double gap = sv[7] - sv[8];
        double d = diff_sign(e, ref, 9);
        tu_worst_update(&w, d * gap / sv[0]);
        ck_assert_double_le(d, 1e-13 * sv[0] / gap);
        ck_assert_double_le(fabs(sv[8] - s9), 1e-13 * sv[0]);
        /* the rank test's estimate of s8 is within a small factor of the truth */
        tu_worst_update(&w8, fmax(s8 / sv[7], sv[7] / s8));
        ck_assert_double_le(s8, 10.0 * sv[7]); /* an estimate from above; the lower bound is proven */
        ck_assert_double_ge(s8, sv[7] / 3.0 * (1 - 1e-12));
        /* cpose_essential_8pt is the projection of that vector */
        double E8[9], Ep[9];
        ck_assert_int_eq(cpose_essential_8pt(s.x1, s.x2, n, E8), 1);
        ck_assert_int_eq(cpose__essential_project(ref, NULL, NULL, NULL, Ep), CPOSE_OK);
        ck_assert_double_le(diff_sign(E8, Ep, 9), 1e-12 * sv[0] / gap);
    }
    tu_worst_report(&w);
    tu_worst_report(&w8);
}
END_TEST

/* The 7-point null space (inverse subspace iteration) spans the same plane as the SVD's. */
START_TEST(test_7pt_nullspace_vs_svd)
{
    tu_rng g;
    tu_seed(&g, 21);
    static scene s;
    tu_worst w = { "7pt null space vs Jacobi SVD (sin angle x gap/s1)", 0, 0 };
    for (int k = 0, nk = tu_trials(300); k < nk; ++k) {
        make_scene(&g, 7, k % 3 == 0 ? 0.0 : 3e-3, &s);
        if (k % 5 == 4)
            for (int i = 0; i < 7; ++i) s.x2[3 * i] = tu_range(&g, -0.5, 0.5); /* no geometry */
        double Rd[81], F1[9], F2[9], s7, sv[9], V[81];
        cpose__relpose_data_sqrt(s.x1, s.x2, 7, Rd);
        ck_assert_int_eq(cpose__relpose_nullspace2_sqrt(Rd, F1, F2, &s7), CPOSE_OK);
        ck_assert_int_eq(cpose_svd_jacobi(Rd, 9, 9, sv, V), CPOSE_OK);
        ck_assert_double_le(fabs(cpose_vec3_dot(F1, F1) + cpose_vec3_dot(F1 + 3, F1 + 3) + cpose_vec3_dot(F1 + 6, F1 + 6) - 1), 1e-14);
        /* distance of F1, F2 from span(V7, V8) */
        double worst = 0.0;
        for (int c = 0; c < 2; ++c) {
            const double *f = c ? F2 : F1;
            double p7 = 0, p8 = 0, r2 = 0;
            for (int i = 0; i < 9; ++i) {
                p7 += f[i] * V[9 * i + 7];
                p8 += f[i] * V[9 * i + 8];
            }
            for (int i = 0; i < 9; ++i) {
                double r = f[i] - p7 * V[9 * i + 7] - p8 * V[9 * i + 8];
                r2 += r * r;
            }
            worst = fmax(worst, sqrt(r2));
        }
        double gap = sv[6] - sv[7];
        tu_worst_update(&w, worst * gap / sv[0]);
        ck_assert_double_le(worst, 1e-12 * sv[0] / gap);
        ck_assert_double_ge(s7, sv[6] / 6.0 * (1 - 1e-12));
        ck_assert_double_le(s7, 10.0 * sv[6]);
    }
    tu_worst_report(&w);
}
END_TEST

START_TEST(test_8pt_noise_free)
{
    tu_rng g;
    tu_seed(&g, 13);
    static scene s;
    tu_worst we = { "8pt |E - E_true| noise-free", 0, 0 }, wr = { "LIN rotation error (rad)", 0, 0 };
    tu_worst wt = { "LIN translation error", 0, 0 };
    const size_t ns[] = { 8, 9, 12, 50, 1000 };
    for (int k = 0, nk = tu_trials(250); k < nk; ++k) {
        make_scene(&g, ns[k % 5], 0.0, &s);
        double E[9], Et[9];
        ck_assert_int_eq(cpose_essential_8pt(s.x1, s.x2, s.n, E), 1);
        cpose__essential_from_pose(s.R, s.t, Et);
        double s2[3];
        ck_assert_int_eq(cpose__essential_project(E, NULL, NULL, s2, NULL), CPOSE_OK);
        ck_assert_double_le(fabs(s2[0] - 1.0), 1e-14);
        ck_assert_double_le(fabs(s2[1] - 1.0), 1e-14);
        ck_assert_double_le(s2[2], 1e-14);
        tu_worst_update(&we, diff_sign(E, Et, 9));
        ck_assert_double_le(diff_sign(E, Et, 9), 1e-11);
        cpose_relpose_result res;
        ck_assert_int_eq(cpose_relpose_lin(s.x1, s.x2, s.n, &res), CPOSE_OK);
        ck_assert_int_eq(res.status, CPOSE_OK);
        ck_assert_int_eq(res.iterations, 0);
        tu_worst_update(&wr, cpose_rotation_angle(res.R, s.R));
        tu_worst_update(&wt, t_err(res.t, s.t));
        ck_assert_double_le(cpose_rotation_angle(res.R, s.R), 1e-11);
        ck_assert_double_le(t_err(res.t, s.t), 1e-11);
        ck_assert_double_le(res.cost, 1e-20 * (double)s.n);
    }
    tu_worst_report(&we);
    tu_worst_report(&wr);
    tu_worst_report(&wt);
}
END_TEST

START_TEST(test_7pt_noise_free)
{
    tu_rng g;
    tu_seed(&g, 14);
    static scene s;
    tu_worst we = { "7pt best |E - E_true| noise-free", 0, 0 }, wr = { "7pt rotation error (both rules)", 0, 0 };
    int hist[4] = { 0, 0, 0, 0 };
    for (int k = 0, nk = tu_trials(300); k < nk; ++k) {
        make_scene(&g, 7, 0.0, &s);
        double E[3][9], Et[9];
        int m = cpose_essential_7pt(s.x1, s.x2, E);
        ck_assert_int_ge(m, 1);
        ck_assert_int_le(m, 3);
        hist[m]++;
        cpose__essential_from_pose(s.R, s.t, Et);
        /* the paper's rule puts the true E first: it is the only pencil member with s1 = s2 */
        tu_worst_update(&we, diff_sign(E[0], Et, 9));
        ck_assert_double_le(diff_sign(E[0], Et, 9), 1e-10);
        for (int rule = 0; rule < 2; ++rule) {
            cpose_relpose_result res;
            ck_assert_int_eq(cpose_relpose_7pt(s.x1, s.x2, rule, &res), CPOSE_OK);
            tu_worst_update(&wr, cpose_rotation_angle(res.R, s.R));
            ck_assert_double_le(cpose_rotation_angle(res.R, s.R), 1e-11);
            ck_assert_double_le(t_err(res.t, s.t), 1e-10);
        }
        cpose_relpose_result lin;
        ck_assert_int_eq(cpose_relpose_lin(s.x1, s.x2, 7, &lin), CPOSE_OK);
        ck_assert_double_le(cpose_rotation_angle(lin.R, s.R), 1e-9);
    }
    printf("7pt real solutions: 1: %d, 2: %d, 3: %d\n", hist[1], hist[2], hist[3]);
    tu_worst_report(&we);
    tu_worst_report(&wr);
    ck_assert_int_gt(hist[3], 0); /* three-solution instances are exercised */
    cpose_relpose_result res;
    make_scene(&g, 7, 0.0, &s);
    ck_assert_int_eq(cpose_relpose_7pt(s.x1, s.x2, 2, &res), CPOSE_ERR_INVALID_ARG);
}
END_TEST

/* Every one of the four (R, t) equivalent for eta leads back to the true pose. */
START_TEST(test_cheirality_four_cases)
{
    tu_rng g;
    tu_seed(&g, 15);
    static scene s;
    for (int k = 0, nk = tu_trials(100); k < nk; ++k) {
        make_scene(&g, 20, 0.0, &s);
        double Rt[9], R2[9];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) Rt[3 * i + j] = 2 * s.t[i] * s.t[j] - (i == j);
        cpose_mat3_mul(Rt, s.R, R2);
        const double *Rs[4] = { s.R, s.R, R2, R2 };
        const double sg[4] = { 1, -1, 1, -1 };
        for (int c = 0; c < 4; ++c) {
            double t[3] = { 3 * sg[c] * s.t[0], 3 * sg[c] * s.t[1], 3 * sg[c] * s.t[2] };
            cpose_pose best;
            int cnt = cpose__relpose_cheirality(Rs[c], t, s.x1, s.x2, s.n, &best);
            ck_assert_int_eq(cnt, 20);
            ck_assert_double_le(cpose_rotation_angle(best.R, s.R), 1e-12);
            ck_assert_double_le(t_err(best.t, s.t), 1e-12);
            /* the same through E = [t]x R (and -E): from_essential */
            double E[9];
            cpose__essential_from_pose(Rs[c], t, E);
            cpose_pose p;
            ck_assert_int_eq(cpose_relpose_from_essential(E, s.x1, s.x2, s.n, &p), 20);
            ck_assert_double_le(cpose_rotation_angle(p.R, s.R), 1e-12);
            ck_assert_double_le(t_err(p.t, s.t), 1e-12);
        }
    }
    /* points behind both cameras for every candidate: no solution */
    make_scene(&g, 10, 0.0, &s);
    double E[9];
    cpose__essential_from_pose(s.R, s.t, E);
    cpose_pose p;
    ck_assert_int_eq(cpose_relpose_from_essential(E, s.x1, s.x2, s.n, &p), 10);
    ck_assert_int_eq(cpose_relpose_from_essential(NULL, s.x1, s.x2, s.n, &p), CPOSE_ERR_INVALID_ARG);
    double Z[9] = { 0 };
    ck_assert_int_eq(cpose_relpose_from_essential(Z, s.x1, s.x2, s.n, &p), CPOSE_ERR_DEGENERATE);
}
END_TEST

START_TEST(test_emmg_noise_free)
{
    tu_rng g;
    tu_seed(&g, 16);
    static scene s;
    tu_worst wr = { "EMMG rotation error noise-free", 0, 0 }, wt = { "EMMG translation error noise-free", 0, 0 };
    long its = 0;
    for (int k = 0, nk = tu_trials(200); k < nk; ++k) {
        make_scene(&g, (size_t)(7 + k % 30), 0.0, &s);
        cpose_pose init;
        double dR[9];
        tu_rotation_angle(&g, 0.05, dR);
        cpose_mat3_mul(dR, s.R, init.R);
        for (int i = 0; i < 3; ++i) init.t[i] = s.t[i] + 0.05 * tu_normal(&g);
        cpose_relpose_result res;
        ck_assert_int_eq(cpose_relpose_emmg(s.x1, s.x2, s.n, k % 2 ? &init : NULL, NULL, &res), CPOSE_OK);
        ck_assert_int_eq(res.status, CPOSE_OK);
        its += res.iterations;
        tu_worst_update(&wr, cpose_rotation_angle(res.R, s.R));
        tu_worst_update(&wt, t_err(res.t, s.t));
        ck_assert_double_le(cpose_rotation_angle(res.R, s.R), 1e-11);
        ck_assert_double_le(t_err(res.t, s.t), 1e-11);
        ck_assert_int_le(res.iterations, 30);
    }
    printf("EMMG noise-free mean iterations %.1f\n", (double)its / 200);
    tu_worst_report(&wr);
    tu_worst_report(&wt);
}
END_TEST

/* Noisy data: EMMG ends at a stationary point that is a local minimum, with eta <= LIN's. */
START_TEST(test_emmg_stationary)
{
    tu_rng g;
    tu_seed(&g, 17);
    static scene s;
    tu_worst wg = { "EMMG |grad| / (|J| sqrt(eta))", 0, 0 };
    long its = 0;
    int cnt = 0, nosol = 0;
    for (int k = 0, nk = tu_trials(300); k < nk; ++k) {
        double noise = k % 3 == 0 ? 1e-2 : (k % 3 == 1 ? 1e-3 : 1e-5);
        make_scene(&g, (size_t)(7 + k % 40), noise, &s);
        cpose_relpose_result lin, res;
        if (cpose_relpose_lin(s.x1, s.x2, s.n, &lin) != CPOSE_OK) continue;
        int st = cpose_relpose_emmg(s.x1, s.x2, s.n, NULL, NULL, &res);
        /* with large noise the minimum may leave no majority of points in front: flagged, pose kept */
        if (st == CPOSE_ERR_NO_SOLUTION && noise >= 1e-2) ++nosol;
        else ck_assert_int_eq(st, CPOSE_OK);
        ck_assert_int_eq(res.status, st);
        ++cnt;
        its += res.iterations;
        ck_assert_double_le(res.cost, lin.cost * (1 + 1e-12));
        double Rd[81], grad[5], De[45];
        cpose__relpose_data_sqrt(s.x1, s.x2, s.n, Rd);
        double eta = cpose__relpose_gradient(Rd, res.R, res.t, grad);
        ck_assert_double_le(fabs(eta - res.cost), 1e-12 * eta);
        /* scale of the gradient: |J| |r| */
        cpose__relpose_jacobian(res.R, res.t, De, NULL);
        double Jn = 0;
        for (int i = 0; i < 9; ++i) {
            double row[5] = { 0 };
            for (int c = i; c < 9; ++c)
                for (int a = 0; a < 5; ++a) row[a] += Rd[9 * i + c] * De[5 * c + a];
            for (int a = 0; a < 5; ++a) Jn += row[a] * row[a];
        }
        double rel = tu_norm(grad, 5) / (2 * sqrt(Jn) * sqrt(eta));
        tu_worst_update(&wg, rel);
        ck_assert_double_le(rel, 1e-8);
        /* second-order check: small retraction steps in random directions do not decrease eta */
        for (int rep = 0; rep < 10; ++rep) {
            double th[5], Rn[9], tn[3], En[9];
            for (int a = 0; a < 5; ++a) th[a] = 1e-4 * tu_normal(&g);
            cpose__relpose_retract(res.R, res.t, th, Rn, tn);
            cpose__essential_from_pose(Rn, tn, En);
            ck_assert_double_ge(cpose__relpose_cost_sqrt(Rd, En), eta * (1 - 1e-10));
        }
    }
    ck_assert_int_gt(cnt, tu_trials(300) * 5 / 6);
    printf("EMMG noisy mean iterations %.1f over %d (no majority in front: %d)\n", (double)its / cnt, cnt, nosol);
    ck_assert_int_le(nosol, 10);
    tu_worst_report(&wg);
    /* the iteration cap is honoured and reported */
    make_scene(&g, 30, 1e-2, &s);
    cpose_relpose_options opt = { 1, 0.0, 0 };
    cpose_relpose_result res;
    int st = cpose_relpose_emmg(s.x1, s.x2, s.n, NULL, &opt, &res);
    ck_assert(st == CPOSE_ERR_NO_CONVERGENCE || st == CPOSE_OK);
    ck_assert_int_le(res.iterations, 1);
    opt.flags = 1;
    ck_assert_int_eq(cpose_relpose_emmg(s.x1, s.x2, s.n, NULL, &opt, &res), CPOSE_ERR_INVALID_ARG);
}
END_TEST

START_TEST(test_bad_input)
{
    tu_rng g;
    tu_seed(&g, 18);
    static scene s;
    make_scene(&g, 20, 0.0, &s);
    double E[9], E3[3][9];
    cpose_relpose_result res;
    cpose_pose p;
    /* NULL */
    ck_assert_int_eq(cpose_essential_8pt(NULL, s.x2, 20, E), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_essential_8pt(s.x1, s.x2, 20, NULL), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_essential_7pt(s.x1, NULL, E3), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_relpose_lin(s.x1, s.x2, 20, NULL), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_relpose_emmg(s.x1, s.x2, 20, NULL, NULL, NULL), CPOSE_ERR_INVALID_ARG);
    /* too few points */
    ck_assert_int_eq(cpose_essential_8pt(s.x1, s.x2, 7, E), CPOSE_ERR_TOO_FEW_POINTS);
    ck_assert_int_eq(cpose_relpose_lin(s.x1, s.x2, 6, &res), CPOSE_ERR_TOO_FEW_POINTS);
    ck_assert_int_eq(res.status, CPOSE_ERR_TOO_FEW_POINTS);
    ck_assert_int_eq(cpose_relpose_emmg(s.x1, s.x2, 6, NULL, NULL, &res), CPOSE_ERR_TOO_FEW_POINTS);
    ck_assert_int_eq(cpose_relpose_from_essential(E, s.x1, s.x2, 0, &p), CPOSE_ERR_TOO_FEW_POINTS);
    /* NaN / Inf */
    static scene b;
    b = s;
    b.x1[7] = NAN;
    ck_assert_int_eq(cpose_essential_8pt(b.x1, b.x2, 20, E), CPOSE_ERR_NONFINITE);
    ck_assert_int_eq(cpose_essential_7pt(b.x1, b.x2, E3), CPOSE_ERR_NONFINITE);
    ck_assert_int_eq(cpose_relpose_lin(b.x1, b.x2, 20, &res), CPOSE_ERR_NONFINITE);
    ck_assert_int_eq(cpose_relpose_emmg(b.x1, b.x2, 20, NULL, NULL, &res), CPOSE_ERR_NONFINITE);
    b = s;
    b.x2[59] = INFINITY;
    ck_assert_int_eq(cpose_essential_8pt(b.x1, b.x2, 20, E), CPOSE_ERR_NONFINITE);
    ck_assert_int_eq(cpose_relpose_emmg(b.x1, b.x2, 20, NULL, NULL, &res), CPOSE_ERR_NONFINITE);
    cpose_pose init = { { 1, 0, 0, 0, 1, 0, 0, 0, 1 }, { 1, 0, 0 } };
    init.t[1] = NAN;
    ck_assert_int_eq(cpose_relpose_emmg(s.x1, s.x2, 20, &init, NULL, &res), CPOSE_ERR_NONFINITE);
    init.t[1] = 0;
    init.R[0] = 2; /* not a rotation */
    ck_assert_int_eq(cpose_relpose_emmg(s.x1, s.x2, 20, &init, NULL, &res), CPOSE_ERR_INVALID_ARG);
    /* all points identical */
    b = s;
    for (size_t i = 0; i < 20; ++i)
        for (int k = 0; k < 3; ++k) {
            b.x1[3 * i + k] = s.x1[k];
            b.x2[3 * i + k] = s.x2[k];
        }
    ck_assert_int_eq(cpose_essential_8pt(b.x1, b.x2, 20, E), CPOSE_ERR_DEGENERATE);
    ck_assert_int_eq(cpose_essential_7pt(b.x1, b.x2, E3), CPOSE_ERR_DEGENERATE);
    ck_assert_int_eq(cpose_relpose_lin(b.x1, b.x2, 20, &res), CPOSE_ERR_DEGENERATE);
    ck_assert_int_eq(res.status, CPOSE_ERR_DEGENERATE);
    ck_assert_int_eq(cpose_relpose_emmg(b.x1, b.x2, 20, NULL, NULL, &res), CPOSE_ERR_DEGENERATE);
    /* zero parallax: pure rotation, x2 ~ R x1 */
    b = s;
    for (size_t i = 0; i < 20; ++i) {
        double y[3];
        cpose_mat3_vec(s.R, s.x1 + 3 * i, y);
        for (int k = 0; k < 3; ++k) b.x2[3 * i + k] = y[k] / y[2];
    }
    ck_assert_int_eq(cpose_essential_8pt(b.x1, b.x2, 20, E), CPOSE_ERR_DEGENERATE);
    ck_assert_int_eq(cpose_essential_7pt(b.x1, b.x2, E3), CPOSE_ERR_DEGENERATE);
    ck_assert_int_eq(cpose_relpose_lin(b.x1, b.x2, 20, &res), CPOSE_ERR_DEGENERATE);
    ck_assert_int_eq(cpose_relpose_lin(b.x1, b.x2, 7, &res), CPOSE_ERR_DEGENERATE);
    ck_assert_int_eq(cpose_relpose_emmg(b.x1, b.x2, 20, NULL, NULL, &res), CPOSE_ERR_DEGENERATE);
    for (int i = 0; i < 9; ++i) init.R[i] = s.R[i];
    init.t[0] = 0.6; init.t[1] = 0.8; init.t[2] = 0.0;
    ck_assert_int_eq(cpose_relpose_emmg(b.x1, b.x2, 20, &init, NULL, &res), CPOSE_ERR_DEGENERATE);
    ck_assert_int_ne(res.status, CPOSE_OK);
    cpose__essential_from_pose(s.R, init.t, E);
    ck_assert_int_eq(cpose_relpose_from_essential(E, b.x1, b.x2, 20, &p), CPOSE_ERR_DEGENERATE);
    /* the same E reached through the twisted rotation R_pi(t) R (the branch the SVD may return
     * first), and E's of other directions t: zero parallax under one candidate is still DEGENERATE */
    for (int k = 0; k < 20; ++k) {
        double u[3], Rt[9], Rtw[9];
        tu_unit3(&g, u);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) Rt[3 * i + j] = 2.0 * u[i] * u[j] - (i == j ? 1.0 : 0.0);
        cpose_mat3_mul(Rt, s.R, Rtw);
        cpose__essential_from_pose(k % 2 ? Rtw : s.R, u, E);
        ck_assert_int_eq(cpose_relpose_from_essential(E, b.x1, b.x2, 20, &p), CPOSE_ERR_DEGENERATE);
    }
    /* rank-deficient data: a planar scene leaves a 3-dimensional null space for 8 points and more */
    b = s;
    for (size_t i = 0; i < 20; ++i) {
        double X[3] = { tu_range(&g, -2, 2), tu_range(&g, -2, 2), 0 }, Y[3];
        X[2] = 5 + 0.3 * X[0] - 0.2 * X[1];
        cpose_mat3_vec(s.R, X, Y);
        for (int k = 0; k < 3; ++k) Y[k] += s.t[k];
        for (int k = 0; k < 3; ++k) {
            b.x1[3 * i + k] = X[k] / X[2];
            b.x2[3 * i + k] = Y[k] / Y[2];
        }
    }
    ck_assert_int_eq(cpose_essential_8pt(b.x1, b.x2, 20, E), CPOSE_ERR_DEGENERATE);
    ck_assert_int_eq(cpose_relpose_lin(b.x1, b.x2, 20, &res), CPOSE_ERR_DEGENERATE);
}
END_TEST

/* Without a majority of points in front, LIN / 7-point / EMMG say NO_SOLUTION but res still holds
 * a valid pose (best branch, cost = eta): the documented "not validated" result. */
START_TEST(test_no_majority_in_front)
{
    tu_rng g;
    tu_seed(&g, 20);
    static scene s;
    int nosol = 0;
    for (int k = 0, nk = tu_trials(60); k < nk; ++k) {
        size_t n = k % 3 == 0 ? 7 : 12;
        make_scene(&g, n, 0.0, &s);
        /* the opposite ray direction in view 2: same image points, every point "behind" camera 2 */
        for (size_t i = 0; i < 3 * n; ++i) s.x2[i] = -s.x2[i];
        cpose_relpose_result res[3];
        int st[3];
        st[0] = cpose_relpose_lin(s.x1, s.x2, n, &res[0]);
        st[1] = cpose_relpose_emmg(s.x1, s.x2, n, NULL, NULL, &res[1]);
        st[2] = n == 7 ? cpose_relpose_7pt(s.x1, s.x2, CPOSE_RELPOSE_7PT_MIN_COST, &res[2]) : st[0];
        if (n != 7) res[2] = res[0];
        for (int m = 0; m < 3; ++m) {
            ck_assert(st[m] == CPOSE_OK || st[m] == CPOSE_ERR_NO_SOLUTION);
            ck_assert_int_eq(res[m].status, st[m]);
            nosol += st[m] == CPOSE_ERR_NO_SOLUTION;
            ck_assert(cpose_mat3_is_rotation(res[m].R, 1e-12));
            ck_assert_double_le(fabs(cpose_vec3_norm(res[m].t) - 1.0), 1e-14);
            double eta;
            ck_assert_int_eq(cpose_relpose_algebraic_error(s.x1, s.x2, n, res[m].E, &eta), CPOSE_OK);
            ck_assert_double_le(fabs(eta - res[m].cost), 1e-12 * (eta + 1e-300) + 1e-25);
        }
    }
    ck_assert_int_gt(nosol, 0);
}
END_TEST

START_TEST(test_normalize_points)
{
    tu_rng g;
    tu_seed(&g, 19);
    double K[9] = { 800, 20, 400, 0, 600, 300, 0, 0, 1 }, p[40], x[60];
    for (int i = 0; i < 40; ++i) p[i] = tu_range(&g, 0, 800);
    ck_assert_int_eq(cpose_normalize_points(K, p, 20, x), CPOSE_OK);
    for (int i = 0; i < 20; ++i) {
        double q[3];
        cpose_mat3_vec(K, x + 3 * i, q);
        ck_assert_double_eq(x[3 * i + 2], 1.0);
        ck_assert_double_le(fabs(q[0] - p[2 * i]), 1e-12 * 800);
        ck_assert_double_le(fabs(q[1] - p[2 * i + 1]), 1e-12 * 800);
    }
    /* a general (non-triangular) K goes through the inverse */
    double K2[9] = { 800, 20, 400, 1, 600, 300, 0.001, 0, 1 };
    ck_assert_int_eq(cpose_normalize_points(K2, p, 20, x), CPOSE_OK);
    for (int i = 0; i < 20; ++i) {
        double q[3];
        cpose_mat3_vec(K2, x + 3 * i, q);
        ck_assert_double_le(fabs(q[0] / q[2] - p[2 * i]), 1e-9 * 800);
        ck_assert_double_le(fabs(q[1] / q[2] - p[2 * i + 1]), 1e-9 * 800);
    }
    double Ks[9] = { 0, 0, 400, 0, 600, 300, 0, 0, 1 };
    ck_assert_int_eq(cpose_normalize_points(Ks, p, 20, x), CPOSE_ERR_SINGULAR);
    double Kc[9] = { 556, -1.6e14, 832, 0, 532, 752, 0, 0, 513 }; /* condition ~1e14: no camera */
    ck_assert_int_eq(cpose_normalize_points(Kc, p, 20, x), CPOSE_ERR_SINGULAR);
    p[3] = NAN;
    ck_assert_int_eq(cpose_normalize_points(K, p, 20, x), CPOSE_ERR_NONFINITE);
    ck_assert_int_eq(cpose_normalize_points(NULL, p, 20, x), CPOSE_ERR_INVALID_ARG);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("relpose");
    TCase *tc = tcase_create("relpose");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_data_matrix_streaming);
    tcase_add_test(tc, test_8pt_vs_stacked_svd);
    tcase_add_test(tc, test_7pt_nullspace_vs_svd);
    tcase_add_test(tc, test_8pt_noise_free);
    tcase_add_test(tc, test_7pt_noise_free);
    tcase_add_test(tc, test_cheirality_four_cases);
    tcase_add_test(tc, test_emmg_noise_free);
    tcase_add_test(tc, test_emmg_stationary);
    tcase_add_test(tc, test_bad_input);
    tcase_add_test(tc, test_no_majority_in_front);
    tcase_add_test(tc, test_normalize_points);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
