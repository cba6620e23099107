/* Internal helpers shared by the src/linalg kernels (not part of the public API). */
#ifndef CPOSE_LINALG_INTERNAL_H
#define CPOSE_LINALG_INTERNAL_H

#include <math.h>

#include <cpose/linalg.h>

/* 1 if all n entries are finite (no NaN/Inf), else 0. */
int cpose__all_finite(const double *a, int n);

/* Max |a_i| over n entries (0 for n <= 0). Inline: called on every 3x3 entry point. */
static inline double cpose__max_abs(const double *a, int n)
{
    double m = 0.0;
    for (int i = 0; i < n; ++i) {
        double v = fabs(a[i]);
        if (v > m) m = v;
    }
    return m;
}

/* Symmetric Jacobi rotation annihilating the (p,q) entry of a symmetric matrix with diagonal
 * app, aqq and off-diagonal apq != 0 (Rutishauser's stable formulas): returns c, s, t with
 * app' = app - t apq, aqq' = aqq + t apq. */
void cpose__jacobi_rot(double app, double aqq, double apq, double *c, double *s, double *t);

/* The bodies of cpose_vec3_dot, cpose_vec3_cross (out may alias a or b) and cpose_mat3_vec (y may
 * alias x), defined once here so that hot 3-vector loops (sym3 closed form, homography decomposition)
 * inline them: an out-of-line call costs more than the arithmetic (+23 % instructions for
 * cpose_homography_decompose). mat3.c implements the public functions with them. */
static inline double cpose__vec3_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void cpose__vec3_cross(const double a[3], const double b[3], double out[3])
{
    double x = a[1] * b[2] - a[2] * b[1];
    double y = a[2] * b[0] - a[0] * b[2];
    double z = a[0] * b[1] - a[1] * b[0];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

static inline void cpose__mat3_vec(const double A[9], const double x[3], double y[3])
{
    double y0 = A[0] * x[0] + A[1] * x[1] + A[2] * x[2];
    double y1 = A[3] * x[0] + A[4] * x[1] + A[5] * x[2];
    double y2 = A[6] * x[0] + A[7] * x[1] + A[8] * x[2];
    y[0] = y0;
    y[1] = y1;
    y[2] = y2;
}

/* Closed-form first stage of cpose_sym3_eig (trigonometric solution of the characteristic cubic):
 * for a symmetric S packed as s00 s01 s02 s11 s12 s22 (finite, max|s_ij| ~ 1: the caller scales),
 * a right-handed orthonormal Q (row-major, columns v u t) with v the eigenvector of the most isolated
 * eigenvalue (longest cross product of two rows of S - mu I) and u, t spanning its complement (that
 * 2x2 block is left to the caller's polish). Q = I when S is a multiple of I or no cross product
 * survives. Accuracy degrades with the eigenvalue gap: always polish (Jacobi on Q^T S Q, or one-sided
 * Jacobi on H Q when S = H^T H). */
void cpose__sym3_eig_closed_form(const double S[6], double Q[9]);

#endif
