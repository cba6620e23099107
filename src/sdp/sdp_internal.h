/* Internal interface of the SDP module (Chesi's SMR relaxation, Section III), not installed.
 *
 * Basis: r = (r1, r2, r3, r4) unit quaternion, r1 the scalar part, R = Omega(r) (eq. 21);
 * q(r) = the 10 products r_a r_b (a <= b, lexicographic: cpose__sdp_qpair), y = q(r) (x) t in R^30,
 * y[3k + j] = q_k t_j. Then vec(E) = L y (E = [t]x Omega(r), row-major vec), eta = y^T P y with
 * P = L^T C L = (Rd L)^T (Rd L) (C = Rd^T Rd the 9 x 9 data matrix of src/relpose), and
 * y^T S y = |r|^4 |t|^2 with S diagonal. The LMI of eq. 34 in this basis is
 *     maximise s  subject to  Z = P + Q(alpha) - s S >= 0,
 * Q(alpha) ranging over the 255-dimensional space of Gram matrices of the zero polynomial (symmetric Q
 * whose entries sum to zero over each of the 210 monomial classes of y y^T). Its dual is the moment
 * problem: minimise <P, X> over X >= 0 that is constant on each class, with <S, X> = 1.
 * All 30 x 30 matrices are row-major full (both triangles).
 */
#ifndef CPOSE_SDP_INTERNAL_H
#define CPOSE_SDP_INTERNAL_H

#include <cpose/sdp.h>

enum { CPOSE__SDP_N = 30, CPOSE__SDP_NN = 900, CPOSE__SDP_NCLASS = 210, CPOSE__SDP_NQ = 255 };

/* ---- generated tables (sdp_tables_generated.c, tools/codegen/sdp_codegen.py) ---- */
extern const unsigned char cpose__sdp_qpair[10][2];
extern const double cpose__sdp_L[9][30];
extern const unsigned char cpose__sdp_Lcol_start[31];
extern const unsigned char cpose__sdp_Lcol_row[48];
extern const double cpose__sdp_Lcol_val[48];
extern const double cpose__sdp_S_diag[30];
extern const unsigned char cpose__sdp_class_of[30][30];
extern const unsigned short cpose__sdp_class_start[211];
extern const unsigned short cpose__sdp_class_pair[465];
extern const unsigned char cpose__sdp_class_size[210];
extern const unsigned char cpose__sdp_class_exp[210][7];
extern const unsigned short cpose__sdp_qbasis[255][2];

/* ---- model (sdp_model.c) ---- */
/* y = q(r) (x) t. */
void cpose__sdp_y(const double r[4], const double t[3], double y[30]);
/* R = Omega(r) (eq. 21; a rotation times |r|^2). */
void cpose__sdp_omega(const double r[4], double R[9]);
/* Unit quaternion of a rotation (r1 >= 0). */
void cpose__sdp_quat_from_rot(const double R[9], double r[4]);
/* P = (Rd L)^T (Rd L) from the 9 x 9 triangular data square root; B (9 x 30, may be NULL) = Rd L. */
void cpose__sdp_build_P(const double Rd[81], double P[900], double B[270]);
/* x^T A x for a 30 x 30 A. */
double cpose__sdp_quad(const double A[900], const double x[30]);
/* Right-hand side of the affine Gram space {G : sum over class c of G_ij = b_c}: b = class sums of
 * a * P - S (the coefficients of a eta(y) - |r|^4 |t|^2). */
void cpose__sdp_class_rhs(const double P[900], double a, double b[210]);
/* Frobenius projection onto the affine Gram space: add (b_c - sum_c G) / size_c to each entry of c. */
void cpose__sdp_project_gram(double G[900], const double b[210]);
/* Frobenius projection onto the moment-consistent matrices (average over each class). */
void cpose__sdp_project_moment(double X[900]);
/* Largest |sum over a class of G_ij - b_c| (residual of membership in the affine Gram space). */
double cpose__sdp_gram_residual(const double G[900], const double b[210]);
/* Cholesky of A + shift I (30 x 30); returns 1 if positive definite. */
int cpose__sdp_chol_ok(const double A[900], double shift);
/* Smallest eigenvalue of the symmetric 30 x 30 A. */
int cpose__sdp_lambda_min(const double A[900], double *lmin);

/* ---- polishing (sdp_polish.c) ---- */
/* Undamped Gauss-Newton on R in SO(3), |t| = 1 for eta = |Rd vec([t]x R)|^2 until the step is at the
 * rounding floor (gradient ~1e-16 relative), at most max_it steps; keeps the best iterate.
 * Returns the number of steps; *eta receives eta at the result. */
int cpose__sdp_polish(const double Rd[81], double R[9], double t[3], int max_it, double *eta);
/* Damped (Levenberg-Marquardt) local search from (R, t) for the multi-start fallback. */
int cpose__sdp_descend(const double Rd[81], double R[9], double t[3], int max_it, double *eta);

/* ---- fast certificate (sdp_fastcert.c) ---- */
typedef struct {
    double lambda_min;   /* smallest eigenvalue of G = P / eta - S + Q (the scaled Z) */
    double residual;     /* sum over classes of |class sum of Q| (exactly 0 for Q in Q(alpha)) */
    int iterations;
} cpose__sdp_cert;
/* Alternating projections between {U W U^T : W >= delta I} (U: complement of span{y1, y2}) and the
 * affine Gram space P / eta - S + Q(alpha), Anderson-accelerated. Q (output) is the final multiplier
 * matrix Q(alpha); the certificate is s_cert = eta (1 + min(0, lambda_min(P / eta - S + Q)) - residual).
 * douglas_rachford != 0: Douglas-Rachford splitting between the same two sets instead.
 * Stops when lambda_min(G) >= -tol / 2 or after max_it iterations. Returns CPOSE_OK or a status. */
int cpose__sdp_fast_cert(const double P[900], const double y1[30], const double y2[30], double eta,
                         double tol, int max_it, int douglas_rachford, double Q[900],
                         cpose__sdp_cert *cert);

/* ---- full first-order SDP (sdp_admm.c) ---- */
/* ADMM on the moment problem min <P / scale, X> s.t. X >= 0, X moment-consistent, <S, X> = 1,
 * warm-started from X (in/out). Also returns the dual slack estimate Zs (scaled by 1 / scale).
 * Returns the iterations used; primal/dual residuals in res[2]. */
int cpose__sdp_admm(const double P[900], double scale, int max_it, double tol, double X[900],
                    double Zs[900], double res[2]);

/* ---- extraction (sdp_extract.c) ---- */
/* From a moment matrix X (30 x 30, PSD, rank 2 at a tight optimum): M_E = L X L^T has rank 1 and
 * gives e = +-vec(E) (unit norm); the t-marginal T_ab = sum_k S_q[k] X[3k+a][3k+b] gives +-t.
 * ratios (may be NULL) receive lambda_2 / lambda_1 of M_E and of the t-marginal (0 at rank 1). */
int cpose__sdp_extract(const double X[900], double E[9], double t[3], double ratios[2]);

#endif
