/* Internal interface shared by the src/homography files (not installed). */
#ifndef CPOSE_HOMOGRAPHY_INTERNAL_H
#define CPOSE_HOMOGRAPHY_INTERNAL_H

#include <stddef.h>

/* Sign vote of x2 ~ +H x1 (positive depth in both views): the number of points with x2^T H x1 > 0
 * minus the number with x2^T H x1 < 0. */
long cpose__homography_sign_vote(const double H[9], const double *x1, const double *x2, size_t n);

#endif
