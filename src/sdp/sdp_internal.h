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
/* Sum over the 210 classes of |class sum of Q| (0 exactly for a Gram matrix of the zero polynomial). */
double cpose__sdp_zero_residual(const double Q[900]);

/* ---- low end of a symmetric spectrum (sdp_eig_low.c) ---- */
/* The k eigenpairs of the symmetric n x n A (full storage, n <= CPOSE_SYMEIG_MAX_N) with eigenvalue
 * below thresh: w[0..k) ascending, V (n x n row-major) columns 0..k-1. Accuracy as cpose_sym_eig
 * (|w - w_exact| <~ eps |A|, residuals checked, falling back to cpose_sym_eig otherwise). */
int cpose__sdp_eig_below(const double *A, int n, double thresh, double *w, double *V, int *k);

/* ---- polishing (sdp_polish.c) ---- */
/* Undamped Gauss-Newton on R in SO(3), |t| = 1 for eta = |Rd vec([t]x R)|^2 until the step is at the
 * rounding floor (gradient ~1e-16 relative), at most max_it steps; keeps the best iterate.
 * Returns the number of steps; *eta receives eta at the result. */
int cpose__sdp_polish(const double Rd[81], double R[9], double t[3], int max_it, double *eta);
/* Damped (Levenberg-Marquardt) local search from (R, t) for the multi-start fallback. */
int cpose__sdp_descend(const double Rd[81], double R[9], double t[3], int max_it, double *eta);

/* ---- eigen backend ---- */
/* The symmetric eigensolvers of the certificate and of the ADMM: the core's (cpose_sym_eig and
 * cpose__sdp_eig_below) or, in the optional library cpose_lapacke, LAPACKE dsyevr
 * (src/lapacke/sdp_lapacke.c). Same contracts as the core functions. */
typedef struct {
    int (*sym_eig)(const double *A, int n, double *w, double *V);
    int (*eig_below)(const double *A, int n, double thresh, double *w, double *V, int *k);
    int lapacke;  /* nonzero: honours opt->use_lapacke (else that option is CPOSE_ERR_NOT_SUPPORTED) */
} cpose__sdp_backend;
/* cpose_relpose_sdp with the given backend. */
int cpose__relpose_sdp_run(const double *x1, const double *x2, size_t n, const cpose_sdp_options *opt,
                           cpose_relpose_result *res, cpose_sdp_report *rep, const cpose__sdp_backend *be);

/* ---- certificate summary (sdp_frame.c) ---- */
typedef struct {
    double lambda_min;   /* smallest eigenvalue of G = P / eta - S + Q (the scaled Z) */
    double residual;     /* sum over classes of |class sum of Q| (exactly 0 for Q in Q(alpha)) */
    int iterations;
} cpose__sdp_cert;

/* ---- canonical frame of a candidate minimiser (sdp_frame.c) ---- */
/* With A e1 = r*, A e4 = (0, t*) (x) r* (the twisted pair) and B e3 = t* (A, B orthogonal),
 * y(A r', B t') = T y(r', t'), T = Sym2(A) (x) B, sends the two minimisers to e_2 and e_29. A dual
 * point G = P / eta* - S + Q (Q in Q(alpha)) with G y1 = G y2 = 0 is then G = T^-T G' T^-1 with
 * G' zero on rows 2, 29 (up to the stationarity residual nfix) and W = C + D on the other 28
 * indices, D subject to one linear condition per monomial class (class sum of D = dc). */
enum { CPOSE__SDP_NB = 28, CPOSE__SDP_NBB = 784, CPOSE__SDP_MFREE = 232 };
typedef struct {
    double T[900], Ti[900];      /* y = T y' and T^-1 = Sym2(A^T) (x) B^T */
    double B0[900];              /* P / eta* - S */
    double Bc[900];              /* T^T B0 T */
    double C[CPOSE__SDP_NBB];    /* its 28 x 28 block */
    double dc[CPOSE__SDP_NCLASS];   /* class sums required of D (0 for classes outside the block) */
    double winv[CPOSE__SDP_NCLASS]; /* 1 / weight of the block entries of each class (0: none) */
    double nfix[CPOSE__SDP_NCLASS]; /* G' on classes without block entries (stationarity residual) */
    unsigned char pu[CPOSE__SDP_MFREE][2], pv[CPOSE__SDP_MFREE][2]; /* free directions M_u - M_v */
    int m;                       /* number of free directions (208) */
    unsigned short bstart[CPOSE__SDP_NCLASS + 1]; /* block entries of class c: bidx[bstart[c] ..) */
    unsigned short bidx[465];    /* 28 i + j (i <= j) of each block entry, in class-pair order */
    signed char blk[30];         /* block index of each of the 30 indices, -1 for 2 and 29 */
    const cpose__sdp_backend *be;
} cpose__sdp_frame;
/* Frame of (r*, t*) (r* the unit quaternion of R*, |t*| = 1) at eta* > 0; D0 (may be NULL): the
 * least-norm admissible D. */
int cpose__sdp_frame_init(const double P[900], const double r[4], const double t[3], double eta,
                          const cpose__sdp_backend *be, cpose__sdp_frame *f, double D0[784]);
/* Frobenius projection of D onto the admissible set (class sums of the block entries = dc). */
void cpose__sdp_frame_project(const cpose__sdp_frame *f, double D[784]);
/* Alternating projections (Anderson-accelerated) between {W >= delta I} and the admissible set,
 * from D (in/out, admissible). Returns 1 when C + D is positive definite (a candidate certificate),
 * 0 otherwise, or a negative status; *iters receives the iterations. */
int cpose__sdp_frame_ap(const cpose__sdp_frame *f, double delta, int max_it, double D[784], int *iters);
/* Barrier (interior-point) Newton method: maximise tau s.t. C + D(beta) - tau I > 0 over the free
 * directions, from D (in/out, admissible); stops once tau > margin (returns 1), when max tau < 0 is
 * proven (not tight at this point, returns 0), or after max_it steps (0). Stack: ~0.25 MB. */
int cpose__sdp_frame_newton(const cpose__sdp_frame *f, double margin, int max_it, double D[784], int *iters);
/* Q = T^-T (G' - Bc) T^-1 in the original frame, lambda_min(P / eta* - S + Q) and the zero-polynomial
 * residual of Q (cert->iterations untouched). */
int cpose__sdp_frame_certificate(const cpose__sdp_frame *f, const double D[784], double Q[900],
                                 cpose__sdp_cert *cert);

/* ---- full first-order SDP (sdp_admm.c) ---- */
/* ADMM on the moment problem min <P / scale, X> s.t. X >= 0, X moment-consistent, <S, X> = 1,
 * warm-started from X (in/out). Also returns the dual slack estimate Zs (scaled by 1 / scale).
 * Returns the iterations used; primal/dual residuals in res[2]. */
int cpose__sdp_admm(const double P[900], double scale, int max_it, double tol, const cpose__sdp_backend *be,
                    double X[900], double Zs[900], double res[2]);

/* ---- extraction (sdp_extract.c) ---- */
/* From a moment matrix X (30 x 30, PSD, rank 2 at a tight optimum): M_E = L X L^T has rank 1 and
 * gives e = +-vec(E) (unit norm); the t-marginal T_ab = sum_k S_q[k] X[3k+a][3k+b] gives +-t.
 * ratios (may be NULL) receive lambda_2 / lambda_1 of M_E and of the t-marginal (0 at rank 1). */
int cpose__sdp_extract(const double X[900], double E[9], double t[3], double ratios[2]);

#endif
