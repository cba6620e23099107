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
} cpose_homography_motion;

/* DLT with Hartley normalisation, n >= 4 (least squares for n > 4). H is scaled to unit Frobenius norm. */
int cpose_homography_dlt(const double *x1, const double *x2, size_t n, double H[9]);

/* Four solutions of eq. 6 when x1/x2 are NULL (H taken with the caller's sign, any scale);
 * with points, only those putting the points in front of both cameras, best first. */
int cpose_homography_decompose(const double H[9], const double *x1, const double *x2, size_t n,
                               cpose_homography_motion out[4]);

/* Known plane (pi_bar, pi_0) in source coordinates: points X on it satisfy pi_bar^T X = pi_0,
 * pi_0 != 0 (paper eq. 4: H = R + t pi_bar^T / pi_0). H is metric up to scale and sign.
 * Returns 1 and the unique pose (Theorem 1), or a negative status. */
int cpose_homography_decompose_known_plane(const double H[9], const double plane[4], cpose_pose *out);

#ifdef __cplusplus
}
#endif
#endif /* CPOSE_HOMOGRAPHY_H */
