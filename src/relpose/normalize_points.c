/* Pixels to normalised camera coordinates x = K^-1 (u, v, 1)^T (paper eq. 10), skew honoured.
 *
 * Any invertible K is accepted (the usual upper-triangular fx s ux; 0 fy uy; 0 0 1 of eq. 3 or a
 * general one) through an LU factorisation with partial pivoting, backward stable per point. The rows
 * of K (and of (u, v, 1)) are first scaled to unit max-norm: a change of pixel units (K -> T K,
 * p -> T p) then leaves the condition test unchanged, so results are scale invariant. K is rejected
 * as SINGULAR when the reciprocal condition estimate of the equilibrated K is below 1e-10 (no camera
 * matrix is that ill-conditioned, and the directions K^-1 p would carry few correct digits). The
 * result is scaled to third coordinate 1 so that eta has the same weighting for any scale of K. */
#include <float.h>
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
    /* LU with partial pivoting; for the usual upper-triangular K it does no pivoting and is plain back
     * substitution. Its reciprocal condition estimate rejects K that no camera has. */
    double LU[9], rs[3], rc = 0.0;
    int piv[3];
    for (int i = 0; i < 3; ++i) {
        double m = fmax(fabs(K[3 * i]), fmax(fabs(K[3 * i + 1]), fabs(K[3 * i + 2])));
        if (!(m >= DBL_MIN)) return CPOSE_ERR_SINGULAR; /* zero (or subnormal: 1/m overflows) row */
        rs[i] = 1.0 / m;
        for (int j = 0; j < 3; ++j) LU[3 * i + j] = K[3 * i + j] * rs[i];
    }
    int st = cpose_lu_factor(LU, 3, piv, &rc);
    if (st < 0) return st;
    if (!(rc >= 1e-10)) return CPOSE_ERR_SINGULAR;
    for (size_t i = 0; i < n; ++i) {
        double y[3] = { p[2 * i] * rs[0], p[2 * i + 1] * rs[1], rs[2] };
        st = cpose_lu_solve(LU, 3, piv, y, 1);
        if (st < 0) return st;
        double a = y[0] / y[2], b = y[1] / y[2];
        /* a direction (almost) parallel to the image plane has no usable normalised point (beyond
         * 1e150 every product formed downstream overflows) */
        if (!(fabs(y[2]) > 0.0) || !(fabs(a) <= 1e150) || !(fabs(b) <= 1e150)) return CPOSE_ERR_DEGENERATE;
        x[3 * i] = a;
        x[3 * i + 1] = b;
        x[3 * i + 2] = 1.0;
    }
    return CPOSE_OK;
}
