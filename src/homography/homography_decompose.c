/* Homography decomposition H = R + (t/d) n^T: Ma, Soatto, Kosecka, Sastry, "An Invitation to 3-D
 * Vision", Sec. 5.3.3, as summarised by Miraldo & Araujo, Sec. II-A, eqs. 6-13.
 *
 * Steps (equation numbers of Miraldo & Araujo):
 *  1. eq. 7: H^T H = V Sigma^2 V^T in closed form (eig_start below, the closed-form stage of
 *     cpose_sym3_eig specialised for H^T H): the most isolated root of the characteristic cubic, its
 *     eigenvector as the longest cross product of two rows of H^T H - mu I, and an orthonormal
 *     complement. The root 2 cos(acos(r)/3) of the normalised cubic is found by two Newton steps from
 *     a quadratic fit (1e-3 -> 1e-6 -> 6e-13, the polish does the rest) instead of acos and cos.
 *     The polish is then done on H itself rather than on H^T H: forming H^T H squares the condition
 *     (for a large t/d, sigma1 >> 1 >> sigma3, v2 and v3 would mix by eps sigma1^2 instead of
 *     eps sigma1), so one-sided Jacobi (Hestenes) rotations on the columns of B = H V make them
 *     orthogonal, which is an SVD of H with sigma_i = |b_i| to full relative accuracy. The first
 *     rotation diagonalises the 2x2 complement; usually one sweep suffices. (cpose_sym3_eig with its
 *     own Jacobi polish of H^T H would cost more than the whole decomposition, and the squaring would
 *     remain.)
 *  2. Proposition 1: normalise H by sigma2 (a positive factor: the caller's sign is kept).
 *  3. eqs. 8-9 (the paper prints eq. 8 twice; the denominator is sqrt(sigma1^2 - sigma3^2)):
 *       u_{1,2} = (sqrt(1 - sigma3^2) v1 +- sqrt(sigma1^2 - 1) v3) / sqrt(sigma1^2 - sigma3^2).
 *     Both square roots are formed from differences of squared singular values, and the pair of
 *     weights is normalised by its own sum of squares (v1 is orthogonal to v3), so u is a unit vector
 *     even when sigma1 ~ 1 or sigma3 ~ 1 (translation along the plane normal, where u1 = u2).
 *  4. eqs. 10-13: U = (v2, u, v2 x u), W = (H v2, H u, H v2 x H u), R = W U^T. With V right-handed,
 *     n = v2 x u = +-c3 v1 - c1 v3 (u = c1 v1 +- c3 v3), and H u, H n are the same combinations of
 *     the columns b_i = H v_i, so neither a cross product for n nor a product with H is needed.
 *  5. eq. 6: t/d = (H - R) n = H n - R n (the paper prints "(H - R) R"; from H = R + (t/d) n^T,
 *     (H - R) n = t/d since |n| = 1), and R n = W e3 = H v2 x H u. The other two solutions are
 *     (R, -t/d, -n).
 * Pure rotation (sigma1 = sigma3 = sigma2 to rounding): H/sigma2 is itself a rotation, t = 0 and the
 * normal is undefined; a negative multiple of a rotation is the mirror configuration (camera 2 at the
 * reflection of camera 1 through an unknown plane): a two-parameter family, reported as degenerate.
 *
 * With points, the sign of H is fixed by x2^T H x1 > 0 (Ma et al.'s positive depth constraint), and
 * the solutions are kept that put the points in front of both cameras: depth in view 1 is
 * d / (n^T x1) and in view 2 it is d (1 + n^T R^T t/d) / ((R n)^T x2) (the plane in view-2
 * coordinates is (R n)^T X2 = d + (R n)^T t). The twin (R, -t/d, -n) has exactly the negated
 * depths, so one pass over the points counts both members of a pair.
 *
 * Two solutions with every point in front (the two-fold ambiguity): for points on the plane both
 * explain the data identically. Any pair x2 ~ H x1 is reproduced exactly by both (the plane-induced
 * map is H for both); the triangulated points d x1 / (n^T x1) lie exactly on each solution's plane;
 * and both epipolar constraints hold, x2^T [t]x R x1 = x2^T [t]x H x1 = 0 for x2 ~ H x1, so the
 * likelihood of noisy planar data depends on (R, t/d, n) only through H (Faugeras & Lustman 1988;
 * Malis & Vargas 2007: a known normal or a third view is needed). Both are returned with
 * ambiguous = 1. The only data-driven difference is parallax off the plane: a point off the plane
 * satisfies the epipolar constraint of the true motion only, so the pair is ordered by the summed
 * squared epipolar angle sin^2 angle(x2, plane(t, R x1)) (smaller first; differences at rounding
 * level keep the order of eq. 6). For noisy planar points that order is a coin toss (50.5 % true
 * first), with a relief of 2 % of the plane's size the true motion is first in 99.9 % (noise-free)
 * and with 5 % relief and 1e-3 noise in 96 % (tests/c/test_homography.c, test_decompose_ambiguity_*).
 */
#include <cpose/homography.h>
#include <cpose/linalg.h>

#include "homography_internal.h"
#include "linalg/linalg_internal.h" /* cpose__max_abs, inline vec3 kernels */

#include <float.h>
#include <math.h>

/* Largest root of t^3 - 3 t - 2 a = 0 for a in [0, 1], i.e. 2 cos(acos(a) / 3) in [sqrt 3, 2]. The
 * derivative 3 t^2 - 3 >= 6 there, so Newton converges quadratically from the quadratic fit (error
 * 1.03e-3 -> 8.6e-7 -> 6.0e-13 over a in [0, 1]). Two steps: an eigenvalue error of 6e-13 p tilts the
 * eigenvector by less than 6e-13 / sqrt 3 (the isolated root is >= sqrt 3 from the others), which
 * the first Hestenes sweep removes (quadratic convergence), so a third step would change nothing. */
static inline double cubic_top_root(double a)
{
    double t = 1.7320508075688772 + a * (0.3213884 - 0.0534392 * a);
    for (int k = 0; k < 2; ++k) {
        double t2 = t * t;
        t -= ((t2 - 3.0) * t - 2.0 * a) / (3.0 * (t2 - 1.0));
    }
    return t;
}

/* Closed-form start for the eigenvectors of the packed symmetric A = H^T H (a00 a01 a02 a11 a12 a22,
 * finite, max entry <= 3): v[0] the eigenvector of the most isolated eigenvalue, v[1], v[2] an
 * orthonormal complement with v[2] = v[0] x v[1] (right-handed). V = I when A is a multiple of I
 * (or no cross product survives). The Hestenes polish on H V does the rest. */
static inline void eig_start(const double A[6], double v[3][3])
{
    double q = (A[0] + A[3] + A[5]) * (1.0 / 3.0);
    double b00 = A[0] - q, b11 = A[3] - q, b22 = A[5] - q;
    double p2 = (b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * (A[1] * A[1] + A[2] * A[2] + A[4] * A[4])) * (1.0 / 6.0);
    if (p2 > 0.0) {
        /* C = (A - q I) / p, det(C) / 2 = cos(3 phi); the most isolated eigenvalue of C is the top one
         * 2 cos(phi) when det(C) >= 0, else the bottom one, and by the symmetry t -> -t of the cubic
         * it is sign(r) times the top root for |r| */
        double ip = 1.0 / sqrt(p2);
        double c00 = b00 * ip, c11 = b11 * ip, c22 = b22 * ip, c01 = A[1] * ip, c02 = A[2] * ip, c12 = A[4] * ip;
        double r = 0.5 * (c00 * (c11 * c22 - c12 * c12) - c01 * (c01 * c22 - c12 * c02) + c02 * (c01 * c12 - c11 * c02));
        double ar = fabs(r);
        if (ar > 1.0) ar = 1.0;
        double mu = cubic_top_root(ar);
        if (r < 0.0) mu = -mu;
        double r0[3] = { c00 - mu, c01, c02 }, r1[3] = { c01, c11 - mu, c12 }, r2[3] = { c02, c12, c22 - mu };
        double x0[3], x1[3], x2[3];
        cpose__vec3_cross(r0, r1, x0);
        cpose__vec3_cross(r0, r2, x1);
        cpose__vec3_cross(r1, r2, x2);
        double n0 = cpose__vec3_dot(x0, x0), n1 = cpose__vec3_dot(x1, x1), n2 = cpose__vec3_dot(x2, x2);
        const double *x = x0;
        double nb = n0;
        if (n1 > nb) { x = x1; nb = n1; }
        if (n2 > nb) { x = x2; nb = n2; }
        if (nb > 0.0) {
            double s = 1.0 / sqrt(nb), e0 = x[0] * s, e1 = x[1] * s, e2 = x[2] * s;
            double a0 = fabs(e0), a1 = fabs(e1), a2 = fabs(e2);
            /* u = e x (axis of the smallest component of e), normalised: one component is 0 */
            v[0][0] = e0; v[0][1] = e1; v[0][2] = e2;
            if (a0 <= a1 && a0 <= a2) { /* u = (0, e2, -e1) / |.|, v[2] = e x u */
                double su = 1.0 / sqrt(e1 * e1 + e2 * e2), u1 = e2 * su, u2 = -e1 * su;
                v[1][0] = 0.0; v[1][1] = u1; v[1][2] = u2;
                v[2][0] = e1 * u2 - e2 * u1; v[2][1] = -e0 * u2; v[2][2] = e0 * u1;
            } else if (a1 <= a2) { /* u = (-e2, 0, e0) / |.| */
                double su = 1.0 / sqrt(e0 * e0 + e2 * e2), u0 = -e2 * su, u2 = e0 * su;
                v[1][0] = u0; v[1][1] = 0.0; v[1][2] = u2;
                v[2][0] = e1 * u2; v[2][1] = e2 * u0 - e0 * u2; v[2][2] = -e1 * u0;
            } else { /* u = (e1, -e0, 0) / |.| */
                double su = 1.0 / sqrt(e0 * e0 + e1 * e1), u0 = e1 * su, u1 = -e0 * su;
                v[1][0] = u0; v[1][1] = u1; v[1][2] = 0.0;
                v[2][0] = -e2 * u1; v[2][1] = e2 * u0; v[2][2] = e0 * u1 - e1 * u0;
            }
            return;
        }
    }
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) v[i][j] = i == j ? 1.0 : 0.0;
}

/* One Hestenes rotation making columns i and j of B orthogonal, applied to V as well; returns |tan|.
 * nq[] holds |b_k|^2 and is updated (al - t ga, be + t ga: exact for the rotation, to O(t^2) for the
 * small ones); the rounding this accumulates (eps max(al, be)) only enters the skip threshold and the
 * polishing tangents, where it changes the mixing of a tiny column by eps^1.5 at most. */
static inline double hestenes(double b[3][3], double v[3][3], double nq[3], int i, int j)
{
    double al = nq[i], be = nq[j];
    double ga = cpose__vec3_dot(b[i], b[j]);
    /* inner products of computed columns are known to a few eps only: below that, nothing to do
     * (this also stops the endless O(1) rotations between columns of equal norm) */
    if (ga * ga <= (16.0 * DBL_EPSILON * DBL_EPSILON) * (al * be)) return 0.0;
    double dbe = be - al, t;
    if (fabs(dbe) > 2e8 * fabs(ga)) {
        /* the polishing rotations: zeta = dbe / (2 ga) > 1e8, t = 1 / (2 zeta) and c = 1 to within
         * t^2 / 2 < 1e-17 */
        t = ga / dbe;
        nq[i] = al - t * ga;
        nq[j] = be + t * ga;
        for (int k = 0; k < 3; ++k) {
            double bi = b[i][k], bj = b[j][k];
            b[i][k] = bi - t * bj;
            b[j][k] = bj + t * bi;
            double vi = v[i][k], vj = v[j][k];
            v[i][k] = vi - t * vj;
            v[j][k] = vj + t * vi;
        }
        return fabs(t);
    }
    /* t = sign(zeta) / (|zeta| + sqrt(1 + zeta^2)) with zeta = dbe / (2 ga), multiplied through by
     * 2 |ga| (one division less; dbe^2 + 4 ga^2 <= 4 max(al, be)^2 cannot overflow, and ga^2 > 0
     * here, so it does not vanish) */
    t = 2.0 * (dbe >= 0.0 ? ga : -ga) / (fabs(dbe) + sqrt(dbe * dbe + 4.0 * ga * ga));
    double c = 1.0 / sqrt(1.0 + t * t), s = c * t;
    nq[i] = al - t * ga;
    nq[j] = be + t * ga;
    for (int k = 0; k < 3; ++k) {
        double bi = b[i][k], bj = b[j][k];
        b[i][k] = c * bi - s * bj;
        b[j][k] = s * bi + c * bj;
        double vi = v[i][k], vj = v[j][k];
        v[i][k] = c * vi - s * vj;
        v[j][k] = s * vi + c * vj;
    }
    return fabs(t);
}

/* Hs = H / max|h_ij| (a positive factor: the sign is kept). Returns 0, CPOSE_ERR_NONFINITE (Inf in
 * H, or NaN in an otherwise zero H) or CPOSE_ERR_DEGENERATE (H = 0). A NaN among finite entries is
 * skipped by the maximum and left in Hs: decompose_core finds it in trace(Hs^T Hs), the points path
 * in its own check. */
static inline int scale_by_max(const double H[9], double Hs[9])
{
    double hm = 0.0;
    for (int i = 0; i < 9; ++i) {
        double a = fabs(H[i]);
        hm = a > hm ? a : hm; /* skips NaN */
    }
    if (!(hm <= DBL_MAX)) return CPOSE_ERR_NONFINITE;
    if (hm == 0.0) {
        double z = 0.0;
        for (int i = 0; i < 9; ++i) z += H[i];
        return z == 0.0 ? CPOSE_ERR_DEGENERATE : CPOSE_ERR_NONFINITE;
    }
    if (hm < 0x1p-1000) { /* 1 / hm would overflow for a subnormal hm */
        for (int i = 0; i < 9; ++i) Hs[i] = H[i] / hm;
        return 0;
    }
    double rh = 1.0 / hm;
    for (int i = 0; i < 9; ++i) Hs[i] = H[i] * rh;
    return 0;
}

/* Decomposition of Hs (max|h_ij| = 1; CPOSE_ERR_NONFINITE for a NaN entry) with the given sign.
 * Writes 4 solutions (or 1 for a pure rotation) and returns their count, or a negative status. */
static int decompose_core(const double Hs[9], cpose_homography_motion sol[4])
{
    /* eq. 7: A = H^T H (packed upper triangle) */
    double A[6];
    A[0] = Hs[0] * Hs[0] + Hs[3] * Hs[3] + Hs[6] * Hs[6];
    A[1] = Hs[0] * Hs[1] + Hs[3] * Hs[4] + Hs[6] * Hs[7];
    A[2] = Hs[0] * Hs[2] + Hs[3] * Hs[5] + Hs[6] * Hs[8];
    A[3] = Hs[1] * Hs[1] + Hs[4] * Hs[4] + Hs[7] * Hs[7];
    A[4] = Hs[1] * Hs[2] + Hs[4] * Hs[5] + Hs[7] * Hs[8];
    A[5] = Hs[2] * Hs[2] + Hs[5] * Hs[5] + Hs[8] * Hs[8];
    if (A[0] + A[3] + A[5] != A[0] + A[3] + A[5]) return CPOSE_ERR_NONFINITE; /* a NaN in Hs */
    double v[3][3], b[3][3];
    eig_start(A, v);
    for (int k = 0; k < 3; ++k) cpose__mat3_vec(Hs, v[k], b[k]);
    /* Hestenes sweeps: the first rotation diagonalises the complement of the isolated eigenvector,
     * the others remove the closed-form error; quadratic convergence, normally one sweep. In the
     * first sweep the (1,2) rotation is the exact 2x2 solve of the complement, not an error. */
    {
        double nq[3] = { cpose__vec3_dot(b[0], b[0]), cpose__vec3_dot(b[1], b[1]), cpose__vec3_dot(b[2], b[2]) };
        hestenes(b, v, nq, 1, 2);
        double t2 = hestenes(b, v, nq, 0, 1), t3 = hestenes(b, v, nq, 0, 2);
        double tmax = t2 > t3 ? t2 : t3;
        int sweep = 1;
        for (; tmax >= 1e-8 && sweep < 10; ++sweep) { /* what is left is of order tmax^2 ~ eps */
            for (int k = 0; k < 3; ++k) nq[k] = cpose__vec3_dot(b[k], b[k]);
            double t1 = hestenes(b, v, nq, 1, 2);
            t2 = hestenes(b, v, nq, 0, 1);
            t3 = hestenes(b, v, nq, 0, 2);
            tmax = t1 > t2 ? t1 : t2;
            tmax = t3 > tmax ? t3 : tmax;
        }
        if (tmax >= 1e-8) return CPOSE_ERR_NO_CONVERGENCE;
    }
    /* squared singular values sigma_i^2 = |b_i|^2, descending; V stays right-handed (a swap of two
     * columns flips it, so the third column is negated then, with its b) */
    double q0 = cpose__vec3_dot(b[0], b[0]), q1 = cpose__vec3_dot(b[1], b[1]), q2 = cpose__vec3_dot(b[2], b[2]);
    double *B0 = b[0], *B1 = b[1], *B2 = b[2], *V0 = v[0], *V1 = v[1], *V2 = v[2], *tp, tq;
    int odd = 0;
#define HSWAP(qa, qb, Ba, Bb, Va, Vb) \
    do { tq = qa; qa = qb; qb = tq; tp = Ba; Ba = Bb; Bb = tp; tp = Va; Va = Vb; Vb = tp; odd ^= 1; } while (0)
    if (q1 > q0) HSWAP(q0, q1, B0, B1, V0, V1);
    if (q2 > q1) HSWAP(q1, q2, B1, B2, V1, V2);
    if (q1 > q0) HSWAP(q0, q1, B0, B1, V0, V1);
#undef HSWAP
    if (odd)
        for (int k = 0; k < 3; ++k) {
            V2[k] = -V2[k];
            B2[k] = -B2[k];
        }
    if (!(q1 > (64.0 * DBL_EPSILON) * (64.0 * DBL_EPSILON) * q0)) return CPOSE_ERR_DEGENERATE; /* rank < 2 */

    /* Proposition 1: sigma2 = 1, H v_i / sigma2 = b_i r2; w1 = H v2 / sigma2 is a unit vector. */
    double r2 = 1.0 / sqrt(q1), rq = r2 * r2;
    double w1[3] = { B1[0] * r2, B1[1] * r2, B1[2] * r2 };

    if (q0 - q2 <= 32.0 * DBL_EPSILON * q0) {
        /* Pure rotation (sigma1 = sigma3 to 16 eps): every direction is preserved; U = (v2, v1, v2 x v1)
         * and W = (H v2, H v1, H v2 x H v1) / sigma2 give R = H / sigma2 as a rotation to rounding. */
        if (cpose_mat3_det(Hs) < 0.0) return CPOSE_ERR_DEGENERATE;
        double u[3] = { V0[0], V0[1], V0[2] }, w2[3], n[3], rn[3];
        double p = cpose__vec3_dot(B0, w1) * r2;
        for (int k = 0; k < 3; ++k) w2[k] = B0[k] * r2 - p * w1[k];
        double s = 1.0 / sqrt(cpose__vec3_dot(w2, w2));
        for (int k = 0; k < 3; ++k) w2[k] *= s;
        cpose__vec3_cross(V1, u, n);
        cpose__vec3_cross(w1, w2, rn);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) sol[0].R[3 * i + j] = w1[i] * V1[j] + w2[i] * u[j] + rn[i] * n[j];
        for (int k = 0; k < 3; ++k) sol[0].t_over_d[k] = sol[0].normal[k] = 0.0;
        sol[0].pure_rotation = 1;
        sol[0].ambiguous = 0;
        return 1;
    }

    /* eqs. 8-9 with the normalised sigma: d1 = 1 - sigma3^2 and d3 = sigma1^2 - 1, formed as differences
     * of squared norms (exact when they are close). Their rounding (from H v and the rotations) is a few
     * eps sigma1 and eps sigma1^2: up to 6 and 9 such units in 2e4 cases with exactly zero values. Below
     * 16 units they are taken as zero (translation along the normal, where u1 = u2): the square root of
     * the rounding would tilt u by sqrt(eps). Inside that band the decomposition is only determined to
     * about sqrt(16 eps) anyway (the two solutions meet there), so the snap costs no accuracy.
     * (d1 <= 16 eps sigma1 is tested squared: no square root for sigma1.) */
    double s1sq = q0 * rq;
    double d1 = q1 - q2, d3 = q0 - q1; /* times sigma2^2 */
    /* d1 <= 16 eps sigma1 and d3 <= 16 eps sigma1^2 in units of sigma2 = 1, without r2 */
    if (d1 * d1 <= (256.0 * DBL_EPSILON * DBL_EPSILON) * q0 * q1) d1 = 0.0;
    if (d3 <= 16.0 * DBL_EPSILON * q0) d3 = 0.0;
    /* u = (c1 v1 +- c3 v3) with c1^2 + c3^2 = 1: the denominator sqrt(sigma1^2 - sigma3^2) of eq. 8;
     * the scale sigma2^2 cancels in d / ws (so this division runs alongside r2's) */
    double ws = d1 + d3;
    if (!(ws > 0.0)) return CPOSE_ERR_DEGENERATE; /* unreachable: that is the pure rotation above */
    double iws = 1.0 / ws, c1 = sqrt(d1 * iws), c3 = sqrt(d3 * iws), e1 = c1 * r2, e3 = c3 * r2;
    /* u = pu1 +- pu3, H u = ph1 +- ph3, n = +-pn3 - pn1, H n = +-pm3 - pm1 */
    double pu1[3], pu3[3], ph1[3], ph3[3], pn1[3], pn3[3], pm1[3], pm3[3];
    for (int k = 0; k < 3; ++k) {
        pu1[k] = c1 * V0[k];
        pu3[k] = c3 * V2[k];
        ph1[k] = e1 * B0[k];
        ph3[k] = e3 * B2[k];
        pn1[k] = c1 * V2[k];
        pn3[k] = c3 * V0[k];
        pm1[k] = e1 * B2[k];
        pm3[k] = e3 * B0[k];
    }
    for (int m = 0; m < 2; ++m) {
        cpose_homography_motion *a = &sol[m], *c = &sol[m + 2];
        double u[3], w2[3], n[3], hn[3], rn[3];
        if (m == 0)
            for (int k = 0; k < 3; ++k) {
                u[k] = pu1[k] + pu3[k];
                w2[k] = ph1[k] + ph3[k];
                n[k] = pn3[k] - pn1[k];
                hn[k] = pm3[k] - pm1[k];
            }
        else /* the twin (-n, -H n) of the second solution: the same R with R (-n) = H u x H v2 */
            for (int k = 0; k < 3; ++k) {
                u[k] = pu1[k] - pu3[k];
                w2[k] = ph1[k] - ph3[k];
                n[k] = pn3[k] + pn1[k];
                hn[k] = pm3[k] + pm1[k];
            }
        /* eqs. 10-13. H u . H v2 = 0 holds to a few eps when the columns b_i are orthogonal to a few
         * eps of their own norms (the Hestenes exit; |H u . H v2| <= 4 eps (c1 sigma1 + c3 sigma3)
         * with c1^2 sigma1^2 + c3^2 sigma3^2 = 1). The first sweep's tracked norms are exact to
         * eps sigma1^2 only, so for sigma1 / sigma2 > 1e4 the exit can leave a tiny column less
         * orthogonal (seen by the fuzzer at sigma2 / sigma1 = 3e-14): one Gram-Schmidt step then.
         * |H u| = 1 to a few eps (and |H u|^2 = sigma3^2 >= 1 - 16 eps sigma1 next to the snap of d1):
         * the normalisation keeps R a rotation to rounding whatever the input (for |w2|^2 = 1 + e,
         * |e| < 1e-8, the Newton step 1.5 - 0.5 |w2|^2 for 1 / |w2| is exact to 3 e^2 / 8 < eps / 2:
         * no square root). */
        if (s1sq > 1e8) {
            double pgs = cpose__vec3_dot(w2, w1);
            for (int k = 0; k < 3; ++k) w2[k] -= pgs * w1[k];
        }
        double s2 = cpose__vec3_dot(w2, w2);
        double s = fabs(s2 - 1.0) < 1e-8 ? 1.5 - 0.5 * s2 : 1.0 / sqrt(s2);
        for (int k = 0; k < 3; ++k) w2[k] *= s;
        if (m == 0) cpose__vec3_cross(w1, w2, rn); /* R n */
        else cpose__vec3_cross(w2, w1, rn);
        /* present each pair with the normal facing view 1's optical axis (n_z >= 0) first: (t/d, n)
         * goes to the twin's slot otherwise; the twin (R, -t/d, -n) has the same R = W U^T (U e3 and
         * W e3 both change sign) */
        if (n[2] < 0.0) {
            cpose_homography_motion *x = a;
            a = c;
            c = x;
        }
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                double r = w1[i] * V1[j] + w2[i] * u[j] + rn[i] * n[j];
                a->R[3 * i + j] = r;
                c->R[3 * i + j] = r;
            }
            /* eq. 6: t/d = H n - R n */
            double td = hn[i] - rn[i];
            a->t_over_d[i] = td;
            a->normal[i] = n[i];
            c->t_over_d[i] = -td;
            c->normal[i] = -n[i];
        }
        a->pure_rotation = c->pure_rotation = 0;
        a->ambiguous = c->ambiguous = 0;
    }
    return 4;
}

long cpose__homography_sign_vote(const double H[9], const double *x1, const double *x2, size_t n)
{
    long vote = 0;
    for (size_t i = 0; i < n; ++i) {
        double hx[3];
        cpose__mat3_vec(H, x1 + 3 * i, hx);
        double e = cpose__vec3_dot(x2 + 3 * i, hx);
        vote += (e > 0.0) - (e < 0.0);
    }
    return vote;
}

static int all_finite(const double *x, size_t n)
{
    double z = 0.0;
    for (size_t i = 0; i < n; ++i) z += 0.0 * x[i]; /* NaN iff some x[i] is NaN or Inf */
    return z == 0.0;
}

/* Epipolar residuals of two motions a, b for the same H ~ R + (t/d) n^T: for each, the summed squared
 * sine of the angle between x2 and its epipolar plane, spanned by t and R x1, i.e. by t and H x1
 * (t x R x1 = t x H x1 / lambda), so H x1 is shared (a point on the epipole, where the plane is
 * undefined, is skipped). Scale-free in x1, x2, H and t. (The per-point normalisation by |t x H x1|
 * matters: without it, the residual of noise alone would grow with the angle between t and the
 * points, a preference for some geometries rather than evidence from the data.) */
static void epipolar_residuals(const double H[9], const double ta[3], const double tb[3], const double *x1,
                               const double *x2, size_t n, double *ra, double *rb)
{
    double sa = 0.0, sb = 0.0;
    for (size_t i = 0; i < n; ++i) {
        const double *y = x2 + 3 * i;
        double hx[3], la[3], lb[3];
        cpose__mat3_vec(H, x1 + 3 * i, hx);
        cpose__vec3_cross(ta, hx, la);
        cpose__vec3_cross(tb, hx, lb);
        double yy = cpose__vec3_dot(y, y), ea = cpose__vec3_dot(la, y), eb = cpose__vec3_dot(lb, y);
        double da = cpose__vec3_dot(la, la) * yy, db = cpose__vec3_dot(lb, lb) * yy;
        if (da > 0.0) sa += ea * ea / da;
        if (db > 0.0) sb += eb * eb / db;
    }
    *ra = sa;
    *rb = sb;
}

int cpose_homography_decompose(const double H[9], const double *x1, const double *x2, size_t n,
                               cpose_homography_motion out[4])
{
    if (!H || !out) return CPOSE_ERR_INVALID_ARG;
    double Hs[9];
    int st = scale_by_max(H, Hs);
    if (!x1) {
        if (x2) return CPOSE_ERR_INVALID_ARG;
        return st < 0 ? st : decompose_core(Hs, out);
    }
    if (!x2) return CPOSE_ERR_INVALID_ARG;
    if (st == CPOSE_ERR_NONFINITE || !all_finite(H, 9)) return CPOSE_ERR_NONFINITE;
    if (n == 0) return CPOSE_ERR_TOO_FEW_POINTS;
    if (!all_finite(x1, 3 * n) || !all_finite(x2, 3 * n)) return CPOSE_ERR_NONFINITE;
    if (st < 0) return st;

    /* Sign of H from x2 ~ +H x1 (positive depth in both views): majority vote, ties by the sum of
     * normalised values. */
    long vote = cpose__homography_sign_vote(Hs, x1, x2, n);
    double sum = 0.0;
    if (vote == 0) /* tie: the sum of cosines decides */
        for (size_t i = 0; i < n; ++i) {
            double hx[3];
            cpose__mat3_vec(Hs, x1 + 3 * i, hx);
            double den = sqrt(cpose__vec3_dot(hx, hx) * cpose__vec3_dot(x2 + 3 * i, x2 + 3 * i));
            if (den > 0.0) sum += cpose__vec3_dot(x2 + 3 * i, hx) / den;
        }
    if (vote < 0 || (vote == 0 && sum < 0.0))
        for (int i = 0; i < 9; ++i) Hs[i] = -Hs[i];
    else if (vote == 0 && sum == 0.0)
        return CPOSE_ERR_DEGENERATE;

    cpose_homography_motion sol[4];
    int m = decompose_core(Hs, sol);
    if (m < 0) return m;
    if (m == 1) {
        out[0] = sol[0];
        return 1;
    }

    /* Points in front of both cameras. A pair (R, t/d, n), (R, -t/d, -n) flips every depth exactly,
     * so cnt[k + 2] counts the points with both depths negative for sol[k], and at most one member of
     * each pair can have more than half the points in front. */
    long cnt[4] = { 0, 0, 0, 0 };
    for (int k = 0; k < 2; ++k) {
        const cpose_homography_motion *a = &sol[k];
        double rn[3];
        cpose__mat3_vec(a->R, a->normal, rn);
        double g = 1.0 + cpose__vec3_dot(rn, a->t_over_d); /* d2 / d = det(H / sigma2) */
        long pos = 0, neg = 0;
        for (size_t i = 0; i < n; ++i) {
            double z1 = cpose__vec3_dot(a->normal, x1 + 3 * i);
            double z2 = g * cpose__vec3_dot(rn, x2 + 3 * i);
            pos += z1 > 0.0 && z2 > 0.0;
            neg += z1 < 0.0 && z2 < 0.0;
        }
        cnt[k] = pos;
        cnt[k + 2] = neg;
    }
    long best = 0;
    for (int k = 0; k < 4; ++k)
        if (cnt[k] > best) best = cnt[k];
    /* all points in front, or (noisy data) the best count when it is a clear majority */
    if (!(2 * best > (long)n)) return CPOSE_ERR_NO_SOLUTION;
    int idx[2], nk = 0;
    for (int k = 0; k < 4 && nk < 2; ++k)
        if (cnt[k] == best) idx[nk++] = k;
    /* a runner-up with a majority but not all points, when the best has all of them, is dropped */
    if (nk == 2) {
        const cpose_homography_motion *a = &sol[idx[0]], *c = &sol[idx[1]];
        /* translation along the normal: both physical solutions coincide (|R_a - R_c|_F < 1.4e-13 is a
         * rotation angle below 1e-13) */
        double dr = 0.0, dn = 0.0;
        for (int k = 0; k < 9; ++k) dr += (a->R[k] - c->R[k]) * (a->R[k] - c->R[k]);
        for (int k = 0; k < 3; ++k) dn += (a->normal[k] - c->normal[k]) * (a->normal[k] - c->normal[k]);
        if (dr < 2e-26 && dn < 1e-26) nk = 1;
    }
    if (nk == 2) {
        /* The two-fold ambiguity (see the top of the file): the smaller epipolar residual first,
         * unless the difference is rounding: directions of t are known to about 1e-9 (1 + d / |t|)
         * (branch points aside), and a rescaled H changes the residuals by ~1e-12 of themselves.
         * Then the order of eq. 6 is kept, so that exact data and H, c H give the same order. For
         * noisy planar points each residual is about half the transfer residual (the component of
         * the noise across its epipolar lines) and the order is a coin toss, as it must be. */
        const double *ta = sol[idx[0]].t_over_d, *tb = sol[idx[1]].t_over_d;
        double ra, rb;
        epipolar_residuals(Hs, ta, tb, x1, x2, n, &ra, &rb);
        double tmin = sqrt(fmin(cpose__vec3_dot(ta, ta), cpose__vec3_dot(tb, tb)));
        double tau = tmin > 0.0 ? 1e-9 * (1.0 + 1.0 / tmin) : HUGE_VAL; /* t = 0: a pure rotation */
        if (ra - rb > 1e-8 * (ra + rb) + (double)n * tau * tau) {
            int t = idx[0];
            idx[0] = idx[1];
            idx[1] = t;
        }
        sol[idx[0]].ambiguous = sol[idx[1]].ambiguous = 1;
    }
    for (int k = 0; k < nk; ++k) out[k] = sol[idx[k]];
    return nk;
}
