/* Homography from n >= 4 point pairs: normalised DLT (Hartley & Zisserman, Alg. 4.2).
 *
 * Each pair gives two rows of A h = 0 (from x2 x (H x1) = 0). The rows are folded one by one into the
 * 9x9 triangular factor of a QR decomposition of A by Givens rotations, so any n is handled without
 * storage for A and without forming A^T A (which would square the condition number); the least-squares
 * solution (n > 4) and the exact one (n = 4) are then the right singular vector of the smallest
 * singular value of that factor, from a one-sided Jacobi SVD.
 * Output: unit Frobenius norm, and the sign for which most pairs have x2^T H x1 > 0 (x2 ~ +H x1, the
 * sign cpose_homography_decompose would choose from the same points).
 */
#include <cpose/homography.h>
#include <cpose/linalg.h>

#include "homography_internal.h"

#include <float.h>
#include <math.h>

/* Dehomogenised point, or 0 when it is at infinity / not finite. */
static int dehom(const double *x, double *u, double *v)
{
    if (!isfinite(x[0]) || !isfinite(x[1]) || !isfinite(x[2])) return -1;
    if (x[2] == 0.0) return 0;
    *u = x[0] / x[2];
    *v = x[1] / x[2];
    return isfinite(*u) && isfinite(*v);
}

/* Hartley normalisation: centroid to the origin, mean distance sqrt(2). */
static int hartley(const double *x, size_t n, double *cx, double *cy, double *s)
{
    double mx = 0.0, my = 0.0;
    for (size_t i = 0; i < n; ++i) {
        double u = 0.0, v = 0.0;
        int r = dehom(x + 3 * i, &u, &v);
        if (r < 0) return CPOSE_ERR_NONFINITE;
        if (r == 0) return CPOSE_ERR_DEGENERATE;
        mx += u;
        my += v;
    }
    mx /= (double)n;
    my /= (double)n;
    double md = 0.0;
    for (size_t i = 0; i < n; ++i) {
        double u = 0.0, v = 0.0;
        dehom(x + 3 * i, &u, &v);
        md += hypot(u - mx, v - my);
    }
    md /= (double)n;
    /* all points coincide (to 1e-12 of their distance from the origin): no scale to normalise by */
    if (!(md > 1e-12 * (fabs(mx) + fabs(my))) || !(md > 1e-300) || !isfinite(md)) return CPOSE_ERR_DEGENERATE;
    *cx = mx;
    *cy = my;
    *s = sqrt(2.0) / md;
    return CPOSE_OK;
}

/* Fold one row into the upper-triangular factor Rt (9x9) by Givens rotations. */
static void givens_fold(double Rt[81], double row[9])
{
    for (int j = 0; j < 9; ++j) {
        if (row[j] == 0.0) continue;
        double a = Rt[9 * j + j], b = row[j];
        double r = hypot(a, b), c = a / r, s = b / r;
        Rt[9 * j + j] = r;
        row[j] = 0.0;
        for (int k = j + 1; k < 9; ++k) {
            double p = Rt[9 * j + k], q = row[k];
            Rt[9 * j + k] = c * p + s * q;
            row[k] = -s * p + c * q;
        }
    }
}

/* One-sided Jacobi SVD of the 9x9 matrix M (rows of M, columns rotated): on return the columns of M
 * are orthogonal with norms = singular values and V (row-major, columns = right vectors). */
static int jacobi9(double M[81], double V[81])
{
    double f2 = 0.0;
    for (int i = 0; i < 81; ++i) {
        V[i] = (i % 10 == 0) ? 1.0 : 0.0;
        f2 += M[i] * M[i];
    }
    const double tiny = 1e-40 * f2;
    for (int sweep = 0; sweep < 60; ++sweep) {
        int rotated = 0;
        for (int p = 0; p < 8; ++p)
            for (int q = p + 1; q < 9; ++q) {
                double al = 0.0, be = 0.0, ga = 0.0;
                for (int k = 0; k < 9; ++k) {
                    al += M[9 * k + p] * M[9 * k + p];
                    be += M[9 * k + q] * M[9 * k + q];
                    ga += M[9 * k + p] * M[9 * k + q];
                }
                /* converged pair: orthogonal to the rounding of its inner product; a column below
                 * 1e-20 |M| (the null vector of exact data) rotates V by less than 1e-20 */
                if (ga == 0.0 || fabs(ga) <= 9.0 * DBL_EPSILON * sqrt(al * be)) continue;
                if (al <= tiny || be <= tiny) continue;
                rotated = 1;
                double zeta = (be - al) / (2.0 * ga);
                double t = (zeta >= 0.0 ? 1.0 : -1.0) / (fabs(zeta) + sqrt(1.0 + zeta * zeta));
                double c = 1.0 / sqrt(1.0 + t * t), s = c * t;
                for (int k = 0; k < 9; ++k) {
                    double a = M[9 * k + p], b = M[9 * k + q];
                    M[9 * k + p] = c * a - s * b;
                    M[9 * k + q] = s * a + c * b;
                    a = V[9 * k + p];
                    b = V[9 * k + q];
                    V[9 * k + p] = c * a - s * b;
                    V[9 * k + q] = s * a + c * b;
                }
            }
        if (!rotated) return CPOSE_OK;
    }
    return CPOSE_ERR_NO_CONVERGENCE;
}

int cpose_homography_dlt(const double *x1, const double *x2, size_t n, double H[9])
{
    if (!x1 || !x2 || !H) return CPOSE_ERR_INVALID_ARG;
    if (n < 4) return CPOSE_ERR_TOO_FEW_POINTS;
    /* NaN/Inf anywhere takes precedence over a degenerate point (a point at infinity) seen earlier:
     * the status must not depend on the order of the points (fuzz finding 11). */
    for (size_t i = 0; i < 3 * n; ++i)
        if (!isfinite(x1[i]) || !isfinite(x2[i])) return CPOSE_ERR_NONFINITE;
    double c1x, c1y, s1, c2x, c2y, s2;
    int st = hartley(x1, n, &c1x, &c1y, &s1);
    if (st < 0) return st;
    st = hartley(x2, n, &c2x, &c2y, &s2);
    if (st < 0) return st;

    double Rt[81] = { 0 };
    for (size_t i = 0; i < n; ++i) {
        double u1 = 0.0, v1 = 0.0, u2 = 0.0, v2 = 0.0;
        dehom(x1 + 3 * i, &u1, &v1);
        dehom(x2 + 3 * i, &u2, &v2);
        double p[3] = { s1 * (u1 - c1x), s1 * (v1 - c1y), 1.0 };
        double u = s2 * (u2 - c2x), v = s2 * (v2 - c2y);
        /* x2 x (H p) = 0, rows 1 and 2 (row 3 is a combination of them) */
        double ra[9] = { 0, 0, 0, -p[0], -p[1], -p[2], v * p[0], v * p[1], v * p[2] };
        double rb[9] = { p[0], p[1], p[2], 0, 0, 0, -u * p[0], -u * p[1], -u * p[2] };
        givens_fold(Rt, ra);
        givens_fold(Rt, rb);
    }
    double V[81];
    for (int i = 0; i < 81; ++i) /* normalised coordinates can still overflow for extreme inputs */
        if (!isfinite(Rt[i])) return CPOSE_ERR_DEGENERATE;
    st = jacobi9(Rt, V);
    if (st < 0) return st;
    double sv[9];
    int imin = 0, imax = 0;
    for (int j = 0; j < 9; ++j) {
        double s = 0.0;
        for (int k = 0; k < 9; ++k) s += Rt[9 * k + j] * Rt[9 * k + j];
        sv[j] = sqrt(s);
        if (sv[j] < sv[imin]) imin = j;
        if (sv[j] > sv[imax]) imax = j;
    }
    double s8 = HUGE_VAL;
    for (int j = 0; j < 9; ++j)
        if (j != imin && sv[j] < s8) s8 = sv[j];
    /* A two-dimensional (numerical) null space: the points do not determine H (e.g. collinear). */
    if (!(s8 > 1e-9 * sv[imax])) return CPOSE_ERR_DEGENERATE;

    double Hn[9];
    for (int k = 0; k < 9; ++k) Hn[k] = V[9 * k + imin];
    /* A rank-deficient H maps the plane to a line: three of four points collinear lands here. */
    double fn = 0.0;
    for (int k = 0; k < 9; ++k) fn += Hn[k] * Hn[k];
    if (!(fabs(cpose_mat3_det(Hn)) > 1e-10 * fn * sqrt(fn))) return CPOSE_ERR_DEGENERATE;

    /* H = T2^-1 Hn T1 */
    double T1[9] = { s1, 0, -s1 * c1x, 0, s1, -s1 * c1y, 0, 0, 1 };
    double T2i[9] = { 1.0 / s2, 0, c2x, 0, 1.0 / s2, c2y, 0, 0, 1 };
    double tmp[9];
    cpose_mat3_mul(Hn, T1, tmp);
    cpose_mat3_mul(T2i, tmp, H);
    double f = 0.0;
    for (int k = 0; k < 9; ++k) f += H[k] * H[k];
    f = sqrt(f);
    if (!(f > 0.0) || !isfinite(f)) return CPOSE_ERR_DEGENERATE;
    for (int k = 0; k < 9; ++k) H[k] /= f;
    /* the sign vote on the final (unit-norm) H, exactly as a caller would evaluate it */
    long vote = cpose__homography_sign_vote(H, x1, x2, n);
    if (vote < 0)
        for (int k = 0; k < 9; ++k) H[k] = -H[k];
    return CPOSE_OK;
}
