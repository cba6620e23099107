/* cpose/types.h - shared conventions: the pose type, status codes, version.
 *
 * Conventions used by every cpose module:
 *   - matrices are row-major double arrays (R[3*i + j] is row i, column j);
 *   - a pose maps world (or source-view) coordinates to camera coordinates:
 *       p_cam = R p_world + t;
 *   - solvers return a solution count >= 0, or a negative cpose_status.
 * Nothing in cpose allocates, keeps global state or performs I/O.
 */
#ifndef CPOSE_TYPES_H
#define CPOSE_TYPES_H

#ifndef CPOSE_CDEF /* the cffi binding preprocesses this header without system headers */
#include <stddef.h>
#endif

#define CPOSE_VERSION_MAJOR 0
#define CPOSE_VERSION_MINOR 1
#define CPOSE_VERSION_PATCH 0
#define CPOSE_VERSION_STRING "0.1.0"

#ifdef __cplusplus
extern "C" {
#endif

/* Rigid transformation p_cam = R p_world + t, R row-major. */
typedef struct {
    double R[9];
    double t[3];
} cpose_pose;

/* Status codes. Every negative value is an error; 0 is success. */
typedef enum {
    CPOSE_OK = 0,
    CPOSE_ERR_INVALID_ARG = -1,      /* NULL pointer, size or option out of range */
    CPOSE_ERR_NONFINITE = -2,        /* NaN or Inf in the input */
    CPOSE_ERR_DEGENERATE = -3,       /* degenerate geometry (coincident/collinear points, parallel rays, ...) */
    CPOSE_ERR_NO_CONVERGENCE = -4,   /* an iterative method did not converge */
    CPOSE_ERR_BUFFER_TOO_SMALL = -5, /* caller-provided output is too small */
    CPOSE_ERR_TOO_FEW_POINTS = -6,   /* fewer points than the method needs */
    CPOSE_ERR_NO_SOLUTION = -7,      /* well-posed input but no solution passed validation */
    CPOSE_ERR_SINGULAR = -8,         /* singular matrix in a linear-algebra kernel */
    CPOSE_ERR_NOT_SUPPORTED = -9     /* option not available in this build (e.g. LAPACKE backend) */
} cpose_status;

/* Static English description of a status (or of a non-negative count: "ok"). Never NULL. */
const char *cpose_status_str(int status);

/* Library version as "MAJOR.MINOR.PATCH"; equals CPOSE_VERSION_STRING of the headers it was built with. */
const char *cpose_version(void);

/* Packed version MAJOR*10000 + MINOR*100 + PATCH of the built library. */
int cpose_version_number(void);

#ifdef __cplusplus
}
#endif
#endif /* CPOSE_TYPES_H */
