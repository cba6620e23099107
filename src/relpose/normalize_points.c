/* Pixels to normalised camera coordinates x = K^-1 (u, v, 1)^T (paper eq. 10), skew honoured.
 *
 * An upper-triangular K (the usual fx s ux; 0 fy uy; 0 0 1 of eq. 3) is solved by back substitution,
 * which is exact to rounding for each point; any other K by an LU factorisation with partial
 * pivoting (backward stable per point), and is rejected as SINGULAR when its estimated reciprocal
 * condition number is below 1e-10 (no camera matrix is that ill-conditioned, and the directions
 * K^-1 p would carry few correct digits). The result is scaled to third coordinate 1 so that eta has
 * the same weighting for any scale of K. */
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
    double LU[9];
    int piv[3];
    if (tri) {
        double m = 0.0;
        for (int i = 0; i < 9; ++i) m = fmax(m, fabs(K[i]));
        /* fx, fy, K33 must be clearly nonzero relative to the largest entry */
        if (!(fabs(K[0]) > 1e-12 * m && fabs(K[4]) > 1e-12 * m && fabs(K[8]) > 1e-12 * m))
            return CPOSE_ERR_SINGULAR;
    } else {
        double rc = 0.0;
        for (int i = 0; i < 9; ++i) LU[i] = K[i];
        int st = cpose_lu_factor(LU, 3, piv, &rc);
        if (st < 0) return st;
        if (!(rc >= 1e-10)) return CPOSE_ERR_SINGULAR;
    }
    for (size_t i = 0; i < n; ++i) {
        double u = p[2 * i], v = p[2 * i + 1], y[3];
        if (tri) {
            y[2] = 1.0 / K[8];
            y[1] = (v - K[5] * y[2]) / K[4];
            y[0] = (u - K[1] * y[1] - K[2] * y[2]) / K[0];
        } else {
            y[0] = u;
            y[1] = v;
            y[2] = 1.0;
            int st = cpose_lu_solve(LU, 3, piv, y, 1);
            if (st < 0) return st;
        }
        double a = y[0] / y[2], b = y[1] / y[2];
        /* a direction (almost) parallel to the image plane has no finite normalised point */
        if (!(fabs(y[2]) > 0.0) || !isfinite(a) || !isfinite(b)) return CPOSE_ERR_DEGENERATE;
        x[3 * i] = a;
        x[3 * i + 1] = b;
        x[3 * i + 2] = 1.0;
    }
    return CPOSE_OK;
}
