/* Polar (nearest-rotation) factor of a 3x3 matrix and Kabsch rigid alignment.
 *
 * Both go through a one-sided (Hestenes) Jacobi SVD of the 3x3 matrix, which computes
 * A V = U S with columns of A V orthogonal to working precision, so U and V are accurate even
 * when A has rank 2 (three point pairs always give a rank-2 cross-covariance). */
#include <float.h>
#include <math.h>

#include "linalg_internal.h"

/* One-sided Jacobi on the columns of the 3x3 matrix A (in place, becomes U S), V accumulates
 * the rotations (columns right singular vectors). Returns the number of sweeps or -1. */
static int svd3_jacobi(double A[9], double V[9])
{
    for (int i = 0; i < 9; ++i) V[i] = (i % 4 == 0) ? 1.0 : 0.0;
    for (int sweep = 0; sweep < 30; ++sweep) {
        int rotated = 0;
        for (int p = 0; p < 2; ++p)
            for (int q = p + 1; q < 3; ++q) {
                double alpha = 0, beta = 0, gamma = 0;
                for (int r = 0; r < 3; ++r) {
                    alpha += A[3 * r + p] * A[3 * r + p];
                    beta += A[3 * r + q] * A[3 * r + q];
                    gamma += A[3 * r + p] * A[3 * r + q];
                }
                if (gamma == 0.0 || fabs(gamma) <= 3.0 * DBL_EPSILON * sqrt(alpha * beta)) continue;
                rotated = 1;
                double c, s, t;
                /* Same rotation as the symmetric Jacobi step on the Gram matrix [alpha gamma; gamma beta]. */
                cpose__jacobi_rot(alpha, beta, gamma, &c, &s, &t);
                for (int r = 0; r < 3; ++r) {
                    double ap = A[3 * r + p], aq = A[3 * r + q];
                    A[3 * r + p] = c * ap - s * aq;
                    A[3 * r + q] = s * ap + c * aq;
                    double vp = V[3 * r + p], vq = V[3 * r + q];
                    V[3 * r + p] = c * vp - s * vq;
                    V[3 * r + q] = s * vp + c * vq;
                }
            }
        if (!rotated) return sweep;
    }
    return -1;
}

/* Gram-Schmidt on two nearly orthonormal 3-vectors (one pass is enough at this distance). */
static void orthonormalise2(double a[3], double b[3])
{
    double na = cpose_vec3_norm(a);
    for (int r = 0; r < 3; ++r) a[r] /= na;
    double d = cpose_vec3_dot(a, b);
    for (int r = 0; r < 3; ++r) b[r] -= d * a[r];
    double nb = cpose_vec3_norm(b);
    for (int r = 0; r < 3; ++r) b[r] /= nb;
}

int cpose_mat3_nearest_rotation(const double A[9], double R[9])
{
    if (!A || !R) return CPOSE_ERR_INVALID_ARG;
    if (!cpose__all_finite(A, 9)) return CPOSE_ERR_NONFINITE;
    double m = cpose__max_abs(A, 9);
    if (m == 0.0) return CPOSE_ERR_DEGENERATE;
    double B[9], V[9];
    for (int i = 0; i < 9; ++i) B[i] = A[i] / m;
    if (svd3_jacobi(B, V) < 0) return CPOSE_ERR_NO_CONVERGENCE;
    double s[3];
    for (int j = 0; j < 3; ++j) {
        double col[3] = { B[j], B[3 + j], B[6 + j] };
        s[j] = cpose_vec3_norm(col);
    }
    /* Order the two largest singular directions first. */
    int idx[3] = { 0, 1, 2 };
    for (int i = 0; i < 2; ++i)
        for (int j = i + 1; j < 3; ++j)
            if (s[idx[j]] > s[idx[i]]) { int tmp = idx[i]; idx[i] = idx[j]; idx[j] = tmp; }
    double s1 = s[idx[0]], s2 = s[idx[1]];
    /* Rank <= 1: the rotation is not unique. */
    if (!(s2 > 64.0 * DBL_EPSILON * s1)) return CPOSE_ERR_DEGENERATE;
    double u1[3], u2[3], u3[3], v1[3], v2[3], v3[3];
    for (int r = 0; r < 3; ++r) {
        u1[r] = B[3 * r + idx[0]] / s1;
        u2[r] = B[3 * r + idx[1]] / s2;
        v1[r] = V[3 * r + idx[0]];
        v2[r] = V[3 * r + idx[1]];
    }
    /* Re-orthonormalise both pairs (orthogonal to a few eps already): keeps R orthogonal to ~2 eps. */
    orthonormalise2(u1, u2);
    orthonormalise2(v1, v2);
    /* R = U diag(1,1,det(U V^T)) V^T = [u1 u2 u1xu2] [v1 v2 v1xv2]^T, whatever the sign of s3. */
    cpose_vec3_cross(u1, u2, u3);
    cpose_vec3_cross(v1, v2, v3);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            R[3 * i + j] = u1[i] * v1[j] + u2[i] * v2[j] + u3[i] * v3[j];
    return CPOSE_OK;
}

int cpose_kabsch(const double *P, const double *Q, size_t n, double R[9], double t[3])
{
    if (!P || !Q || !R || !t) return CPOSE_ERR_INVALID_ARG;
    if (n < 3) return CPOSE_ERR_TOO_FEW_POINTS;
    double pc[3] = { 0, 0, 0 }, qc[3] = { 0, 0, 0 };
    for (size_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) {
            pc[k] += P[3 * i + k];
            qc[k] += Q[3 * i + k];
        }
    for (int k = 0; k < 3; ++k) {
        pc[k] /= (double)n;
        qc[k] /= (double)n;
    }
    if (!cpose__all_finite(pc, 3) || !cpose__all_finite(qc, 3)) return CPOSE_ERR_NONFINITE;
    /* Cross-covariance M = sum (q_i - qc)(p_i - pc)^T; R = argmax tr(R^T M) = polar factor of M. */
    double M[9] = { 0 };
    for (size_t i = 0; i < n; ++i) {
        double a[3], b[3];
        for (int k = 0; k < 3; ++k) {
            a[k] = P[3 * i + k] - pc[k];
            b[k] = Q[3 * i + k] - qc[k];
        }
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) M[3 * r + c] += b[r] * a[c];
    }
    int st = cpose_mat3_nearest_rotation(M, R);
    if (st < 0) return st;
    double Rp[3];
    cpose_mat3_vec(R, pc, Rp);
    for (int k = 0; k < 3; ++k) t[k] = qc[k] - Rp[k];
    return CPOSE_OK;
}
