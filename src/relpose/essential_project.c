/* Closest essential matrix U diag(1,1,0) V^T of a 3x3 matrix, with the rotations U, V.
 *
 * The right singular vectors come from the closed-form symmetric eigenproblem of M^T M: the null
 * direction v3 is well separated from the other two whenever M is near an essential matrix, and when
 * s1 ~ s2 the vectors v1, v2 are only mixed inside their plane by O(eps / (s1^2 - s2^2)), which moves
 * u1 v1^T + u2 v2^T by O(eps) only. U is built from M v1, M v2 (Gram-Schmidt), so U and V are exactly
 * orthonormal and right-handed by construction. */
#include <math.h>

#include <cpose/linalg.h>

#include "relpose_internal.h"

static double unit3(double v[3])
{
    double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (n > 0.0)
        for (int i = 0; i < 3; ++i) v[i] /= n;
    return n;
}

int cpose__essential_project(const double M[9], double U[9], double V[9], double s[3], double E[9])
{
    for (int i = 0; i < 9; ++i)
        if (!isfinite(M[i])) return CPOSE_ERR_NONFINITE;
    double m = 0.0;
    for (int i = 0; i < 9; ++i) {
        double a = fabs(M[i]);
        m = a > m ? a : m;
    }
    if (m == 0.0) return CPOSE_ERR_DEGENERATE;
    double Ms[9], MtM[9], w[3], W[9];
    for (int i = 0; i < 9; ++i) Ms[i] = M[i] / m; /* scale-free: no overflow in M^T M */
    cpose_mat3_mul_tn(Ms, Ms, MtM);
    int st = cpose_sym3_eig(MtM, w, W);
    if (st < 0) return st;
    double va[3] = { W[2], W[5], W[8] }, vb[3] = { W[1], W[4], W[7] }, vc[3];
    cpose_vec3_cross(va, vb, vc);
    unit3(vc);
    double ua[3], ub[3], uc[3];
    cpose_mat3_vec(Ms, va, ua);
    cpose_mat3_vec(Ms, vb, ub);
    double sa = unit3(ua);
    double d = cpose_vec3_dot(ua, ub);
    for (int i = 0; i < 3; ++i) ub[i] -= d * ua[i];
    double sb = unit3(ub);
    double Mvc[3];
    cpose_mat3_vec(Ms, vc, Mvc);
    double sc = cpose_vec3_norm(Mvc);
    if (s) {
        s[0] = sa * m;
        s[1] = sb * m;
        s[2] = sc * m;
    }
    if (!(sa > 0.0) || !(sb > 1e-12 * sa)) return CPOSE_ERR_DEGENERATE;
    cpose_vec3_cross(ua, ub, uc);
    unit3(uc);
    for (int i = 0; i < 3; ++i) {
        if (U) {
            U[3 * i] = ua[i];
            U[3 * i + 1] = ub[i];
            U[3 * i + 2] = uc[i];
        }
        if (V) {
            V[3 * i] = va[i];
            V[3 * i + 1] = vb[i];
            V[3 * i + 2] = vc[i];
        }
    }
    if (E)
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) E[3 * i + j] = ua[i] * va[j] + ub[i] * vb[j];
    return CPOSE_OK;
}
