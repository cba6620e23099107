/* Internal interface of the relpose module (not installed), shared with src/sdp.
 *
 * Vectorisation: e = vec(E) row-major, e[3r + c] = E[r][c]. The epipolar constraint of point i is
 *   x2_i^T E x1_i = a_i . e   with   a_i = x2_i (x) x1_i,   a_i[3r + c] = x2_i[r] x1_i[c],
 * so the algebraic error (paper eq. 9) is the quadratic form
 *   eta(E) = e^T C e,   C = sum_i a_i a_i^T   (9 x 9, symmetric, "data matrix"),
 * and equally eta(E) = |Rd e|^2 with Rd the 9 x 9 upper-triangular QR factor of the stacked rows
 * (Rd^T Rd = C). Both are accumulated in one streaming pass without allocation; Rd (blocked Householder)
 * is the better-conditioned one and is what the 8/7-point solvers and EMMG use. Everything after the
 * pass costs O(1) in n.
 *
 * These signatures are stable (the SDP module relies on them).
 */
#ifndef CPOSE_RELPOSE_INTERNAL_H
#define CPOSE_RELPOSE_INTERNAL_H

#include <cpose/relpose.h>

/* NULL -> INVALID_ARG, n < nmin -> TOO_FEW_POINTS, NaN/Inf -> NONFINITE (in this order), else CPOSE_OK. */
int cpose__relpose_check_input(const double *x1, const double *x2, size_t n, size_t nmin);

/* C = sum_i a_i a_i^T, full 9 x 9 row-major (both triangles written). */
void cpose__relpose_data_matrix(const double *x1, const double *x2, size_t n, double C[81]);

/* Upper-triangular Rd (9 x 9 row-major, zeros below the diagonal, diagonal >= 0) with Rd^T Rd = C,
 * by Householder updates of 32 buffered rows at a time (stack memory only). */
void cpose__relpose_data_sqrt(const double *x1, const double *x2, size_t n, double Rd[81]);

/* eta = e^T C e and eta = |Rd e|^2 for E given as 9 entries (row-major). */
double cpose__relpose_cost_C(const double C[81], const double E[9]);
double cpose__relpose_cost_sqrt(const double Rd[81], const double E[9]);

/* E = [t]x R. */
void cpose__essential_from_pose(const double R[9], const double t[3], double E[9]);

/* SVD of a 3x3 M ~ essential: rotations U, V (det +1) and s descending with M ~ U diag(s) V^T
 * (the third singular vectors are only determined up to sign; det fixed by the cross product).
 * Then E = U diag(1,1,0) V^T is the closest normalised essential matrix (E may be NULL).
 * DEGENERATE if s[1] <= 1e-12 s[0] (rank < 2), NONFINITE on NaN/Inf. */
int cpose__essential_project(const double M[9], double U[9], double V[9], double s[3], double E[9]);

/* Cheirality among the four poses equivalent to (R, t) for the algebraic error:
 * (R, t), (R, -t), (Rt R, t), (Rt R, -t) with Rt the rotation by pi about t.
 * Writes the one with most points in front of both views (t normalised to |t| = 1) and returns that
 * count; DEGENERATE if every point has (numerically) zero parallax. */
int cpose__relpose_cheirality(const double R[9], const double t[3], const double *x1, const double *x2,
                              size_t n, cpose_pose *best);

/* The best of the four (R, t) of E (as cpose_relpose_from_essential, input not re-checked): returns
 * the number of points in front (>= 0, the pose is written even for 0) or a negative status. */
int cpose__relpose_pose_from_essential(const double E[9], const double *x1, const double *x2, size_t n,
                                       cpose_pose *pose);

/* Orthonormal basis b1, b2 of the tangent plane of S^2 at the unit vector t (t, b1, b2 right-handed). */
void cpose__sphere_basis(const double t[3], double b1[3], double b2[3]);

/* Derivatives of e(R, t) = vec([t]x R) for the retraction
 *   R(w) = R exp([w]x),   t(b) = exp_t(b[0] b1 + b[1] b2)   (exponential map of S^2),
 * at w = b = 0, with the parameter order (w0, w1, w2, b0, b1):
 *   De   9 x 5 row-major, De[5m + a] = d e_m / d theta_a;
 *   D2e  (optional, may be NULL) 15 x 9: D2e[9 k + m] for the packed pairs (a <= b),
 *        k = a*5 - a*(a-1)/2 + (b - a), the second derivatives d^2 e_m / d theta_a d theta_b. */
void cpose__relpose_jacobian(const double R[9], const double t[3], double De[45], double D2e[135]);

/* Apply a step theta (5) of the retraction above. */
void cpose__relpose_retract(const double R[9], const double t[3], const double theta[5], double Rn[9],
                            double tn[3]);

/* Riemannian gradient of eta at (R, t) in the coordinates above: grad = 2 De^T C e (5 entries).
 * Computed from Rd: grad = 2 (Rd De)^T (Rd e). Returns eta. */
double cpose__relpose_gradient(const double Rd[81], const double R[9], const double t[3], double grad[5]);

/* EMMG core on the square-root data matrix: Levenberg-Marquardt from (R0, t0) (R0 a rotation, t0 != 0).
 * Fills res (R, t, E, cost, iterations, status) without the final cheirality selection.
 * Returns CPOSE_OK or CPOSE_ERR_NO_CONVERGENCE (res holds the best iterate either way). */
int cpose__relpose_emmg_sqrt(const double Rd[81], const double R0[9], const double t0[3],
                             const cpose_relpose_options *opt, cpose_relpose_result *res);

/* Fill res from a pose: t normalised, E = [t]x R, cost = |Rd e|^2, the given iterations; checks that
 * everything is finite, R is a rotation (1e-9) and |t| = 1, else res->status = NO_SOLUTION.
 * Returns res->status (CPOSE_OK or negative). */
int cpose__relpose_finish(const double Rd[81], const cpose_pose *pose, int iterations,
                          cpose_relpose_result *res);

/* Smallest right singular vector e (|e| = 1) of Rd by inverse iteration with triangular solves, and
 * s9 (its singular value) and s8_bound, an estimate of the next singular value s8 with
 * s8 / 3 <= s8_bound (and ~ s8): DEGENERATE-level tests use s8_bound. Falls back to the Jacobi SVD when the iteration
 * converges slowly (s9 ~ s8). Either output pointer s9 / s8_bound may be NULL. */
int cpose__relpose_smallest_vector(const double Rd[81], double e[9], double *s9, double *s8_bound);

/* cpose_relpose_lin on checked input with its Rd already accumulated (Rd unused for n = 7). */
int cpose__relpose_lin_sqrt(const double Rd[81], const double *x1, const double *x2, size_t n,
                            cpose_relpose_result *res);

/* Orthonormal basis F1, F2 of the two-dimensional (numerical) null space of Rd (7 points), by inverse
 * subspace iteration (Jacobi SVD fallback when slow), and s7_est, an estimate of the third-smallest
 * singular value with s7 / 6 <= s7_est (and ~ s7), for the rank test. */
int cpose__relpose_nullspace2_sqrt(const double Rd[81], double F1[9], double F2[9], double *s7_est);

/* LIN 8-point on a given Rd: closest essential E (singular values 1, 1, 0); returns 1 or DEGENERATE. */
int cpose__essential_8pt_sqrt(const double Rd[81], double E[9]);

/* x <- T^-1 x and x <- T^-T x for an n x n upper-triangular T (row stride ld), reciprocal pivots inv. */
void cpose__relpose_solve_upper(const double *T, int n, int ld, const double *inv, double *x);
void cpose__relpose_solve_upper_t(const double *T, int n, int ld, const double *inv, double *x);

#endif
