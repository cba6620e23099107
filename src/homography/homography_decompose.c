/* Homography decomposition H = R + (t/d) n^T: Ma, Soatto, Kosecka, Sastry, "An Invitation to 3-D
 * Vision", Sec. 5.3.3, as summarised by Miraldo & Araujo, Sec. II-A, eqs. 6-13.
 *
 * Steps (equation numbers of Miraldo & Araujo):
 *  1. eq. 7: H^T H = V Sigma^2 V^T in closed form: the trigonometric solution of the characteristic
 *     cubic gives the most isolated eigenvalue, its eigenvector is a cross product of two rows of
 *     H^T H - mu I (cpose__sym3_eig_closed_form, the first stage of cpose_sym3_eig, shared with it).
 *     The polish is then done on H itself rather than on H^T H: forming H^T H squares the condition
 *     (for a large t/d, sigma1 >> 1 >> sigma3, v2 and v3 would mix by eps sigma1^2 instead of
 *     eps sigma1), so one-sided Jacobi
 *     (Hestenes) rotations on the columns of B = H V make them orthogonal, which is an SVD of H with
 *     sigma_i = |b_i| to full relative accuracy. The first rotation diagonalises the 2x2 complement;
 *     usually one sweep suffices. (cpose_sym3_eig with its own Jacobi polish of H^T H costs 0.32 us
 *     alone on the bench machine, more than the whole 0.3 us budget, and the squaring would remain.)
 *  2. Proposition 1: normalise H by sigma2 (a positive factor: the caller's sign is kept).
 *  3. eqs. 8-9 (the paper prints eq. 8 twice; the denominator is sqrt(sigma1^2 - sigma3^2)):
 *       u_{1,2} = (sqrt(1 - sigma3^2) v1 +- sqrt(sigma1^2 - 1) v3) / sqrt(sigma1^2 - sigma3^2).
 *     Both square roots are formed as sqrt((1 - s)(1 + s)) from the normalised singular values, and
 *     the pair is normalised by its own hypot (v1 is orthogonal to v3), so u is a unit vector even
 *     when sigma1 ~ 1 or sigma3 ~ 1 (translation along the plane normal, where u1 = u2).
 *  4. eqs. 10-13: U = (v2, u, v2 x u), W = (H v2, H u, H v2 x H u), R = W U^T; H u is taken from the
 *     refined columns b_i, not recomputed.
 *  5. eq. 6: n = v2 x u and t/d = (H - R) n (the paper prints "(H - R) R"; from H = R + (t/d) n^T,
 *     (H - R) n = t/d since |n| = 1). The other two solutions are (R, -t/d, -n).
 * Pure rotation (sigma1 = sigma3 = sigma2 to rounding): H/sigma2 is itself a rotation, t = 0 and the
 * normal is undefined; a negative multiple of a rotation is the mirror configuration (camera 2 at the
 * reflection of camera 1 through an unknown plane): a two-parameter family, reported as degenerate.
 *
 * With points, the sign of H is fixed by x2^T H x1 > 0 (Ma et al.'s positive depth constraint), and
 * the solutions are kept that put the points in front of both cameras: depth in view 1 is
 * d / (n^T x1) and in view 2 it is d (1 + n^T R^T t/d) / ((R n)^T x2) (the plane in view-2
 * coordinates is (R n)^T X2 = d + (R n)^T t).
 */
#include <cpose/homography.h>
#include <cpose/linalg.h>

#include "homography_internal.h"
#include "linalg/linalg_internal.h" /* cpose__sym3_eig_closed_form, cpose__max_abs, inline vec3 kernels */

#include <float.h>
#include <math.h>

static void normalise3(double v[3])
{
    double s = 1.0 / sqrt(cpose__vec3_dot(v, v));
    v[0] *= s;
    v[1] *= s;
    v[2] *= s;
}

/* One Hestenes rotation making columns i and j of B orthogonal, applied to V as well; returns |tan|. */
static double hestenes(double b[3][3], double v[3][3], int i, int j)
{
    double al = cpose__vec3_dot(b[i], b[i]), be = cpose__vec3_dot(b[j], b[j]);
    double ga = cpose__vec3_dot(b[i], b[j]);
    /* inner products of computed columns are known to a few eps only: below that, nothing to do
     * (this also stops the endless O(1) rotations between columns of equal norm) */
    if (ga * ga <= (16.0 * DBL_EPSILON * DBL_EPSILON) * (al * be)) return 0.0;
    double zeta = (be - al) / (2.0 * ga), t, c, s;
    if (fabs(zeta) > 1e8) {
        /* the polishing rotations: t = 1/(2 zeta) and c = 1 to within t^2/2 < 1e-17 */
        t = s = 0.5 / zeta;
        c = 1.0;
    } else {
        t = (zeta >= 0.0 ? 1.0 : -1.0) / (fabs(zeta) + sqrt(1.0 + zeta * zeta));
        c = 1.0 / sqrt(1.0 + t * t);
        s = c * t;
    }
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

static double dist3(const double a[3], const double b[3])
{
    double d[3] = { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
    return sqrt(cpose__vec3_dot(d, d));
}

static void swap3(double a[3], double b[3])
{
    for (int k = 0; k < 3; ++k) {
        double t = a[k];
        a[k] = b[k];
        b[k] = t;
    }
}

/* R = W U^T from U = (v2, u, v2 x u) and W = (w1, w2, w1 x w2), w1 = H v2 (unit, normalised by the
 * caller); w2 = H u is re-orthonormalised against w1 so that R is a rotation to rounding whatever the
 * input. Returns n = v2 x u and R n. */
static void rotation_from_pair(const double v2[3], const double u[3], const double w1[3], const double hu[3],
                               double R[9], double n[3], double rn[3])
{
    double w2[3];
    double p = cpose__vec3_dot(hu, w1);
    for (int k = 0; k < 3; ++k) w2[k] = hu[k] - p * w1[k];
    normalise3(w2);
    cpose__vec3_cross(v2, u, n);
    cpose__vec3_cross(w1, w2, rn);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) R[3 * i + j] = w1[i] * v2[j] + w2[i] * u[j] + rn[i] * n[j];
}

/* Hs = H / max|h_ij| (a positive factor: the sign is kept); -1 for H = 0. */
static int scale_by_max(const double H[9], double Hs[9])
{
    double hm = cpose__max_abs(H, 9);
    if (hm == 0.0) return -1;
    double rh = 1.0 / hm;
    for (int i = 0; i < 9; ++i) Hs[i] = H[i] * rh;
    return 0;
}

/* Decomposition of a finite H with the given sign. Writes 4 solutions (or 1 for a pure rotation) and
 * returns their count, or a negative status. */
static int decompose_core(const double H[9], cpose_homography_motion sol[4])
{
    double Hs[9];
    if (scale_by_max(H, Hs) < 0) return CPOSE_ERR_DEGENERATE;

    /* eq. 7: A = H^T H (packed upper triangle) */
    double A[6];
    {
        static const int I[6] = { 0, 0, 0, 1, 1, 2 }, J[6] = { 0, 1, 2, 1, 2, 2 };
        for (int k = 0; k < 6; ++k)
            A[k] = Hs[I[k]] * Hs[J[k]] + Hs[3 + I[k]] * Hs[3 + J[k]] + Hs[6 + I[k]] * Hs[6 + J[k]];
    }
    /* closed-form start (stage 1 of cpose_sym3_eig): v[0] the isolated eigenvector of A, v[1], v[2]
     * its complement; the Hestenes sweeps below replace its Jacobi polish on A (see step 1) */
    double v[3][3], b[3][3], Q[9];
    cpose__sym3_eig_closed_form(A, Q);
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) v[k][i] = Q[3 * i + k];
    for (int k = 0; k < 3; ++k) cpose__mat3_vec(Hs, v[k], b[k]);
    /* Hestenes sweeps: the first rotation diagonalises the complement of the isolated eigenvector,
     * the others remove the closed-form error; quadratic convergence, normally one sweep. */
    int sweep = 0;
    for (; sweep < 10; ++sweep) {
        /* in the first sweep the (1,2) rotation is the exact 2x2 solve of the complement, not an error */
        double t1 = hestenes(b, v, 1, 2), tmax = sweep ? t1 : 0.0;
        double t2 = hestenes(b, v, 0, 1), t3 = hestenes(b, v, 0, 2);
        if (t2 > tmax) tmax = t2;
        if (t3 > tmax) tmax = t3;
        if (tmax < 1e-8) break; /* what is left is of order tmax^2 ~ eps */
    }
    if (sweep == 10) return CPOSE_ERR_NO_CONVERGENCE;
    /* squared singular values sigma_i^2 = |b_i|^2, descending */
    double q[3];
    for (int k = 0; k < 3; ++k) q[k] = cpose__vec3_dot(b[k], b[k]);
    for (int i = 0; i < 2; ++i)
        for (int j = i + 1; j < 3; ++j)
            if (q[j] > q[i]) {
                double t = q[i];
                q[i] = q[j];
                q[j] = t;
                swap3(b[i], b[j]);
                swap3(v[i], v[j]);
            }
    if (!(q[1] > (64.0 * DBL_EPSILON) * (64.0 * DBL_EPSILON) * q[0])) return CPOSE_ERR_DEGENERATE; /* rank < 2 */

    /* Proposition 1: sigma2 = 1. The b_i become the columns H v_i of H / sigma2; hv2 is a unit vector. */
    double r2 = 1.0 / sqrt(q[1]), rq = r2 * r2;
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) b[k][i] *= r2;
    const double *hv2 = b[1];

    if (q[0] - q[2] <= 32.0 * DBL_EPSILON * q[0]) {
        /* Pure rotation (sigma1 = sigma3 to 16 eps): every direction is preserved; U = (v2, v1, v2 x v1)
         * gives R = H / sigma2. */
        if (cpose_mat3_det(Hs) < 0.0) return CPOSE_ERR_DEGENERATE;
        double n[3], rn[3];
        rotation_from_pair(v[1], v[0], hv2, b[0], sol[0].R, n, rn);
        for (int k = 0; k < 3; ++k) sol[0].t_over_d[k] = sol[0].normal[k] = 0.0;
        sol[0].pure_rotation = 1;
        return 1;
    }

    /* eqs. 8-9 with the normalised sigma: d1 = 1 - sigma3^2 and d3 = sigma1^2 - 1, formed as differences
     * of squared norms (exact when they are close). Their rounding (from H v and the rotations) is a few
     * eps sigma1 and eps sigma1^2: up to 6 and 9 such units in 2e4 cases with exactly zero values. Below
     * 16 units they are taken as zero (translation along the normal, where u1 = u2): the square root of
     * the rounding would tilt u by sqrt(eps). Inside that band the decomposition is only determined to
     * about sqrt(16 eps) anyway (the two solutions meet there), so the snap costs no accuracy. */
    double s1 = sqrt(q[0] * rq);
    double d1 = (q[1] - q[2]) * rq, d3 = (q[0] - q[1]) * rq;
    if (d1 <= 16.0 * DBL_EPSILON * s1) d1 = 0.0;
    if (d3 <= 16.0 * DBL_EPSILON * s1 * s1) d3 = 0.0;
    /* u = (w1 v1 +- w3 v3) with w1^2 + w3^2 = 1: the denominator sqrt(sigma1^2 - sigma3^2) of eq. 8 */
    double ws = d1 + d3;
    if (!(ws > 0.0)) return CPOSE_ERR_DEGENERATE; /* unreachable: that is the pure rotation above */
    double w1 = sqrt(d1 / ws), w3 = sqrt(d3 / ws);
    for (int m = 0; m < 2; ++m) {
        double sg = m == 0 ? 1.0 : -1.0;
        double u[3], hu[3], n[3], rn[3], hn[3];
        for (int k = 0; k < 3; ++k) {
            u[k] = w1 * v[0][k] + sg * w3 * v[2][k];
            hu[k] = w1 * b[0][k] + sg * w3 * b[2][k];
        }
        /* eqs. 10-13 */
        cpose_homography_motion *a = &sol[m];
        rotation_from_pair(v[1], u, hv2, hu, a->R, n, rn);
        /* eq. 6: t/d = (H - R) n = H n - R n, with H n from the columns b_k = H v_k */
        double c0 = cpose__vec3_dot(n, v[0]), c1 = cpose__vec3_dot(n, v[1]), c2 = cpose__vec3_dot(n, v[2]);
        for (int k = 0; k < 3; ++k) hn[k] = c0 * b[0][k] + c1 * b[1][k] + c2 * b[2][k];
        for (int k = 0; k < 3; ++k) {
            a->normal[k] = n[k];
            a->t_over_d[k] = hn[k] - rn[k];
        }
        a->pure_rotation = 0;
        /* present each pair with the normal facing view 1's optical axis (n_z >= 0) first */
        if (a->normal[2] < 0.0)
            for (int k = 0; k < 3; ++k) {
                a->normal[k] = -a->normal[k];
                a->t_over_d[k] = -a->t_over_d[k];
            }
        cpose_homography_motion *c = &sol[m + 2];
        for (int k = 0; k < 9; ++k) c->R[k] = a->R[k];
        for (int k = 0; k < 3; ++k) {
            c->normal[k] = -a->normal[k];
            c->t_over_d[k] = -a->t_over_d[k];
        }
        c->pure_rotation = 0;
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
    for (size_t i = 0; i < n; ++i)
        if (!isfinite(x[i])) return 0;
    return 1;
}

int cpose_homography_decompose(const double H[9], const double *x1, const double *x2, size_t n,
                               cpose_homography_motion out[4])
{
    if (!H || !out) return CPOSE_ERR_INVALID_ARG;
    if ((x1 == NULL) != (x2 == NULL)) return CPOSE_ERR_INVALID_ARG;
    if (!all_finite(H, 9)) return CPOSE_ERR_NONFINITE;
    cpose_homography_motion sol[4];
    if (!x1) return decompose_core(H, out);
    if (n == 0) return CPOSE_ERR_TOO_FEW_POINTS;
    if (!all_finite(x1, 3 * n) || !all_finite(x2, 3 * n)) return CPOSE_ERR_NONFINITE;

    /* Sign of H from x2 ~ +H x1 (positive depth in both views): majority vote, ties by the sum of
     * normalised values. */
    double Hs[9];
    if (scale_by_max(H, Hs) < 0) return CPOSE_ERR_DEGENERATE;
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

    int m = decompose_core(Hs, sol);
    if (m < 0) return m;
    if (m == 1) {
        out[0] = sol[0];
        return 1;
    }

    /* Points in front of both cameras. A pair (R, t/d, n), (R, -t/d, -n) flips every depth, so at
     * most one member of each pair can have more than half the points in front. */
    long cnt[4];
    long best = 0;
    for (int k = 0; k < 4; ++k) {
        const cpose_homography_motion *a = &sol[k];
        double rn[3];
        cpose__mat3_vec(a->R, a->normal, rn);
        double g = 1.0 + cpose__vec3_dot(rn, a->t_over_d); /* d2 / d = det(H / sigma2) */
        cnt[k] = 0;
        for (size_t i = 0; i < n; ++i) {
            double z1 = cpose__vec3_dot(a->normal, x1 + 3 * i);
            double z2 = g * cpose__vec3_dot(rn, x2 + 3 * i);
            if (z1 > 0.0 && z2 > 0.0) ++cnt[k];
        }
        if (cnt[k] > best) best = cnt[k];
    }
    /* all points in front, or (noisy data) the best count when it is a clear majority */
    if (!(2 * best > (long)n)) return CPOSE_ERR_NO_SOLUTION;
    int idx[2], nk = 0;
    for (int k = 0; k < 4 && nk < 2; ++k)
        if (cnt[k] == best) idx[nk++] = k;
    /* a runner-up with a majority but not all points, when the best has all of them, is dropped */
    if (nk == 2) {
        const cpose_homography_motion *a = &sol[idx[0]], *c = &sol[idx[1]];
        /* translation along the normal: both physical solutions coincide */
        if (cpose_rotation_angle(a->R, c->R) < 1e-13 && dist3(a->normal, c->normal) < 1e-13) nk = 1;
    }
    for (int k = 0; k < nk; ++k) out[k] = sol[idx[k]];
    return nk;
}
