/* cpose/relpose.h - relative pose through the essential matrix: LIN 8-point, LIN 7-point, EMMG.
 *
 * Minimises the algebraic error eta = sum_i (x2_i^T E x1_i)^2 (G. Chesi, "Estimation of the camera
 * pose from image point correspondences through the essential matrix and convex optimization",
 * eq. 9) with the paper's baselines (Section IV).
 *
 * Conventions: normalised homogeneous points x = K^-1 p, row-major n x 3; x1 in view 1, x2 in view 2.
 * A relative pose maps view-1 camera coordinates to view 2: X2 = R X1 + t, E = [t]x R,
 * x2^T E x1 = 0, |t| = 1. (The paper writes m_i^T E m*_i with X = R X* + t: its F* is our view 1.)
 */
#ifndef CPOSE_RELPOSE_H
#define CPOSE_RELPOSE_H

#include "types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int max_iterations;    /* <= 0: default */
    double rel_tol;        /* relative decrease of eta to stop; <= 0: default */
    unsigned flags;        /* reserved, 0 */
} cpose_relpose_options;

typedef struct {
    double R[9];
    double t[3];           /* unit norm */
    double E[9];           /* [t]x R */
    double cost;           /* eta */
    int iterations;
    int status;            /* cpose_status of the estimate */
} cpose_relpose_result;

/* Pixels p (n x 2) to normalised homogeneous points x (n x 3) with the full K^-1 (skew honoured). */
int cpose_normalize_points(const double K[9], const double *p, size_t n, double *x);

int cpose_essential_8pt(const double *x1, const double *x2, size_t n, double E[9]);        /* n >= 8 */
int cpose_essential_7pt(const double *x1, const double *x2, double E[3][9]);               /* n = 7, <= 3 */
int cpose_relpose_from_essential(const double E[9], const double *x1, const double *x2, size_t n,
                                 cpose_pose *pose);                                        /* 4-fold + cheirality */
int cpose_relpose_emmg(const double *x1, const double *x2, size_t n, const cpose_pose *init,
                       const cpose_relpose_options *opt, cpose_relpose_result *res);

#ifdef __cplusplus
}
#endif
#endif /* CPOSE_RELPOSE_H */
