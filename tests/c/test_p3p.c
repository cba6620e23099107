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

/* Every returned pose: points on their bearings and in front (1e-9 rad), R orthonormal to 1e-14
 * with det R > 0; the worst values go to wa and wr. */
static void check_pose(const cpose_pose *p, const double X[9], const double F[9], tu_worst *wa, tu_worst *wr,
                       int k, int i)
{
    double a = alignment(p, X, F);
    tu_worst_update(wa, a);
    ck_assert_msg(a < 1e-9, "instance %d pose %d misaligned by %.3e", k, i, a);
    double RtR[9], orth = 0.0;
    cpose_mat3_mul_tn(p->R, p->R, RtR);
    for (int e = 0; e < 9; ++e)
        orth = fmax(orth, fabs(RtR[e] - (e % 4 == 0)));
    tu_worst_update(wr, orth);
    ck_assert(orth < 1e-14);
    ck_assert(cpose_mat3_det(p->R) > 0.0);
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
        for (int i = 0; i < n; ++i)
            check_pose(&poses[i], X, F, &wa, &wr, k, i);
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

/* The perspective protocol of tools/bench (points in front of a pinhole camera, z in [100, 600], lateral
 * +-250): 2.0 poses per instance, and the one where most candidates take a Gauss-Newton step (~60 %),
 * stopped by the size of the step (see refine_fast). Every returned pose on its bearings, R orthonormal
 * to rounding, the ground truth found, and the accuracy of the benchmark (median 6.9e-16, p99 6.1e-14
 * on 1e5 trials; PoseLib 1.2e-15 / 2.0e-13) kept to within a factor of ~2 / ~3. */
START_TEST(test_random_perspective)
{
    tu_rng g;
    tu_seed(&g, 3307);
    enum { T = 20000 };
    static double rerr[T];
    int miss = 0, total = 0;
    tu_worst wa = {"p3p perspective bearing misalignment (rad)", 0, 0};
    tu_worst wr = {"p3p perspective |R^T R - I|", 0, 0};
    for (int k = 0; k < T; ++k) {
        double R[9], t[3], X[9], F[9];
        cpose_pose poses[4];
        instance(&g, 250.0, 100.0, R, t, X, F);
        int n = cpose_p3p(X, F, poses);
        ck_assert_int_ge(n, 0);
        ck_assert_int_le(n, 4);
        total += n;
        for (int i = 0; i < n; ++i)
            check_pose(&poses[i], X, F, &wa, &wr, k, i);
        rerr[k] = best_match(poses, n, R, t, 250.0, NULL);
        if (!(rerr[k] < 1e-6))
            miss++;
    }
    qsort(rerr, T, sizeof rerr[0], cmp_double);
    printf("p3p perspective: %d/%d without the ground truth, median rotation error %.3e, 99th pct %.3e, "
           "mean #solutions %.4f\n",
           miss, T, rerr[T / 2], rerr[(T * 99) / 100], (double)total / T);
    tu_worst_report(&wa);
    tu_worst_report(&wr);
    ck_assert_int_le(miss, 2);
    ck_assert(rerr[T / 2] < 1.5e-15);
    ck_assert(rerr[(T * 99) / 100] < 2e-13);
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
    for (int k = 0, nk = tu_trials(500); k < nk; ++k) {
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
    /* precedence: a NaN/Inf is reported as NONFINITE also when a degeneracy is met first (a zero or
     * parallel bearing before a NaN point, coincident points before a NaN bearing) */
    for (int e = 0; e < 9; ++e) {
        memcpy(Fb, F, sizeof Fb);
        Fb[0] = Fb[1] = Fb[2] = 0.0; /* zero first bearing */
        memcpy(Xb, X, sizeof Xb);
        Xb[e] = NAN;
        ck_assert_int_eq(cpose_p3p(Xb, Fb, poses), CPOSE_ERR_NONFINITE);
        for (int c = 0; c < 3; ++c)
            Fb[c] = F[c], Fb[6 + c] = 2.5 * F[c]; /* parallel bearings 1 and 3 */
        ck_assert_int_eq(cpose_p3p(Xb, Fb, poses), CPOSE_ERR_NONFINITE);
        memcpy(Xb, X, sizeof Xb);
        for (int c = 0; c < 3; ++c)
            Xb[3 + c] = X[c]; /* coincident points 1 and 2 */
        memcpy(Fb, F, sizeof Fb);
        Fb[e] = e % 2 ? INFINITY : NAN;
        ck_assert_int_eq(cpose_p3p(Xb, Fb, poses), CPOSE_ERR_NONFINITE);
    }
    /* a huge finite scene whose squared distances overflow is rejected, not answered with garbage */
    for (int e = 0; e < 9; ++e)
        Xb[e] = X[e] * 1e200;
    int st = cpose_p3p(Xb, F, poses);
    ck_assert(st == CPOSE_ERR_DEGENERATE || st >= 0);
    for (int i = 0; i < st; ++i)
        ck_assert(isfinite(poses[i].t[0]) && isfinite(poses[i].R[0]));
}
END_TEST

/* The validation contract of cpose_p3p (gp3p.h), evaluated in long double on a returned pose:
 * |R^T R - I| <= 1e-9, and for each point (R X_i + t) . f_i > 0 and
 * |(R X_i + t) x f_i|^2 <= 1e-18 |R X_i + t|^2 + (64 eps (|X_i|_max + |t|_max))^2 with f_i = F_i / |F_i|.
 * Returns the largest ratio lhs / rhs over the three points (<= 1 passes), +inf if a point is behind,
 * R is not a rotation or the pose is not finite. */
static double contract_ratio(const cpose_pose *p, const double X[9], const double F[9])
{
    for (int e = 0; e < 9; ++e)
        if (!isfinite(p->R[e]) || (e < 3 && !isfinite(p->t[e])))
            return INFINITY;
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
            long double d = -(long double)(a == b);
            for (int k = 0; k < 3; ++k)
                d += (long double)p->R[3 * k + a] * p->R[3 * k + b];
            if (fabsl(d) > 1e-9L)
                return INFINITY;
        }
    const double tn = fmax(fabs(p->t[0]), fmax(fabs(p->t[1]), fabs(p->t[2])));
    double worst = 0.0;
    for (int i = 0; i < 3; ++i) {
        long double q[3], f[3], fn = 0.0L;
        for (int r = 0; r < 3; ++r) {
            q[r] = (long double)p->R[3 * r] * X[3 * i] + (long double)p->R[3 * r + 1] * X[3 * i + 1] +
                   (long double)p->R[3 * r + 2] * X[3 * i + 2] + p->t[r];
            f[r] = F[3 * i + r];
            fn += f[r] * f[r];
        }
        fn = sqrtl(fn);
        for (int r = 0; r < 3; ++r)
            f[r] /= fn;
        const long double cx = q[1] * f[2] - q[2] * f[1], cy = q[2] * f[0] - q[0] * f[2], cz = q[0] * f[1] - q[1] * f[0];
        if (!(q[0] * f[0] + q[1] * f[1] + q[2] * f[2] > 0.0L))
            return INFINITY;
        const double xn = fmax(fabs(X[3 * i]), fmax(fabs(X[3 * i + 1]), fabs(X[3 * i + 2])));
        const long double rt = 64.0L * DBL_EPSILON * ((long double)xn + tn);
        const long double rhs = 1e-18L * (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]) + rt * rt;
        const double ratio = (double)((cx * cx + cy * cy + cz * cz) / rhs);
        worst = fmax(worst, ratio);
    }
    return worst;
}

/* Bearings that come from no pose in particular: random world triangles and random bearings. Every
 * real P3P solution in front satisfies the equations exactly, so the solution sets (including empty
 * ones: no real degenerate member with two real lines, lines that miss the conic, all candidates
 * behind) must match the independent gP3P route (central rays, front only, PEP14 root finder), and
 * every returned pose must satisfy the validation contract. */
START_TEST(test_random_bearings_vs_gp3p)
{
    tu_rng g;
    tu_seed(&g, 3308);
    enum { T = 3000 };
    int same = 0, hist[5] = {0};
    const double O[9] = {0};
    for (int k = 0; k < T; ++k) {
        double X[9], F[9];
        cpose_pose a[4], b[8];
        for (int e = 0; e < 9; ++e)
            X[e] = tu_range(&g, -250, 250);
        for (int i = 0; i < 3; ++i) { /* bearings within 55 degrees of +z (a camera's field of view) */
            F[3 * i] = tu_range(&g, -1, 1), F[3 * i + 1] = tu_range(&g, -1, 1), F[3 * i + 2] = 1.0;
        }
        const int na = cpose_p3p(X, F, a);
        ck_assert_int_ge(na, 0);
        hist[na]++;
        for (int i = 0; i < na; ++i)
            ck_assert_msg(contract_ratio(&a[i], X, F) <= 1.0, "instance %d pose %d", k, i);
        const int nb = cpose_gp3p_rays(X, O, F, CPOSE_FRONT_ONLY | CPOSE_GP3P_PEP14, b);
        if (nb < 0)
            continue;
        int ok = na == nb;
        for (int i = 0; i < na && ok; ++i)
            ok = best_match(b, nb, a[i].R, a[i].t, 250.0, NULL) < 1e-7;
        same += ok;
    }
    printf("p3p random bearings vs gp3p_rays: same solution sets on %d/%d (p3p counts 0:%d 1:%d 2:%d 3:%d 4:%d)\n",
           same, T, hist[0], hist[1], hist[2], hist[3], hist[4]);
    ck_assert_int_gt(hist[0], 0); /* the empty case is exercised */
    ck_assert_int_ge(same, T - T / 200);
}
END_TEST

/* Every returned pose satisfies the validation contract, on scene families that exercise both ways
 * the solver validates a pose: the cheap proof from the distance residuals (well-conditioned
 * triangles, depths comparable to the scene) and the direct test of the points (thin triangles,
 * points near the camera, coordinates far from the origin, narrow fields of view, extreme scales,
 * a point far from the other two). The ground truth must also be found in the well-posed families. */
START_TEST(test_validation_contract)
{
    tu_rng g;
    tu_seed(&g, 3306);
    enum { T = 2000, NF = 8 };
    static const char *fam[NF] = {"cube", "thin", "near camera", "world offset", "narrow", "far-ish", "scale", "bearing scale"};
    for (int fi = 0; fi < NF; ++fi) {
        int miss = 0, poses_total = 0;
        double worst = 0.0;
        const int nt = tu_trials(T);
        for (int k = 0; k < nt; ++k) {
            double R[9], t[3], X[9], F[9], P[9];
            cpose_pose poses[4];
            tu_rotation(&g, R);
            double sc = 1.0;
            for (int c = 0; c < 3; ++c)
                t[c] = tu_range(&g, -250, 250);
            for (int e = 0; e < 9; ++e)
                P[e] = tu_range(&g, -250, 250);
            if (fi == 1) { /* third point off the line of the others by 1e-1 .. 1e-3 of the size */
                const double h = pow(10.0, tu_range(&g, -3, -1)), u = tu_range(&g, -0.3, 1.3);
                for (int c = 0; c < 3; ++c)
                    P[6 + c] = P[c] + u * (P[3 + c] - P[c]) + h * tu_range(&g, -250, 250);
            } else if (fi == 2) { /* one point 1e-1 .. 1e-4 of the scene from the camera */
                const double m = pow(10.0, tu_range(&g, -4, -1));
                for (int c = 0; c < 3; ++c)
                    P[3 * (k % 3) + c] *= m;
            } else if (fi == 3) { /* the scene far from the world origin */
                const double o = pow(10.0, tu_range(&g, 3, 12));
                for (int c = 0; c < 3; ++c)
                    t[c] = o * tu_range(&g, -1, 1);
            } else if (fi == 4) { /* a triangle of size 1 at distance 1e2 .. 1e5 */
                const double d = pow(10.0, tu_range(&g, 2, 5));
                for (int i = 0; i < 3; ++i)
                    P[3 * i] = tu_range(&g, -0.5, 0.5), P[3 * i + 1] = tu_range(&g, -0.5, 0.5),
                    P[3 * i + 2] = d + tu_range(&g, 0, 1);
            } else if (fi == 5) { /* one point 1e1 .. 1e3 times further than the others */
                const double m = pow(10.0, tu_range(&g, 1, 3));
                for (int c = 0; c < 3; ++c)
                    P[3 * (k % 3) + c] *= m;
            } else if (fi == 6) { /* the whole scene scaled by 1e-150 .. 1e150 */
                sc = pow(10.0, tu_range(&g, -150, 150));
                for (int e = 0; e < 9; ++e)
                    P[e] *= sc;
                for (int c = 0; c < 3; ++c)
                    t[c] *= sc;
            }
            for (int i = 0; i < 3; ++i) {
                const double bs = fi == 7 ? pow(10.0, tu_range(&g, -100, 100)) : 1.0;
                for (int c = 0; c < 3; ++c) {
                    F[3 * i + c] = P[3 * i + c] * bs;
                    X[3 * i + c] = R[c] * (P[3 * i] - t[0]) + R[3 + c] * (P[3 * i + 1] - t[1]) +
                                   R[6 + c] * (P[3 * i + 2] - t[2]);
                }
            }
            const int n = cpose_p3p(X, F, poses);
            ck_assert_int_ge(n, 0);
            poses_total += n;
            for (int i = 0; i < n; ++i) {
                const double r = contract_ratio(&poses[i], X, F);
                worst = fmax(worst, r);
                ck_assert_msg(r <= 1.0, "%s instance %d pose %d violates the contract (ratio %.3e)", fam[fi], k, i, r);
            }
            if (!(best_match(poses, n, R, t, 250.0 * sc, NULL) < 1e-6))
                miss++;
        }
        printf("p3p contract, %-13s: %5d poses, worst residual / tolerance %.3e, ground truth missed %d / %d\n", fam[fi],
               poses_total, worst, miss, nt);
        /* the well-posed families must find the ground truth (thin triangles and near-camera points
         * lose eps (L / h)^2 and eps L / l, narrow views eps d^2 / size^2, and coordinates 1e12 from the
         * origin carry eps 1e12 into the world edges: not asserted there) */
        if (fi == 0 || fi == 5 || fi == 6 || fi == 7)
            ck_assert_int_le(miss, T / 1000);
    }
}
END_TEST

/* Coordinates near DBL_MAX (fuzz_gp3p, entry p3p, recorded in tests/fuzz/regressions/gp3p): world points
 * at -1.8e308 and 1e300 gave a pose with t = inf. Now: no pose, or finite poses within the contract. */
START_TEST(test_huge_coordinates)
{
    const double X[9] = {-0.375, -10.75, 0, 0, 0, -DBL_MAX, 1e300, 0, -DBL_MAX};
    const double F[9] = {1e300, 0.67485116723947991, 1e-154, 1e8, -1.6981937216748522, -1.9035614494129898,
                         0.7106096484973109, 1.6760798761959463, 1.9990339357458844};
    cpose_pose poses[4];
    int n = cpose_p3p(X, F, poses);
    ck_assert_msg(n >= 0 || n == CPOSE_ERR_DEGENERATE, "status %d", n);
    for (int i = 0; i < n; ++i)
        ck_assert(contract_ratio(&poses[i], X, F) <= 1.0);
    /* random scenes with one coordinate replaced by +-(0.25 .. 1) DBL_MAX */
    tu_rng g;
    tu_seed(&g, 3307);
    int returned = 0;
    for (int k = 0, nk = tu_trials(3000); k < nk; ++k) {
        double R[9], t[3], Y[9], B[9];
        instance(&g, 250.0, 0.0, R, t, Y, B);
        Y[k % 9] = (k & 1 ? -1.0 : 1.0) * DBL_MAX * tu_range(&g, 0.25, 1.0);
        n = cpose_p3p(Y, B, poses);
        ck_assert_msg(n >= 0 || n == CPOSE_ERR_DEGENERATE, "status %d", n);
        for (int i = 0; i < n; ++i)
            ck_assert_msg(contract_ratio(&poses[i], Y, B) <= 1.0, "instance %d pose %d", k, i);
        returned += n > 0 ? n : 0;
    }
    printf("p3p coordinates near DBL_MAX: %d poses returned on 3000 scenes, all within the contract\n", returned);
    /* second fuzz input (18:12): points at -DBL_MAX, a finite pose whose R X_i + t overflowed in doubles
     * (the evaluated check let inf <= inf pass): every returned pose must evaluate finitely */
    {
        const double M = DBL_MAX;
        const double X2[9] = {9.875, -M, -M, -M, -M, -M, 1.3799541500107453, 1, 1};
        const double F2[9] = {-M, 9.875, -M, -M, -M, 14.25, 100000000, M, 4};
        const int n2 = cpose_p3p(X2, F2, poses);
        ck_assert_msg(n2 >= 0 || n2 == CPOSE_ERR_DEGENERATE, "status %d", n2);
        for (int i = 0; i < n2; ++i) {
            ck_assert(contract_ratio(&poses[i], X2, F2) <= 1.0);
            for (int q = 0; q < 3; ++q)
                for (int r = 0; r < 3; ++r)
                    ck_assert(isfinite(poses[i].R[3 * r] * X2[3 * q] + poses[i].R[3 * r + 1] * X2[3 * q + 1] +
                                       poses[i].R[3 * r + 2] * X2[3 * q + 2] + poses[i].t[r]));
        }
    }
}
END_TEST

/* Subnormal-size scenes (fuzz_gp3p, entry p3p, recorded in tests/fuzz/regressions/gp3p: world points
 * ~1e-321 gave a pose off its bearing by one subnormal ulp, 5e-4 of the scale). Now: scenes whose edges
 * are all below 2^-961 are CPOSE_ERR_DEGENERATE; down to that size poses are found and within the
 * contract. */
START_TEST(test_tiny_coordinates)
{
    const double X[9] = {0, 8.2014897209646926e-322, 3.7944241600607735e-321, 0, 0, 0, 0, 1.2549267404367662e-321, 0};
    const double F[9] = {0, 1.3852600723000345e-309, 0.12424134419262325, -0.86682658843749949, 0.30475293196292663,
                         5.9303737112464196e-299, -0.76220703125, 9.9999999999999997e+199, -1.1553244005534909e-274};
    cpose_pose poses[4];
    ck_assert_int_eq(cpose_p3p(X, F, poses), CPOSE_ERR_DEGENERATE);
    tu_rng g;
    tu_seed(&g, 3309);
    int found = 0, degenerate = 0;
    for (int k = 0; k < 2000; ++k) {
        double R[9], t[3], Y[9], B[9];
        instance(&g, 250.0, 0.0, R, t, Y, B);
        const double sc = pow(10.0, tu_range(&g, -320, -280));
        for (int e = 0; e < 9; ++e)
            Y[e] *= sc;
        const int n = cpose_p3p(Y, B, poses);
        ck_assert_msg(n >= 0 || n == CPOSE_ERR_DEGENERATE, "status %d", n);
        degenerate += n < 0;
        for (int i = 0; i < n; ++i)
            ck_assert_msg(contract_ratio(&poses[i], Y, B) <= 1.0, "instance %d pose %d", k, i);
        if (n > 0 && sc >= 1e-285) {
            const double ts[3] = {t[0] * sc, t[1] * sc, t[2] * sc};
            found += best_match(poses, n, R, ts, 250.0 * sc, NULL) < 1e-6;
        }
    }
    printf("p3p tiny scenes (1e-320..1e-280): %d degenerate, ground truth found on %d, every pose within the contract\n",
           degenerate, found);
    ck_assert_int_gt(degenerate, 0);
    ck_assert_int_gt(found, 0);
}
END_TEST

/* The fast route (squared edges in [1e-12, 1e12], no far vertex, moderate bearing norms: one pass with
 * the labels fixed so that edge 23 is the longest) against the general route it declines to otherwise:
 * the same scene (1) under the 6 orders of its correspondences (every relabelling branch of the fast
 * route), (2) with the world scaled by 2^24 (squared edges ~1e19: the general route, power-of-two
 * scaling; t scales, R does not), (3) with the bearings scaled by 1e150 (|b|^2 > 1e280: the general
 * route rescales them). Same solution sets, poses within 1e-10; cube and perspective protocols. */
START_TEST(test_fast_vs_general_route)
{
    tu_rng g;
    tu_seed(&g, 3308);
    enum { T = 3000 };
    static const int perm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    tu_worst wp = {"p3p relabelled vs original pose deviation", 0, 0};
    tu_worst ws = {"p3p general route (world x 2^24) vs fast route pose deviation", 0, 0};
    tu_worst wb = {"p3p general route (bearings x 1e150) vs fast route pose deviation", 0, 0};
    int total = 0;
    const int nt = tu_trials(T);
    for (int k = 0; k < nt; ++k) {
        double R[9], t[3], X[9], F[9];
        cpose_pose a[4], b[4];
        instance(&g, 250.0, k % 2 ? 100.0 : 0.0, R, t, X, F);
        const int na = cpose_p3p(X, F, a);
        ck_assert_int_ge(na, 0);
        total += na;
        for (int q = 1; q < 6; ++q) {
            double Xp[9], Fp[9];
            for (int i = 0; i < 3; ++i)
                for (int c = 0; c < 3; ++c)
                    Xp[3 * i + c] = X[3 * perm[q][i] + c], Fp[3 * i + c] = F[3 * perm[q][i] + c];
            const int nb = cpose_p3p(Xp, Fp, b);
            ck_assert_msg(nb == na, "instance %d order %d: %d poses vs %d", k, q, nb, na);
            for (int i = 0; i < na; ++i) {
                double te;
                const double e = best_match(b, nb, a[i].R, a[i].t, 250.0, &te);
                tu_worst_update(&wp, fmax(e, te));
                ck_assert_msg(e < 1e-10 && te < 1e-10, "instance %d order %d pose %d: %.3e / %.3e", k, q, i, e, te);
            }
        }
        {
            const double sc = 16777216.0; /* 2^24: exact */
            double Xs[9];
            for (int e = 0; e < 9; ++e)
                Xs[e] = X[e] * sc;
            const int nb = cpose_p3p(Xs, F, b);
            ck_assert_msg(nb == na, "instance %d scaled: %d poses vs %d", k, nb, na);
            for (int i = 0; i < na; ++i) {
                const double ts[3] = {a[i].t[0] * sc, a[i].t[1] * sc, a[i].t[2] * sc};
                double te;
                const double e = best_match(b, nb, a[i].R, ts, 250.0 * sc, &te);
                tu_worst_update(&ws, fmax(e, te));
                ck_assert_msg(e < 1e-10 && te < 1e-10, "instance %d scaled pose %d: %.3e / %.3e", k, i, e, te);
            }
        }
        {
            double Fb[9];
            for (int e = 0; e < 9; ++e)
                Fb[e] = F[e] * 1e150;
            const int nb = cpose_p3p(X, Fb, b);
            ck_assert_msg(nb == na, "instance %d bearings x 1e150: %d poses vs %d", k, nb, na);
            for (int i = 0; i < na; ++i) {
                double te;
                const double e = best_match(b, nb, a[i].R, a[i].t, 250.0, &te);
                tu_worst_update(&wb, fmax(e, te));
                ck_assert_msg(e < 1e-10 && te < 1e-10, "instance %d bearings x 1e150 pose %d: %.3e / %.3e", k, i, e, te);
            }
        }
    }
    printf("p3p fast vs general route: %d instances, %d poses, all 6 orders and both general-route variants agree\n", nt,
           total);
    tu_worst_report(&wp);
    tu_worst_report(&ws);
    tu_worst_report(&wb);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("p3p");
    TCase *tc = tcase_create("p3p");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_random_ground_truth);
    tcase_add_test(tc, test_random_perspective);
    tcase_add_test(tc, test_vs_gp3p);
    tcase_add_test(tc, test_near_degenerate);
    tcase_add_test(tc, test_far_vertex);
    tcase_add_test(tc, test_known_answer);
    tcase_add_test(tc, test_deterministic_and_scaling);
    tcase_add_test(tc, test_status);
    tcase_add_test(tc, test_validation_contract);
    tcase_add_test(tc, test_huge_coordinates);
    tcase_add_test(tc, test_random_bearings_vs_gp3p);
    tcase_add_test(tc, test_fast_vs_general_route);
    tcase_add_test(tc, test_tiny_coordinates);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
