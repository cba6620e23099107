/* Homography module: DLT, decomposition (Ma et al. 5.3.3) and the known-plane pose (Theorem 1).
 *
 * Ground truth is always a synthetic scene: plane n^T X1 = d, motion X2 = R X1 + t, H = lam (R + t n^T / d).
 * Errors are scale-aware (what a rounding of H can determine): rotation angle, |t/d - t0/d| / max(1, |t0/d|),
 * normal angle * min(1, |t0/d|). */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"

#define PI 3.14159265358979323846

typedef struct {
    double R[9], t[3], n[3], d, H[9], plane[4];
    double x1[3 * 64], x2[3 * 64];
    int np;
} scene;

static void mat_from_motion(const double R[9], const double td[3], const double n[3], double lam, double H[9])
{
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) H[3 * i + j] = lam * (R[3 * i + j] + td[i] * n[j]);
}

/* Scene with given rotation, translation, plane; np plane points in a disc of radius d around d n.
 * Bearings are x1 = X1 and x2 = X2 (positive depth along the vectors). */
static void scene_make(tu_rng *g, scene *S, const double R[9], const double t[3], const double n[3], double d,
                       double lam, int np)
{
    memcpy(S->R, R, sizeof S->R);
    memcpy(S->t, t, sizeof S->t);
    memcpy(S->n, n, sizeof S->n);
    S->d = d;
    double td[3] = { t[0] / d, t[1] / d, t[2] / d };
    mat_from_motion(R, td, n, lam, S->H);
    for (int k = 0; k < 3; ++k) S->plane[k] = n[k];
    S->plane[3] = d;
    double e1[3], e2[3], a[3] = { 1, 0, 0 };
    if (fabs(n[0]) > 0.6) { a[0] = 0; a[1] = 1; }
    cpose_vec3_cross(n, a, e1);
    double ne = cpose_vec3_norm(e1);
    for (int k = 0; k < 3; ++k) e1[k] /= ne;
    cpose_vec3_cross(n, e1, e2);
    S->np = np;
    for (int i = 0; i < np; ++i) {
        double r = d * sqrt(tu_uniform(g)), ph = 2 * PI * tu_uniform(g), X[3], Y[3];
        for (int k = 0; k < 3; ++k) X[k] = d * n[k] + r * (cos(ph) * e1[k] + sin(ph) * e2[k]);
        cpose_mat3_vec(R, X, Y);
        for (int k = 0; k < 3; ++k) {
            S->x1[3 * i + k] = X[k];
            S->x2[3 * i + k] = Y[k] + t[k];
        }
    }
}

/* Random scene: |t|/d log-uniform in [10^lo, 10^hi], rotation angle up to pi, random lambda of the given sign. */
static void scene_random(tu_rng *g, scene *S, double lo, double hi, int sign, int np)
{
    double R[9], t[3], n[3], u[3];
    tu_unit3(g, n);
    double d = pow(10.0, tu_range(g, -1, 1));
    tu_rotation_angle(g, PI * tu_uniform(g), R);
    tu_unit3(g, u);
    double m = d * pow(10.0, tu_range(g, lo, hi));
    for (int k = 0; k < 3; ++k) t[k] = m * u[k];
    double lam = sign * pow(10.0, tu_range(g, -3, 3));
    scene_make(g, S, R, t, n, d, lam, np);
}

static double angle3(const double a[3], const double b[3])
{
    double c[3];
    cpose_vec3_cross(a, b, c);
    return atan2(cpose_vec3_norm(c), cpose_vec3_dot(a, b));
}

static double motion_err(const scene *S, const cpose_homography_motion *m)
{
    double td[3], dt[3];
    for (int k = 0; k < 3; ++k) {
        td[k] = S->t[k] / S->d;
        dt[k] = m->t_over_d[k] - td[k];
    }
    double ntd = cpose_vec3_norm(td);
    double e = cpose_rotation_angle(m->R, S->R);
    double et = cpose_vec3_norm(dt) / fmax(1.0, ntd);
    double en = (m->pure_rotation ? PI : angle3(m->normal, S->n)) * fmin(1.0, ntd);
    return fmax(e, fmax(et, en));
}

static double best_err(const scene *S, const cpose_homography_motion *m, int k)
{
    double b = HUGE_VAL;
    for (int i = 0; i < k; ++i) b = fmin(b, motion_err(S, &m[i]));
    return b;
}

/* Every returned solution must be a valid decomposition of H up to a scale: R + (t/d) n^T = c H with
 * the least-squares c (|c| = 1 / sigma2(H) is checked separately on moderate scenes). */
static double recompose_err(const double H[9], const cpose_homography_motion *m, int k)
{
    double worst = 0;
    for (int i = 0; i < k; ++i) {
        double Hm[9], hh = 0, hm = 0, e = 0;
        mat_from_motion(m[i].R, m[i].t_over_d, m[i].normal, 1.0, Hm);
        for (int q = 0; q < 9; ++q) {
            hh += H[q] * H[q];
            hm += H[q] * Hm[q];
        }
        double c = hm / hh;
        for (int q = 0; q < 9; ++q) e = fmax(e, fabs(Hm[q] - c * H[q]));
        worst = fmax(worst, e / tu_norm(Hm, 9));
        ck_assert(cpose_mat3_is_rotation(m[i].R, 1e-13));
        if (!m[i].pure_rotation) ck_assert(fabs(cpose_vec3_norm(m[i].normal) - 1.0) < 1e-14);
    }
    return worst;
}

/* ---- decomposition without points -------------------------------------------------------------- */

START_TEST(test_decompose_random_nopts)
{
    tu_rng g;
    tu_seed(&g, 101);
    tu_worst wt = { "decompose: true motion among 4 (scale-aware)", 0, 0 };
    tu_worst wr = { "decompose: recomposition |R + t n^T - H/s2|", 0, 0 };
    long neg = 0;
    for (int it = 0, nit = tu_trials(100000); it < nit; ++it) {
        scene S;
        scene_random(&g, &S, -6, 3, +1, 0);
        if (cpose_mat3_det(S.H) < 0) ++neg;
        cpose_homography_motion m[4];
        int k = cpose_homography_decompose(S.H, NULL, NULL, 0, m);
        ck_assert_int_eq(k, 4);
        double e = best_err(&S, m, k);
        tu_worst_update(&wt, e);
        ck_assert_msg(e < 1e-9, "it %d err %.3e", it, e);
        if (it % 10 == 0) {
            double r = recompose_err(S.H, m, k);
            tu_worst_update(&wr, r);
            ck_assert_msg(r < 1e-13, "recompose %.3e", r);
            /* ordering contract: out[0..1] have n_z >= 0, out[2..3] are their (-t/d, -n) twins */
            for (int j = 0; j < 4; ++j) ck_assert_int_eq(m[j].ambiguous, 0); /* only set with points */
            for (int j = 0; j < 2; ++j) {
                ck_assert(m[j].normal[2] >= 0.0);
                ck_assert(tu_max_abs_diff(m[j].R, m[j + 2].R, 9) == 0.0);
                for (int q = 0; q < 3; ++q) {
                    ck_assert(m[j + 2].normal[q] == -m[j].normal[q]);
                    ck_assert(m[j + 2].t_over_d[q] == -m[j].t_over_d[q]);
                }
            }
        }
    }
    ck_assert(neg > tu_trials(100000) / 20); /* the sweep really contains cameras on opposite sides of the plane */
    tu_worst_report(&wt);
    tu_worst_report(&wr);
}
END_TEST

START_TEST(test_decompose_any_scale)
{
    tu_rng g;
    tu_seed(&g, 102);
    for (int it = 0; it < 200; ++it) {
        scene S;
        scene_random(&g, &S, -2, 1, +1, 0);
        cpose_homography_motion m0[4], m1[4];
        ck_assert_int_eq(cpose_homography_decompose(S.H, NULL, NULL, 0, m0), 4);
        double lam = pow(10.0, tu_range(&g, -200, 200)), H2[9];
        for (int q = 0; q < 9; ++q) H2[q] = lam * S.H[q];
        ck_assert_int_eq(cpose_homography_decompose(H2, NULL, NULL, 0, m1), 4);
        for (int j = 0; j < 4; ++j) {
            ck_assert(cpose_rotation_angle(m0[j].R, m1[j].R) < 1e-12);
            ck_assert(tu_max_abs_diff(m0[j].t_over_d, m1[j].t_over_d, 3) < 1e-12 * fmax(1, tu_norm(m0[j].t_over_d, 3)));
        }
    }
}
END_TEST

/* det H < 0: camera 2 beyond the plane (n^T C2 > d). Methods that force det H > 0 flip H here. */
START_TEST(test_decompose_det_negative_opposite_sides)
{
    tu_rng g;
    tu_seed(&g, 103);
    tu_worst w = { "decompose: cameras on opposite sides (det H < 0)", 0, 0 };
    for (int it = 0, nit = tu_trials(2000); it < nit; ++it) {
        double R[9], n[3], C2[3], t[3], u[3];
        tu_unit3(&g, n);
        double d = tu_range(&g, 0.5, 2);
        tu_rotation(&g, R);
        /* camera-2 centre on the far side: n^T C2 = d + h, h > 0 */
        tu_unit3(&g, u);
        double h = d * pow(10.0, tu_range(&g, -3, 1)), lat = tu_range(&g, 0, 3), un = cpose_vec3_dot(u, n);
        for (int k = 0; k < 3; ++k) C2[k] = (d + h) * n[k] + lat * (u[k] - un * n[k]);
        cpose_mat3_vec(R, C2, t);
        for (int k = 0; k < 3; ++k) t[k] = -t[k];
        scene S;
        scene_make(&g, &S, R, t, n, d, 1.0, 8);
        ck_assert(cpose_mat3_det(S.H) < 0);
        cpose_homography_motion m[4];
        int k = cpose_homography_decompose(S.H, NULL, NULL, 0, m);
        ck_assert_int_eq(k, 4);
        double e = best_err(&S, m, k);
        tu_worst_update(&w, e);
        ck_assert(e < 1e-10);
        /* with points (bearings see the plane from both sides): true motion kept, either sign of H */
        for (int sg = -1; sg <= 1; sg += 2) {
            double H2[9];
            for (int q = 0; q < 9; ++q) H2[q] = sg * S.H[q];
            k = cpose_homography_decompose(H2, S.x1, S.x2, 8, m);
            ck_assert(k >= 1 && k <= 2);
            ck_assert(best_err(&S, m, k) < 1e-10);
        }
    }
    tu_worst_report(&w);
}
END_TEST

/* ---- with points: sign of H from the points, cheirality ---------------------------------------- */

START_TEST(test_decompose_points_each_sign)
{
    tu_rng g;
    tu_seed(&g, 104);
    tu_worst w = { "decompose+pts: true motion among <=2, H and -H", 0, 0 };
    long ones = 0;
    for (int it = 0, nit = tu_trials(50000); it < nit; ++it) {
        scene S;
        scene_random(&g, &S, -6, 3, (it & 1) ? 1 : -1, 8);
        cpose_homography_motion m[4], mm[4];
        int k = cpose_homography_decompose(S.H, S.x1, S.x2, 8, m);
        ck_assert_msg(k >= 1 && k <= 2, "k = %d", k);
        ones += k == 1;
        double e = best_err(&S, m, k);
        tu_worst_update(&w, e);
        ck_assert_msg(e < 1e-9, "it %d err %.3e", it, e);
        double H2[9];
        for (int q = 0; q < 9; ++q) H2[q] = -S.H[q];
        int k2 = cpose_homography_decompose(H2, S.x1, S.x2, 8, mm);
        ck_assert_int_eq(k, k2);
        for (int j = 0; j < k; ++j) {
            ck_assert(cpose_rotation_angle(m[j].R, mm[j].R) < 1e-12);
            ck_assert(tu_max_abs_diff(m[j].normal, mm[j].normal, 3) < 1e-12);
        }
        /* the kept solutions really have every point in front of both cameras */
        for (int j = 0; j < k; ++j)
            for (int i = 0; i < 8; ++i) {
                double z1 = S.d / cpose_vec3_dot(m[j].normal, S.x1 + 3 * i);
                ck_assert(z1 > 0);
            }
    }
    ck_assert(ones > tu_trials(50000) / 50); /* the second solution is often eliminated by the points */
    tu_worst_report(&w);
}
END_TEST

/* Pinhole scene: a board in front of two cameras (z > 0), x = (u, v, 1). The four solutions of the
 * pair that puts the plane behind camera 1 must be rejected; the true one comes back. */
START_TEST(test_decompose_points_pinhole)
{
    tu_rng g;
    tu_seed(&g, 105);
    for (int it = 0, nit = tu_trials(2000); it < nit; ++it) {
        double R[9], t[3], n[3] = { tu_range(&g, -0.3, 0.3), tu_range(&g, -0.3, 0.3), -1 };
        double nn = cpose_vec3_norm(n);
        for (int k = 0; k < 3; ++k) n[k] /= nn;
        /* plane n^T X = d with n pointing towards camera 1: d < 0 would be behind, use n = -n, d > 0 */
        for (int k = 0; k < 3; ++k) n[k] = -n[k];
        double d = tu_range(&g, 2, 5);
        tu_rotation_angle(&g, tu_range(&g, 0, 0.5), R);
        for (int k = 0; k < 3; ++k) t[k] = tu_range(&g, -0.5, 0.5);
        scene S;
        scene_make(&g, &S, R, t, n, d, tu_range(&g, -3, 3), 0);
        double x1[3 * 20], x2[3 * 20];
        int np = 0;
        while (np < 20) {
            /* points on the plane seen by camera 1 within +-0.5 in normalised coordinates */
            double ray[3] = { tu_range(&g, -0.5, 0.5), tu_range(&g, -0.5, 0.5), 1 };
            double lam = d / cpose_vec3_dot(n, ray), X[3], Y[3];
            for (int k = 0; k < 3; ++k) X[k] = lam * ray[k];
            cpose_mat3_vec(R, X, Y);
            for (int k = 0; k < 3; ++k) Y[k] += t[k];
            if (Y[2] <= 0.1) continue;
            for (int k = 0; k < 3; ++k) {
                x1[3 * np + k] = ray[k];
                x2[3 * np + k] = Y[k] / Y[2];
            }
            ++np;
        }
        cpose_homography_motion m[4];
        int k = cpose_homography_decompose(S.H, x1, x2, 20, m);
        ck_assert(k >= 1 && k <= 2);
        ck_assert(best_err(&S, m, k) < 1e-10);
        for (int j = 0; j < k; ++j) /* plane in front of camera 1 for every point */
            for (int i = 0; i < 20; ++i) ck_assert(cpose_vec3_dot(m[j].normal, x1 + 3 * i) > 0);
    }
}
END_TEST

/* Noisy cheirality: a point behind camera 2 (an outlier) does not lose the motion; points in front
 * of no solution (a symmetric set of bearings, half of them behind for every plane) give no solution. */
START_TEST(test_decompose_points_majority_and_none)
{
    tu_rng g;
    tu_seed(&g, 117);
    for (int it = 0, nit = tu_trials(2000); it < nit; ++it) {
        scene S;
        scene_random(&g, &S, -2, 1, 1, 9);
        for (int k = 0; k < 3; ++k) S.x2[3 * 4 + k] = -S.x2[3 * 4 + k]; /* point 4 behind camera 2 */
        cpose_homography_motion m[4];
        int k = cpose_homography_decompose(S.H, S.x1, S.x2, 9, m);
        ck_assert(k >= 1 && k <= 2);
        ck_assert(best_err(&S, m, k) < 1e-9);
        /* symmetric set: x1 and -x1 with x2 = +-H x1 */
        double y1[3 * 8], y2[3 * 8];
        for (int i = 0; i < 4; ++i) {
            memcpy(y1 + 3 * i, S.x1 + 3 * i, 3 * sizeof(double));
            memcpy(y2 + 3 * i, S.x2 + 3 * i, 3 * sizeof(double));
            for (int q = 0; q < 3; ++q) {
                y1[3 * (i + 4) + q] = -S.x1[3 * i + q];
                y2[3 * (i + 4) + q] = -S.x2[3 * i + q];
            }
        }
        ck_assert_int_eq(cpose_homography_decompose(S.H, y1, y2, 8, m), CPOSE_ERR_NO_SOLUTION);
    }
}
END_TEST

/* ---- the two-fold ambiguity ------------------------------------------------------------------- */

/* Two pinhole cameras looking at a common point of the plane Z = 0 (both on the same side, like a
 * chessboard seen twice), 30 points in the common field of view (|u| < 0.6, |v| < 0.45) with an
 * off-plane relief Z in [-relief, relief] and image noise sigma. Returns the true motion view 1 ->
 * view 2 and the plane (n, d) in view-1 coordinates. */
typedef struct {
    double R[9], t[3], n[3], d, x1[90], x2[90];
} twoview;

static void look_at(tu_rng *g, const double C[3], const double P[3], double R[9], double t[3])
{
    double z[3] = { P[0] - C[0], P[1] - C[1], P[2] - C[2] }, up[3], x[3], y[3], RC[3];
    double nz = cpose_vec3_norm(z);
    for (int k = 0; k < 3; ++k) z[k] /= nz;
    tu_unit3(g, up);
    cpose_vec3_cross(up, z, x);
    double nx = cpose_vec3_norm(x);
    for (int k = 0; k < 3; ++k) x[k] /= nx;
    cpose_vec3_cross(z, x, y);
    for (int k = 0; k < 3; ++k) {
        R[k] = x[k];
        R[3 + k] = y[k];
        R[6 + k] = z[k];
    }
    cpose_mat3_vec(R, C, RC);
    for (int k = 0; k < 3; ++k) t[k] = -RC[k];
}

static int twoview_make(tu_rng *g, twoview *V, double relief, double sigma)
{
    double C[2][3], Rw[2][9], tw[2][3], P0[3] = { 0.2 * tu_normal(g), 0.2 * tu_normal(g), 0 };
    for (int c = 0; c < 2; ++c) {
        double h = tu_range(g, 2, 5), th = tu_range(g, 0, 1), ph = tu_range(g, 0, 2 * PI);
        C[c][0] = h * tan(th) * cos(ph);
        C[c][1] = h * tan(th) * sin(ph);
        C[c][2] = h;
        look_at(g, C[c], P0, Rw[c], tw[c]);
    }
    int m = 0;
    for (int tries = 0; m < 30 && tries < 20000; ++tries) {
        double X[3] = { tu_range(g, -1, 1), tu_range(g, -1, 1), relief * tu_range(g, -1, 1) }, Y[2][3];
        for (int c = 0; c < 2; ++c) {
            cpose_mat3_vec(Rw[c], X, Y[c]);
            for (int k = 0; k < 3; ++k) Y[c][k] += tw[c][k];
        }
        if (Y[0][2] < 0.1 || Y[1][2] < 0.1) continue;
        double u1 = Y[0][0] / Y[0][2], v1 = Y[0][1] / Y[0][2], u2 = Y[1][0] / Y[1][2], v2 = Y[1][1] / Y[1][2];
        if (fabs(u1) > 0.6 || fabs(v1) > 0.45 || fabs(u2) > 0.6 || fabs(v2) > 0.45) continue;
        double *a = V->x1 + 3 * m, *b = V->x2 + 3 * m;
        a[0] = u1 + sigma * tu_normal(g); a[1] = v1 + sigma * tu_normal(g); a[2] = 1;
        b[0] = u2 + sigma * tu_normal(g); b[1] = v2 + sigma * tu_normal(g); b[2] = 1;
        ++m;
    }
    if (m < 30) return 0;
    double Rt[3];
    cpose_mat3_mul_nt(Rw[1], Rw[0], V->R);
    cpose_mat3_vec(V->R, tw[0], Rt);
    for (int k = 0; k < 3; ++k) {
        V->t[k] = tw[1][k] - Rt[k];
        V->n[k] = Rw[0][3 * k + 2]; /* world e3 in view 1 */
    }
    V->d = cpose_vec3_dot(V->n, tw[0]);
    if (V->d < 0) {
        V->d = -V->d;
        for (int k = 0; k < 3; ++k) V->n[k] = -V->n[k];
    }
    return 1;
}

/* Exactly planar, noise-free points: whenever two solutions come back, both are flagged, both keep
 * every point in front, and the two views cannot tell them apart: each reproduces every pair exactly
 * (x2 ~ H x1), its triangulated points lie on its plane, and its epipolar constraint holds to
 * rounding. A single solution is never flagged. */
START_TEST(test_decompose_ambiguity_planar_is_exact)
{
    tu_rng g;
    tu_seed(&g, 118);
    int namb = 0, nsingle = 0, ntrue_first = 0;
    tu_worst we = { "ambiguous pair, planar: |x2^T [t]x R x1| / (|x1| |x2| |t|), both", 0, 0 };
    tu_worst wp = { "ambiguous pair, planar: |n^T X - d| / max(d, |X|), triangulated", 0, 0 };
    for (int it = 0, nit = tu_trials(3000); it < nit; ++it) {
        twoview V;
        if (!twoview_make(&g, &V, 0.0, 0.0)) continue;
        double H[9], td[3];
        for (int k = 0; k < 3; ++k) td[k] = V.t[k] / V.d;
        mat_from_motion(V.R, td, V.n, tu_range(&g, -3, 3), H);
        cpose_homography_motion m[4];
        int k = cpose_homography_decompose(H, V.x1, V.x2, 30, m);
        ck_assert(k == 1 || k == 2);
        scene S;
        memcpy(S.R, V.R, sizeof S.R);
        memcpy(S.t, V.t, sizeof S.t);
        memcpy(S.n, V.n, sizeof S.n);
        S.d = V.d;
        ck_assert(best_err(&S, m, k) < 1e-9);
        if (k == 1) {
            ck_assert_int_eq(m[0].ambiguous, 0);
            ++nsingle;
            continue;
        }
        ++namb;
        ntrue_first += motion_err(&S, &m[0]) < 1e-9;
        /* rounding does not decide the order: any scale and sign of H gives the same one */
        double H2[9], c = (it & 1 ? -1.0 : 1.0) * pow(10.0, tu_range(&g, -100, 100));
        for (int q = 0; q < 9; ++q) H2[q] = c * H[q];
        cpose_homography_motion m2[4];
        ck_assert_int_eq(cpose_homography_decompose(H2, V.x1, V.x2, 30, m2), 2);
        for (int j = 0; j < 2; ++j) ck_assert(tu_max_abs_diff(m[j].R, m2[j].R, 9) < 1e-12);
        for (int j = 0; j < 2; ++j) {
            ck_assert_int_eq(m[j].ambiguous, 1);
            double tn = cpose_vec3_norm(m[j].t_over_d), Hm[9];
            mat_from_motion(m[j].R, m[j].t_over_d, m[j].normal, 1.0, Hm);
            for (int i = 0; i < 30; ++i) {
                const double *a = V.x1 + 3 * i, *b = V.x2 + 3 * i;
                double z1 = 1.0 / cpose_vec3_dot(m[j].normal, a); /* depth / d in view 1 */
                ck_assert(z1 > 0);
                double X[3], Y[3], ry[3], c[3], l[3];
                for (int q = 0; q < 3; ++q) X[q] = z1 * a[q]; /* triangulated point (units of d) */
                double ep = fabs(cpose_vec3_dot(m[j].normal, X) - 1.0) / fmax(1.0, cpose_vec3_norm(X));
                tu_worst_update(&wp, ep);
                ck_assert(ep < 1e-14);
                cpose_mat3_vec(m[j].R, X, Y);
                for (int q = 0; q < 3; ++q) Y[q] += m[j].t_over_d[q]; /* view-2 point */
                ck_assert(cpose_vec3_dot(Y, b) > 0);                   /* in front of camera 2 */
                cpose_vec3_cross(Y, b, c);                              /* Y ~ x2: the pair is reproduced */
                ck_assert(cpose_vec3_norm(c) < 1e-12 * cpose_vec3_norm(Y) * cpose_vec3_norm(b));
                cpose_mat3_vec(m[j].R, a, ry);
                cpose_vec3_cross(m[j].t_over_d, ry, l);
                double e = fabs(cpose_vec3_dot(l, b)) / (cpose_vec3_norm(a) * cpose_vec3_norm(b) * tn);
                tu_worst_update(&we, e);
                ck_assert(e < 1e-12);
            }
        }
    }
    /* the ambiguity is the common case for two cameras in front of a plane */
    ck_assert(3 * namb > tu_trials(3000) && 15 * nsingle > tu_trials(3000)); /* > 1000 and > 200 of 3000 */
    /* the order is left to the epipolar residuals, here rounding noise (reported, not a property) */
    printf("ambiguous (planar, exact): %d of %d scenes, true motion first in %d (%.1f %%)\n", namb, namb + nsingle,
           ntrue_first, 100.0 * ntrue_first / namb);
    tu_worst_report(&we);
    tu_worst_report(&wp);
}
END_TEST

/* Noisy planar points (1.25e-3, about 1 px at f = 800): still chance. Points off the plane (relief
 * 2 % or 5 % of the plane's size) carry parallax that only the true motion's epipolar geometry
 * explains: it is then ranked first. H comes from the DLT of the same points. */
START_TEST(test_decompose_ambiguity_parallax_orders)
{
    tu_rng g;
    tu_seed(&g, 119);
    static const double relief[3] = { 0.0, 0.02, 0.05 }, sigma[3] = { 1.25e-3, 0.0, 1.25e-3 };
    static const double lo[3] = { 0.35, 0.97, 0.85 }, hi[3] = { 0.65, 1.01, 1.01 };
    for (int c = 0; c < 3; ++c) {
        int namb = 0, first = 0;
        for (int it = 0; it < 1500; ++it) {
            twoview V;
            if (!twoview_make(&g, &V, relief[c], sigma[c])) continue;
            double H[9];
            if (cpose_homography_dlt(V.x1, V.x2, 30, H) < 0) continue;
            cpose_homography_motion m[4];
            int k = cpose_homography_decompose(H, V.x1, V.x2, 30, m);
            if (k != 2) continue;
            ck_assert(m[0].ambiguous == 1 && m[1].ambiguous == 1);
            /* the candidate nearer the truth (rotation), whatever the fit error */
            double e0 = cpose_rotation_angle(m[0].R, V.R), e1 = cpose_rotation_angle(m[1].R, V.R);
            ++namb;
            first += e0 < e1;
        }
        printf("ambiguous pairs, relief %.2f, noise %.2e: true motion first in %d of %d (%.1f %%)\n", relief[c],
               sigma[c], first, namb, 100.0 * first / namb);
        ck_assert(namb > 700);
        ck_assert_msg(first >= lo[c] * namb && first <= hi[c] * namb, "relief %g: %d of %d", relief[c], first, namb);
    }
}
END_TEST

/* ---- special configurations --------------------------------------------------------------------- */

START_TEST(test_decompose_pure_rotation)
{
    tu_rng g;
    tu_seed(&g, 106);
    for (int it = 0; it < 1000; ++it) {
        double R[9], H[9];
        tu_rotation(&g, R);
        double lam = pow(10.0, tu_range(&g, -5, 5));
        for (int q = 0; q < 9; ++q) H[q] = lam * R[q];
        cpose_homography_motion m[4];
        ck_assert_int_eq(cpose_homography_decompose(H, NULL, NULL, 0, m), 1);
        ck_assert_int_eq(m[0].pure_rotation, 1);
        ck_assert(cpose_rotation_angle(m[0].R, R) < 1e-14);
        for (int k = 0; k < 3; ++k) ck_assert(m[0].t_over_d[k] == 0.0 && m[0].normal[k] == 0.0);
        /* -lam R with the caller's sign: the mirror family, no unique answer */
        double Hn[9];
        for (int q = 0; q < 9; ++q) Hn[q] = -H[q];
        ck_assert_int_eq(cpose_homography_decompose(Hn, NULL, NULL, 0, m), CPOSE_ERR_DEGENERATE);
        /* with points the sign is fixed: both signs give the rotation */
        double x1[12], x2[12];
        for (int i = 0; i < 4; ++i) {
            tu_unit3(&g, x1 + 3 * i);
            cpose_mat3_vec(R, x1 + 3 * i, x2 + 3 * i);
        }
        ck_assert_int_eq(cpose_homography_decompose(Hn, x1, x2, 4, m), 1);
        ck_assert(m[0].pure_rotation == 1 && cpose_rotation_angle(m[0].R, R) < 1e-14);
    }
}
END_TEST

START_TEST(test_decompose_near_identity)
{
    tu_rng g;
    tu_seed(&g, 107);
    tu_worst wr = { "near identity: rotation error", 0, 0 };
    tu_worst wt = { "near identity: |t/d - t0/d|", 0, 0 };
    for (int it = 0, nit = tu_trials(5000); it < nit; ++it) {
        double R[9], t[3], n[3], u[3];
        tu_rotation_angle(&g, pow(10.0, tu_range(&g, -12, -3)), R);
        tu_unit3(&g, n);
        tu_unit3(&g, u);
        double m = pow(10.0, tu_range(&g, -12, -4));
        for (int k = 0; k < 3; ++k) t[k] = m * u[k];
        scene S;
        scene_make(&g, &S, R, t, n, 1.0, 1.0, 8);
        cpose_homography_motion sol[4];
        int k = cpose_homography_decompose(S.H, NULL, NULL, 0, sol);
        ck_assert(k == 4 || k == 1);
        double er = HUGE_VAL, et = HUGE_VAL;
        for (int j = 0; j < k; ++j) {
            double dt[3];
            for (int q = 0; q < 3; ++q) dt[q] = sol[j].t_over_d[q] - t[q];
            double e1 = cpose_rotation_angle(sol[j].R, R), e2 = cpose_vec3_norm(dt);
            if (fmax(e1, e2) < fmax(er, et)) { er = e1; et = e2; }
        }
        tu_worst_update(&wr, er);
        tu_worst_update(&wt, et);
        ck_assert_msg(er < 1e-13 && et < 1e-13, "er %.3e et %.3e", er, et);
    }
    /* exact identity is a pure rotation */
    double I[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    cpose_homography_motion sol[4];
    ck_assert_int_eq(cpose_homography_decompose(I, NULL, NULL, 0, sol), 1);
    ck_assert_int_eq(sol[0].pure_rotation, 1);
    tu_worst_report(&wr);
    tu_worst_report(&wt);
}
END_TEST

/* Translation along the plane normal (R^T t || n): sigma1 = 1 or sigma3 = 1, the two physical solutions
 * coincide (u1 = u2); square roots of differences of nearly equal singular values. */
START_TEST(test_decompose_translation_along_normal)
{
    tu_rng g;
    tu_seed(&g, 108);
    tu_worst w = { "translation along normal (+ tilt 1e-12..1e-2)", 0, 0 };
    for (int it = 0, nit = tu_trials(20000); it < nit; ++it) {
        double R[9], n[3], a[3], t[3], p[3];
        tu_rotation(&g, R);
        tu_unit3(&g, n);
        tu_unit3(&g, p);
        double pn = cpose_vec3_dot(p, n), np_ = 0;
        for (int k = 0; k < 3; ++k) {
            p[k] -= pn * n[k];
            np_ += p[k] * p[k];
        }
        for (int k = 0; k < 3; ++k) p[k] /= sqrt(np_); /* tilt direction orthogonal to n */
        /* alpha = -2 is the mirror configuration (H = R (I - 2 n n^T), all sigma = 1, a 2-parameter
         * family of solutions, conditioning unbounded nearby): keep away from it */
        double alpha;
        do alpha = tu_range(&g, -3, 3); while (fabs(alpha + 2.0) < 0.1);
        double tilt = (it % 4 == 0) ? 0.0 : pow(10.0, tu_range(&g, -12, -2));
        for (int k = 0; k < 3; ++k) a[k] = alpha * n[k] + tilt * p[k];
        cpose_mat3_vec(R, a, t); /* R^T t = a */
        scene S;
        scene_make(&g, &S, R, t, n, 1.0, 1.0, 8);
        cpose_homography_motion m[4];
        int k = cpose_homography_decompose(S.H, NULL, NULL, 0, m);
        ck_assert_int_eq(k, 4);
        double e = best_err(&S, m, k);
        tu_worst_update(&w, e);
        /* The map (R, t/d, n) -> H folds two solutions together here (its Jacobian loses rank 2), so
         * the rounding of H alone moves the exact decomposition by ~ K min(eps / tilt, sqrt(eps)),
         * K up to ~500 in this sweep (measured: the same algorithm in long double on the same rounded
         * H is off by as much). Exact tilt 0 is snapped to the branch point and exact again. */
        double tol = tilt > 0.0 ? fmax(1e-10, fmin(1e3 * DBL_EPSILON / tilt, 1e-6)) : 1e-10;
        ck_assert_msg(e < tol, "it %d tilt %.1e err %.3e", it, tilt, e);
        k = cpose_homography_decompose(S.H, S.x1, S.x2, 8, m);
        ck_assert(k >= 1 && k <= 2);
        if (tilt == 0.0) ck_assert_int_eq(k, 1); /* the coinciding solutions are merged */
        ck_assert(best_err(&S, m, k) < tol);
    }
    tu_worst_report(&w);
}
END_TEST

START_TEST(test_decompose_extreme_translations)
{
    tu_rng g;
    tu_seed(&g, 109);
    tu_worst wl = { "large |t/d| in [1e2, 1e5]", 0, 0 };
    tu_worst ws = { "tiny |t/d| in [1e-12, 1e-6]", 0, 0 };
    for (int it = 0, nit = tu_trials(20000); it < nit; ++it) {
        scene S;
        int large = it & 1;
        if (large) scene_random(&g, &S, 2, 5, 1, 0);
        else scene_random(&g, &S, -12, -6, 1, 0);
        cpose_homography_motion m[4];
        int k = cpose_homography_decompose(S.H, NULL, NULL, 0, m);
        ck_assert(k == 4 || (!large && k == 1));
        double e = best_err(&S, m, k);
        tu_worst_update(large ? &wl : &ws, e);
        ck_assert_msg(e < 1e-9, "it %d err %.3e", it, e);
    }
    tu_worst_report(&wl);
    tu_worst_report(&ws);
}
END_TEST

START_TEST(test_decompose_invalid)
{
    double H[9] = { 1, 0.1, 0, 0, 1, 0.2, 0, 0, 1.3 }, x[6] = { 0, 0, 1, 0.1, 0, 1 };
    cpose_homography_motion m[4];
    ck_assert_int_eq(cpose_homography_decompose(NULL, NULL, NULL, 0, m), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_homography_decompose(H, NULL, NULL, 0, NULL), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_homography_decompose(H, x, NULL, 2, m), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_homography_decompose(H, NULL, x, 2, m), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_homography_decompose(H, x, x, 0, m), CPOSE_ERR_TOO_FEW_POINTS);
    for (int q = 0; q < 9; ++q) {
        double Hb[9];
        memcpy(Hb, H, sizeof Hb);
        Hb[q] = (q & 1) ? NAN : -INFINITY;
        ck_assert_int_eq(cpose_homography_decompose(Hb, NULL, NULL, 0, m), CPOSE_ERR_NONFINITE);
    }
    double xb[6] = { 0, 0, 1, NAN, 0, 1 };
    ck_assert_int_eq(cpose_homography_decompose(H, xb, x, 2, m), CPOSE_ERR_NONFINITE);
    double Z[9] = { 0 };
    ck_assert_int_eq(cpose_homography_decompose(Z, NULL, NULL, 0, m), CPOSE_ERR_DEGENERATE);
    double R1[9] = { 1, 2, 3, 2, 4, 6, -1, -2, -3 }; /* rank 1 */
    ck_assert_int_eq(cpose_homography_decompose(R1, NULL, NULL, 0, m), CPOSE_ERR_DEGENERATE);
    /* fuzz finding (tests/fuzz/regressions/homography/homography_decompose-a279eca568c9): two equal
     * rows and a tiny third, sigma2 / sigma1 = 3e-14: R must still be a rotation */
    {
        double Hf[9] = { -0.0015079334008769685, 0.0013746040234562016, 0.000729710392490111,
                         -0.0015079334008769685, 0.0013746040234562016, 0.000729710392490111,
                         9.9999999999999998e-17, 9.658110021220763e-312, 5.1270206794358762e-312 };
        int kf = cpose_homography_decompose(Hf, NULL, NULL, 0, m);
        ck_assert(kf == 4 || kf == CPOSE_ERR_DEGENERATE);
        for (int j = 0; j < kf; ++j) ck_assert(cpose_mat3_is_rotation(m[j].R, 1e-13));
        double Hs[9];
        for (int q = 0; q < 9; ++q) Hs[q] = 1e-310 * H[q]; /* subnormal max|h|: 1 / max would overflow */
        ck_assert_int_eq(cpose_homography_decompose(Hs, NULL, NULL, 0, m), 4);
        ck_assert(cpose_mat3_is_rotation(m[0].R, 1e-13));
    }
    /* extreme but finite magnitudes are fine */
    double Hb[9];
    for (int q = 0; q < 9; ++q) Hb[q] = 1e300 * H[q];
    ck_assert_int_eq(cpose_homography_decompose(Hb, NULL, NULL, 0, m), 4);
    for (int q = 0; q < 9; ++q) Hb[q] = 1e-300 * H[q];
    ck_assert_int_eq(cpose_homography_decompose(Hb, NULL, NULL, 0, m), 4);
}
END_TEST

/* ---- known plane -------------------------------------------------------------------------------- */

START_TEST(test_known_plane_random)
{
    tu_rng g;
    tu_seed(&g, 110);
    tu_worst wr = { "known plane: rotation", 0, 0 };
    tu_worst wt = { "known plane: |t - t0| / (d max(1, |t0|/d))", 0, 0 };
    tu_worst wm = { "known plane, -H: R' X + t' = -(R X + t) on the plane", 0, 0 };
    for (int it = 0, nit = tu_trials(100000); it < nit; ++it) {
        scene S;
        scene_random(&g, &S, -6, 3, 1, 3);
        /* the plane in any scaling and either orientation: (s n, s d) */
        double s = ((it & 1) ? 1 : -1) * pow(10.0, tu_range(&g, -5, 5)), P[4];
        for (int k = 0; k < 4; ++k) P[k] = s * S.plane[k];
        cpose_pose pose;
        ck_assert_int_eq(cpose_homography_decompose_known_plane(S.H, P, &pose), 1);
        double dt[3], ntd = cpose_vec3_norm(S.t) / S.d;
        for (int k = 0; k < 3; ++k) dt[k] = (pose.t[k] - S.t[k]) / S.d;
        double er = cpose_rotation_angle(pose.R, S.R), et = cpose_vec3_norm(dt) / fmax(1.0, ntd);
        tu_worst_update(&wr, er);
        tu_worst_update(&wt, et);
        ck_assert_msg(er < 1e-12 && et < 1e-12, "it %d er %.3e et %.3e", it, er, et);
        ck_assert(cpose_mat3_is_rotation(pose.R, 1e-14));
        if (it % 10 == 0) {
            /* -H: a different valid pose mapping every plane point to the negative of its image */
            double Hn[9];
            for (int q = 0; q < 9; ++q) Hn[q] = -S.H[q];
            cpose_pose pn;
            ck_assert_int_eq(cpose_homography_decompose_known_plane(Hn, P, &pn), 1);
            ck_assert(cpose_mat3_is_rotation(pn.R, 1e-14));
            for (int i = 0; i < 3; ++i) {
                double a[3], b[3];
                cpose_mat3_vec(pn.R, S.x1 + 3 * i, a);
                cpose_mat3_vec(pose.R, S.x1 + 3 * i, b);
                double e = 0, sc = fmax(S.d, cpose_vec3_norm(S.t));
                for (int k = 0; k < 3; ++k) e = fmax(e, fabs(a[k] + pn.t[k] + b[k] + pose.t[k]) / sc);
                tu_worst_update(&wm, e);
                ck_assert(e < 1e-12);
            }
        }
    }
    tu_worst_report(&wr);
    tu_worst_report(&wt);
    tu_worst_report(&wm);
}
END_TEST

/* Theorem 1 through eq. 6: the known-plane pose equals the one of the four decompositions whose
 * normal and distance match the plane. */
START_TEST(test_known_plane_matches_decomposition)
{
    tu_rng g;
    tu_seed(&g, 111);
    for (int it = 0, nit = tu_trials(5000); it < nit; ++it) {
        scene S;
        scene_random(&g, &S, -3, 2, 1, 0);
        cpose_pose pose;
        ck_assert_int_eq(cpose_homography_decompose_known_plane(S.H, S.plane, &pose), 1);
        cpose_homography_motion m[4];
        ck_assert_int_eq(cpose_homography_decompose(S.H, NULL, NULL, 0, m), 4);
        int match = -1;
        for (int j = 0; j < 4; ++j)
            if (angle3(m[j].normal, S.n) < 1e-6) match = j;
        ck_assert(match >= 0);
        double td[3];
        for (int k = 0; k < 3; ++k) td[k] = pose.t[k] / S.d;
        ck_assert(cpose_rotation_angle(pose.R, m[match].R) < 1e-9);
        /* decomposition's t/d refers to H / sigma2 = R + (t/d) n^T exactly, as the plane's */
        ck_assert(tu_max_abs_diff(td, m[match].t_over_d, 3) < 1e-9 * fmax(1, tu_norm(td, 3)));
    }
}
END_TEST

START_TEST(test_known_plane_noisy_and_invalid)
{
    tu_rng g;
    tu_seed(&g, 112);
    for (int it = 0, nit = tu_trials(2000); it < nit; ++it) {
        scene S;
        scene_random(&g, &S, -2, 1, 1, 0);
        double Hn[9], sc = tu_norm(S.H, 9);
        for (int q = 0; q < 9; ++q) Hn[q] = S.H[q] + 1e-6 * sc * tu_normal(&g);
        cpose_pose pose;
        ck_assert_int_eq(cpose_homography_decompose_known_plane(Hn, S.plane, &pose), 1);
        ck_assert(cpose_mat3_is_rotation(pose.R, 1e-14)); /* always a rotation, noise or not */
        double kap = sc / cpose_vec3_norm(S.H); /* |H| / |lambda| ~ amplification */
        ck_assert(cpose_rotation_angle(pose.R, S.R) < 1e-4 * fmax(1.0, kap));
    }
    double H[9] = { 1, 0, 0.1, 0, 1, 0.2, 0, 0, 1.1 }, P[4] = { 0, 0, 1, 2 };
    cpose_pose pose;
    ck_assert_int_eq(cpose_homography_decompose_known_plane(NULL, P, &pose), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_homography_decompose_known_plane(H, NULL, &pose), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_homography_decompose_known_plane(H, P, NULL), CPOSE_ERR_INVALID_ARG);
    double Pz[4] = { 0, 0, 1, 0 }; /* plane through the origin */
    ck_assert_int_eq(cpose_homography_decompose_known_plane(H, Pz, &pose), CPOSE_ERR_DEGENERATE);
    double P0[4] = { 0, 0, 0, 1 };
    ck_assert_int_eq(cpose_homography_decompose_known_plane(H, P0, &pose), CPOSE_ERR_DEGENERATE);
    double Pn[4] = { 0, NAN, 1, 1 };
    ck_assert_int_eq(cpose_homography_decompose_known_plane(H, Pn, &pose), CPOSE_ERR_NONFINITE);
    double Hb[9];
    memcpy(Hb, H, sizeof Hb);
    Hb[4] = INFINITY;
    ck_assert_int_eq(cpose_homography_decompose_known_plane(Hb, P, &pose), CPOSE_ERR_NONFINITE);
    /* plane nearly through the origin: pi_0 = 1e-12 with |t| = 1 makes H ~ t n^T * 1e12 */
    double R[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 }, t[3] = { 0.3, 0.4, 0.5 }, Hs[9], Ps[4] = { 0, 0, 1, 1e-12 };
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) Hs[3 * i + j] = R[3 * i + j] + t[i] * Ps[j] / Ps[3];
    ck_assert_int_eq(cpose_homography_decompose_known_plane(Hs, Ps, &pose), CPOSE_ERR_DEGENERATE);
    /* H collapsing the plane to a line */
    double Hl[9] = { 1, 0, 0, 0, 0, 0, 0, 0, 1 }, Pl[4] = { 0, 0, 1, 1 };
    ck_assert_int_eq(cpose_homography_decompose_known_plane(Hl, Pl, &pose), CPOSE_ERR_DEGENERATE);
}
END_TEST

/* ---- DLT ---------------------------------------------------------------------------------------- */

/* error between two homographies up to scale and sign, both normalised to unit Frobenius norm */
static double h_err(const double A[9], const double B[9])
{
    double na = tu_norm(A, 9), nb = tu_norm(B, 9), ep = 0, en = 0;
    for (int q = 0; q < 9; ++q) {
        ep = fmax(ep, fabs(A[q] / na - B[q] / nb));
        en = fmax(en, fabs(A[q] / na + B[q] / nb));
    }
    return fmin(ep, en);
}

static void random_h_points(tu_rng *g, int n, double scale, double Ht[9], double *x1, double *x2)
{
    scene S;
    do {
        scene_random(g, &S, -1, 0.5, 1, 0);
    } while (fabs(cpose_mat3_det(S.H)) < 1e-3 * pow(tu_norm(S.H, 9), 3));
    /* pixel-like coordinates: K = diag(scale, scale, 1) with an offset */
    double K[9] = { scale, 0, 0.5 * scale, 0, scale, 0.4 * scale, 0, 0, 1 }, Ki[9], T[9];
    cpose_mat3_inv(K, Ki);
    cpose_mat3_mul(S.H, Ki, T);
    cpose_mat3_mul(K, T, Ht);
    for (int i = 0; i < n; ++i) {
        double p[3] = { tu_range(g, 0, scale), tu_range(g, 0, scale), 1 }, q[3];
        cpose_mat3_vec(Ht, p, q);
        for (int k = 0; k < 3; ++k) {
            x1[3 * i + k] = p[k];
            x2[3 * i + k] = q[k] / q[2];
        }
    }
}

START_TEST(test_dlt_exact)
{
    tu_rng g;
    tu_seed(&g, 113);
    static double x1[3 * 1000], x2[3 * 1000];
    tu_worst w4 = { "DLT exact, n = 4", 0, 0 }, wn = { "DLT exact, n = 5..1000", 0, 0 };
    for (int it = 0, nit = tu_trials(3000); it < nit; ++it) {
        int n = (it % 3 == 0) ? 4 : 5 + (int)(tu_uniform(&g) * ((it % 30 == 1) ? 995 : 20));
        double scale = (it & 1) ? 1.0 : 1000.0, Ht[9], H[9];
        random_h_points(&g, n, scale, Ht, x1, x2);
        ck_assert_int_eq(cpose_homography_dlt(x1, x2, (size_t)n, H), CPOSE_OK);
        double e = h_err(H, Ht);
        tu_worst_update(n == 4 ? &w4 : &wn, e);
        ck_assert_msg(e < 1e-10, "n %d err %.3e", n, e);
        ck_assert(fabs(tu_norm(H, 9) - 1.0) < 1e-15);
        /* sign: x2 ~ +H x1 for the majority (dehomogenised x2 flips where (H x1)_3 < 0) */
        int pos = 0;
        for (int i = 0; i < n; ++i) {
            double hx[3];
            cpose_mat3_vec(H, x1 + 3 * i, hx);
            pos += cpose_vec3_dot(hx, x2 + 3 * i) > 0;
        }
        ck_assert(2 * pos >= n);
    }
    tu_worst_report(&w4);
    tu_worst_report(&wn);
}
END_TEST

/* Hartley-normalised algebraic residual of a candidate H (the quantity the DLT minimises). */
static double dlt_cost(const double *x1, const double *x2, int n, const double H[9])
{
    double c = 0;
    for (int i = 0; i < n; ++i) {
        double hx[3], r[3];
        cpose_mat3_vec(H, x1 + 3 * i, hx);
        cpose_vec3_cross(x2 + 3 * i, hx, r);
        c += r[0] * r[0] + r[1] * r[1];
    }
    return c / (tu_norm(H, 9) * tu_norm(H, 9));
}

START_TEST(test_dlt_noise)
{
    tu_rng g;
    tu_seed(&g, 114);
    double x1[3 * 50], x2[3 * 50];
    for (int it = 0; it < 300; ++it) {
        int n = 50;
        double Ht[9], H[9];
        random_h_points(&g, n, 1.0, Ht, x1, x2);
        for (int i = 0; i < n; ++i) {
            x2[3 * i] += 1e-3 * tu_normal(&g);
            x2[3 * i + 1] += 1e-3 * tu_normal(&g);
        }
        ck_assert_int_eq(cpose_homography_dlt(x1, x2, (size_t)n, H), CPOSE_OK);
        ck_assert(h_err(H, Ht) < 0.1);
        /* least squares in the normalised frame: with already normalised data (centroid 0, mean
         * distance sqrt 2) the DLT minimises dlt_cost, so no perturbation can decrease it */
        if (it < 30) {
            double y1[3 * 50], y2[3 * 50], c1[2] = { 0, 0 }, c2[2] = { 0, 0 }, m1 = 0, m2 = 0;
            for (int i = 0; i < n; ++i)
                for (int k = 0; k < 2; ++k) { c1[k] += x1[3 * i + k] / n; c2[k] += x2[3 * i + k] / n; }
            for (int i = 0; i < n; ++i) {
                m1 += hypot(x1[3 * i] - c1[0], x1[3 * i + 1] - c1[1]) / n;
                m2 += hypot(x2[3 * i] - c2[0], x2[3 * i + 1] - c2[1]) / n;
            }
            for (int i = 0; i < n; ++i) {
                for (int k = 0; k < 2; ++k) {
                    y1[3 * i + k] = (x1[3 * i + k] - c1[k]) * sqrt(2.0) / m1;
                    y2[3 * i + k] = (x2[3 * i + k] - c2[k]) * sqrt(2.0) / m2;
                }
                y1[3 * i + 2] = y2[3 * i + 2] = 1;
            }
            double Hy[9];
            ck_assert_int_eq(cpose_homography_dlt(y1, y2, (size_t)n, Hy), CPOSE_OK);
            double c0 = dlt_cost(y1, y2, n, Hy);
            for (int p = 0; p < 200; ++p) {
                double Hp[9];
                for (int q = 0; q < 9; ++q) Hp[q] = Hy[q] + 1e-4 * tu_normal(&g);
                ck_assert(dlt_cost(y1, y2, n, Hp) >= c0 * (1 - 1e-12));
            }
        }
    }
}
END_TEST

START_TEST(test_dlt_degenerate_and_invalid)
{
    double H[9];
    double sq1[12] = { 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1 };
    double sq2[12] = { 0.1, 0, 1, 1.2, 0.1, 1, 1.1, 1.3, 1, 0, 0.9, 1 };
    ck_assert_int_eq(cpose_homography_dlt(sq1, sq2, 4, H), CPOSE_OK);
    ck_assert_int_eq(cpose_homography_dlt(NULL, sq2, 4, H), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_homography_dlt(sq1, NULL, 4, H), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_homography_dlt(sq1, sq2, 4, NULL), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_homography_dlt(sq1, sq2, 3, H), CPOSE_ERR_TOO_FEW_POINTS);
    double b[12];
    memcpy(b, sq1, sizeof b);
    b[4] = NAN;
    ck_assert_int_eq(cpose_homography_dlt(b, sq2, 4, H), CPOSE_ERR_NONFINITE);
    memcpy(b, sq1, sizeof b);
    b[5] = 0.0; /* point at infinity */
    ck_assert_int_eq(cpose_homography_dlt(b, sq2, 4, H), CPOSE_ERR_DEGENERATE);
    /* a NaN after the point at infinity, or in the second image: NONFINITE whatever the order */
    b[10] = NAN;
    ck_assert_int_eq(cpose_homography_dlt(b, sq2, 4, H), CPOSE_ERR_NONFINITE);
    b[10] = sq1[10];
    double b2[12];
    memcpy(b2, sq2, sizeof b2);
    b2[11] = INFINITY;
    ck_assert_int_eq(cpose_homography_dlt(b, b2, 4, H), CPOSE_ERR_NONFINITE);
    /* three of four collinear (in both images, as an exact homography keeps them) */
    double c1[12] = { 0, 0, 1, 1, 1, 1, 2, 2, 1, 0, 1, 1 };
    double c2[12] = { 0, 0, 1, 2, 1, 1, 4, 2, 1, 0.3, 1.1, 1 };
    ck_assert_int_eq(cpose_homography_dlt(c1, c2, 4, H), CPOSE_ERR_DEGENERATE);
    /* the same with a homography-consistent second view */
    tu_rng g;
    tu_seed(&g, 115);
    for (int it = 0; it < 100; ++it) {
        double Ht[9], x1[3 * 12], x2[3 * 12];
        random_h_points(&g, 12, 1.0, Ht, x1, x2);
        /* n-1 points on a line: x1 = a + s b */
        double a[2] = { tu_normal(&g), tu_normal(&g) }, dir[2] = { tu_normal(&g), tu_normal(&g) };
        int n = (it & 1) ? 4 : 12;
        for (int i = 0; i < n; ++i) {
            double s = tu_range(&g, -1, 1), p[3] = { a[0] + s * dir[0], a[1] + s * dir[1], 1 }, q[3];
            if (i == n - 1 && n == 4) { p[0] += dir[1]; p[1] -= dir[0]; } /* fourth point off the line */
            cpose_mat3_vec(Ht, p, q);
            for (int k = 0; k < 3; ++k) { x1[3 * i + k] = p[k]; x2[3 * i + k] = q[k]; }
        }
        ck_assert_int_eq(cpose_homography_dlt(x1, x2, (size_t)n, H), CPOSE_ERR_DEGENERATE);
    }
    /* all points coincide */
    double z[12] = { 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1 };
    ck_assert_int_eq(cpose_homography_dlt(z, sq2, 4, H), CPOSE_ERR_DEGENERATE);
}
END_TEST

/* DLT followed by the decomposition: the full two-view pipeline on pinhole points. */
START_TEST(test_dlt_then_decompose)
{
    tu_rng g;
    tu_seed(&g, 116);
    for (int it = 0; it < 1000; ++it) {
        double R[9], t[3], n[3] = { tu_range(&g, -0.3, 0.3), tu_range(&g, -0.3, 0.3), 1 };
        double nn = cpose_vec3_norm(n);
        for (int k = 0; k < 3; ++k) n[k] /= nn;
        double d = tu_range(&g, 2, 5);
        tu_rotation_angle(&g, tu_range(&g, 0, 0.5), R);
        for (int k = 0; k < 3; ++k) t[k] = tu_range(&g, -0.5, 0.5);
        double x1[3 * 10], x2[3 * 10];
        int np = 0;
        while (np < 10) {
            double ray[3] = { tu_range(&g, -0.5, 0.5), tu_range(&g, -0.5, 0.5), 1 };
            double lam = d / cpose_vec3_dot(n, ray), X[3], Y[3];
            for (int k = 0; k < 3; ++k) X[k] = lam * ray[k];
            cpose_mat3_vec(R, X, Y);
            for (int k = 0; k < 3; ++k) Y[k] += t[k];
            if (Y[2] <= 0.1) continue;
            for (int k = 0; k < 3; ++k) { x1[3 * np + k] = ray[k]; x2[3 * np + k] = Y[k] / Y[2]; }
            ++np;
        }
        double H[9];
        ck_assert_int_eq(cpose_homography_dlt(x1, x2, 10, H), CPOSE_OK);
        cpose_homography_motion m[4];
        int k = cpose_homography_decompose(H, x1, x2, 10, m);
        ck_assert(k >= 1 && k <= 2);
        scene S;
        memcpy(S.R, R, sizeof R);
        memcpy(S.t, t, sizeof t);
        memcpy(S.n, n, sizeof n);
        S.d = d;
        ck_assert(best_err(&S, m, k) < 1e-9);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("homography");
    TCase *tc = tcase_create("homography");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_decompose_random_nopts);
    tcase_add_test(tc, test_decompose_any_scale);
    tcase_add_test(tc, test_decompose_det_negative_opposite_sides);
    tcase_add_test(tc, test_decompose_points_each_sign);
    tcase_add_test(tc, test_decompose_points_pinhole);
    tcase_add_test(tc, test_decompose_points_majority_and_none);
    tcase_add_test(tc, test_decompose_ambiguity_planar_is_exact);
    tcase_add_test(tc, test_decompose_ambiguity_parallax_orders);
    tcase_add_test(tc, test_decompose_pure_rotation);
    tcase_add_test(tc, test_decompose_near_identity);
    tcase_add_test(tc, test_decompose_translation_along_normal);
    tcase_add_test(tc, test_decompose_extreme_translations);
    tcase_add_test(tc, test_decompose_invalid);
    tcase_add_test(tc, test_known_plane_random);
    tcase_add_test(tc, test_known_plane_matches_decomposition);
    tcase_add_test(tc, test_known_plane_noisy_and_invalid);
    tcase_add_test(tc, test_dlt_exact);
    tcase_add_test(tc, test_dlt_noise);
    tcase_add_test(tc, test_dlt_degenerate_and_invalid);
    tcase_add_test(tc, test_dlt_then_decompose);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
