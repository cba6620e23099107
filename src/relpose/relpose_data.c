/* The data matrix of the algebraic error (paper eq. 9) in one streaming pass, and eta from it.
 *
 * eta(E) = sum_i (x2_i^T E x1_i)^2 = e^T C e with C = sum_i a_i a_i^T, a_i = x2_i (x) x1_i
 * (see relpose_internal.h for the vectorisation). The square-root form Rd (Rd^T Rd = C) is built by
 * blocked Householder updates of 32 buffered rows at a time: it never forms C, so its accuracy is that of a QR of the
 * stacked n x 9 matrix (condition kappa, not kappa^2), with O(1) memory for any n. */
#include <math.h>
#include <string.h>

#include <cpose/linalg.h>

#include "relpose_internal.h"

int cpose__relpose_check_input(const double *x1, const double *x2, size_t n, size_t nmin)
{
    if (!x1 || !x2) return CPOSE_ERR_INVALID_ARG;
    if (n < nmin) return CPOSE_ERR_TOO_FEW_POINTS;
    for (size_t i = 0; i < 3 * n; ++i)
        if (!isfinite(x1[i]) || !isfinite(x2[i])) return CPOSE_ERR_NONFINITE;
    return CPOSE_OK;
}

static void constraint_row(const double *x1, const double *x2, double a[9])
{
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) a[3 * r + c] = x2[r] * x1[c];
}

void cpose__relpose_data_matrix(const double *x1, const double *x2, size_t n, double C[81])
{
    memset(C, 0, 81 * sizeof(double));
    for (size_t i = 0; i < n; ++i) {
        double a[9];
        constraint_row(x1 + 3 * i, x2 + 3 * i, a);
        for (int r = 0; r < 9; ++r)
            for (int c = r; c < 9; ++c) C[9 * r + c] += a[r] * a[c];
    }
    for (int r = 0; r < 9; ++r)
        for (int c = 0; c < r; ++c) C[9 * r + c] = C[9 * c + r];
}

enum { BLOCK = 32 };

/* Householder QR of [Rd; B] (Rd 9 x 9 upper triangular, B m x 9 stored by columns, Bt[c][i] = B[i][c],
 * m a multiple of 4)
 * into Rd. Column k of the stack is nonzero only in row k of Rd and in B, so each reflector touches
 * one row of Rd and the block; the block's columns are contiguous so the inner loops vectorise. */
/* Dot product of two m-vectors (m a multiple of 4) with four interleaved partial sums (vectorises). */
static double dot4(const double *restrict a, const double *restrict b, int m)
{
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    for (int i = 0; i < m; i += 4) {
        s0 += a[i] * b[i];
        s1 += a[i + 1] * b[i + 1];
        s2 += a[i + 2] * b[i + 2];
        s3 += a[i + 3] * b[i + 3];
    }
    return (s0 + s1) + (s2 + s3);
}

static void qr_update(double *restrict Rd, double (*restrict Bt)[BLOCK], int m)
{
    for (int k = 0; k < 9; ++k) {
        double *bk = Bt[k];
        double alpha = Rd[9 * k + k], xx = dot4(bk, bk, m);
        if (xx == 0.0) continue;
        double nrm = sqrt(alpha * alpha + xx);
        double beta = alpha >= 0.0 ? -nrm : nrm; /* new diagonal, no cancellation in v0 */
        double v0 = alpha - beta;                 /* v = (v0, B[:,k]), H = I - tau v v^T */
        double tau = -v0 / beta;                  /* 2 v0^2 / (v^T v), as v^T v = -2 beta v0 */
        double inv = 1.0 / v0;                    /* scale v so that v0 = 1 */
        for (int i = 0; i < m; ++i) bk[i] *= inv;
        Rd[9 * k + k] = beta;
        for (int j = k + 1; j < 9; ++j) {
            double *bj = Bt[j];
            double sdot = (Rd[9 * k + j] + dot4(bk, bj, m)) * tau;
            Rd[9 * k + j] -= sdot;
            for (int i = 0; i < m; ++i) bj[i] -= sdot * bk[i];
        }
    }
}

void cpose__relpose_data_sqrt(const double *x1, const double *x2, size_t n, double Rd[81])
{
    /* Rows are buffered BLOCK at a time on the stack and folded into Rd by one blocked Householder
     * update: O(1) memory, ~80 flops and 9/BLOCK square roots per point. */
    memset(Rd, 0, 81 * sizeof(double));
    double Bt[9][BLOCK];
    int m = 0;
    for (size_t i = 0; i < n; ++i) {
        const double *p = x1 + 3 * i, *q = x2 + 3 * i;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) Bt[3 * r + c][m] = q[r] * p[c];
        if (++m == BLOCK) {
            qr_update(Rd, Bt, m);
            m = 0;
        }
    }
    if (m) {
        int m4 = (m + 3) & ~3; /* zero rows change nothing: pad to a multiple of 4 */
        for (int c = 0; c < 9; ++c)
            for (int i = m; i < m4; ++i) Bt[c][i] = 0.0;
        qr_update(Rd, Bt, m4);
    }
    for (int k = 0; k < 9; ++k) /* unique form: nonnegative diagonal */
        if (Rd[9 * k + k] < 0.0)
            for (int j = k; j < 9; ++j) Rd[9 * k + j] = -Rd[9 * k + j];
}

double cpose__relpose_cost_C(const double C[81], const double E[9])
{
    double eta = 0.0;
    for (int r = 0; r < 9; ++r) {
        double s = 0.0;
        for (int c = 0; c < 9; ++c) s += C[9 * r + c] * E[c];
        eta += E[r] * s;
    }
    return eta;
}

double cpose__relpose_cost_sqrt(const double Rd[81], const double E[9])
{
    double eta = 0.0;
    for (int r = 0; r < 9; ++r) {
        double s = 0.0;
        for (int c = r; c < 9; ++c) s += Rd[9 * r + c] * E[c];
        eta += s * s;
    }
    return eta;
}

void cpose__essential_from_pose(const double R[9], const double t[3], double E[9])
{
    /* row r of [t]x R = (t x column of R)... written out: [t]x = [0 -t3 t2; t3 0 -t1; -t2 t1 0] */
    for (int c = 0; c < 3; ++c) {
        double r0 = R[c], r1 = R[3 + c], r2 = R[6 + c];
        E[c] = t[1] * r2 - t[2] * r1;
        E[3 + c] = t[2] * r0 - t[0] * r2;
        E[6 + c] = t[0] * r1 - t[1] * r0;
    }
}

int cpose_relpose_algebraic_error(const double *x1, const double *x2, size_t n, const double E[9],
                                  double *eta)
{
    if (!E || !eta) return CPOSE_ERR_INVALID_ARG;
    int st = cpose__relpose_check_input(x1, x2, n, 0);
    if (st < 0) return st;
    for (int i = 0; i < 9; ++i)
        if (!isfinite(E[i])) return CPOSE_ERR_NONFINITE;
    double s = 0.0;
    for (size_t i = 0; i < n; ++i) {
        const double *p = x1 + 3 * i, *q = x2 + 3 * i;
        double r = 0.0;
        for (int a = 0; a < 3; ++a) r += q[a] * (E[3 * a] * p[0] + E[3 * a + 1] * p[1] + E[3 * a + 2] * p[2]);
        s += r * r;
    }
    if (!isfinite(s)) return CPOSE_ERR_NONFINITE; /* finite input whose products overflow */
    *eta = s;
    return CPOSE_OK;
}

int cpose__relpose_finish(const double Rd[81], const cpose_pose *pose, int iterations,
                          cpose_relpose_result *res)
{
    double tn = sqrt(pose->t[0] * pose->t[0] + pose->t[1] * pose->t[1] + pose->t[2] * pose->t[2]);
    for (int i = 0; i < 9; ++i) res->R[i] = pose->R[i];
    for (int i = 0; i < 3; ++i) res->t[i] = tn > 0.0 ? pose->t[i] / tn : 0.0;
    cpose__essential_from_pose(res->R, res->t, res->E);
    res->cost = cpose__relpose_cost_sqrt(Rd, res->E);
    res->iterations = iterations;
    int ok = isfinite(res->cost) && tn > 0.0 && isfinite(tn) && cpose_mat3_is_rotation(res->R, 1e-9);
    for (int i = 0; i < 9; ++i) ok = ok && isfinite(res->E[i]);
    res->status = ok ? CPOSE_OK : CPOSE_ERR_NO_SOLUTION;
    return res->status;
}
