/* cpose/relpose.h - relative pose through the essential matrix: LIN 8-point, LIN 7-point, EMMG.
 *
 * Minimises the algebraic error eta = sum_i (x2_i^T E x1_i)^2 (G. Chesi, "Estimation of the camera
 * pose from image point correspondences through the essential matrix and convex optimization",
 * eq. 9) with the paper's baselines (Section IV).
 *
 * Conventions: normalised homogeneous points x = K^-1 p, row-major n x 3; x1 in view 1, x2 in view 2.
 * A relative pose maps view-1 camera coordinates to view 2: X2 = R X1 + t, E = [t]x R,
 * x2^T E x1 = 0, |t| = 1. (The paper writes m_i^T E m*_i with X = R X* + t: its F* is our view 1.)
 *
 * Essential matrices returned by the solvers are normalised to singular values (1, 1, 0), i.e.
 * E = [t]x R with |t| = 1, and are defined up to sign. "In front" means positive depths lambda in
 * lambda2 x2 = lambda1 R x1 + t (for x = K^-1 p with third coordinate 1 this is positive z).
 * All functions are allocation-free for any n: the data enter through one streaming pass.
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

/* Pixels p (n x 2) to normalised homogeneous points x (n x 3) with the full K^-1 (skew honoured),
 * third coordinate 1. SINGULAR for a K with reciprocal condition < 1e-10, DEGENERATE for a pixel
 * whose ray is (nearly) parallel to the image plane (only possible for a non-triangular K). */
int cpose_normalize_points(const double K[9], const double *p, size_t n, double *x);

int cpose_essential_8pt(const double *x1, const double *x2, size_t n, double E[9]);        /* n >= 8 */
int cpose_essential_7pt(const double *x1, const double *x2, double E[3][9]);               /* n = 7, <= 3 */
int cpose_relpose_from_essential(const double E[9], const double *x1, const double *x2, size_t n,
                                 cpose_pose *pose);                                        /* 4-fold + cheirality */
int cpose_relpose_emmg(const double *x1, const double *x2, size_t n, const cpose_pose *init,
                       const cpose_relpose_options *opt, cpose_relpose_result *res);

/* Details of the functions above.
 * cpose_essential_8pt: linear least squares min |A e|, |e| = 1 over the entries of E (rows
 *   a_i = x2_i (x) x1_i), then the closest essential matrix; returns 1, or TOO_FEW_POINTS (n < 8),
 *   NONFINITE, DEGENERATE (null space of dimension > 1: identical points, pure rotation, planar scene).
 * cpose_essential_7pt: the 2-D null space pencil and the cubic det(E) = 0; returns the number of real
 *   solutions (1..3), each projected to the closest essential matrix, sorted by the paper's rule
 *   (the pencil member whose singular values best match (s, s, 0), i.e. largest s2/s1, first).
 * cpose_relpose_from_essential: the four (R, t) of E = U diag(1,1,0) V^T and the one that puts most
 *   points in front of both cameras; returns that number of points (>= 1), NO_SOLUTION if none is in
 *   front, DEGENERATE for a rank < 2 E or zero parallax.
 * cpose_relpose_emmg: Riemannian Levenberg-Marquardt (Gauss-Newton plus the exact second-order term)
 *   on SO(3) x S^2 minimising eta, started from init (or from cpose_relpose_lin when init is NULL);
 *   opt may be NULL (defaults: 100 iterations, rel_tol 1e-15). Stops when an accepted step decreases
 *   eta by <= rel_tol * eta, or at the rounding floor of eta (where steps are accepted only if they
 *   halve the gradient); the final pose is re-selected for
 *   cheirality. Returns CPOSE_OK, or CPOSE_ERR_NO_CONVERGENCE (res still holds the best pose) when
 *   the iteration cap is hit, CPOSE_ERR_NO_SOLUTION when no branch puts a majority of the points in
 *   front (res still holds the local minimum), or the LIN / input errors. eta(result) <= eta(init). */

/* Rule choosing one of the up to three 7-point solutions. */
typedef enum {
    CPOSE_RELPOSE_7PT_SINGULAR_VALUES = 0, /* the paper's rule: best (s, s, 0) singular-value match */
    CPOSE_RELPOSE_7PT_MIN_COST = 1         /* lowest eta of the projected E among cheirality-valid poses */
} cpose_relpose_7pt_rule;

/* LIN for n = 7 with the chosen rule, then cheirality. res->cost is eta of the essential matrix.
 * NO_SOLUTION when no candidate puts a majority of the points in front; res then holds the candidate
 * with most points in front (a valid pose, not validated). */
int cpose_relpose_7pt(const double *x1, const double *x2, int rule, cpose_relpose_result *res);

/* LIN: 8-point for n >= 8, 7-point (paper's rule) for n = 7, then cheirality (a majority of the points
 * must be in front, else NO_SOLUTION, with res holding the best branch as for cpose_relpose_7pt).
 * Returns CPOSE_OK or a negative status (also in res->status). */
int cpose_relpose_lin(const double *x1, const double *x2, size_t n, cpose_relpose_result *res);

/* Algebraic error eta = sum_i (x2_i^T E x1_i)^2 (eq. 9); NONFINITE also when the sum overflows. */
int cpose_relpose_algebraic_error(const double *x1, const double *x2, size_t n, const double E[9],
                                  double *eta);

#ifdef __cplusplus
}
#endif
#endif /* CPOSE_RELPOSE_H */
