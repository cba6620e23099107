/* cpose/sdp.h - global minimum of the algebraic error over the essential manifold by a convex LMI.
 *
 * Minimises eta = y^T P y over R = Omega(r), |r| = |t| = 1, y = q(r) (x) t in R^30, through the
 * square matricial representation relaxation of G. Chesi, "Estimation of the camera pose from image
 * point correspondences through the essential matrix and convex optimization" (Section III, eq. 34),
 * and returns a rigorous lower bound (certificate) with the estimate.
 */
#ifndef CPOSE_SDP_H
#define CPOSE_SDP_H

#include "types.h"
#include "relpose.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
    CPOSE_SDP_PATH_FAST = 1,   /* first-order certificate (alternating projections) at the polished
                                  local optimum */
    CPOSE_SDP_PATH_FULL = 2,   /* second-order certificate: interior-point (barrier Newton) method on
                                  the dual LMI reduced to the complement of the two minimisers; with
                                  full_sdp also after the moment ADMM (the primal of eq. 34) */
    CPOSE_SDP_PATH_SEARCH = 3  /* multi-start local search found a better minimum, then certified */
};

typedef struct {
    double gap_tol;        /* certified when relative gap <= gap_tol; <= 0: 1e-6 */
    int max_iterations;    /* cap on the Newton steps of the second-order certificate; <= 0: 120 */
    int full_sdp;          /* nonzero: skip the first-order certificate (ADMM + second-order only) */
    int use_lapacke;       /* nonzero: eigen-decompositions through LAPACKE dsyevr. Honoured only by
                              cpose_relpose_sdp_lapacke (cpose/sdp_lapacke.h, library cpose_lapacke,
                              built with CPOSE_WITH_LAPACKE); the libm-only core cpose_relpose_sdp
                              cannot link LAPACKE and returns CPOSE_ERR_NOT_SUPPORTED */
} cpose_sdp_options;

typedef struct {
    double lower_bound;    /* s_cert: rigorous lower bound on min eta */
    double gap;            /* (eta(R,t) - s_cert) / eta(R,t) */
    int certified;         /* gap <= gap_tol */
    int iterations;
    int path;              /* CPOSE_SDP_PATH_* that produced the answer */
    double primal_residual;
    double dual_residual;
} cpose_sdp_report;

/* Global minimiser (R, t) of eta with a certificate. x1, x2: n x 3 normalised homogeneous points,
 * n >= 7. opt may be NULL (defaults), rep may be NULL. No allocation for any n (one streaming pass
 * over the points, then O(1)). Returns CPOSE_OK with res filled (the four-fold ambiguity resolved by
 * cheirality) and rep->certified telling whether the gap reached gap_tol (an uncertified answer is
 * still the best point found, with a valid but looser lower bound); or a negative status:
 * INVALID_ARG (NULL, gap_tol >= 1 or NaN), TOO_FEW_POINTS, NONFINITE, DEGENERATE, NOT_SUPPORTED.
 * rep->lower_bound is rigorous up to the rounding of one 30 x 30 eigenvalue computation; when eta is
 * below its rounding floor (noise-free data) lower_bound = 0, gap = 0 and certified = 1.
 * rep->iterations counts all iterations (local refinement, certificate iterations and Newton steps, ADMM);
 * rep->primal_residual: sum of |class sums| of the multiplier matrix Q(alpha) (0 for an exact
 * zero polynomial); rep->dual_residual: max(0, -lambda_min) of the scaled Z = P / eta - S + Q.
 * Stack: about 330 KB in the worst case (mostly the 209 x 209 Schur matrix of the second-order stage). */
int cpose_relpose_sdp(const double *x1, const double *x2, size_t n,
                      const cpose_sdp_options *opt, cpose_relpose_result *res, cpose_sdp_report *rep);

#ifdef __cplusplus
}
#endif
#endif /* CPOSE_SDP_H */
