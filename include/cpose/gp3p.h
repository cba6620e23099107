/* cpose/gp3p.h - minimal generalized absolute pose (3 points, 3 Plücker lines) and central P3P.
 *
 * Solves  (R p_i + t) x d_i = m_i  (point i lies on line i), i = 1..3,
 * by the homography method of P. Miraldo and H. Araujo, "Direct Solution to the Minimal
 * Generalized Pose" (plane homography, three quadrics, polynomial eigenvalue problem,
 * homography decomposition).
 * Two routes, the same solution sets (tools/bench/results/gp3p.md):
 *   default (no method flag) = CPOSE_GP3P_OCTIC: the quadrics intersected through a degree-8
 *     polynomial, the pose computed directly on the known plane (the fast route, 7-10x faster);
 *   CPOSE_GP3P_PEP14: the paper's four steps (14x14 polynomial eigenvalue problem, Ma et al.'s
 *     homography decomposition with the known plane selecting the solution, Theorem 1), with a
 *     final Gauss-Newton polish of every pose.
 *
 * Layout: every 3x3 input array holds item i in row i (points_world[3*i + k]).
 * Lines are Plücker (d, m) with m = x × d for any point x on the line (camera frame).
 * A returned pose maps world to camera: p_cam = R p_world + t.
 * Return: number of poses written (0..8, 0..4 for P3P), or a negative cpose_status:
 *   CPOSE_ERR_INVALID_ARG  NULL pointer, unknown flag bits or both method flags (checked before
 *                          the data)
 *   CPOSE_ERR_NONFINITE    NaN/Inf anywhere in the input (whatever else is wrong with the data)
 *   CPOSE_ERR_DEGENERATE   coincident or collinear points, zero directions, all three directions
 *                          parallel (a free translation along them; two parallel rays of a generalized
 *                          camera are an ordinary, solved case),
 *                          lines that are not Plücker lines: |d·m| > 1e-6 |d| max(|m|, s) (s: the
 *                          spread of the points). Below that (float32 data, say) the moment is
 *                          projected onto d⊥ and the poses satisfy the projected lines, so the
 *                          incidence with the caller's m is off by at most that parallel part.
 *   CPOSE_ERR_NO_CONVERGENCE the eigenvalue iteration of the CPOSE_GP3P_PEP14 route did not converge
 *                          (seen only on inputs whose entries span hundreds of orders of magnitude)
 * Every returned pose satisfies the three incidences to a tolerance relative to the data scale.
 */
#ifndef CPOSE_GP3P_H
#define CPOSE_GP3P_H

#include "types.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
    CPOSE_FRONT_ONLY = 1u,   /* keep only poses with every point in front along its ray: d_i·(p_i^c - o_i) > 0 */
    CPOSE_GP3P_PEP14 = 2u,   /* the paper's route: 14x14 polynomial eigenvalue problem + Ma decomposition */
    CPOSE_GP3P_OCTIC = 4u,   /* the fast route (the default): degree-8 polynomial + direct known-plane pose */
    CPOSE_GP3P_POLISH = 8u   /* one Gauss-Newton step on the incidences for every pose (the PEP14 route always
                              * does it): on the default route ~+78 % instructions, median error as PEP14's */
};

int cpose_gp3p(const double points_world[9], const double line_dirs[9],
               const double line_moments[9], cpose_pose poses[8]);

/* cpose_gp3p uses the default route (CPOSE_GP3P_OCTIC). */
/* Rays given as origin + direction (directions need not be unit). flags: CPOSE_FRONT_ONLY,
 * at most one of CPOSE_GP3P_PEP14 / CPOSE_GP3P_OCTIC (neither: the default, CPOSE_GP3P_OCTIC), and
 * CPOSE_GP3P_POLISH. */
int cpose_gp3p_rays(const double points_world[9], const double ray_origins[9],
                    const double ray_dirs[9], unsigned flags, cpose_pose poses[8]);

/* Batch of n independent gP3P problems (arrays of n consecutive 3x3 blocks, layout as cpose_gp3p):
 * poses[8*i ..] and counts[i] receive the result of cpose_gp3p (default route) on problem i (a count, or a negative
 * status for that problem). Returns CPOSE_OK, or CPOSE_ERR_INVALID_ARG for NULL arrays. */
int cpose_gp3p_batch(const double *points_world, const double *line_dirs, const double *line_moments,
                     size_t n, cpose_pose *poses, int *counts);

/* Central case: bearings through the camera centre (need not be unit). Only poses with all
 * three points in front of the camera are returned (at most 4). Every returned pose is validated:
 * |R^T R - I| <= 1e-9 and, for each point, (R X_i + t) . f_i > 0 and
 * |(R X_i + t) x f_i|^2 <= 1e-18 |R X_i + t|^2 + (64 eps (|X_i|_max + |t|_max))^2  (f_i unit; the second
 * term is the rounding of R X_i + t itself). Candidates that fail are dropped, so 0 is returned
 * (not an error status) when no pose passes; the statuses are those listed above. */
int cpose_p3p(const double points_world[9], const double bearings[9], cpose_pose poses[4]);

#ifdef __cplusplus
}
#endif
#endif /* CPOSE_GP3P_H */
