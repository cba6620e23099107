/* cpose/linalg.h - small dense linear algebra kernels (allocation-free, fixed maximum sizes).
 *
 * All matrices are row-major. "V" outputs hold eigen/singular vectors as COLUMNS:
 * V[i*n + j] is component i of vector j. Symmetric eigenvalues are returned in
 * ascending order (as LAPACK dsyev). Functions that can fail return a cpose_status:
 * CPOSE_ERR_INVALID_ARG (NULL, size out of range), CPOSE_ERR_NONFINITE (NaN/Inf input, or
 * eigen/singular values that overflow because the entries are within a small factor of DBL_MAX),
 * CPOSE_ERR_SINGULAR, CPOSE_ERR_NO_CONVERGENCE. Nothing allocates; inputs are scaled internally,
 * so any finite input works without overflow.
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
int cpose_mat3_inv(const double A[9], double Ainv[9]);        /* CPOSE_ERR_SINGULAR if |det| tiny relative to |A|^3 (or the inverse overflows) */
/* Max |R^T R - I| entry and det(R); returns 1 if R is a rotation within tol, else 0. */
int cpose_mat3_is_rotation(const double R[9], double tol);
/* Geodesic angle (rad) between two rotations, accurate also for tiny angles (atan2 form). */
double cpose_rotation_angle(const double R1[9], const double R2[9]);
/* Nearest rotation (polar factor with det +1) of a 3x3 matrix, any scale. CPOSE_ERR_DEGENERATE if
 * rank(A) < 2 (then it is not unique), CPOSE_ERR_NONFINITE, CPOSE_ERR_INVALID_ARG (NULL). */
int cpose_mat3_nearest_rotation(const double A[9], double R[9]);
/* Rigid alignment (Kabsch/Umeyama without scale): find R, t minimising sum |Q_i - (R P_i + t)|^2,
 * P and Q are n x 3 row-major, n >= 3, non-collinear. Returns CPOSE_OK, CPOSE_ERR_TOO_FEW_POINTS
 * (n < 3), CPOSE_ERR_DEGENERATE (collinear/coincident points), CPOSE_ERR_NONFINITE or
 * CPOSE_ERR_INVALID_ARG (NULL). Both use a one-sided Jacobi SVD of the 3x3 (cross-)covariance. */
int cpose_kabsch(const double *P, const double *Q, size_t n, double R[9], double t[3]);

/* ---- symmetric 3x3 eigenproblem in closed form ------------------------- */
/* Eigenvalues ascending in w, orthonormal right-handed eigenvectors as columns of V (V may be NULL).
 * Trigonometric solution of the characteristic cubic with refinement for (nearly) repeated eigenvalues.
 * The lower triangle is read. Accuracy (tests/c/test_linalg*.c): |w - w_dsyev| <= 2e-15 ||A||_F,
 * ||A V - V diag(w)|| <= 1e-15 ||A||_F, |V^T V - I| <= 1.4e-15, also for repeated eigenvalues. */
int cpose_sym3_eig(const double A[9], double w[3], double V[9]);

/* ---- general small kernels --------------------------------------------- */
/* One-sided Jacobi SVD of the m x n matrix A (m <= CPOSE_SVD_MAX_M, n <= CPOSE_SVD_MAX_N):
 * singular values s[min(m,n)... n] descending (s has n entries, trailing zeros when m < n),
 * right singular vectors as columns of V (n x n, may be NULL). |s - s_dgesvd| <= 4e-15 s_max,
 * |V^T V - I| <= 1e-14. */
int cpose_svd_jacobi(const double *A, int m, int n, double *s, double *V);
/* Orthonormal basis of the k-dimensional (numerical) null space of the m x n matrix A:
 * basis is n x k (columns), the right singular vectors of the k smallest singular values
 * (basis[i*k + j] = entry i of vector j), 1 <= k <= n. sv (may be NULL) receives all n singular
 * values descending; check sv[n-k-1] >> sv[n-k] if the rank is not known. ||A N|| ~ 1e-16 ||A||. */
int cpose_nullspace(const double *A, int m, int n, int k, double *basis, double *sv);

/* LU with partial pivoting of the n x n matrix A in place (n <= CPOSE_LU_MAX_N), P A = L U with
 * unit lower L; piv[k] is the row exchanged with row k at step k (0-based, LAPACK order).
 * rcond (may be NULL) receives an estimate of the reciprocal 1-norm condition number (Hager/Higham,
 * as dgecon: within [1, 5] of the truth in the tests). Returns CPOSE_ERR_SINGULAR for an exact
 * zero pivot or rcond < DBL_EPSILON (singular to working precision; the factors and rcond are still
 * written). */
int cpose_lu_factor(double *A, int n, int *piv, double *rcond);
/* Solve A X = B with the factors from cpose_lu_factor; B is n x nrhs row-major, overwritten by X. */
int cpose_lu_solve(const double *LU, int n, const int *piv, double *B, int nrhs);

/* Real non-symmetric eigenproblem, n <= CPOSE_EIG_MAX_N: balancing (permutation and scaling),
 * Householder Hessenberg reduction and Francis double-shift QR. Eigenvalues wr + i wi in the order of
 * the real Schur form (unsorted, like dgeev; complex pairs adjacent, positive imaginary part first).
 * V (may be NULL), n x n: column j is the unit-norm eigenvector of eigenvalue j when wi[j] == 0,
 * sign fixed by its largest-magnitude component being positive (columns of complex eigenvalues are
 * zero). Backward stable like dgeev: |lambda - lambda_dgeevx| <= 4e-15 ||A||_F / rcond_e(lambda),
 * residuals ||A v - lambda v|| <= 4e-14 ||A||_F even for graded and defective matrices. Returns
 * CPOSE_OK, CPOSE_ERR_INVALID_ARG, CPOSE_ERR_NONFINITE or CPOSE_ERR_NO_CONVERGENCE (the QR
 * iteration did not converge; or, a safeguard that no known input reaches, an eigenvector whose
 * residual stays above 1e-9 n ||A||_F after inverse iteration, which would mean a wrong
 * eigenvalue: a status, never a wrong vector). */
int cpose_eig(const double *A, int n, double *wr, double *wi, double *V);

/* Symmetric eigenproblem, n <= CPOSE_SYMEIG_MAX_N (only the lower triangle is read).
 * Eigenvalues ascending in w, orthonormal eigenvectors as columns of V (may be NULL).
 * Householder tridiagonalisation + implicit QR with Wilkinson shifts: |w - w_dsyev| <= 3e-15 ||A||_F,
 * ||A V - V diag(w)|| <= 3e-15 ||A||_F, |V^T V - I| <= 5e-15 (as dsyev). */
int cpose_sym_eig(const double *A, int n, double *w, double *V);

#ifdef __cplusplus
}
#endif
#endif /* CPOSE_LINALG_H */
