/* Tests of the central P3P solver cpose_p3p (src/gp3p/p3p.c):
 *  - seeded random instances (the paper's protocol, central): ground truth recovered, every returned
 *    pose a rotation with all three bearings aligned and points in front;
 *  - agreement of the solution sets with the independent gP3P route (cpose_gp3p_rays on rays through
 *    the origin, CPOSE_FRONT_ONLY, PEP14 root finder);
 *  - near-degenerate geometry (nearly collinear points, distant points / narrow bearings, extreme
 *    scales, non-unit bearings), a known answer, determinism;
 *  - statuses for NULL / NaN / Inf / zero or parallel bearings / coincident or collinear points.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* random instance: camera-frame points in a box, random pose; X = R^T (P - t), f = P (not unit) */
static void instance(tu_rng *g, double half, double zmin, double R[9], double t[3], double X[9], double F[9])
{
    tu_rotation(g, R);
    for (int c = 0; c < 3; ++c)
        t[c] = tu_range(g, -half, half);
    for (int i = 0; i < 3; ++i) {
        double P[3];
        for (int c = 0; c < 3; ++c)
            P[c] = tu_range(g, -half, half);
        if (zmin > 0.0)
            P[2] = tu_range(g, zmin, zmin + 2.0 * half);
        for (int c = 0; c < 3; ++c) {
            F[3 * i + c] = P[c];
            X[3 * i + c] = R[c] * (P[0] - t[0]) + R[3 + c] * (P[1] - t[1]) + R[6 + c] * (P[2] - t[2]);
        }
    }
}

/* worst angle between R X_i + t and F_i; also fails (returns +inf) if a point is behind */
static double alignment(const cpose_pose *p, const double X[9], const double F[9])
{
    double worst = 0.0;
    for (int i = 0; i < 3; ++i) {
        double q[3], cr[3];
        cpose_mat3_vec(p->R, X + 3 * i, q);
        for (int c = 0; c < 3; ++c)
            q[c] += p->t[c];
        cpose_vec3_cross(q, F + 3 * i, cr);
        double d = cpose_vec3_dot(q, F + 3 * i);
        if (!(d > 0.0))
            return INFINITY;
        worst = fmax(worst, atan2(cpose_vec3_norm(cr), d));
    }
    return worst;
}

/* smallest pose distance to (R, t): rotation angle and relative translation error */
static double best_match(const cpose_pose *poses, int n, const double R[9], const double t[3], double scale,
                         double *terr)
{
    double best = INFINITY, bt = INFINITY;
    for (int i = 0; i < n; ++i) {
        double e = cpose_rotation_angle(poses[i].R, R);
        double d[3] = {poses[i].t[0] - t[0], poses[i].t[1] - t[1], poses[i].t[2] - t[2]};
        double et = cpose_vec3_norm(d) / scale;
        if (e + et < best + bt)
            best = e, bt = et;
    }
    if (terr)
        *terr = bt;
    return best;
}

START_TEST(test_random_ground_truth)
{
    tu_rng g;
    tu_seed(&g, 3301);
    enum { T = 20000 };
    static double rerr[T];
    int miss = 0, total = 0, hist[5] = {0};
    tu_worst wa = {"p3p bearing misalignment of returned poses (rad)", 0, 0};
    tu_worst wr = {"p3p |R^T R - I| of returned poses", 0, 0};
    tu_worst wt = {"p3p ground-truth translation rel. error", 0, 0};
    for (int k = 0; k < T; ++k) {
        double R[9], t[3], X[9], F[9];
        cpose_pose poses[4];
        instance(&g, 250.0, 0.0, R, t, X, F);
        int n = cpose_p3p(X, F, poses);
        ck_assert_int_ge(n, 0);
        ck_assert_int_le(n, 4);
        hist[n]++;
        total += n;
        for (int i = 0; i < n; ++i) {
            double a = alignment(&poses[i], X, F);
            tu_worst_update(&wa, a);
            ck_assert_msg(a < 1e-9, "instance %d pose %d misaligned by %.3e", k, i, a);
            double RtR[9], orth = 0.0;
            cpose_mat3_mul_tn(poses[i].R, poses[i].R, RtR);
            for (int e = 0; e < 9; ++e)
                orth = fmax(orth, fabs(RtR[e] - (e % 4 == 0)));
            tu_worst_update(&wr, orth);
            ck_assert(orth < 1e-14);
            ck_assert(cpose_mat3_det(poses[i].R) > 0.0);
        }
        double te;
        rerr[k] = best_match(poses, n, R, t, 250.0, &te);
        if (!(rerr[k] < 1e-6))
            miss++;
        else
            tu_worst_update(&wt, te);
    }
    qsort(rerr, T, sizeof rerr[0], cmp_double);
    printf("p3p random: %d/%d without the ground truth, median rotation error %.3e, 99th pct %.3e, "
           "mean #solutions %.4f (0:%d 1:%d 2:%d 3:%d 4:%d)\n",
           miss, T, rerr[T / 2], rerr[(T * 99) / 100], (double)total / T, hist[0], hist[1], hist[2], hist[3],
           hist[4]);
    tu_worst_report(&wa);
    tu_worst_report(&wr);
    tu_worst_report(&wt);
    ck_assert_int_le(miss, 2);
    ck_assert(rerr[T / 2] < 4e-15);
    ck_assert(rerr[(T * 99) / 100] < 1e-11);
}
END_TEST

START_TEST(test_vs_gp3p)
{
    /* the same instance through the generalized solver with all ray origins at the centre */
    tu_rng g;
    tu_seed(&g, 3302);
    enum { T = 3000 };
    int same = 0;
    const double O[9] = {0};
    for (int k = 0; k < T; ++k) {
        double R[9], t[3], X[9], F[9];
        cpose_pose a[4], b[8];
        instance(&g, 250.0, 0.0, R, t, X, F);
        int na = cpose_p3p(X, F, a);
        int nb = cpose_gp3p_rays(X, O, F, CPOSE_FRONT_ONLY | CPOSE_GP3P_PEP14, b);
        ck_assert_int_ge(na, 0);
        if (nb < 0)
            continue;
        int ok = na == nb;
        for (int i = 0; i < na && ok; ++i)
            ok = best_match(b, nb, a[i].R, a[i].t, 250.0, NULL) < 1e-7;
        same += ok;
    }
    printf("p3p vs gp3p_rays(central, front only): same solution sets on %d/%d\n", same, T);
    ck_assert_int_ge(same, T - T / 200);
}
END_TEST

START_TEST(test_near_degenerate)
{
    tu_rng g;
    tu_seed(&g, 3303);
    tu_worst w1 = {"p3p nearly collinear (1e-4) rotation error (< 1e-5)", 0, 0};
    tu_worst w2 = {"p3p distant points (1e3 x size) rotation error", 0, 0};
    tu_worst w3 = {"p3p scale 1e-6 / 1e6 rotation error", 0, 0};
    int miss1 = 0, miss2 = 0, miss3 = 0;
    enum { T = 2000 };
    static double col_err[T];
    for (int k = 0; k < T; ++k) {
        double R[9], t[3], X[9], F[9], P[9];
        cpose_pose poses[4];
        /* nearly collinear world points: third point 1e-4 (relative) off the line of the others */
        instance(&g, 250.0, 0.0, R, t, X, F);
        {
            double u = tu_range(&g, -1.0, 2.0), off[3];
            tu_unit3(&g, off);
            for (int c = 0; c < 3; ++c)
                X[6 + c] = X[c] + u * (X[3 + c] - X[c]) + 1e-4 * 250.0 * off[c];
            for (int i = 0; i < 3; ++i)
                for (int c = 0; c < 3; ++c)
                    P[3 * i + c] = R[3 * c] * X[3 * i] + R[3 * c + 1] * X[3 * i + 1] + R[3 * c + 2] * X[3 * i + 2] + t[c];
            int n = cpose_p3p(X, P, poses);
            ck_assert_int_ge(n, 0);
            for (int i = 0; i < n; ++i)
                ck_assert(alignment(&poses[i], X, P) < 1e-7);
            /* the distance formulation (eq. 27) carries the triangle's height h only through squared
             * edge lengths: the rotation about the near-line is sensitive as eps (L / h)^2 ~ 1e-8 */
            double e = best_match(poses, n, R, t, 250.0, NULL);
            col_err[k] = e;
            if (e < 1e-5)
                tu_worst_update(&w1, e);
            else
                miss1++;
        }
        /* distant points: triangle of size 1 at distance ~1e3 (bearings ~1e-3 apart) */
        {
            tu_rotation(&g, R);
            double c0[3] = {tu_range(&g, -1, 1), tu_range(&g, -1, 1), 1000.0};
            for (int i = 0; i < 3; ++i) {
                for (int c = 0; c < 3; ++c)
                    P[3 * i + c] = c0[c] + tu_range(&g, -0.5, 0.5);
            }
            for (int c = 0; c < 3; ++c)
                t[c] = tu_range(&g, -5, 5);
            for (int i = 0; i < 3; ++i)
                for (int c = 0; c < 3; ++c)
                    X[3 * i + c] = R[c] * (P[3 * i] - t[0]) + R[3 + c] * (P[3 * i + 1] - t[1]) +
                                   R[6 + c] * (P[3 * i + 2] - t[2]);
            int n = cpose_p3p(X, P, poses);
            ck_assert_int_ge(n, 0);
            for (int i = 0; i < n; ++i)
                ck_assert(alignment(&poses[i], X, P) < 1e-9);
            double e = best_match(poses, n, R, t, 1000.0, NULL);
            if (e < 1e-6)
                tu_worst_update(&w2, e);
            else
                miss2++;
        }
        /* extreme scales: the whole scene scaled by 1e-6 or 1e6, bearings scaled by random factors */
        {
            const double sc = (k & 1) ? 1e-6 : 1e6;
            instance(&g, 250.0, 0.0, R, t, X, F);
            for (int e = 0; e < 9; ++e)
                X[e] *= sc;
            for (int c = 0; c < 3; ++c)
                t[c] *= sc;
            for (int i = 0; i < 3; ++i) {
                double f = pow(10.0, tu_range(&g, -8, 8));
                for (int c = 0; c < 3; ++c)
                    F[3 * i + c] *= f;
            }
            int n = cpose_p3p(X, F, poses);
            ck_assert_int_ge(n, 0);
            for (int i = 0; i < n; ++i)
                ck_assert(alignment(&poses[i], X, F) < 1e-9);
            double e = best_match(poses, n, R, t, 250.0 * sc, NULL);
            if (e < 1e-8)
                tu_worst_update(&w3, e);
            else
                miss3++;
        }
    }
    tu_worst_report(&w1);
    tu_worst_report(&w2);
    tu_worst_report(&w3);
    qsort(col_err, T, sizeof col_err[0], cmp_double);
    printf("p3p near-degenerate misses: collinear %d (median error %.3e), distant %d, scale %d (of %d each)\n",
           miss1, col_err[T / 2], miss2, miss3, T);
    ck_assert(col_err[T / 2] < 1e-7);
    ck_assert_int_le(miss1, T / 100);
    ck_assert_int_le(miss2, T / 100);
    ck_assert_int_le(miss3, 2);
}
END_TEST

/* One world point far from the other two (issue 7: 1e16 away, poses off their bearings by 1e-2):
 * two near points at depth 2-4, the third at 1e3..1e18 in a random direction in front, at a random
 * index. The ground truth must be found, and every returned pose must be a rotation with all three
 * points on their bearings (sin <= 1e-9). */
START_TEST(test_far_vertex)
{
    tu_rng g;
    tu_seed(&g, 4404);
    tu_worst wr = {"p3p far vertex (1e3..1e18) rotation error", 0, 0};
    tu_worst wb = {"p3p far vertex worst bearing sine of returned poses", 0, 0};
    enum { T = 3000 };
    int miss = 0;
    for (int k = 0; k < T; ++k) {
        double R[9], t[3], X[9], F[9];
        tu_rotation(&g, R);
        for (int c = 0; c < 3; ++c)
            t[c] = tu_range(&g, -1.0, 1.0);
        const int fi = (int)(tu_uniform(&g) * 3.0);
        const double far = pow(10.0, tu_range(&g, 3.0, 18.0));
        for (int i = 0; i < 3; ++i) {
            double P[3];
            if (i == fi) {
                double u[3] = {tu_range(&g, -0.5, 0.5), tu_range(&g, -0.5, 0.5), 1.0};
                const double n = tu_norm(u, 3);
                for (int c = 0; c < 3; ++c)
                    P[c] = u[c] / n * far;
            } else {
                P[0] = tu_range(&g, -1.0, 1.0), P[1] = tu_range(&g, -1.0, 1.0), P[2] = tu_range(&g, 2.0, 4.0);
            }
            for (int c = 0; c < 3; ++c) {
                F[3 * i + c] = P[c];
                X[3 * i + c] = R[c] * (P[0] - t[0]) + R[3 + c] * (P[1] - t[1]) + R[6 + c] * (P[2] - t[2]);
            }
        }
        cpose_pose poses[4];
        const int n = cpose_p3p(X, F, poses);
        ck_assert_msg(n >= 0, "case %d (far index %d at %.3e): status %d", k, fi, far, n);
        double best = INFINITY;
        for (int q = 0; q < n; ++q) {
            double RtR[9];
            cpose_mat3_mul_tn(poses[q].R, poses[q].R, RtR);
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b)
                    ck_assert(fabs(RtR[3 * a + b] - (a == b)) <= 1e-9);
            for (int i = 0; i < 3; ++i) {
                double pc[3], cr[3];
                cpose_mat3_vec(poses[q].R, X + 3 * i, pc);
                for (int c = 0; c < 3; ++c)
                    pc[c] += poses[q].t[c];
                cpose_vec3_cross(pc, F + 3 * i, cr);
                const double sn = cpose_vec3_norm(cr) / (cpose_vec3_norm(pc) * cpose_vec3_norm(F + 3 * i));
                tu_worst_update(&wb, sn);
                ck_assert_msg(sn <= 1e-9 && cpose_vec3_dot(pc, F + 3 * i) > 0.0, "case %d pose %d point %d: sin %.3e", k, q, i, sn);
            }
            best = fmin(best, tu_max_abs_diff(poses[q].R, R, 9));
        }
        if (best <= 1e-6)
            tu_worst_update(&wr, best);
        else
            miss++;
    }
    tu_worst_report(&wr);
    tu_worst_report(&wb);
    printf("p3p far vertex: ground truth missed on %d of %d\n", miss, T);
    ck_assert_int_le(miss, T / 1000);
}
END_TEST

START_TEST(test_known_answer)
{
    /* identity pose, points on the unit axes: (bearings = points); the identity must be among the
     * solutions, exactly to rounding. */
    const double X[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    cpose_pose poses[4];
    int n = cpose_p3p(X, X, poses);
    ck_assert_int_ge(n, 1);
    const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, z[3] = {0, 0, 0};
    double te;
    double e = best_match(poses, n, I, z, 1.0, &te);
    ck_assert_msg(e < 1e-15 && te < 1e-15, "identity off by %.3e / %.3e", e, te);
    /* an equilateral triangle seen head-on from its axis: point i at (cos, sin, 0) + (0, 0, 2) */
    double Y[9], B[9];
    for (int i = 0; i < 3; ++i) {
        double a = 2.0943951023931957 * i;
        Y[3 * i] = cos(a), Y[3 * i + 1] = sin(a), Y[3 * i + 2] = 0.0;
        B[3 * i] = cos(a), B[3 * i + 1] = sin(a), B[3 * i + 2] = 2.0;
    }
    n = cpose_p3p(Y, B, poses);
    ck_assert_int_ge(n, 1);
    const double t2[3] = {0, 0, 2};
    e = best_match(poses, n, I, t2, 2.0, &te);
    ck_assert_msg(e < 1e-14 && te < 1e-14, "head-on triangle off by %.3e / %.3e", e, te);
}
END_TEST

START_TEST(test_deterministic_and_scaling)
{
    tu_rng g;
    tu_seed(&g, 3304);
    for (int k = 0; k < 500; ++k) {
        double R[9], t[3], X[9], F[9], F2[9];
        cpose_pose a[4], b[4], c[4];
        instance(&g, 250.0, 0.0, R, t, X, F);
        int na = cpose_p3p(X, F, a), nb = cpose_p3p(X, F, b);
        ck_assert_int_eq(na, nb);
        ck_assert(memcmp(a, b, sizeof(cpose_pose) * (size_t)na) == 0);
        /* bearings need not be unit: scaling each by a positive factor changes nothing */
        for (int i = 0; i < 3; ++i) {
            double f = tu_range(&g, 0.1, 10.0);
            for (int cc = 0; cc < 3; ++cc)
                F2[3 * i + cc] = F[3 * i + cc] * f;
        }
        int nc = cpose_p3p(X, F2, c);
        ck_assert_int_eq(na, nc);
        for (int i = 0; i < na; ++i)
            ck_assert(best_match(c, nc, a[i].R, a[i].t, 250.0, NULL) < 1e-10);
    }
}
END_TEST

START_TEST(test_status)
{
    const double X[9] = {1, 2, 3, -1, 0, 4, 2, -2, 5};
    double F[9];
    cpose_pose poses[4];
    for (int e = 0; e < 9; ++e)
        F[e] = X[e] + (e % 3 == 2 ? 3.0 : 0.0);
    ck_assert_int_ge(cpose_p3p(X, F, poses), 1);
    ck_assert_int_eq(cpose_p3p(NULL, F, poses), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_p3p(X, NULL, poses), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_p3p(X, F, NULL), CPOSE_ERR_INVALID_ARG);
    double Xb[9], Fb[9];
    for (int e = 0; e < 9; ++e) {
        memcpy(Xb, X, sizeof Xb);
        memcpy(Fb, F, sizeof Fb);
        Xb[e] = NAN;
        ck_assert_int_eq(cpose_p3p(Xb, F, poses), CPOSE_ERR_NONFINITE);
        Xb[e] = -INFINITY;
        ck_assert_int_eq(cpose_p3p(Xb, F, poses), CPOSE_ERR_NONFINITE);
        Fb[e] = INFINITY;
        ck_assert_int_eq(cpose_p3p(X, Fb, poses), CPOSE_ERR_NONFINITE);
    }
    /* zero bearing */
    memcpy(Fb, F, sizeof Fb);
    Fb[3] = Fb[4] = Fb[5] = 0.0;
    ck_assert_int_eq(cpose_p3p(X, Fb, poses), CPOSE_ERR_DEGENERATE);
    /* parallel bearings (same direction, different length) */
    memcpy(Fb, F, sizeof Fb);
    for (int c = 0; c < 3; ++c)
        Fb[6 + c] = 2.5 * F[c];
    ck_assert_int_eq(cpose_p3p(X, Fb, poses), CPOSE_ERR_DEGENERATE);
    /* coincident points */
    memcpy(Xb, X, sizeof Xb);
    for (int c = 0; c < 3; ++c)
        Xb[3 + c] = X[c];
    ck_assert_int_eq(cpose_p3p(Xb, F, poses), CPOSE_ERR_DEGENERATE);
    /* collinear points */
    for (int c = 0; c < 3; ++c)
        Xb[3 + c] = X[3 + c], Xb[6 + c] = 0.25 * X[c] + 0.75 * X[3 + c];
    ck_assert_int_eq(cpose_p3p(Xb, F, poses), CPOSE_ERR_DEGENERATE);
    /* a huge finite scene whose squared distances overflow is rejected, not answered with garbage */
    for (int e = 0; e < 9; ++e)
        Xb[e] = X[e] * 1e200;
    int st = cpose_p3p(Xb, F, poses);
    ck_assert(st == CPOSE_ERR_DEGENERATE || st >= 0);
    for (int i = 0; i < st; ++i)
        ck_assert(isfinite(poses[i].t[0]) && isfinite(poses[i].R[0]));
}
END_TEST

int main(void)
{
    Suite *s = suite_create("p3p");
    TCase *tc = tcase_create("p3p");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_random_ground_truth);
    tcase_add_test(tc, test_vs_gp3p);
    tcase_add_test(tc, test_near_degenerate);
    tcase_add_test(tc, test_far_vertex);
    tcase_add_test(tc, test_known_answer);
    tcase_add_test(tc, test_deterministic_and_scaling);
    tcase_add_test(tc, test_status);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
