/* Internal interface of the gP3P module (not installed).
 *
 * The three distance-preservation quadrics of Miraldo & Araujo eq. 29, in the paper's coefficient
 * order k1..k10 (stored 0-based):
 *   f_j(a,b,c) = k[j][0] a^2 + k[j][1] b^2 + k[j][2] c^2 + k[j][3] ab + k[j][4] ac + k[j][5] bc
 *              + k[j][6] a + k[j][7] b + k[j][8] c + k[j][9],     j = 0, 1, 2 (pairs 12, 13, 23).
 * A root finder writes the real solutions (a, b, c) it finds into sol (at most max_sol) and returns
 * their count, or a negative cpose_status. Both root finders solve the same system, so the setup
 * (null space, parametrisation, polishing, decomposition) is shared by both paths.
 */
#ifndef CPOSE_GP3P_INTERNAL_H
#define CPOSE_GP3P_INTERNAL_H

#include <cpose/types.h>

/* Paper step 3: polynomial eigenvalue problem C2 a^2 + C1 a + C0, inverted and reduced to 14x14. */
int cpose__quadrics_pep14(const double k[3][10], double sol[][3], int max_sol);

/* Fast path (issue 9): hidden-variable resultant / octic in one unknown, b and c by a linear solve. */
int cpose__quadrics_octic(const double k[3][10], double sol[][3], int max_sol);

#endif
