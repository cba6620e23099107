/* Homography with a known plane -> the unique pose (Miraldo & Araujo, Theorem 1, eq. 4).
 *
 * Model (eq. 4): for points X on the plane pi_bar^T X = pi_0 (source frame),
 *     H X = lambda (R X + t),   H = lambda (R + t pi_bar^T / pi_0).
 *
 * Method. Instead of running the four-fold decomposition of eq. 6 and picking the candidate whose
 * normal matches the plane, we use the plane directly: for every direction e in the plane
 * (pi_bar^T e = 0) the translation term vanishes, H e = lambda R e. With an orthonormal basis
 * (e1, e2) of the plane directions and n = pi_bar / |pi_bar| = e1 x e2:
 *     R e1 = H e1 / lambda,  R e2 = H e2 / lambda,  R n = (R e1) x (R e2),
 *     t = H X0 / lambda - R X0   for the plane point X0 = (pi_0 / |pi_bar|) n.
 * Why this rather than "decompose and match": it needs no eigen-decomposition of H^T H (so none of
 * its conditioning near sigma1 ~ sigma2 ~ sigma3, or for H dominated by t pi_bar^T / pi_0), no case
 * split for pure rotation or det(H) < 0 (which are ordinary cases here), no matching tolerance, and
 * it is exact to rounding for an exact H (a few dozen flops). For an inexact H (noise, a solver
 * residual) the two columns H e1, H e2 are replaced by their orthogonal-Procrustes (polar) factor,
 * i.e. the rotation closest in Frobenius norm to H on the plane, and lambda by the least-squares scale
 * tr((M^T M)^(1/2)) / 2 with M = [H e1, H e2], all in closed form (2x2 matrix square root).
 *
 * Sign. lambda > 0 is assumed (the caller's sign is kept). -H is NOT the same pose: it is the valid
 * homography of the pose R' = R Rot(n, pi), t' = -(R X0 + t) - R' X0, which maps every plane point to
 * the negative of its image (both signs pass this function; a cheirality test tells them apart, as
 * in the paper's central case, Sec. II-C, where H and -H are both solutions).
 */
#include <cpose/homography.h>
#include <cpose/linalg.h>

#include "linalg/linalg_internal.h" /* cpose__vec3_dot, cpose__vec3_cross, cpose__mat3_vec */

#include <math.h>

/* Above this value of ||H||_F / lambda (about 1/sqrt(eps)), the term t pi_bar^T / pi_0 swamps the
 * rotation: R would carry only half the digits (rounding of H alone costs kappa * eps). */
#define KNOWN_PLANE_MAX_KAPPA 1e8

int cpose_homography_decompose_known_plane(const double H[9], const double plane[4], cpose_pose *out)
{
    if (!H || !plane || !out) return CPOSE_ERR_INVALID_ARG;
    for (int i = 0; i < 9; ++i)
        if (!isfinite(H[i])) return CPOSE_ERR_NONFINITE;
    for (int i = 0; i < 4; ++i)
        if (!isfinite(plane[i])) return CPOSE_ERR_NONFINITE;

    /* scale by max |pi_bar_i| first: |pi_bar|^2 may underflow or overflow */
    double pm = fmax(fabs(plane[0]), fmax(fabs(plane[1]), fabs(plane[2])));
    if (!(pm > 0.0)) return CPOSE_ERR_DEGENERATE; /* no plane normal */
    double rpm = 1.0 / pm, pb[3] = { plane[0] * rpm, plane[1] * rpm, plane[2] * rpm };
    double pn = sqrt(cpose__vec3_dot(pb, pb)), rpn = 1.0 / pn;
    double n[3] = { pb[0] * rpn, pb[1] * rpn, pb[2] * rpn };
    double dist = (plane[3] / pm) / pn; /* signed distance of the plane from the source origin */
    /* pi_0 = 0: the plane passes through the origin and eq. 4 (division by pi_0) does not exist. */
    if (dist == 0.0) return CPOSE_ERR_DEGENERATE;
    if (!isfinite(dist)) return CPOSE_ERR_DEGENERATE; /* |pi_0| / |pi_bar| overflows */

    /* Work with H / max|H_ij|: the scale is free, this keeps every product below overflow. */
    double hm = 0.0;
    for (int i = 0; i < 9; ++i)
        if (fabs(H[i]) > hm) hm = fabs(H[i]);
    if (hm == 0.0) return CPOSE_ERR_DEGENERATE;
    double Hs[9], hf2 = 0.0, rhm = 1.0 / hm;
    for (int i = 0; i < 9; ++i) {
        Hs[i] = H[i] * rhm;
        hf2 += Hs[i] * Hs[i];
    }

    /* Orthonormal in-plane basis with e1 x e2 = n (e1 from the axis least aligned with n). */
    int ax = 0;
    if (fabs(n[1]) < fabs(n[ax])) ax = 1;
    if (fabs(n[2]) < fabs(n[ax])) ax = 2;
    double ea[3] = { 0.0, 0.0, 0.0 }, e1[3], e2[3];
    ea[ax] = 1.0;
    cpose__vec3_cross(n, ea, e1);
    double ne1 = 1.0 / sqrt(cpose__vec3_dot(e1, e1));
    for (int k = 0; k < 3; ++k) e1[k] *= ne1;
    cpose__vec3_cross(n, e1, e2); /* e1 x (n x e1) = n */

    double a[3], b[3], c[3];
    cpose__mat3_vec(Hs, e1, a); /* = lambda R e1 */
    cpose__mat3_vec(Hs, e2, b); /* = lambda R e2 */
    cpose__vec3_cross(a, b, c);
    double aa = cpose__vec3_dot(a, a), bb = cpose__vec3_dot(b, b), ab = cpose__vec3_dot(a, b);
    double sd = sqrt(cpose__vec3_dot(c, c)); /* sqrt(det M^T M), M = [a b], computed without cancellation */
    /* H must map the plane onto a plane: a rank-deficient restriction has no rotation. */
    if (!(sd > 1e-14 * (aa + bb))) return CPOSE_ERR_DEGENERATE;

    /* Polar factor of M: Q = M (M^T M)^(-1/2), with sqrt(S) = (S + sqrt(det S) I) / tau for a 2x2 SPD
     * S, tau = sqrt(tr S + 2 sqrt(det S)); det sqrt(S) = sd. Exact H: S = lambda^2 I, Q = M / lambda. */
    double tau = sqrt(aa + bb + 2.0 * sd);
    double p = (aa + sd) / tau, q = ab / tau, r = (bb + sd) / tau;
    double lambda = 0.5 * tau; /* tr(sqrt S) / 2 */
    if (sqrt(hf2) > KNOWN_PLANE_MAX_KAPPA * lambda) return CPOSE_ERR_DEGENERATE;

    double r1[3], r2[3], r3[3], rsd = 1.0 / sd;
    for (int k = 0; k < 3; ++k) {
        r1[k] = (r * a[k] - q * b[k]) * rsd;
        r2[k] = (p * b[k] - q * a[k]) * rsd;
    }
    /* Q is orthonormal to eps * cond(M): re-orthonormalise when that shows, so that R is a rotation to
     * rounding also for an H far from rigid on the plane (never needed for a homography of the plane) */
    double n1 = cpose__vec3_dot(r1, r1), n2 = cpose__vec3_dot(r2, r2), c12 = cpose__vec3_dot(r1, r2);
    if (fabs(c12) > 1e-14 || fabs(n1 - 1.0) > 1e-14 || fabs(n2 - 1.0) > 1e-14) {
        double l1 = 1.0 / sqrt(n1);
        for (int k = 0; k < 3; ++k) r1[k] *= l1;
        c12 = cpose__vec3_dot(r1, r2);
        for (int k = 0; k < 3; ++k) r2[k] -= c12 * r1[k];
        double l2 = 1.0 / sqrt(cpose__vec3_dot(r2, r2));
        for (int k = 0; k < 3; ++k) r2[k] *= l2;
    }
    cpose__vec3_cross(r1, r2, r3); /* R n */

    /* R = r1 e1^T + r2 e2^T + r3 n^T */
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) out->R[3 * i + j] = r1[i] * e1[j] + r2[i] * e2[j] + r3[i] * n[j];

    /* t = H X0 / lambda - R X0 with X0 = dist n on the plane, R X0 = dist r3. */
    double hn[3];
    cpose__mat3_vec(Hs, n, hn);
    double rl = 1.0 / lambda;
    for (int k = 0; k < 3; ++k) {
        out->t[k] = dist * (hn[k] * rl - r3[k]);
        if (!isfinite(out->t[k])) return CPOSE_ERR_DEGENERATE; /* t not representable (plane too far) */
    }
    return 1;
}
