/* (R, t) from an essential matrix: the four-fold ambiguity and cheirality.
 *
 * With E = U diag(1,1,0) V^T (U, V rotations) and W the rotation by pi/2 about z, the matrices
 * [t]x R with R in {U W V^T, U W^T V^T} and t = +-u3 are +-E, so all four explain the data equally
 * (eta is even in E). U W^T V^T = Rt U W V^T with Rt = 2 t t^T - I the rotation by pi about t, so the
 * four candidates are those of any one pose: (R, t), (R, -t), (Rt R, t), (Rt R, -t).
 *
 * Depths without an explicit triangulation: from lambda2 x2 = lambda1 y + t, y = R x1, crossing with
 * x2 and with y gives lambda1 = -((t x x2) . c) / |c|^2 and lambda2 = -((t x y) . c) / |c|^2,
 * c = y x x2 (exact for noise-free data, the usual two-ray estimate otherwise). Negating t negates
 * both, so one pass per rotation scores two candidates. */
#include <math.h>

#include <cpose/linalg.h>

#include "relpose_internal.h"

/* Parallax below this sine is treated as zero (pure rotation or a point at the epipole). */
static const double kMinParallax = 1e-9;

static void score(const double R[9], const double t[3], const double *x1, const double *x2, size_t n,
                  size_t *front_pos, size_t *front_neg, size_t *with_parallax)
{
    /* written out (no calls): this loop is the O(n) part of LIN and EMMG after the data pass */
    const double thr = kMinParallax * kMinParallax;
    size_t fp = 0, fn = 0, np = 0;
    for (size_t i = 0; i < n; ++i) {
        const double *p = x1 + 3 * i, *q = x2 + 3 * i;
        double y0 = R[0] * p[0] + R[1] * p[1] + R[2] * p[2];
        double y1 = R[3] * p[0] + R[4] * p[1] + R[5] * p[2];
        double y2 = R[6] * p[0] + R[7] * p[1] + R[8] * p[2];
        double c0 = y1 * q[2] - y2 * q[1], c1 = y2 * q[0] - y0 * q[2], c2 = y0 * q[1] - y1 * q[0];
        double c2n = c0 * c0 + c1 * c1 + c2 * c2;
        double yy = y0 * y0 + y1 * y1 + y2 * y2, xx = q[0] * q[0] + q[1] * q[1] + q[2] * q[2];
        if (!(c2n > thr * yy * xx)) continue;
        ++np;
        /* s1 = -(t x x2) . c, s2 = -(t x y) . c */
        double a0 = t[1] * q[2] - t[2] * q[1], a1 = t[2] * q[0] - t[0] * q[2], a2 = t[0] * q[1] - t[1] * q[0];
        double b0 = t[1] * y2 - t[2] * y1, b1 = t[2] * y0 - t[0] * y2, b2 = t[0] * y1 - t[1] * y0;
        double s1 = -(a0 * c0 + a1 * c1 + a2 * c2), s2 = -(b0 * c0 + b1 * c1 + b2 * c2);
        if (s1 > 0.0 && s2 > 0.0) ++fp;
        else if (s1 < 0.0 && s2 < 0.0) ++fn;
    }
    *front_pos = fp;
    *front_neg = fn;
    *with_parallax = np;
}

int cpose__relpose_cheirality(const double R[9], const double t[3], const double *x1, const double *x2,
                              size_t n, cpose_pose *best)
{
    double tn = cpose_vec3_norm(t);
    if (!(tn > 0.0) || !isfinite(tn)) return CPOSE_ERR_DEGENERATE;
    double u[3] = { t[0] / tn, t[1] / tn, t[2] / tn };
    double Rt[9], R2[9];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) Rt[3 * i + j] = 2.0 * u[i] * u[j] - (i == j ? 1.0 : 0.0);
    cpose_mat3_mul(Rt, R, R2);
    size_t a[2], b[2], pa, pb;
    score(R, u, x1, x2, n, &a[0], &a[1], &pa);
    score(R2, u, x1, x2, n, &b[0], &b[1], &pb);
    size_t cnt[4] = { a[0], a[1], b[0], b[1] };
    int k = 0;
    for (int j = 1; j < 4; ++j)
        if (cnt[j] > cnt[k]) k = j;
    /* No parallax under one of the two rotations means x2 ~ R x1 for every point: pure-rotation data
     * (E = [t]x R for any t), whichever branch the E at hand favours. */
    if (pa == 0 || pb == 0) return CPOSE_ERR_DEGENERATE;
    const double *Rb = k < 2 ? R : R2;
    double sg = (k & 1) ? -1.0 : 1.0;
    for (int i = 0; i < 9; ++i) best->R[i] = Rb[i];
    for (int i = 0; i < 3; ++i) best->t[i] = sg * u[i];
    return (int)(cnt[k] > (size_t)0x7fffffff ? 0x7fffffff : cnt[k]);
}

int cpose__relpose_pose_from_essential(const double E[9], const double *x1, const double *x2, size_t n,
                                       cpose_pose *pose)
{
    double U[9], V[9], s[3];
    int st = cpose__essential_project(E, U, V, s, NULL);
    if (st < 0) return st;
    /* R = U W V^T with W = [0 -1 0; 1 0 0; 0 0 1], t = u3 */
    double UW[9], R[9];
    for (int i = 0; i < 3; ++i) {
        UW[3 * i] = U[3 * i + 1];
        UW[3 * i + 1] = -U[3 * i];
        UW[3 * i + 2] = U[3 * i + 2];
    }
    cpose_mat3_mul_nt(UW, V, R);
    double t[3] = { U[2], U[5], U[8] };
    return cpose__relpose_cheirality(R, t, x1, x2, n, pose);
}

int cpose_relpose_from_essential(const double E[9], const double *x1, const double *x2, size_t n,
                                 cpose_pose *pose)
{
    if (!E || !pose) return CPOSE_ERR_INVALID_ARG;
    int st = cpose__relpose_check_input(x1, x2, n, 1);
    if (st < 0) return st;
    cpose_pose best;
    int cnt = cpose__relpose_pose_from_essential(E, x1, x2, n, &best);
    if (cnt < 0) return cnt;
    if (cnt == 0) return CPOSE_ERR_NO_SOLUTION;
    *pose = best;
    return cnt;
}
