/* Pixels to normalised camera coordinates x = K^-1 (u, v, 1)^T (paper eq. 10), skew honoured.
 *
 * An upper-triangular K (the usual fx s ux; 0 fy uy; 0 0 1 of eq. 3) is solved by back substitution,
 * which is exact to rounding for each point; any other invertible K goes through its inverse. The
 * result is scaled to third coordinate 1 so that eta has the same weighting for any scale of K. */
#include <math.h>

#include <cpose/linalg.h>
#include <cpose/relpose.h>

int cpose_normalize_points(const double K[9], const double *p, size_t n, double *x)
{
    if (!K || (!p && n) || (!x && n)) return CPOSE_ERR_INVALID_ARG;
    for (int i = 0; i < 9; ++i)
        if (!isfinite(K[i])) return CPOSE_ERR_NONFINITE;
    for (size_t i = 0; i < 2 * n; ++i)
        if (!isfinite(p[i])) return CPOSE_ERR_NONFINITE;
    int tri = (K[3] == 0.0 && K[6] == 0.0 && K[7] == 0.0);
    double Ki[9];
    if (tri) {
        double m = 0.0;
        for (int i = 0; i < 9; ++i) m = fmax(m, fabs(K[i]));
        /* fx, fy, K33 must be clearly nonzero relative to the largest entry */
        if (!(fabs(K[0]) > 1e-12 * m && fabs(K[4]) > 1e-12 * m && fabs(K[8]) > 1e-12 * m))
            return CPOSE_ERR_SINGULAR;
    } else {
        int st = cpose_mat3_inv(K, Ki);
        if (st < 0) return st;
    }
    for (size_t i = 0; i < n; ++i) {
        double u = p[2 * i], v = p[2 * i + 1], y[3];
        if (tri) {
            y[2] = 1.0 / K[8];
            y[1] = (v - K[5] * y[2]) / K[4];
            y[0] = (u - K[1] * y[1] - K[2] * y[2]) / K[0];
        } else {
            for (int r = 0; r < 3; ++r) y[r] = Ki[3 * r] * u + Ki[3 * r + 1] * v + Ki[3 * r + 2];
        }
        if (!(fabs(y[2]) > 0.0)) return CPOSE_ERR_DEGENERATE; /* point at infinity of the image plane */
        x[3 * i] = y[0] / y[2];
        x[3 * i + 1] = y[1] / y[2];
        x[3 * i + 2] = 1.0;
    }
    return CPOSE_OK;
}
