/* Two-dimensional null space of the square-root data matrix Rd (the 7-point pencil), by inverse
 * subspace iteration with triangular solves, and a rank test for the third-smallest singular value.
 *
 * Same scheme as the 8-point's single vector (essential_8pt.c): tiny pivots of Rd are raised to
 * 4 eps |Rd|_F, so a (near-)singular Rd maps any start onto its null space; each step applies
 * (Rd^T Rd)^-1 to two vectors and re-orthonormalises them (rate (s8/s7)^2). Rank test: with K the two
 * coordinates where the 2 x 2 block X_K of the basis has the largest smallest singular value, every
 * unit u with u_K = 0 has |Rd u| >= s7 sigma_min(X_K), so Rd with those two columns deleted
 * (re-triangularised, 7 x 7) has smallest singular value in [s7 sigma_min(X_K), s7]. A Jacobi SVD
 * takes over when the iteration converges slowly. */
#include <float.h>
#include <math.h>

#include <cpose/linalg.h>

#include "relpose_internal.h"

static void pivots(const double *T, int n, int ld, double delta, double *inv)
{
    for (int i = 0; i < n; ++i) {
        double d = T[ld * i + i];
        if (fabs(d) < delta) d = d < 0.0 ? -delta : delta;
        inv[i] = 1.0 / d;
    }
}

static double dot9(const double *a, const double *b)
{
    double s = 0.0;
    for (int i = 0; i < 9; ++i) s += a[i] * b[i];
    return s;
}

/* Orthonormalise the two 9-vectors (Gram-Schmidt twice); 0 if they are dependent. */
static int orth2(double a[9], double b[9])
{
    double na = sqrt(dot9(a, a));
    if (!(na > 0.0) || !isfinite(na)) return 0;
    for (int i = 0; i < 9; ++i) a[i] /= na;
    for (int pass = 0; pass < 2; ++pass) {
        double d = dot9(a, b);
        for (int i = 0; i < 9; ++i) b[i] -= d * a[i];
    }
    double nb = sqrt(dot9(b, b));
    if (!(nb > 1e-300) || !isfinite(nb)) return 0;
    for (int i = 0; i < 9; ++i) b[i] /= nb;
    return 1;
}

static int svd_fallback(const double Rd[81], double F1[9], double F2[9], double *s7)
{
    double V[81], sv[9];
    int st = cpose_svd_jacobi(Rd, 9, 9, sv, V);
    /* only reached when the smallest singular values are nearly equal: an SVD that does not converge
     * there (extreme dynamic range) leaves the null space undetermined */
    if (st == CPOSE_ERR_NO_CONVERGENCE) return CPOSE_ERR_DEGENERATE;
    if (st < 0) return st;
    for (int i = 0; i < 9; ++i) {
        F1[i] = V[9 * i + 7];
        F2[i] = V[9 * i + 8];
    }
    *s7 = sv[6];
    return CPOSE_OK;
}

int cpose__relpose_nullspace2_sqrt(const double Rd[81], double F1[9], double F2[9], double *s7_est)
{
    double fro = 0.0;
    for (int i = 0; i < 81; ++i) fro += Rd[i] * Rd[i];
    fro = sqrt(fro);
    if (!isfinite(fro)) return CPOSE_ERR_NONFINITE;
    if (fro == 0.0) return CPOSE_ERR_DEGENERATE;
    const double delta = 4.0 * DBL_EPSILON * fro;
    double inv[9], a[9], b[9];
    pivots(Rd, 9, 9, delta, inv);
    for (int i = 0; i < 9; ++i) {
        a[i] = 1.0;
        b[i] = (i & 1) ? -1.0 : 1.0;
    }
    b[8] = 0.5; /* not orthogonal to the last pivot direction, not parallel to a */
    cpose__relpose_solve_upper(Rd, 9, 9, inv, a);
    cpose__relpose_solve_upper(Rd, 9, 9, inv, b);
    if (!orth2(a, b)) return svd_fallback(Rd, F1, F2, s7_est);
    int conv = 0;
    double prev = HUGE_VAL;
    for (int it = 0; it < 40 && !conv; ++it) {
        double za[9], zb[9];
        for (int i = 0; i < 9; ++i) {
            za[i] = a[i];
            zb[i] = b[i];
        }
        cpose__relpose_solve_upper_t(Rd, 9, 9, inv, za);
        cpose__relpose_solve_upper(Rd, 9, 9, inv, za);
        cpose__relpose_solve_upper_t(Rd, 9, 9, inv, zb);
        cpose__relpose_solve_upper(Rd, 9, 9, inv, zb);
        if (!orth2(za, zb)) break;
        /* subspace change: the part of the new basis outside the old span */
        double d = 0.0;
        for (int c = 0; c < 2; ++c) {
            const double *z = c ? zb : za;
            double pa = dot9(a, z), pb = dot9(b, z), r2 = 0.0;
            for (int i = 0; i < 9; ++i) {
                double r = z[i] - pa * a[i] - pb * b[i];
                r2 += r * r;
            }
            d = fmax(d, sqrt(r2));
        }
        for (int i = 0; i < 9; ++i) {
            a[i] = za[i];
            b[i] = zb[i];
        }
        double r = d / prev;
        if (d <= 8.0 * DBL_EPSILON) conv = 1;
        else if (it == 0) { /* no rate yet */
        } else if (r >= 0.5) {
            if (d <= 1e-10) conv = 1; /* rounding floor */
            else break;               /* slow: s8 ~ s7 */
        } else if (d * r / (1.0 - r) <= 8.0 * DBL_EPSILON) conv = 1;
        prev = d;
    }
    if (!conv) return svd_fallback(Rd, F1, F2, s7_est);
    for (int i = 0; i < 9; ++i) {
        F1[i] = a[i];
        F2[i] = b[i];
    }
    /* rank test: delete the two coordinates with the best-conditioned 2 x 2 block of the basis */
    int k1 = 0, k2 = 1;
    double best = -1.0;
    for (int p = 0; p < 9; ++p)
        for (int q = p + 1; q < 9; ++q) {
            /* smallest singular value of [a_p b_p; a_q b_q] */
            double m00 = a[p], m01 = b[p], m10 = a[q], m11 = b[q];
            double f = m00 * m00 + m01 * m01 + m10 * m10 + m11 * m11, det = fabs(m00 * m11 - m01 * m10);
            double disc = sqrt(fmax(f * f - 4.0 * det * det, 0.0));
            double smin = sqrt(fmax(0.5 * (f - disc), 0.0));
            if (smin > best) {
                best = smin;
                k1 = p;
                k2 = q;
            }
        }
    double T[9][7];
    for (int i = 0; i < 9; ++i)
        for (int j = 0, c = 0; c < 9; ++c) {
            if (c == k1 || c == k2) continue;
            T[i][j++] = c >= i ? Rd[9 * i + c] : 0.0;
        }
    for (int k = 0; k < 7; ++k) { /* Householder QR of the 9 x 7 block */
        double xx = 0.0;
        for (int i = k; i < 9; ++i) xx += T[i][k] * T[i][k];
        double nrm = sqrt(xx);
        if (nrm == 0.0) continue;
        double beta = T[k][k] >= 0.0 ? -nrm : nrm, v0 = T[k][k] - beta, tau = -v0 / beta;
        for (int i = k + 1; i < 9; ++i) T[i][k] /= v0;
        T[k][k] = beta;
        for (int j = k + 1; j < 7; ++j) {
            double s = T[k][j];
            for (int i = k + 1; i < 9; ++i) s += T[i][k] * T[i][j];
            s *= tau;
            T[k][j] -= s;
            for (int i = k + 1; i < 9; ++i) T[i][j] -= s * T[i][k];
        }
    }
    double invT[7], y[7], ny = 0.0;
    pivots(&T[0][0], 7, 7, delta, invT);
    for (int i = 0; i < 7; ++i) y[i] = 1.0;
    cpose__relpose_solve_upper(&T[0][0], 7, 7, invT, y);
    for (int i = 0; i < 7; ++i) ny += y[i] * y[i];
    ny = sqrt(ny);
    for (int i = 0; i < 7; ++i) y[i] /= ny;
    cpose__relpose_solve_upper_t(&T[0][0], 7, 7, invT, y);
    cpose__relpose_solve_upper(&T[0][0], 7, 7, invT, y);
    double rho = 0.0;
    for (int i = 0; i < 7; ++i) rho += y[i] * y[i];
    rho = sqrt(rho);
    *s7_est = (rho > 0.0 && isfinite(rho)) ? 1.0 / sqrt(rho) : 0.0;
    return CPOSE_OK;
}
