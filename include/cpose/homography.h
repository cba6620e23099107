/* cpose/homography.h - planar homography: DLT estimation and decomposition H = R + (t/d) n^T.
 *
 * Decomposition after Y. Ma, S. Soatto, J. Kosecka, S. Sastry, "An Invitation to 3-D Vision",
 * §5.3.3 (as used by Miraldo & Araujo, eqs. 6-13), with the closed-form symmetric 3x3 eigensolver.
 *
 * Points: n normalised image points as homogeneous 3-vectors, row-major n x 3 (x1[3*i + k]),
 * x2_i ~ H x1_i. Motion convention: X2 = R X1 + t for camera coordinates X1, X2 of the two views,
 * and the plane is n^T X1 = d in view-1 coordinates, so that H ~ R + (t/d) n^T.
 */
#ifndef CPOSE_HOMOGRAPHY_H
#define CPOSE_HOMOGRAPHY_H

#include "types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double R[9];          /* rotation view 1 -> view 2 */
    double t_over_d[3];   /* t / d */
    double normal[3];     /* unit plane normal n in view-1 coordinates (zero if pure rotation) */
    int pure_rotation;    /* 1 when sigma1 == sigma3 (t = 0, normal undefined) */
    int ambiguous;        /* with points: 1 on both of two returned solutions that the two views cannot
                           * tell apart (the two-fold ambiguity, see cpose_homography_decompose); else 0 */
} cpose_homography_motion;

/* DLT with Hartley normalisation, n >= 4 (least squares for n > 4). H is scaled to unit Frobenius norm. */
/* Details of cpose_homography_dlt: returns CPOSE_OK; the sign of H is chosen so that most pairs have
 * x2^T H x1 > 0. CPOSE_ERR_TOO_FEW_POINTS (n < 4), CPOSE_ERR_NONFINITE, CPOSE_ERR_DEGENERATE (a point
 * at infinity, x[2] = 0; coincident or collinear points: a 2-D null space or a singular H). */
int cpose_homography_dlt(const double *x1, const double *x2, size_t n, double H[9]);

/* Four solutions of eq. 6 when x1/x2 are NULL (H taken with the caller's sign, any scale);
 * with points, only those putting the points in front of both cameras, best first. */
/* Details of cpose_homography_decompose:
 *  - x1, x2: n x 3 homogeneous points or bearings; a point X = rho x is in front when rho > 0 (so
 *    x = (u, v, 1) for a pinhole camera). Both NULL = no points (n ignored); exactly one NULL, or a NULL
 *    H / out: CPOSE_ERR_INVALID_ARG; points with n = 0: CPOSE_ERR_TOO_FEW_POINTS.
 *    H is normalised by sigma2(H) > 0 (Proposition 1), so t_over_d refers to H / sigma2.
 *  - Without points: 4 solutions; out[0], out[1] are the two physically distinct motions with
 *    normal[2] >= 0, out[2], out[3] the same motions with (-t/d, -n). Any det(H) sign is fine
 *    (det < 0: the cameras are on opposite sides of the plane).
 *  - With points: the sign of H is fixed by x2^T H x1 > 0 (majority), then the solutions with every
 *    point at positive depth in both views are returned (1 or 2, identical ones merged; with noise,
 *    those with the largest clear majority of points in front), or CPOSE_ERR_NO_SOLUTION.
 *  - Two solutions (both with ambiguous = 1): the two-fold ambiguity of a plane seen in two views
 *    (Faugeras & Lustman; Malis & Vargas). For points on the plane the two motions are
 *    observationally equivalent: both map every x1 to H x1, put the same points in front, place the
 *    triangulated points exactly on their own plane and satisfy their own epipolar constraint
 *    (x2^T [t]x R x1 = x2^T [t]x H x1 = 0), so nothing in the two views separates them; it takes a
 *    known normal (e.g. from a single-view board pose), a third view or a motion prior. The pair is
 *    ordered by the epipolar residual (summed squared angle between x2 and its epipolar plane,
 *    smaller first): this uses parallax of points off the plane when there is any (true motion first
 *    in 99.9 % of the ambiguous cases with a relief of 2 % of the plane's extent, noise-free; 96 % at
 *    5 % with 1e-3 noise) and is a coin toss for planar points (50 %). ambiguous = 0 for a single
 *    solution and whenever x1 / x2 are NULL.
 *  - Pure rotation (sigma1 = sigma3 to 16 eps): 1 solution, pure_rotation = 1, t_over_d = normal = 0.
 *    A negative multiple of a rotation (the mirror configuration: a 2-parameter family of planes) and
 *    rank(H) < 2 give CPOSE_ERR_DEGENERATE; NaN/Inf give CPOSE_ERR_NONFINITE. */
int cpose_homography_decompose(const double H[9], const double *x1, const double *x2, size_t n,
                               cpose_homography_motion out[4]);

/* Known plane (pi_bar, pi_0) in source coordinates: points X on it satisfy pi_bar^T X = pi_0,
 * pi_0 != 0 (paper eq. 4: H = R + t pi_bar^T / pi_0). H is metric up to scale and sign.
 * Returns 1 and the unique pose (Theorem 1), or a negative status. */
/* Details of cpose_homography_decompose_known_plane:
 *  - plane = (pi_bar[0], pi_bar[1], pi_bar[2], pi_0); pi_bar need not be unit.
 *  - H ~ lambda (R + t pi_bar^T / pi_0) with any lambda > 0: the result satisfies R X + t = H X / lambda
 *    for every plane point X (R, t computed directly on the plane: R e = H e / lambda for in-plane
 *    directions e, no eigen-decomposition). The sign is the caller's: -H is the homography of a
 *    different valid pose (R Rot(n, pi), mapping every plane point to minus its image), so a caller
 *    holding H only up to sign decomposes both H and -H and keeps the pose with points in front.
 *  - An inexact H gives the rotation closest to H on the plane (orthogonal Procrustes, closed form).
 *  - CPOSE_ERR_DEGENERATE: pi_bar = 0; pi_0 = 0 (plane through the source origin: eq. 4 undefined);
 *    ||H||_F / lambda > 1e8 (plane nearly through the origin, |t| / |dist| huge: R would keep fewer
 *    than half the digits; move the origin off the plane); H maps the plane to a line or point;
 *    |pi_0| / |pi_bar| or t overflows.
 *    CPOSE_ERR_NONFINITE: NaN/Inf in H or plane; CPOSE_ERR_INVALID_ARG: NULL. */
int cpose_homography_decompose_known_plane(const double H[9], const double plane[4], cpose_pose *out);

#ifdef __cplusplus
}
#endif
#endif /* CPOSE_HOMOGRAPHY_H */
