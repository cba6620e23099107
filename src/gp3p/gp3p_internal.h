/* Internal interface of the gP3P module (not installed).
 *
 * The three distance-preservation quadrics of Miraldo & Araujo eq. 29, in the paper's coefficient
 * order k1..k10 (stored 0-based):
 *   f_j(a,b,c) = k[j][0] a^2 + k[j][1] b^2 + k[j][2] c^2 + k[j][3] ab + k[j][4] ac + k[j][5] bc
 *              + k[j][6] a + k[j][7] b + k[j][8] c + k[j][9],     j = 0, 1, 2 (pairs 12, 13, 23).
 * A root finder writes the real solutions (a, b, c) it finds into sol (at most max_sol) and returns
 * their count, or a negative cpose_status. Both root finders solve the same system, so the setup
 * (null space, parametrisation, polishing, decomposition) is shared by both paths.
 */
#ifndef CPOSE_GP3P_INTERNAL_H
#define CPOSE_GP3P_INTERNAL_H

#include <cpose/types.h>
#include <math.h>
#include <string.h>

/* Always-inlined helpers of the hot kernels (a call costs more than their arithmetic). */
#if defined(__GNUC__)
#define CPOSE__GP3P_INLINE static inline __attribute__((always_inline))
#define CPOSE__GP3P_ALIGN16 __attribute__((aligned(16)))
#else
#define CPOSE__GP3P_INLINE static inline
#define CPOSE__GP3P_ALIGN16
#endif

/* Two-lane double arithmetic for the hot kernels of the default gP3P route (quadrics_octic.c,
 * gp3p.c). With GNU C (gcc, clang) a vector extension type, i.e. SSE2 on baseline x86-64 (gcc's
 * auto-vectoriser shuffled these loops into up to 2x the instructions); otherwise a struct of two
 * doubles. Each lane does the same IEEE operations in the same order as the scalar code would, so
 * the results are bit-identical either way (madd is a multiply and an add, two roundings). */
#if defined(__GNUC__) && !defined(CPOSE__GP3P_NO_VEC) /* -DCPOSE__GP3P_NO_VEC: the portable form (tests) */
#define CPOSE__GP3P_VEC 1
typedef double cpose__v2 __attribute__((vector_size(16)));
CPOSE__GP3P_INLINE cpose__v2 cpose__v2_ld(const double *p)
{
    cpose__v2 v;
    memcpy(&v, p, sizeof v);
    return v;
}
CPOSE__GP3P_INLINE void cpose__v2_st(double *p, cpose__v2 v) { memcpy(p, &v, sizeof v); }
CPOSE__GP3P_INLINE cpose__v2 cpose__v2_set(double a, double b)
{
    const cpose__v2 v = {a, b};
    return v;
}
CPOSE__GP3P_INLINE cpose__v2 cpose__v2_add(cpose__v2 a, cpose__v2 b) { return a + b; }
CPOSE__GP3P_INLINE cpose__v2 cpose__v2_sub(cpose__v2 a, cpose__v2 b) { return a - b; }
CPOSE__GP3P_INLINE cpose__v2 cpose__v2_mul(cpose__v2 a, cpose__v2 b) { return a * b; }
CPOSE__GP3P_INLINE cpose__v2 cpose__v2_div(cpose__v2 a, cpose__v2 b) { return a / b; }
CPOSE__GP3P_INLINE cpose__v2 cpose__v2_abs(cpose__v2 a) /* clears the sign bits */
{
    typedef long long cpose__v2i __attribute__((vector_size(16)));
    const cpose__v2i m = {0x7fffffffffffffffLL, 0x7fffffffffffffffLL};
    return (cpose__v2)((cpose__v2i)a & m);
}
CPOSE__GP3P_INLINE double cpose__v2_lo(cpose__v2 a) { return a[0]; }
CPOSE__GP3P_INLINE double cpose__v2_hi(cpose__v2 a) { return a[1]; }
#else
typedef struct {
    double l, h;
} cpose__v2;
CPOSE__GP3P_INLINE cpose__v2 cpose__v2_ld(const double *p)
{
    const cpose__v2 v = {p[0], p[1]};
    return v;
}
CPOSE__GP3P_INLINE void cpose__v2_st(double *p, cpose__v2 v) { p[0] = v.l, p[1] = v.h; }
CPOSE__GP3P_INLINE cpose__v2 cpose__v2_set(double a, double b)
{
    const cpose__v2 v = {a, b};
    return v;
}
CPOSE__GP3P_INLINE cpose__v2 cpose__v2_add(cpose__v2 a, cpose__v2 b)
{
    const cpose__v2 v = {a.l + b.l, a.h + b.h};
    return v;
}
CPOSE__GP3P_INLINE cpose__v2 cpose__v2_sub(cpose__v2 a, cpose__v2 b)
{
    const cpose__v2 v = {a.l - b.l, a.h - b.h};
    return v;
}
CPOSE__GP3P_INLINE cpose__v2 cpose__v2_mul(cpose__v2 a, cpose__v2 b)
{
    const cpose__v2 v = {a.l * b.l, a.h * b.h};
    return v;
}
CPOSE__GP3P_INLINE cpose__v2 cpose__v2_div(cpose__v2 a, cpose__v2 b)
{
    const cpose__v2 v = {a.l / b.l, a.h / b.h};
    return v;
}
CPOSE__GP3P_INLINE cpose__v2 cpose__v2_abs(cpose__v2 a)
{
    const cpose__v2 v = {fabs(a.l), fabs(a.h)};
    return v;
}
CPOSE__GP3P_INLINE double cpose__v2_lo(cpose__v2 a) { return a.l; }
CPOSE__GP3P_INLINE double cpose__v2_hi(cpose__v2 a) { return a.h; }
#endif
CPOSE__GP3P_INLINE cpose__v2 cpose__v2_madd(cpose__v2 acc, cpose__v2 a, cpose__v2 b)
{
    return cpose__v2_add(acc, cpose__v2_mul(a, b));
}

/* Paper step 3: polynomial eigenvalue problem C2 a^2 + C1 a + C0, inverted and reduced to 14x14. */
int cpose__quadrics_pep14(const double k[3][10], double sol[][3], int max_sol);

/* Fast path (issue 9): hidden-variable resultant / octic in one unknown, b and c by a linear solve;
 * the solutions are Newton-polished on the quadrics down to rounding level (relative residual 4 eps). */
int cpose__quadrics_octic(const double k[3][10], double sol[][3], int max_sol);

/* Octic path internals (quadrics_octic.c, quadrics_octic_generated.c). The quadrics in (h, x, y), h the
 * hidden variable, normalised to E1 = x^2 + .., E2 = xy + .., E3 = y^2 + .. with
 * e[i] = {A0, A1, B0, B1, G0, G1, G2}: E_i = lead_i + (A0 + A1 h) x + (B0 + B1 h) y + G0 + G1 h + G2 h^2.
 * rows: M(h) (1, x, y)^T = 0 with M[r][col] = sum_d rows[r][col][d] h^d; p: det M(h) = sum_d p[d] h^d. */
void cpose__octic_rows(const double e[3][7], double rows[3][3][5]);
void cpose__octic_det(const double rows[3][3][5], double p[9]);

/* Closed-form null space of the 9x10 matrix N of eq. 18 (gp3p_nullspace_fast.c, Section V-A3's
 * "analytical" null space), N built literally as the paper does from points p_i (in the caller's
 * frame), directions d_i and right-hand sides w_i (rows of p, d, w):
 *   N rows 3i..3i+2 = [ p_i^T kron [d_i]_x , -w_i ],   xi = (vec(H) column-stacked, xi_10).
 * (With Plücker moments m = x × d the incidence is d × p = -m, so such a caller passes w = -m.)
 * null(N) = { (vec(H), s) : H p_i = s x_i + t_i d_i },  x_i = w_i × d_i / |d_i|^2, i.e.
 * H = (s X + D diag(t)) P^-1 with P = [p1 p2 p3] (invertible iff the plane misses the origin,
 * Theorem 2). Output: an orthonormal basis as the 4 columns of basis (10x4 row-major,
 * basis[4*r + j] = entry r of vector j, the layout of cpose_nullspace(N, 9, 10, 4, ...)): columns
 * 0..2 span null(M) (the homogeneous part, entry 9 exactly 0), column 3 is orthogonal to them with
 * entry 9 > 0 (so column 3 / entry 9 is the minimum-norm particular solution). Gram-Schmidt with
 * one re-orthogonalisation pass. Returns CPOSE_OK, or CPOSE_ERR_DEGENERATE when P is singular
 * (|det P| <= 1e-12 max|p|^3) or the directions are zero or dependent. */
int cpose__gp3p_nullspace_fast(const double p[9], const double d[9], const double w[9], double basis[40]);

/* PEP14 path internals (quadrics_pep14.c, gp3p_pep14_generated.c from tools/codegen/gp3p_codegen.py).
 * v = 15 monomials b^i c^j of eq. 36 (cpose__pep14_mono[r] = {i, j}); row r of C0/C1/C2 is the product
 * b^rows[r][0] c^rows[r][1] f_(rows[r][2]); the reduced eigenvector holds the entries keep[0..13] of
 * nu = (v, v/a) of eq. 37 (index >= 15: v_(index-15)/a), with b, c, 1 at pos_b, pos_c, pos_1. */
extern const unsigned char cpose__pep14_mono[15][2];
extern const unsigned char cpose__pep14_rows[15][3];
extern const unsigned char cpose__pep14_keep[14];
extern const unsigned char cpose__pep14_pos_b, cpose__pep14_pos_c, cpose__pep14_pos_1;
void cpose__pep14_fill_c0(const double k[3][10], double C0[225]);   /* C0, 15x15 */
void cpose__pep14_fill_rhs(const double k[3][10], double B[210]);   /* kept columns of [C2 C1], 15x14 */
void cpose__pep14_assemble(const double X[210], double A[196]);     /* 14x14 from X = C0^-1 B */

/* The literal 14x14 eigenproblem (reference for tests and the benchmark); cpose__quadrics_pep14 deflates
 * the six zero eigenvalues exactly first and iterates on 8x8 (quadrics_pep14.c). */
int cpose__quadrics_pep14_full(const double k[3][10], double sol[][3], int max_sol);

/* Newton polish of (a, b, c) on the three quadrics (at most iters steps, stops when the residual no
 * longer decreases). Returns the final max |f_j| divided by the scale of the terms (a relative
 * residual); x is updated in place only by steps that decrease the residual. */
double cpose__quadrics_polish(const double k[3][10], double x[3], int iters);

/* gp3p.c stages, exposed for the unit tests and the benchmark. */
typedef struct {
    double p[9];     /* world points in the normalised frame: p' = (p - c) / s + n */
    double d[9];     /* unit directions */
    double m[9];     /* moments about o, divided by s (exactly 0 for central data) */
    double n[3];     /* unit plane normal (plane n^T p' = 1) */
    double c[3];     /* world centroid */
    double o[3];     /* origin of the normalised camera frame, in camera coordinates */
    double s;        /* scale (RMS distance of the points from their centroid) */
    double ddev;     /* max_i | |d_i|^2 - 1 | (rounding level unless |d|^2 under- or overflowed) */
} cpose__gp3p_frame;
/* Validation and normalised frames: p_c' = (p_c - o) / s = R' p' + t'. */
int cpose__gp3p_frame_setup(const double pw[9], const double dirs[9], const double moms[9], cpose__gp3p_frame *f);
/* F1..F4 (row-major 3x3) of eq. 25 with the isometric parametrisation; use_svd: from cpose_nullspace. */
int cpose__gp3p_homography_space(const cpose__gp3p_frame *f, int use_svd, double F[4][9]);
/* Quadric coefficients (eq. 30, transposes restored), quadric j divided by |q_j|^2. */
void cpose__gp3p_quadric_coeffs(const cpose__gp3p_frame *f, double F[4][9], double k[3][10]);
/* The fast route's steps 1-2 (gp3p.c): the same isometric (a, b, c) as cpose__gp3p_homography_space
 * (closed form, Sec. V-A3), kept as depths along the lines, H p_i = x_i + tau_i d_i with
 * tau = V (a, b, c)^T + c4 (V upper triangular) and x_i = d_i × m_i (frame units), and the quadric
 * coefficients of cpose__gp3p_quadric_coeffs computed from them without forming F1..F4.
 * Returns CPOSE_OK or CPOSE_ERR_DEGENERATE (plane through the origin, rank-deficient N). */
typedef struct {
    double V[3][3];
    double c4[3];
    double x[9];
} cpose__gp3p_depths;
int cpose__gp3p_depth_space(const cpose__gp3p_frame *f, cpose__gp3p_depths *D, double k[3][10]);
/* Option bits beyond the public flags: null space from the SVD of N instead of the closed form;
 * root finding by the literal 14x14 eigenproblem. */
enum { CPOSE__GP3P_SVD_NULLSPACE = 256u, CPOSE__GP3P_PEP14_FULL = 512u };
/* Step 4 variants (measurement and tests): the pose from H by the direct known-plane route
 * (cpose_homography_decompose_known_plane, default of the OCTIC path) or by the paper's
 * decomposition (eqs. 6-13 + Theorem 1, default of the PEP14 path), whatever the root finder; the
 * final pose Gauss-Newton polish (refine_pose in gp3p.c) never, or on every pose (default: every pose
 * on the PEP14 path, only poses with an incidence residual above 1e-13 otherwise). */
enum { CPOSE__GP3P_POSE_DIRECT = 1024u, CPOSE__GP3P_POSE_MA = 2048u, CPOSE__GP3P_NO_POLISH = 4096u,
       CPOSE__GP3P_ALWAYS_POLISH = 8192u };
/* Paper step 4 (gp3p.c): the pose (R, t) with H = R + t n^T from the four solutions of Ma et al.'s
 * decomposition (cpose_homography_decompose, eqs. 6-13), the one selected by the known plane
 * n^T p = 1 (Theorem 1; n unit). Returns 1, or a negative status. */
int cpose__gp3p_pose_ma(const double H[9], const double n[3], cpose_pose *P);
/* cpose_gp3p with options (public flags + the bit above); origins needed only with CPOSE_FRONT_ONLY. */
int cpose__gp3p_ex(const double points_world[9], const double line_dirs[9], const double line_moments[9],
                   const double *origins, unsigned opts, cpose_pose poses[8]);

#endif
