/* LIN for n >= 8 (paper Section IV-A, item 1): linear least squares on the entries of E, then the
 * closest essential matrix.
 *
 * min |A e| s.t. |e| = 1 with A the stacked rows a_i = x2_i (x) x1_i is solved on the 9 x 9 QR
 * factor Rd of A (one streaming pass, O(1) memory), whose right singular vectors are those of A: this
 * keeps the conditioning of A instead of the kappa^2 of the normal matrix C = A^T A. The smallest
 * right singular vector of the triangular Rd comes from inverse iteration (two 9 x 9 triangular
 * solves per step, rate (s9/s8)^2; noise-free data converge in one or two steps), the rank test from
 * the same iteration on Rd with one column deleted (within a factor 3 of s8, see below); a Jacobi
 * SVD takes over when s9 ~ s8. The solution is then projected to U diag(1,1,0) V^T. */
#include <float.h>
#include <math.h>

#include <cpose/linalg.h>

#include "relpose_internal.h"

/* The 8th singular value below this fraction of |Rd|_F means a null space of dimension >= 2
 * (identical points, pure rotation, planar scene...): no unique E. */
static const double kRankTol = 1e-10;

/* Triangular solves with an n x n upper-triangular T (row stride ld) whose reciprocal pivots are inv:
 * x <- T^-1 x and x <- T^-T x (shared with nullspace2_sqrt.c through relpose_internal.h). */
void cpose__relpose_solve_upper(const double *T, int n, int ld, const double *inv, double *x)
{
    for (int i = n - 1; i >= 0; --i) {
        double s = x[i];
        for (int j = i + 1; j < n; ++j) s -= T[ld * i + j] * x[j];
        x[i] = s * inv[i];
    }
}

void cpose__relpose_solve_upper_t(const double *T, int n, int ld, const double *inv, double *x)
{
    for (int i = 0; i < n; ++i) {
        double s = x[i];
        for (int j = 0; j < i; ++j) s -= T[ld * j + i] * x[j];
        x[i] = s * inv[i];
    }
}

static double normalise(double *x, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; ++i) s += x[i] * x[i];
    s = sqrt(s);
    if (s > 0.0 && isfinite(s))
        for (int i = 0; i < n; ++i) x[i] /= s;
    return s;
}

/* Reciprocal pivots, tiny pivots raised to delta (LAPACK-style perturbation for inverse iteration:
 * a singular T then maps almost everything onto its null vector). */
static void pivots(const double *T, int n, int ld, double delta, double *inv)
{
    for (int i = 0; i < n; ++i) {
        double d = T[ld * i + i];
        if (fabs(d) < delta) d = d < 0.0 ? -delta : delta;
        inv[i] = 1.0 / d;
    }
}

static int svd_fallback(const double Rd[81], double e[9], double *s9, double *s8)
{
    double V[81], sv[9];
    int st = cpose_svd_jacobi(Rd, 9, 9, sv, V);
    /* only reached when the smallest singular values are nearly equal: an SVD that does not converge
     * there (extreme dynamic range) leaves the null space undetermined */
    if (st == CPOSE_ERR_NO_CONVERGENCE) return CPOSE_ERR_DEGENERATE;
    if (st < 0) return st;
    for (int i = 0; i < 9; ++i) e[i] = V[9 * i + 8];
    if (!(normalise(e, 9) > 0.0)) return CPOSE_ERR_DEGENERATE;
    if (s9) *s9 = sv[8];
    if (s8) *s8 = sv[7];
    return CPOSE_OK;
}

int cpose__relpose_smallest_vector(const double Rd[81], double e[9], double *s9, double *s8_bound)
{
    double fro = 0.0;
    for (int i = 0; i < 81; ++i) fro += Rd[i] * Rd[i];
    fro = sqrt(fro);
    if (!isfinite(fro)) return CPOSE_ERR_NONFINITE;
    if (fro == 0.0) return CPOSE_ERR_DEGENERATE;
    const double delta = 4.0 * DBL_EPSILON * fro;
    double inv[9], x[9], z[9];
    pivots(Rd, 9, 9, delta, inv);
    /* inverse iteration x <- (Rd^T Rd)^-1 x; the rate is (s9/s8)^2 */
    for (int i = 0; i < 9; ++i) x[i] = 1.0;
    cpose__relpose_solve_upper(Rd, 9, 9, inv, x);
    normalise(x, 9);
    /* Stopping: converged when the step is at rounding level, or when the predicted remaining error
     * d r / (1 - r) (r = ratio of successive steps) is; a ratio >= 1/2 means either the rounding floor
     * (the iterate jitters at ~eps kappa: small steps, accepted) or slow convergence, s9 ~ s8 (larger
     * steps: the Jacobi SVD decides instead). */
    int conv = 0;
    double prev = HUGE_VAL;
    for (int it = 0; it < 40 && !conv; ++it) {
        for (int i = 0; i < 9; ++i) z[i] = x[i];
        cpose__relpose_solve_upper_t(Rd, 9, 9, inv, z);
        cpose__relpose_solve_upper(Rd, 9, 9, inv, z);
        if (!(normalise(z, 9) > 0.0)) break;
        double dp = 0.0, dm = 0.0;
        for (int i = 0; i < 9; ++i) {
            double a = fabs(z[i] - x[i]), b = fabs(z[i] + x[i]);
            dp = a > dp ? a : dp;
            dm = b > dm ? b : dm;
        }
        double sg = dp <= dm ? 1.0 : -1.0, d = dp <= dm ? dp : dm;
        for (int i = 0; i < 9; ++i) x[i] = sg * z[i];
        double r = d / prev;
        if (d <= 4.0 * DBL_EPSILON) conv = 1;
        else if (it == 0) { /* no rate yet */
        } else if (r >= 0.5) {
            if (d <= 1e-10) conv = 1;
            else break;
        } else if (d * r / (1.0 - r) <= 4.0 * DBL_EPSILON) conv = 1;
        prev = d;
    }
    if (!conv) return svd_fallback(Rd, e, s9, s8_bound); /* s8 ~ s9: slow, let the SVD decide */
    double r[9];
    for (int i = 0; i < 9; ++i) {
        double s = 0.0;
        for (int j = i; j < 9; ++j) s += Rd[9 * i + j] * x[j];
        r[i] = s;
    }
    if (s9) *s9 = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3] + r[4] * r[4] + r[5] * r[5]
                       + r[6] * r[6] + r[7] * r[7] + r[8] * r[8]);
    for (int i = 0; i < 9; ++i) e[i] = x[i];
    if (!s8_bound) return CPOSE_OK;
    /* Rank test without a second decomposition. Let k be the largest component of x ~ v9 (|x_k| >= 1/3).
     * For unit u with u_k = 0, |Rd u|^2 >= s8^2 (1 - (v9.u)^2) >= s8^2 x_k^2, so the smallest singular
     * value of Rd with column k deleted lies in [s8 / 3, s8]. Deleting a column of a triangular matrix
     * leaves a Hessenberg block that 8 - k Givens rotations re-triangularise; the smallest singular
     * value of that 8 x 8 T is then estimated by inverse iteration (an estimate from above). */
    int k = 0;
    for (int i = 1; i < 9; ++i)
        if (fabs(x[i]) > fabs(x[k])) k = i;
    double T[9][8];
    for (int i = 0; i < 9; ++i)
        for (int j = 0, c = 0; c < 9; ++c) {
            if (c == k) continue;
            T[i][j++] = c >= i ? Rd[9 * i + c] : 0.0;
        }
    for (int j = k; j < 8; ++j) { /* zero T[j+1][j] against T[j][j] */
        double a = T[j][j], b = T[j + 1][j];
        if (b == 0.0) continue;
        double r = sqrt(a * a + b * b), c = a / r, sn = b / r;
        for (int q = j; q < 8; ++q) {
            double u = T[j][q], w = T[j + 1][q];
            T[j][q] = c * u + sn * w;
            T[j + 1][q] = c * w - sn * u;
        }
    }
    double invT[8], y[8], rho = 0.0;
    pivots(&T[0][0], 8, 8, delta, invT);
    for (int i = 0; i < 8; ++i) y[i] = 1.0;
    cpose__relpose_solve_upper(&T[0][0], 8, 8, invT, y);
    normalise(y, 8);
    cpose__relpose_solve_upper_t(&T[0][0], 8, 8, invT, y); /* one step: an order-of-magnitude estimate suffices */
    cpose__relpose_solve_upper(&T[0][0], 8, 8, invT, y);
    rho = normalise(y, 8);
    *s8_bound = rho > 0.0 ? 1.0 / sqrt(rho) : 0.0;
    return CPOSE_OK;
}

int cpose__essential_8pt_sqrt(const double Rd[81], double E[9])
{
    double e[9], s9, s8;
    int st = cpose__relpose_smallest_vector(Rd, e, &s9, &s8);
    if (st < 0) return st;
    double fro = 0.0;
    for (int i = 0; i < 81; ++i) fro += Rd[i] * Rd[i];
    if (!(s8 > kRankTol * sqrt(fro))) return CPOSE_ERR_DEGENERATE;
    st = cpose__essential_project(e, NULL, NULL, NULL, E);
    return st < 0 ? st : 1;
}

int cpose_essential_8pt(const double *x1, const double *x2, size_t n, double E[9])
{
    if (!E) return CPOSE_ERR_INVALID_ARG;
    int st = cpose__relpose_check_input(x1, x2, n, 8);
    if (st < 0) return st;
    double Rd[81];
    cpose__relpose_data_sqrt(x1, x2, n, Rd);
    return cpose__essential_8pt_sqrt(Rd, E);
}
