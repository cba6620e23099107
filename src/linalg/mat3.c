/* 3-vectors and 3x3 matrices: products, determinant, inverse, skew, rotation checks. */
#include <float.h>
#include <math.h>

#include "linalg_internal.h"

int cpose__all_finite(const double *a, int n)
{
    /* x - x is NaN for Inf and NaN; summing keeps the loop branch-free. */
    double acc = 0.0;
    for (int i = 0; i < n; ++i) acc += a[i] - a[i];
    return acc == 0.0;
}

void cpose__jacobi_rot(double app, double aqq, double apq, double *c, double *s, double *t)
{
    double theta = (aqq - app) / (2.0 * apq);
    double tt;
    if (fabs(theta) > 1e150) {
        tt = 0.5 / theta; /* theta^2 would overflow; t ~ 1/(2 theta) */
    } else {
        tt = 1.0 / (fabs(theta) + sqrt(theta * theta + 1.0));
        if (theta < 0.0) tt = -tt;
    }
    *t = tt;
    *c = 1.0 / sqrt(tt * tt + 1.0);
    *s = tt * *c;
}

void cpose_vec3_cross(const double a[3], const double b[3], double out[3]) { cpose__vec3_cross(a, b, out); }

double cpose_vec3_dot(const double a[3], const double b[3]) { return cpose__vec3_dot(a, b); }

double cpose_vec3_norm(const double a[3])
{
    /* Scaled to avoid overflow/underflow of the squares. */
    double m = fabs(a[0]);
    if (fabs(a[1]) > m) m = fabs(a[1]);
    if (fabs(a[2]) > m) m = fabs(a[2]);
    if (m == 0.0 || !(m <= DBL_MAX)) return m;
    double x = a[0] / m, y = a[1] / m, z = a[2] / m;
    return m * sqrt(x * x + y * y + z * z);
}

void cpose_mat3_skew(const double v[3], double S[9])
{
    S[0] = 0.0;   S[1] = -v[2]; S[2] = v[1];
    S[3] = v[2];  S[4] = 0.0;   S[5] = -v[0];
    S[6] = -v[1]; S[7] = v[0];  S[8] = 0.0;
}

void cpose_mat3_mul(const double A[9], const double B[9], double C[9])
{
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}

void cpose_mat3_mul_tn(const double A[9], const double B[9], double C[9])
{
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            C[3 * i + j] = A[i] * B[j] + A[3 + i] * B[3 + j] + A[6 + i] * B[6 + j];
}

void cpose_mat3_mul_nt(const double A[9], const double B[9], double C[9])
{
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            C[3 * i + j] = A[3 * i] * B[3 * j] + A[3 * i + 1] * B[3 * j + 1] + A[3 * i + 2] * B[3 * j + 2];
}

void cpose_mat3_vec(const double A[9], const double x[3], double y[3]) { cpose__mat3_vec(A, x, y); }

void cpose_mat3_transpose(const double A[9], double At[9])
{
    double t[9];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) t[3 * j + i] = A[3 * i + j];
    for (int i = 0; i < 9; ++i) At[i] = t[i]; /* in-place transpose allowed */
}

double cpose_mat3_det(const double A[9])
{
    return A[0] * (A[4] * A[8] - A[5] * A[7])
         - A[1] * (A[3] * A[8] - A[5] * A[6])
         + A[2] * (A[3] * A[7] - A[4] * A[6]);
}

int cpose_mat3_inv(const double A[9], double Ainv[9])
{
    if (!A || !Ainv) return CPOSE_ERR_INVALID_ARG;
    if (!cpose__all_finite(A, 9)) return CPOSE_ERR_NONFINITE;
    double m = cpose__max_abs(A, 9);
    if (m == 0.0) return CPOSE_ERR_SINGULAR;
    /* Work on A/m so the threshold is scale-free and the cofactors cannot overflow. */
    double B[9];
    for (int i = 0; i < 9; ++i) B[i] = A[i] / m;
    double c[9];
    c[0] = B[4] * B[8] - B[5] * B[7];
    c[1] = B[2] * B[7] - B[1] * B[8];
    c[2] = B[1] * B[5] - B[2] * B[4];
    c[3] = B[5] * B[6] - B[3] * B[8];
    c[4] = B[0] * B[8] - B[2] * B[6];
    c[5] = B[2] * B[3] - B[0] * B[5];
    c[6] = B[3] * B[7] - B[4] * B[6];
    c[7] = B[1] * B[6] - B[0] * B[7];
    c[8] = B[0] * B[4] - B[1] * B[3];
    double det = B[0] * c[0] + B[1] * c[3] + B[2] * c[6];
    /* max|B| = 1, so |det| <= 6; below ~eps the inverse carries no correct digit. */
    if (!(fabs(det) > 8.0 * DBL_EPSILON)) return CPOSE_ERR_SINGULAR;
    /* (c / det) / m: no denormal intermediate det * m for tiny matrices */
    double out[9];
    for (int i = 0; i < 9; ++i) out[i] = (c[i] / det) / m;
    /* the inverse of a matrix with entries near DBL_MIN can exceed DBL_MAX: not representable */
    if (!cpose__all_finite(out, 9)) return CPOSE_ERR_SINGULAR;
    for (int i = 0; i < 9; ++i) Ainv[i] = out[i];
    return CPOSE_OK;
}

int cpose_mat3_is_rotation(const double R[9], double tol)
{
    if (!R || !cpose__all_finite(R, 9)) return 0;
    double RtR[9];
    cpose_mat3_mul_tn(R, R, RtR);
    double e = 0.0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double d = fabs(RtR[3 * i + j] - (i == j ? 1.0 : 0.0));
            if (d > e) e = d;
        }
    return e <= tol && fabs(cpose_mat3_det(R) - 1.0) <= tol;
}

double cpose_rotation_angle(const double R1[9], const double R2[9])
{
    double M[9];
    cpose_mat3_mul_tn(R1, R2, M);
    /* sin from the skew part, cos from the trace: atan2 is accurate near 0 and near pi. */
    double ax[3] = { M[7] - M[5], M[2] - M[6], M[3] - M[1] };
    double s = 0.5 * cpose_vec3_norm(ax);
    double c = 0.5 * (M[0] + M[4] + M[8] - 1.0);
    return atan2(s, c);
}
