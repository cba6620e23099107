/* cpose/linalg.h - small dense linear algebra kernels (allocation-free, fixed maximum sizes).
 *
 * All matrices are row-major. "V" outputs hold eigen/singular vectors as COLUMNS:
 * V[i*n + j] is component i of vector j. Symmetric eigenvalues are returned in
 * ascending order (as LAPACK dsyev). Functions that can fail return a cpose_status.
 * Accuracy figures measured against LAPACKE are in the README (tests/c/test_linalg*.c).
 */
#ifndef CPOSE_LINALG_H
#define CPOSE_LINALG_H

#include "types.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
    CPOSE_LU_MAX_N = 16,
    CPOSE_EIG_MAX_N = 16,     /* non-symmetric eigenproblem */
    CPOSE_SYMEIG_MAX_N = 32,  /* symmetric eigenproblem */
    CPOSE_SVD_MAX_N = 16,     /* columns of the Jacobi SVD / null space */
    CPOSE_SVD_MAX_M = 32      /* rows of the Jacobi SVD / null space */
};

/* ---- 3-vectors and 3x3 matrices ---------------------------------------- */
void cpose_vec3_cross(const double a[3], const double b[3], double out[3]);
double cpose_vec3_dot(const double a[3], const double b[3]);
double cpose_vec3_norm(const double a[3]);
void cpose_mat3_skew(const double v[3], double S[9]);          /* S x = v x x */
void cpose_mat3_mul(const double A[9], const double B[9], double C[9]);   /* C = A B  (C may alias neither) */
void cpose_mat3_mul_tn(const double A[9], const double B[9], double C[9]); /* C = A^T B */
void cpose_mat3_mul_nt(const double A[9], const double B[9], double C[9]); /* C = A B^T */
void cpose_mat3_vec(const double A[9], const double x[3], double y[3]);    /* y = A x */
void cpose_mat3_transpose(const double A[9], double At[9]);
double cpose_mat3_det(const double A[9]);
int cpose_mat3_inv(const double A[9], double Ainv[9]);        /* CPOSE_ERR_SINGULAR if |det| tiny relative to |A|^3 */
/* Max |R^T R - I| entry and det(R); returns 1 if R is a rotation within tol, else 0. */
int cpose_mat3_is_rotation(const double R[9], double tol);
/* Geodesic angle (rad) between two rotations, accurate also for tiny angles (atan2 form). */
double cpose_rotation_angle(const double R1[9], const double R2[9]);
/* Nearest rotation (polar factor with det +1) of a 3x3 matrix. */
int cpose_mat3_nearest_rotation(const double A[9], double R[9]);
/* Rigid alignment (Kabsch/Umeyama without scale): find R, t minimising sum |Q_i - (R P_i + t)|^2,
 * P and Q are n x 3 row-major, n >= 3, non-collinear. */
int cpose_kabsch(const double *P, const double *Q, size_t n, double R[9], double t[3]);

/* ---- symmetric 3x3 eigenproblem in closed form ------------------------- */
/* Eigenvalues ascending in w, orthonormal right-handed eigenvectors as columns of V (V may be NULL).
 * Trigonometric solution of the characteristic cubic with refinement for (nearly) repeated eigenvalues. */
int cpose_sym3_eig(const double A[9], double w[3], double V[9]);

/* ---- general small kernels --------------------------------------------- */
/* One-sided Jacobi SVD of the m x n matrix A (m <= CPOSE_SVD_MAX_M, n <= CPOSE_SVD_MAX_N):
 * singular values s[min(m,n)... n] descending (s has n entries, trailing zeros when m < n),
 * right singular vectors as columns of V (n x n, may be NULL). */
int cpose_svd_jacobi(const double *A, int m, int n, double *s, double *V);
/* Orthonormal basis of the k-dimensional (numerical) null space of the m x n matrix A:
 * basis is n x k (columns), the right singular vectors of the k smallest singular values.
 * sv (may be NULL) receives all n singular values descending. */
int cpose_nullspace(const double *A, int m, int n, int k, double *basis, double *sv);

/* LU with partial pivoting of the n x n matrix A in place (n <= CPOSE_LU_MAX_N).
 * rcond (may be NULL) receives an estimate of the reciprocal 1-norm condition number. */
int cpose_lu_factor(double *A, int n, int *piv, double *rcond);
/* Solve A X = B with the factors from cpose_lu_factor; B is n x nrhs row-major, overwritten by X. */
int cpose_lu_solve(const double *LU, int n, const int *piv, double *B, int nrhs);

/* Real non-symmetric eigenproblem, n <= CPOSE_EIG_MAX_N: Householder Hessenberg reduction and
 * Francis double-shift QR. Eigenvalues wr + i wi (complex pairs adjacent, positive imaginary part first).
 * V (may be NULL), n x n: column j is the unit-norm eigenvector of eigenvalue j when wi[j] == 0
 * (columns of complex eigenvalues are zero). Returns CPOSE_OK or CPOSE_ERR_NO_CONVERGENCE. */
int cpose_eig(const double *A, int n, double *wr, double *wi, double *V);

/* Symmetric eigenproblem, n <= CPOSE_SYMEIG_MAX_N (only the lower triangle is read).
 * Eigenvalues ascending in w, orthonormal eigenvectors as columns of V (may be NULL). */
int cpose_sym_eig(const double *A, int n, double *w, double *V);

#ifdef __cplusplus
}
#endif
#endif /* CPOSE_LINALG_H */
