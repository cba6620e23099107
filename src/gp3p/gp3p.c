/* Minimal generalized absolute pose by the homography method of P. Miraldo and H. Araujo,
 * "Direct Solution to the Minimal Generalized Pose" (four steps, Sec. IV):
 *   1. null space of N (eq. 18), H = a F1 + b F2 + c F3 + F4 (eq. 25);
 *   2. three distance-preservation quadrics in (a, b, c) (eqs. 27-30);
 *   3. their real intersections (polynomial eigenvalue problem, Sec. III, quadrics_pep14.c, or the
 *      octic of quadrics_octic.c);
 *   4. H for each root and the pose from H and the known plane (Theorem 1).
 * Two routes share steps 1-2 (and the frames, polish and validation below):
 *  - CPOSE_GP3P_PEP14, the paper's four steps: step 3 by the eigenproblem (quadrics_pep14.c), step 4
 *    by Ma et al.'s decomposition (eqs. 6-13, cpose_homography_decompose) with the unique solution
 *    selected by the known plane (cpose__gp3p_pose_ma), then a Gauss-Newton polish of every pose.
 *  - Default (no method flag) = CPOSE_GP3P_OCTIC, the fast route (issue 9, gp3p_fast): steps 1-2 in
 *    the depths along the lines that the closed-form null space provides (cpose__gp3p_depth_space:
 *    the same isometric (a, b, c), F1..F4 never formed), step 3 by the octic (quadrics_octic.c, roots
 *    polished to rounding there), step 4 directly on the known plane from the three camera points
 *    H p_i (R e = H e / lambda for in-plane directions, closed-form Procrustes, as
 *    cpose_homography_decompose_known_plane does from H), the incidences proved by a bound from the
 *    construction (exactly evaluated only where it does not settle them). 13x fewer instructions
 *    than PEP14 (11.1k vs 144k per call; PoseLib's gp3p 11.3k), the same solution sets, the same
 *    failures (0 in 1e5); median rotation error 1.02e-15 against 9.2e-16 for PEP14, the difference
 *    being PEP14's polish of every pose (CPOSE_GP3P_POLISH here; tools/bench/results/gp3p.md,
 *    "gP3P, session 3"). Option bits that change the route (SVD null space, Ma's step 4) take the
 *    generic gp3p_solve with the octic.
 *
 * Hardening, each for a measured reason (tools/bench/results/gp3p.md):
 *  - Frames. The world frame is moved to the centroid of the points, scaled by their RMS spread s, and
 *    shifted by one unit along the plane normal, so the plane is n^T p' = 1: Theorem 2's condition
 *    (plane not through the origin) always holds with margin, whatever the caller's frame. (With the
 *    plane through the origin the ranks of M and N look normal but H p = R p + t no longer determines
 *    t, and every solution is wrong.) The camera frame is moved to the least-squares nearest point of
 *    the three lines (the origin itself for central data, m = 0, so F4 = 0 stays exact) and scaled by
 *    the same s, so that moments are O(1). (Moving it further, to near the points, makes H = O(1)
 *    for far points and improves their median error 20x, but loses more near-double roots in the
 *    eigenproblem: tried and rejected, see tools/bench/results/gp3p.md.)
 *  - Parametrisation of null(N). The paper scales each basis vector e_i of null(N) so that its 10th
 *    entry is 1 and sets f_i = e_i - e_4 (eqs. 21-24). An SVD basis has arbitrary 10th entries, often
 *    tiny, so this divides by them and then subtracts nearly equal large vectors: F1..F3 become huge
 *    and nearly dependent. Measured in a numpy replica (400 instances of the paper's protocol): cond(C0)
 *    of the eigenproblem has median 1.2e5, 90th percentile 1e8, 99th 9e11, and the literal method loses
 *    the true root on 9.3 % of instances. The best parametrisation is the isometric one: F1..F3 an
 *    orthonormal basis of null(M) (the homogeneous solutions, 10th entry 0) and F4 the minimum-norm
 *    solution of M vec(H) = w (10th entry 1, orthogonal to F1..F3), so (a, b, c) -> H is an isometry
 *    onto the affine solution set and the quadrics carry the conditioning of the geometry only
 *    (cond(C0): median 1.1e2, 99th percentile 3.3e4 for the closed-form basis below; 0 lost roots in
 *    1e5 with the polish). From any
 *    orthonormal basis E = [e1..e4] of null(N) (cpose_nullspace) it is obtained by the Householder
 *    reflection mapping the 10th row w of E to |w| e4; by default it is computed directly from the
 *    closed-form null space of Sec. V-A3 (cpose__gp3p_nullspace_fast: Gram-Schmidt of the three
 *    homogeneous generators, then of the particular one), which is 10x cheaper than the SVD and as
 *    accurate (median rotation error 1.1e-15 vs 1.8e-15). A fixed choice: no randomness.
 *  - Eq. 30 as printed drops transposes; the coefficients are k1 = |F1 q|^2, k4 = 2 (F1 q).(F2 q), ...,
 *    k10 = |F4 q|^2 - |q|^2 (i.e. q^T (F1^T F2 + F2^T F1) q), verified symbolically by the generator.
 *    Each quadric is divided by |q|^2 so the three have the same scale.
 *  - With m = x × d (Sec. I-C) the incidence of eq. 14 is d × p = -m (the paper writes +m).
 *  - Roots are Newton-polished on the quadrics; the pose gets Gauss-Newton steps on the incidences
 *    (refine_pose): on the PEP14 path always, otherwise when its incidence residual is above 1e-13
 *    (nearly collinear points) or a point is far from the camera frame origin (far points). Every
 *    pose is validated in the end: a rotation to 1e-9 and the three incidences to 1e-9 relative to
 *    the data scale; failures are dropped.
 * Central case (all m = 0, eqs. 31-32): F4 = 0, the quadrics lose their linear terms and the roots come
 * in pairs +-(a, b, c), i.e. H and -H, both valid for lines (the second puts the points behind the
 * centre); the same code handles it. Deterministic: no random pre-rotations.
 */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cpose/gp3p.h>
#include <cpose/homography.h>
#include <cpose/linalg.h>

#include "../linalg/linalg_internal.h" /* cpose__all_finite */
#include "gp3p_internal.h"

enum { GP3P_MAX_SOL = 8 };

/* relative tolerances */
#define GP3P_COLLINEAR 1e-10  /* |(p2-p1) x (p3-p1)| / max edge^2 */
#define GP3P_PLUCKER 1e-6     /* |d.m| / (|d| max(|m|, s)) */
#define GP3P_RANK 1e-11       /* sigma_6 / sigma_1 of N */
#define GP3P_ROT_TOL 1e-9
#define GP3P_INC_TOL 1e-9     /* incidence distance / (s + |p_c - o|) */
#define GP3P_REFINE_ABOVE 1e-13 /* pose Gauss-Newton when the algebraic pose is worse than this */
#define GP3P_FAR 8.0 /* ... or when a point is farther than this (in units of s) from the camera frame origin */

/* 1 if all n entries are finite (inline, called on every entry point): x - x is NaN for Inf and NaN;
 * two independent sums so that the pair vectorises */
static inline int gp3p_finite(const double *a, int n)
{
    double s0 = 0.0, s1 = 0.0;
    int i = 0;
    for (; i + 1 < n; i += 2) {
        s0 += a[i] - a[i];
        s1 += a[i + 1] - a[i + 1];
    }
    if (i < n) s0 += a[i] - a[i];
    return s0 + s1 == 0.0;
}

/* max without libm's fmax (a call: gcc does not inline it); every use has ordered operands or treats
 * NaN as "fail" through the comparison that follows */
#define GP3P_MAX(x, y) ((x) > (y) ? (x) : (y))

/* Step 0: validation and frames. (Inline 3-vector kernels and reciprocals: this runs on every call.) */
int cpose__gp3p_frame_setup(const double pw[9], const double dirs[9], const double moms[9], cpose__gp3p_frame *f)
{
    double e1[3], e2[3], e3[3], nv[3];
    for (int k = 0; k < 3; ++k) f->c[k] = (pw[k] + pw[3 + k] + pw[6 + k]) / 3.0;
    double s2 = 0.0;
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) {
            double v = pw[3 * i + k] - f->c[k];
            s2 += v * v;
        }
    f->s = sqrt(s2 / 3.0);
    if (!(f->s > 0.0) || !isfinite(f->s)) return CPOSE_ERR_DEGENERATE; /* coincident points */
    const double rs = 1.0 / f->s;
    /* work on edges scaled by 1/s against overflow/underflow */
    for (int k = 0; k < 3; ++k) {
        e1[k] = (pw[3 + k] - pw[k]) * rs;
        e2[k] = (pw[6 + k] - pw[k]) * rs;
        e3[k] = (pw[6 + k] - pw[3 + k]) * rs;
    }
    cpose__vec3_cross(e1, e2, nv);
    double nn = sqrt(cpose__vec3_dot(nv, nv));
    double emax = GP3P_MAX(cpose__vec3_dot(e1, e1), GP3P_MAX(cpose__vec3_dot(e2, e2), cpose__vec3_dot(e3, e3)));
    if (!(nn > GP3P_COLLINEAR * emax)) return CPOSE_ERR_DEGENERATE; /* collinear or coincident */
    const double rn = 1.0 / nn;
    for (int k = 0; k < 3; ++k) f->n[k] = nv[k] * rn;
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) f->p[3 * i + k] = (pw[3 * i + k] - f->c[k]) * rs + f->n[k];

    /* lines: unit directions, moments scaled alike; Plücker condition d.m = 0 to rounding */
    int central = 1;
    double ddev = 0.0;
    for (int i = 0; i < 3; ++i) {
        const double *d = dirs + 3 * i, *m = moms + 3 * i;
        double dn = sqrt(cpose__vec3_dot(d, d));
        if (!(dn > 0.0) || !isfinite(dn)) return CPOSE_ERR_DEGENERATE;
        const double rd = 1.0 / dn;
        double du[3] = { d[0] * rd, d[1] * rd, d[2] * rd };
        ddev = GP3P_MAX(ddev, fabs(cpose__vec3_dot(du, du) - 1.0)); /* |d|^2 under- or overflowed */
        double mu[3] = { m[0] * rd, m[1] * rd, m[2] * rd };
        double mn = sqrt(cpose__vec3_dot(mu, mu));
        if (!isfinite(mn)) {
            /* |m| beyond sqrt(DBL_MAX): the squares overflowed, and an infinite |m| would let any
             * d.m pass the Plücker test below (fuzz: m = (-1e300, ..) along d = (5e125, ..) was
             * accepted, its parallel part projected away, and the pose was off that line by 100 %) */
            const double mx = GP3P_MAX(fabs(mu[0]), GP3P_MAX(fabs(mu[1]), fabs(mu[2])));
            const double a0 = mu[0] / mx, a1 = mu[1] / mx, a2 = mu[2] / mx;
            mn = mx * sqrt(a0 * a0 + a1 * a1 + a2 * a2);
        }
        double dm = cpose__vec3_dot(du, mu);
        if (!(fabs(dm) <= GP3P_PLUCKER * GP3P_MAX(mn, f->s))) return CPOSE_ERR_DEGENERATE;
        for (int k = 0; k < 3; ++k) {
            f->d[3 * i + k] = du[k];
            f->m[3 * i + k] = mu[k] - dm * du[k]; /* project onto d-perp: exact Plücker line */
        }
        if (mn != 0.0) central = 0;
    }
    f->ddev = ddev;
    /* all three directions parallel: translation along them is free */
    {
        double c12[3], c13[3], c23[3];
        cpose__vec3_cross(f->d, f->d + 3, c12);
        cpose__vec3_cross(f->d, f->d + 6, c13);
        cpose__vec3_cross(f->d + 3, f->d + 6, c23);
        double mx = GP3P_MAX(cpose__vec3_dot(c12, c12), GP3P_MAX(cpose__vec3_dot(c13, c13), cpose__vec3_dot(c23, c23)));
        if (!(mx > 1e-20)) return CPOSE_ERR_DEGENERATE;
    }
    /* camera origin: least-squares nearest point of the lines, sum (I - d d^T)(o - x0_i) = 0 with
     * x0_i = d_i × m_i the foot of the line; central data keep o = 0 (and m = 0) exactly. */
    f->o[0] = f->o[1] = f->o[2] = 0.0;
    if (!central) {
        double S[9] = { 3, 0, 0, 0, 3, 0, 0, 0, 3 }, b[3] = { 0, 0, 0 };
        for (int i = 0; i < 3; ++i) {
            const double *d = f->d + 3 * i;
            double x0[3];
            cpose__vec3_cross(d, f->m + 3 * i, x0);
            for (int r = 0; r < 3; ++r) {
                b[r] += x0[r];
                for (int q = r; q < 3; ++q) S[3 * r + q] -= d[r] * d[q]; /* upper triangle */
            }
        }
        S[3] = S[1], S[6] = S[2], S[7] = S[5];
        /* S o = b by Cramer's rule on the symmetric S (entries <= 3); a nearly singular S (directions
         * nearly parallel: |det| <= 8 eps max|S|^3, the threshold of cpose_mat3_inv) falls back to the
         * centroid of the feet */
        double c0[3], c1[3], c2[3];
        cpose__vec3_cross(S + 3, S + 6, c0);
        cpose__vec3_cross(S + 6, S, c1);
        cpose__vec3_cross(S, S + 3, c2);
        const double det = cpose__vec3_dot(S, c0);
        /* max |S_ij| is on the diagonal: S = sum_i (I - d_i d_i^T) is positive semidefinite, so
         * |S_ij| <= sqrt(S_ii S_jj) (to rounding), and S_ii >= 0 */
        const double sm = GP3P_MAX(fabs(S[0]), GP3P_MAX(fabs(S[4]), fabs(S[8])));
        if (fabs(det) > 8.0 * DBL_EPSILON * sm * sm * sm) {
            const double rdet = 1.0 / det; /* S^-1 = [c0 c1 c2] / det (S symmetric) */
            for (int r = 0; r < 3; ++r) f->o[r] = (c0[r] * b[0] + c1[r] * b[1] + c2[r] * b[2]) * rdet;
        } else {
            for (int r = 0; r < 3; ++r) f->o[r] = b[r] / 3.0;
        }
        for (int i = 0; i < 3; ++i) {
            double od[3];
            cpose__vec3_cross(f->o, f->d + 3 * i, od);
            for (int k = 0; k < 3; ++k) f->m[3 * i + k] = (f->m[3 * i + k] - od[k]) * rs;
        }
    }
    return CPOSE_OK;
}

/* Closed-form null space of N (Sec. V-A3, contract in gp3p_internal.h): H p_i = s x_i + t_i d_i,
 * x_i = w_i × d_i / |d_i|^2, so H = (s X + D diag(t)) P^-1 with P = [p1 p2 p3]. The homogeneous
 * generators d_i (row i of P^-1) are orthonormalised first (classical Gram-Schmidt, twice), then the
 * particular one (X P^-1, xi10 = 1) against them: the 4th vector is the one carrying xi10. */
int cpose__gp3p_nullspace_fast(const double p[9], const double d[9], const double w[9], double basis[40])
{
    double Pt[9], Pti[9]; /* P^T has the points as rows, so (P^-1)^T = (P^T)^-1 and row i of P^-1 is
                             column i of (P^T)^-1 */
    for (int e = 0; e < 9; ++e) Pt[e] = p[e];
    if (cpose_mat3_inv(Pt, Pti) != CPOSE_OK) return CPOSE_ERR_DEGENERATE;
    double g[4][10];
    for (int i = 0; i < 3; ++i) {
        const double *di = d + 3 * i;
        double gi[3] = { Pti[i], Pti[3 + i], Pti[6 + i] }; /* row i of P^-1 */
        /* H = d_i gi^T, column-stacked: vec index 3 * col + row */
        for (int c = 0; c < 3; ++c)
            for (int r = 0; r < 3; ++r) g[i][3 * c + r] = di[r] * gi[c];
        g[i][9] = 0.0;
    }
    double X[9]; /* columns x_i */
    for (int i = 0; i < 3; ++i) {
        const double *di = d + 3 * i;
        double xi[3];
        cpose_vec3_cross(w + 3 * i, di, xi);
        double dd = cpose_vec3_dot(di, di);
        if (!(dd > 0.0)) return CPOSE_ERR_DEGENERATE;
        for (int r = 0; r < 3; ++r) X[3 * r + i] = xi[r] / dd;
    }
    /* X P^-1 = X (P^T)^-T: entry (r, c) = sum_i X[r][i] Pti[c][i] */
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r)
            g[3][3 * c + r] = X[3 * r] * Pti[3 * c] + X[3 * r + 1] * Pti[3 * c + 1] + X[3 * r + 2] * Pti[3 * c + 2];
    g[3][9] = 1.0;
    for (int j = 0; j < 4; ++j) {
        for (int pass = 0; pass < 2; ++pass)
            for (int l = 0; l < j; ++l) {
                double s = 0.0;
                for (int e = 0; e < 10; ++e) s += g[l][e] * g[j][e];
                for (int e = 0; e < 10; ++e) g[j][e] -= s * g[l][e];
            }
        double nn = 0.0;
        for (int e = 0; e < 10; ++e) nn += g[j][e] * g[j][e];
        nn = sqrt(nn);
        if (!(nn > 0.0) || !isfinite(nn)) return CPOSE_ERR_DEGENERATE;
        for (int e = 0; e < 10; ++e) g[j][e] /= nn;
    }
    for (int e = 0; e < 10; ++e)
        for (int j = 0; j < 4; ++j) basis[4 * e + j] = g[j][e];
    return CPOSE_OK;
}

/* Step 1: null(N) (eq. 18) and the isometric parametrisation (see the file comment).
 * Default: the closed form above (Sec. V-A3). With use_svd: N built literally with H row-major
 * (xi = (H00, H01, ..., H22, xi10)); rows D_i H p_i + m_i xi10 = 0 (incidence d × p = -m), and the
 * orthonormal basis of its 4-dimensional null space from the Jacobi SVD (cpose_nullspace). Both give
 * the same F1..F4 up to a rotation of (a, b, c); the SVD path is the reference (tests, benchmark). */
int cpose__gp3p_homography_space(const cpose__gp3p_frame *f, int use_svd, double F[4][9])
{
    double E[40];
    if (use_svd) {
        double N[90], sv[10];
        for (int i = 0; i < 3; ++i) {
            const double *d = f->d + 3 * i, *p = f->p + 3 * i;
            double D[9];
            cpose_mat3_skew(d, D);
            for (int r = 0; r < 3; ++r) {
                double *row = N + 10 * (3 * i + r);
                for (int a = 0; a < 3; ++a)
                    for (int b = 0; b < 3; ++b) row[3 * a + b] = D[3 * r + a] * p[b];
                row[9] = f->m[3 * i + r];
            }
        }
        int st = cpose_nullspace(N, 9, 10, 4, E, sv);
        if (st != CPOSE_OK) return st;
        if (!(sv[5] > GP3P_RANK * sv[0])) return CPOSE_ERR_DEGENERATE; /* rank(N) < 6 (Theorem 2) */
    } else {
        double w[9], Ec[40];
        for (int e = 0; e < 9; ++e) w[e] = -f->m[e];
        int st = cpose__gp3p_nullspace_fast(f->p, f->d, w, Ec);
        if (st != CPOSE_OK) return st;
        /* column-stacked vec(H) -> row-major */
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                for (int j = 0; j < 4; ++j) E[4 * (3 * r + c) + j] = Ec[4 * (3 * c + r) + j];
        for (int j = 0; j < 4; ++j) E[36 + j] = Ec[36 + j];
    }
    /* Householder reflection P = I - 2 v v^T / v^T v with (w^T P) = -sign(w4) |w| e4^T */
    double w[4] = { E[36], E[37], E[38], E[39] };
    double nw = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2] + w[3] * w[3]);
    if (!(nw > 1e-12)) return CPOSE_ERR_DEGENERATE; /* xi10 = 1 unreachable */
    double v[4] = { w[0], w[1], w[2], w[3] + (w[3] >= 0.0 ? nw : -nw) };
    double vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3];
    double Ep[40];
    for (int r = 0; r < 10; ++r) {
        double ev = E[4 * r] * v[0] + E[4 * r + 1] * v[1] + E[4 * r + 2] * v[2] + E[4 * r + 3] * v[3];
        for (int j = 0; j < 4; ++j) Ep[4 * r + j] = E[4 * r + j] - 2.0 * ev * v[j] / vv;
    }
    double x10 = Ep[39]; /* = -sign(w4) |w| */
    for (int r = 0; r < 9; ++r) {
        for (int j = 0; j < 3; ++j) F[j][r] = Ep[4 * r + j];
        F[3][r] = Ep[4 * r + 3] / x10;
    }
    return CPOSE_OK;
}

/* Step 2: quadric coefficients (eq. 29-30 with the transposes restored), each divided by |q|^2. */
void cpose__gp3p_quadric_coeffs(const cpose__gp3p_frame *f, double F[4][9], double k[3][10])
{
    static const int pair[3][2] = { { 0, 1 }, { 0, 2 }, { 1, 2 } };
    for (int j = 0; j < 3; ++j) {
        double q[3], u[4][3];
        for (int r = 0; r < 3; ++r) q[r] = f->p[3 * pair[j][0] + r] - f->p[3 * pair[j][1] + r];
        for (int l = 0; l < 4; ++l) cpose_mat3_vec(F[l], q, u[l]);
        /* Gram matrix of u_l = F_l q, divided by |q|^2 */
        double G[4][4], qq = cpose_vec3_dot(q, q);
        for (int l = 0; l < 4; ++l)
            for (int m = l; m < 4; ++m) G[l][m] = (u[l][0] * u[m][0] + u[l][1] * u[m][1] + u[l][2] * u[m][2]) / qq;
        k[j][0] = G[0][0];
        k[j][1] = G[1][1];
        k[j][2] = G[2][2];
        k[j][3] = 2.0 * G[0][1];
        k[j][4] = 2.0 * G[0][2];
        k[j][5] = 2.0 * G[1][2];
        k[j][6] = 2.0 * G[0][3];
        k[j][7] = 2.0 * G[1][3];
        k[j][8] = 2.0 * G[2][3];
        k[j][9] = G[3][3] - 1.0;
    }
}

/* Quadric of the pair (a, b), q = p_a - p_b (see cpose__gp3p_depth_space), from W[i] = (V[i][0..2],
 * c4[i]) (V upper triangular: the zeros fold in exactly). Component r of the four vectors u_l = F_l q,
 * U = (u_0, u_1 | u_2, u_3) = W[a] d_a[r] - W[b] d_b[r] + (0, 0 | 0, x_a[r] - x_b[r]), two lanes at a
 * time, and the ten Gram entries as five lane pairs (u0 u0, u1 u1), (u2 u2, u3 u3), (u0 u2, u1 u3),
 * (u0 u3, u1 u2), (u0 u1, u2 u3) summed over r: the same products and sums, in the same order, as the
 * 3-vector dot products. */
static inline void depth_quadric(const double *p, const double *d, const double *x, const double (*W)[4], int a,
                                 int b, double kj[10])
{
    const double *da = d + 3 * a, *db = d + 3 * b;
    double q[3];
    for (int r = 0; r < 3; ++r) q[r] = p[3 * a + r] - p[3 * b + r];
    const double qq = cpose__vec3_dot(q, q);
    const cpose__v2 wal = cpose__v2_ld(W[a]), wah = cpose__v2_ld(W[a] + 2), wbl = cpose__v2_ld(W[b]),
                    wbh = cpose__v2_ld(W[b] + 2);
    cpose__v2 A = cpose__v2_set(0.0, 0.0), B = A, C = A, D = A, F = A;
    for (int r = 0; r < 3; ++r) {
        const cpose__v2 ar = cpose__v2_set(da[r], da[r]), br = cpose__v2_set(db[r], db[r]);
        const cpose__v2 lo = cpose__v2_sub(cpose__v2_mul(wal, ar), cpose__v2_mul(wbl, br));
        cpose__v2 hi = cpose__v2_sub(cpose__v2_mul(wah, ar), cpose__v2_mul(wbh, br));
        hi = cpose__v2_add(hi, cpose__v2_set(0.0, x[3 * a + r] - x[3 * b + r]));
        const double l0 = cpose__v2_lo(lo), l1 = cpose__v2_hi(lo), h0 = cpose__v2_lo(hi), h1 = cpose__v2_hi(hi);
        const cpose__v2 a2 = cpose__v2_mul(lo, lo), b2 = cpose__v2_mul(hi, hi), c2 = cpose__v2_mul(lo, hi),
                        d2 = cpose__v2_mul(lo, cpose__v2_set(h1, h0)),
                        f2 = cpose__v2_mul(cpose__v2_set(l0, h0), cpose__v2_set(l1, h1));
        if (r == 0)
            A = a2, B = b2, C = c2, D = d2, F = f2;
        else
            A = cpose__v2_add(A, a2), B = cpose__v2_add(B, b2), C = cpose__v2_add(C, c2), D = cpose__v2_add(D, d2),
            F = cpose__v2_add(F, f2);
    }
    /* eq. 29-30 with the transposes restored, divided by |q|^2: k = (|u0|^2, |u1|^2, |u2|^2, 2 u0.u1,
     * 2 u0.u2, 2 u1.u2, 2 u0.u3, 2 u1.u3, 2 u2.u3, |u3|^2 - 1) */
    const cpose__v2 Q = cpose__v2_set(qq, qq), one2 = cpose__v2_set(1.0, 2.0), two1 = cpose__v2_set(2.0, 1.0),
                    two = cpose__v2_set(2.0, 2.0);
    cpose__v2_st(kj, cpose__v2_div(A, Q));
    cpose__v2_st(kj + 2, cpose__v2_div(cpose__v2_mul(cpose__v2_set(cpose__v2_lo(B), cpose__v2_lo(F)), one2), Q));
    cpose__v2_st(kj + 4, cpose__v2_div(cpose__v2_mul(cpose__v2_set(cpose__v2_lo(C), cpose__v2_hi(D)), two), Q));
    cpose__v2_st(kj + 6, cpose__v2_div(cpose__v2_mul(cpose__v2_set(cpose__v2_lo(D), cpose__v2_hi(C)), two), Q));
    cpose__v2_st(kj + 8, cpose__v2_sub(cpose__v2_div(cpose__v2_mul(cpose__v2_set(cpose__v2_hi(F), cpose__v2_hi(B)),
                                                                    two1), Q),
                                       cpose__v2_set(0.0, 1.0)));
}

/* Steps 1-2 of the fast route in the coordinates the closed form provides (Sec. V-A3): H p_i = x_i +
 * tau_i d_i (x_i = d_i × m_i the foot of line i, tau_i the depth along it), i.e. H = X P^-1 + sum_i
 * tau_i d_i g_i^T with g_i the rows of P^-1 (g_i . p_k = delta_ik). The generators G_i = d_i g_i^T
 * (10th entry 0) and G_4 = X P^-1 (10th entry 1) have the Frobenius Gram matrix
 *   <G_i, G_j> = (d_i.d_j)(g_i.g_j),  <G_i, G_4> = sum_k (d_i.x_k)(g_k.g_i),
 *   <G_4, G_4> = sum_kl (x_k.x_l)(g_k.g_l) + 1,
 * so Gram-Schmidt of cpose__gp3p_nullspace_fast (F = G L^-T, Gamma = L L^T by Cholesky) needs no
 * 10-vectors: it is the same isometric (a, b, c) (positive diagonal, same order), with
 *   tau = V (a, b, c)^T + c4,   V = L3^-T (upper triangular),  c4 = -L3^-T (L30, L31, L32)^T,
 * and F_l q for q = p_a - p_b is V_al d_a - V_bl d_b (l < 3), c4_a d_a - c4_b d_b + x_a - x_b (l = 3).
 * Gamma = Gamma_d o Gamma_g + ... is conditioned like P (Schur: lambda_min >= lambda_min(P^-T P^-1)
 * since diag Gamma_d = 1), and a Cholesky error only perturbs the isometry, never the solution set:
 * the depths tau are exact functions of (a, b, c). */
int cpose__gp3p_depth_space(const cpose__gp3p_frame *f, cpose__gp3p_depths *D, double k[3][10])
{
    const double *p = f->p, *d = f->d;
    /* rows of P^-1 (P = [p1 p2 p3]): g_i = p_j × p_k / det, (i, j, k) cyclic */
    double g[3][3];
    cpose__vec3_cross(p + 3, p + 6, g[0]);
    cpose__vec3_cross(p + 6, p, g[1]);
    cpose__vec3_cross(p, p + 3, g[2]);
    const double det = cpose__vec3_dot(p, g[0]);
    /* |p_i| <= |p_i - n| + 1 <= sqrt(3) + 1 in the normalised frame (RMS spread 1), so this is
     * cpose_mat3_inv's test |det| <= 8 eps max|p|^3 with the bound for max|p| */
    if (!(fabs(det) > 8.0 * DBL_EPSILON * 20.5)) return CPOSE_ERR_DEGENERATE; /* plane through o */
    const double rdet = 1.0 / det;
    for (int i = 0; i < 3; ++i)
        for (int r = 0; r < 3; ++r) g[i][r] *= rdet;
    double *x = D->x;
    for (int i = 0; i < 3; ++i) cpose__vec3_cross(d + 3 * i, f->m + 3 * i, x + 3 * i); /* d × m: on the line */
    double gg[3][3], dd[3][3], dx[3][3], xx[3][3];
    for (int i = 0; i < 3; ++i)
        for (int j = i; j < 3; ++j) {
            gg[i][j] = gg[j][i] = cpose__vec3_dot(g[i], g[j]);
            dd[i][j] = dd[j][i] = cpose__vec3_dot(d + 3 * i, d + 3 * j);
            xx[i][j] = xx[j][i] = cpose__vec3_dot(x + 3 * i, x + 3 * j);
        }
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) dx[i][j] = cpose__vec3_dot(d + 3 * i, x + 3 * j);
    double G[4][4];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j <= i; ++j) G[i][j] = dd[i][j] * gg[i][j];
        G[3][i] = dx[i][0] * gg[0][i] + dx[i][1] * gg[1][i] + dx[i][2] * gg[2][i];
    }
    double g33 = 1.0;
    for (int a = 0; a < 3; ++a)
        g33 += xx[a][a] * gg[a][a] + 2.0 * (a < 2 ? xx[a][a + 1] * gg[a][a + 1] : xx[0][2] * gg[0][2]);
    G[3][3] = g33;
    /* Cholesky Gamma = L L^T (lower) */
    double L[4][4];
    for (int j = 0; j < 4; ++j) {
        double s = G[j][j];
        for (int q = 0; q < j; ++q) s -= L[j][q] * L[j][q];
        if (!(s > 0.0) || !isfinite(s)) return CPOSE_ERR_DEGENERATE;
        const double l = sqrt(s), rl = 1.0 / l;
        L[j][j] = l;
        for (int i = j + 1; i < 4; ++i) {
            double t = G[i][j];
            for (int q = 0; q < j; ++q) t -= L[i][q] * L[j][q];
            L[i][j] = t * rl;
        }
    }
    /* the 10th entry of the unit 4th basis vector is 1 / L33 (cpose__gp3p_homography_space's |w|) */
    if (!(L[3][3] < 1e12)) return CPOSE_ERR_DEGENERATE; /* xi10 = 1 unreachable */
    /* V = L3^-T (upper triangular), c4 = -V (L30, L31, L32) */
    double (*V)[3] = D->V;
    V[0][0] = 1.0 / L[0][0], V[1][1] = 1.0 / L[1][1], V[2][2] = 1.0 / L[2][2];
    V[1][0] = V[2][0] = V[2][1] = 0.0;
    V[0][1] = -L[1][0] * V[1][1] * V[0][0];
    V[1][2] = -L[2][1] * V[2][2] * V[1][1];
    V[0][2] = -(L[1][0] * V[1][2] + L[2][0] * V[2][2]) * V[0][0];
    for (int i = 0; i < 3; ++i) D->c4[i] = -(V[i][0] * L[3][0] + V[i][1] * L[3][1] + V[i][2] * L[3][2]);
    /* eq. 29-30 with the transposes restored: Gram matrix of u_l = F_l q, divided by |q|^2 */
    CPOSE__GP3P_ALIGN16 double W[3][4];
    for (int i = 0; i < 3; ++i) W[i][0] = V[i][0], W[i][1] = V[i][1], W[i][2] = V[i][2], W[i][3] = D->c4[i];
    depth_quadric(p, d, x, (const double(*)[4])W, 0, 1, k[0]);
    depth_quadric(p, d, x, (const double(*)[4])W, 0, 2, k[1]);
    depth_quadric(p, d, x, (const double(*)[4])W, 1, 2, k[2]);
    return CPOSE_OK;
}

/* Incidence distance of the three points to their lines, relative to s + min(|p_c - o|, |p_c|)
 * (normalised units: 1 + min(|p_c'|, |p_c' + o / s|)); returns the worst. The frame origin o (the
 * lines' nearest point) is far from the data when the lines are nearly parallel: relative to
 * |p_c - o| alone, a pose off its lines by 4e-5 of the caller's scale passed (fuzz finding 19:
 * lines 1.4e-7 rad apart, coordinates 1e16). The caller's frame is a data scale too, so the
 * smaller of the two distances is the yardstick. */
static double incidence_residual(const cpose__gp3p_frame *f, const double R[9], const double t[3], double *depth)
{
    double worst = 0.0, dmax = 0.0;
    const double rs = 1.0 / f->s;
    for (int i = 0; i < 3; ++i) {
        double pc[3], r[3], pu[3];
        cpose__mat3_vec(R, f->p + 3 * i, pc);
        for (int k = 0; k < 3; ++k) pc[k] += t[k];
        cpose__vec3_cross(f->d + 3 * i, pc, r);
        for (int k = 0; k < 3; ++k) r[k] += f->m[3 * i + k];
        for (int k = 0; k < 3; ++k) pu[k] = pc[k] + f->o[k] * rs;
        double dp = sqrt(cpose__vec3_dot(pc, pc)), du = sqrt(cpose__vec3_dot(pu, pu));
        double e = sqrt(cpose__vec3_dot(r, r)) / (1.0 + (du < dp ? du : dp));
        if (!(e <= worst)) worst = e;
        if (dp > dmax) dmax = dp;
    }
    if (depth) *depth = dmax;
    return worst;
}

/* Solve the 6x6 SPD system A x = b in place by Cholesky; returns 0 if A is not (numerically) SPD. */
static int chol6(double A[36], double b[6])
{
    for (int j = 0; j < 6; ++j) {
        double s = A[6 * j + j];
        for (int k = 0; k < j; ++k) s -= A[6 * j + k] * A[6 * j + k];
        if (!(s > 0.0)) return 0;
        double l = sqrt(s);
        A[6 * j + j] = l;
        for (int i = j + 1; i < 6; ++i) {
            double t = A[6 * i + j];
            for (int k = 0; k < j; ++k) t -= A[6 * i + k] * A[6 * j + k];
            A[6 * i + j] = t / l;
        }
    }
    for (int i = 0; i < 6; ++i) {
        double t = b[i];
        for (int k = 0; k < i; ++k) t -= A[6 * i + k] * b[k];
        b[i] = t / A[6 * i + i];
    }
    for (int i = 5; i >= 0; --i) {
        double t = b[i];
        for (int k = i + 1; k < 6; ++k) t -= A[6 * k + i] * b[k];
        b[i] = t / A[6 * i + i];
    }
    return 1;
}

/* Gauss-Newton on the pose itself: the nine incidence residuals r_i = d_i × (R p_i + t) + m_i
 * (normalised frames) in (omega, delta), R <- exp([omega]x) R, t <- t + delta. The minimal problem has
 * an exact zero-residual solution, so this converges quadratically from the homography's pose: one
 * step, and more (at most 4) while the residual is above 1e-13 and decreasing; steps that do not
 * reduce the residual are rejected. Returns the final relative incidence residual. When it runs
 * (each for a measured reason, tools/bench/results/gp3p.md):
 *  - PEP14 path: on every pose. Ma et al.'s decomposition (step 4) alone is measurably less accurate
 *    than the direct known-plane pose (1e5 trials: median rotation error 1.83e-15 vs 1.13e-15, worst
 *    incidence 8e-12 vs 5e-14); with the polish it is better than both (9.1e-16, worst 7e-16).
 *  - Default/OCTIC path: when the algebraic pose's residual is above 1e-13 (ill-conditioned
 *    instances lose digits in the quadrics and in H, not in the incidences: nearly collinear points,
 *    1e-5 of the spread off the line, lost 82 % of the trials to the validation before, none after),
 *    or when a point is farther than 8 s from the camera frame origin (far points: the incidence
 *    residual, relative to the depth, hides the rotation error; rig of size 50, points at depth 5000
 *    / 50 000, spread 500: median rotation error 3.0e-14 -> 1.7e-15 / 2.8e-12 -> 1.7e-14). Neither
 *    triggers on the paper's protocol except for ~1 % of the poses (zero cost measured for the far
 *    rule); polishing every pose there would double the instructions (bench_gp3p --callgrind:
 *    21.4k vs 10.6k per solve) for a median of 9.2e-16 instead of 1.02e-15. */
static double refine_pose(const cpose__gp3p_frame *f, double R[9], double t[3], double res)
{
    for (int it = 0; it < 4 && res > 0.0 && (it == 0 || res > GP3P_REFINE_ABOVE); ++it) {
        double JtJ[36] = { 0 }, Jtr[6] = { 0 };
        for (int i = 0; i < 3; ++i) {
            const double *d = f->d + 3 * i;
            double q[3], pc[3], r[3];
            cpose_mat3_vec(R, f->p + 3 * i, q); /* R p_i */
            for (int k = 0; k < 3; ++k) pc[k] = q[k] + t[k];
            cpose_vec3_cross(d, pc, r);
            for (int k = 0; k < 3; ++k) r[k] += f->m[3 * i + k];
            /* J = [ D [q]x^T ... ] : d(r)/d(omega) = D (omega × q)' = -D [q]x, d(r)/d(delta) = D */
            double D[9], Qx[9], J[3][6];
            cpose_mat3_skew(d, D);
            cpose_mat3_skew(q, Qx);
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b) {
                    double s = 0.0;
                    for (int c = 0; c < 3; ++c) s -= D[3 * a + c] * Qx[3 * c + b];
                    J[a][b] = s;
                    J[a][3 + b] = D[3 * a + b];
                }
            for (int a = 0; a < 6; ++a) {
                for (int b = 0; b < 6; ++b) JtJ[6 * a + b] += J[0][a] * J[0][b] + J[1][a] * J[1][b] + J[2][a] * J[2][b];
                Jtr[a] += J[0][a] * r[0] + J[1][a] * r[1] + J[2][a] * r[2];
            }
        }
        double step[6];
        for (int a = 0; a < 6; ++a) step[a] = -Jtr[a];
        if (!chol6(JtJ, step)) break;
        /* R' = exp([omega]x) R (Rodrigues), t' = t + delta */
        double w[3] = { step[0], step[1], step[2] };
        double th = sqrt(cpose_vec3_dot(w, w)), W[9], E[9], Rn[9], tn[3];
        cpose_mat3_skew(w, W);
        double sa = th > 1e-8 ? sin(th) / th : 1.0 - th * th / 6.0;
        double cb = th > 1e-8 ? (1.0 - cos(th)) / (th * th) : 0.5 - th * th / 24.0;
        double W2[9];
        cpose_mat3_mul(W, W, W2);
        for (int e = 0; e < 9; ++e) E[e] = (e % 4 == 0 ? 1.0 : 0.0) + sa * W[e] + cb * W2[e];
        cpose_mat3_mul(E, R, Rn);
        for (int k = 0; k < 3; ++k) tn[k] = t[k] + step[3 + k];
        double rn = incidence_residual(f, Rn, tn, NULL);
        if (!(rn < res)) break;
        for (int e = 0; e < 9; ++e) R[e] = Rn[e];
        for (int k = 0; k < 3; ++k) t[k] = tn[k];
        res = rn;
    }
    return res;
}

/* Paper step 4: Ma et al.'s decomposition (eqs. 6-13: H^T H = V Sigma^2 V^T by the closed-form 3x3
 * eigensolver, H / sigma2 by Proposition 1, u1, u2 of eqs. 8-9, R = W U^T of eqs. 10-13, t/d and N of
 * eq. 6) gives four solutions (R_j, t_j/d, N_j), two pairs (R, t/d, N) and (R, -t/d, -N). In the
 * normalised frames the plane of the points is n^T p' = 1 (n unit), i.e. the paper's (pi_bar, pi_0) =
 * (n, 1): N = pi_bar / |pi_bar| = n and d = pi_0 / |pi_bar| = 1, and H = R + t n^T exactly (H p_i =
 * R p_i + t on three independent points). Theorem 1: the known plane leaves one solution, the one whose
 * normal is n (sign included), and t = (t/d) d. Where the two physical solutions meet (t along n,
 * sigma1 = 1 or sigma3 = 1) both normals equal n and the choice does not matter. When H is a rotation to
 * rounding (sigma1 = sigma3, t = 0: the normal is undefined, 1 solution), eq. 6 with the known normal
 * gives what is left of t: t = (H - R) n. */
int cpose__gp3p_pose_ma(const double H[9], const double n[3], cpose_pose *P)
{
    if (!H || !n || !P) return CPOSE_ERR_INVALID_ARG;
    cpose_homography_motion sol[4];
    int ns = cpose_homography_decompose(H, NULL, NULL, 0, sol);
    if (ns < 0) return ns;
    int best = 0;
    if (ns == 1) {
        double Hn[3], Rn[3];
        cpose_mat3_vec(H, n, Hn);
        cpose_mat3_vec(sol[0].R, n, Rn);
        for (int k = 0; k < 3; ++k) P->t[k] = Hn[k] - Rn[k];
    } else {
        double cbest = -2.0;
        for (int j = 0; j < ns; ++j) {
            double c = cpose_vec3_dot(sol[j].normal, n);
            if (c > cbest) {
                cbest = c;
                best = j;
            }
        }
        for (int k = 0; k < 3; ++k) P->t[k] = sol[best].t_over_d[k]; /* d = 1 */
    }
    for (int e = 0; e < 9; ++e) P->R[e] = sol[best].R[e];
    return 1;
}

/* Far points (depth >> spread): H = R + t' n^T with |t'| ~ depth / s, so the solutions (a, b, c) are
 * ~ depth while the members of each group (those sharing a sign of t', the two groups mirror each
 * other as H and -H do in the central case) differ by O(1): tight clusters far from the origin,
 * whose roots are ill-conditioned in every hidden variable (relative gaps ~ s / depth; rig of size
 * 50, points at 5e4: four roots within 1e-3 relative). For each cluster among the solutions found
 * (beyond 16 from the origin, members within a quarter of its size), the system is solved again
 * with the origin of (a, b, c) moved to the cluster's mean z0 (the same isometric F1..F3, the
 * particular solution tau = V z0 + c4 instead of the minimum-norm one: the quadrics of
 * depth_quadric with c4 + V z0), where the cluster is O(1) wide; the union is kept, repeats
 * (1e-7 relative) merged, the recentred copy preferred. Never on the paper's protocol. */
static int recentre_far(const cpose__gp3p_frame *f, const cpose__gp3p_depths *D, double sol[][3], int ns)
{
    const int n0 = ns;
    int done[GP3P_MAX_SOL] = { 0 };
    for (int r0 = 0; r0 < n0; ++r0) {
        if (done[r0]) continue;
        const double zr = sqrt(cpose__vec3_dot(sol[r0], sol[r0]));
        if (!(zr > 16.0)) continue;
        double z0[3] = { 0.0, 0.0, 0.0 };
        int m = 0;
        for (int r = 0; r < n0; ++r) {
            double dz[3] = { sol[r][0] - sol[r0][0], sol[r][1] - sol[r0][1], sol[r][2] - sol[r0][2] };
            if (!(cpose__vec3_dot(dz, dz) <= 0.0625 * zr * zr)) continue;
            done[r] = 1, ++m;
            for (int c = 0; c < 3; ++c) z0[c] += sol[r][c];
        }
        for (int c = 0; c < 3; ++c) z0[c] /= m;
        double c4[3], k[3][10], s2[GP3P_MAX_SOL][3];
        for (int i = 0; i < 3; ++i)
            c4[i] = D->c4[i] + D->V[i][0] * z0[0] + D->V[i][1] * z0[1] + D->V[i][2] * z0[2];
        CPOSE__GP3P_ALIGN16 double W[3][4];
        for (int i = 0; i < 3; ++i) W[i][0] = D->V[i][0], W[i][1] = D->V[i][1], W[i][2] = D->V[i][2], W[i][3] = c4[i];
        depth_quadric(f->p, f->d, D->x, (const double(*)[4])W, 0, 1, k[0]);
        depth_quadric(f->p, f->d, D->x, (const double(*)[4])W, 0, 2, k[1]);
        depth_quadric(f->p, f->d, D->x, (const double(*)[4])W, 1, 2, k[2]);
        const int n2 = cpose__quadrics_octic((const double(*)[10])k, s2, GP3P_MAX_SOL);
        for (int r = 0; r < n2; ++r) {
            double z[3] = { s2[r][0] + z0[0], s2[r][1] + z0[1], s2[r][2] + z0[2] };
            const double tol = 1e-7 * GP3P_MAX(1.0, sqrt(cpose__vec3_dot(z, z)));
            int dup = -1;
            for (int q = 0; q < ns && dup < 0; ++q)
                if (fabs(sol[q][0] - z[0]) <= tol && fabs(sol[q][1] - z[1]) <= tol && fabs(sol[q][2] - z[2]) <= tol)
                    dup = q;
            if (dup >= 0) {
                for (int c = 0; c < 3; ++c) sol[dup][c] = z[c]; /* the better-conditioned copy */
            } else if (ns < GP3P_MAX_SOL) {
                for (int c = 0; c < 3; ++c) sol[ns][c] = z[c];
                ++ns;
            }
        }
    }
    return ns;
}

/* The last filter of both routes for a pose in the caller's frames: finite t; with FRONT_ONLY every
 * point ahead along its ray; and not a repeat of poses[0..count) (a near-double root split by
 * rounding gives the same pose twice: keep one). s is the frame scale of the translation test. */
static inline int gp3p_keep_pose(const cpose_pose *c, const double pw[9], const double *origins,
                                 const double dirs[9], int front_only, const cpose_pose *poses, int count,
                                 double s)
{
    if (!gp3p_finite(c->t, 3)) return 0;
    if (front_only)
        for (int i = 0; i < 3; ++i) {
            double pc[3];
            cpose__mat3_vec(c->R, pw + 3 * i, pc);
            for (int k = 0; k < 3; ++k) pc[k] += c->t[k] - origins[3 * i + k];
            if (!(cpose__vec3_dot(dirs + 3 * i, pc) > 0.0)) return 0;
        }
    for (int q = 0; q < count; ++q) {
        if (!(fabs(poses[q].R[0] - c->R[0]) <= 1e-9)) continue; /* the usual case, decided at once */
        const double tn = sqrt(cpose__vec3_dot(c->t, c->t));
        double dr = 0.0, dt = 0.0;
        for (int e = 0; e < 9; ++e) dr = GP3P_MAX(dr, fabs(poses[q].R[e] - c->R[e]));
        for (int e = 0; e < 3; ++e) dt = GP3P_MAX(dt, fabs(poses[q].t[e] - c->t[e]));
        if (dr <= 1e-9 && dt <= 1e-9 * (s + tn)) return 0;
    }
    return 1;
}

/* Per-call constants of the default route's pose step (gp3p_fast / fast_pose). */
typedef struct {
    double V[6];                  /* V00 V01 V02 V11 V12 V22 of cpose__gp3p_depths (upper triangle) */
    double c4[3];
    const double *x, *d;          /* tau = V z + c4, C_i = x_i + tau_i d_i */
    double e1[3], e2[3], n[3];    /* in-plane frame and plane normal */
    double be, ga, kap, rl1, rhgt; /* q1 = al e1 + be n, q2 = kap e1 + hgt e2 + ga n; 1 / al, 1 / hgt */
    double mmax, prm, gec, ecn4;  /* incidence bound: max|m|, max|p - n|, max|ga_i| + |ec|, 4 |ec| */
    double Ec[3];                 /* e1.c, e2.c, n.c (R c for the caller's frame) */
    double o[3], s;
} fast_pose_ctx;

/* The pose of one root (see gp3p_fast): R in R, and either (return 1, only with use_bound) the
 * incidences proved by the bound below, t_out the translation in the caller's frames; or (return 2)
 * they are to be checked exactly: t' (normalised frames) in tn, H n / lambda in tRn; or 0: no pose. */
/* 3-vectors as (x, y) in one two-lane value and z (fast_pose); the same operations, in the same
 * order, as the scalar 3-vector code */
typedef struct {
    cpose__v2 xy;
    double z;
} fp_v3;
CPOSE__GP3P_INLINE fp_v3 fp_ld(const double *p)
{
    fp_v3 v;
    v.xy = cpose__v2_ld(p), v.z = p[2];
    return v;
}
CPOSE__GP3P_INLINE void fp_st(double *p, fp_v3 v) { cpose__v2_st(p, v.xy), p[2] = v.z; }
CPOSE__GP3P_INLINE fp_v3 fp_add(fp_v3 a, fp_v3 b)
{
    a.xy = cpose__v2_add(a.xy, b.xy), a.z += b.z;
    return a;
}
CPOSE__GP3P_INLINE fp_v3 fp_sub(fp_v3 a, fp_v3 b)
{
    a.xy = cpose__v2_sub(a.xy, b.xy), a.z -= b.z;
    return a;
}
CPOSE__GP3P_INLINE fp_v3 fp_scale(fp_v3 a, double s)
{
    a.xy = cpose__v2_mul(a.xy, cpose__v2_set(s, s)), a.z *= s;
    return a;
}
CPOSE__GP3P_INLINE fp_v3 fp_madd(fp_v3 acc, fp_v3 a, double s) /* acc + a s */
{
    acc.xy = cpose__v2_madd(acc.xy, a.xy, cpose__v2_set(s, s)), acc.z += a.z * s;
    return acc;
}
CPOSE__GP3P_INLINE fp_v3 fp_msub(fp_v3 acc, fp_v3 a, double s) /* acc - a s */
{
    acc.xy = cpose__v2_sub(acc.xy, cpose__v2_mul(a.xy, cpose__v2_set(s, s))), acc.z -= a.z * s;
    return acc;
}
CPOSE__GP3P_INLINE double fp_dot(fp_v3 a, fp_v3 b)
{
    const cpose__v2 m = cpose__v2_mul(a.xy, b.xy);
    return cpose__v2_lo(m) + cpose__v2_hi(m) + a.z * b.z;
}

/* The pose of one root (see gp3p_fast): R in R, and either (return 1, only with use_bound) the
 * incidences proved by the bound below, t_out the translation in the caller's frames; or (return 2)
 * they are to be checked exactly: t' (normalised frames) in tn, H n / lambda in tRn; or 0: no pose. */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static int fast_pose(const fast_pose_ctx *restrict X, const double *restrict z, double *restrict R,
                     double *restrict t_out, double *restrict tn, double *restrict tRn, int use_bound)
{
    const double *V = X->V, *x = X->x, *d = X->d;
    const double tau[3] = { V[0] * z[0] + V[1] * z[1] + V[2] * z[2] + X->c4[0], V[3] * z[1] + V[4] * z[2] + X->c4[1],
                            V[5] * z[2] + X->c4[2] };
    /* the camera points C_i = x_i + tau_i d_i */
    const fp_v3 C0 = fp_madd(fp_ld(x), fp_ld(d), tau[0]), C1 = fp_madd(fp_ld(x + 3), fp_ld(d + 3), tau[1]),
                C2 = fp_madd(fp_ld(x + 6), fp_ld(d + 6), tau[2]);
    const fp_v3 cb = fp_scale(fp_add(fp_add(C0, C1), C2), 1.0 / 3.0);              /* H n */
    const fp_v3 a = fp_scale(fp_msub(fp_sub(C1, C0), cb, X->be), X->rl1);          /* H e1 = lambda R e1 */
    const fp_v3 b = fp_scale(fp_msub(fp_msub(fp_sub(C2, C0), a, X->kap), cb, X->ga), X->rhgt); /* H e2 */
    /* polar factor of M = [a b]: Q = M (M^T M)^(-1/2), sqrt(S) = (S + sqrt(det S) I) / tau2 */
    double av[3], bv[3], cr[3];
    fp_st(av, a), fp_st(bv, b);
    cpose__vec3_cross(av, bv, cr);
    const double aa = fp_dot(a, a), bb = fp_dot(b, b), ab = fp_dot(a, b);
    const double sd = sqrt(cpose__vec3_dot(cr, cr));
    if (!(sd > 1e-14 * (aa + bb))) return 0; /* H does not map the plane onto a plane */
    const double tau2 = sqrt(aa + bb + 2.0 * sd), rt = 1.0 / tau2;
    const double pp = (aa + sd) * rt, qq = ab * rt, rr = (bb + sd) * rt;
    const double rlam = 2.0 * rt; /* 1 / lambda, lambda = tr(sqrt S) / 2 */
    const double cbn2 = fp_dot(cb, cb);
    if (!(cbn2 * rlam * rlam <= 1e16)) return 0; /* |H n| / lambda > 1e8 */
    /* |[r1 r2] - M / lambda|_F^2 for the exact polar factor [r1 r2] = M S^(-1/2) (S = M^T M with
     * singular values s1, s2 of M, lambda = (s1 + s2) / 2): 2 (s1 - s2)^2 / (s1 + s2)^2, with
     * (s1^2 - s2^2)^2 = (aa - bb)^2 + 4 ab^2 and s1 + s2 = tau2 (no cancellation) */
    const double rt2 = rt * rt, amb = aa - bb;
    double dl2 = 2.0 * (amb * amb + 4.0 * ab * ab) * rt2 * rt2;
    const double rsd = 1.0 / sd;
    fp_v3 r1 = fp_scale(fp_msub(fp_scale(a, rr), b, qq), rsd), r2 = fp_scale(fp_msub(fp_scale(b, pp), a, qq), rsd);
    double n1 = fp_dot(r1, r1), n2 = fp_dot(r2, r2), c12 = fp_dot(r1, r2);
    if (fabs(c12) > 1e-14 || fabs(n1 - 1.0) > 1e-14 || fabs(n2 - 1.0) > 1e-14) {
        r1 = fp_scale(r1, 1.0 / sqrt(n1));
        c12 = fp_dot(r1, r2);
        r2 = fp_msub(r2, r1, c12);
        r2 = fp_scale(r2, 1.0 / sqrt(fp_dot(r2, r2)));
        n1 = fp_dot(r1, r1), n2 = fp_dot(r2, r2), c12 = fp_dot(r1, r2);
        if (!(fabs(c12) <= GP3P_ROT_TOL && fabs(n1 - 1.0) <= GP3P_ROT_TOL && fabs(n2 - 1.0) <= GP3P_ROT_TOL))
            return 0;
        /* no longer the exact polar factor: the misfit directly */
        const fp_v3 u1 = fp_msub(r1, a, rlam), u2 = fp_msub(r2, b, rlam);
        dl2 = fp_dot(u1, u1) + fp_dot(u2, u2);
    }
    double r1v[3], r2v[3], r3v[3];
    fp_st(r1v, r1), fp_st(r2v, r2);
    cpose__vec3_cross(r1v, r2v, r3v);
    /* R = [r1 r2 r3] [e1 e2 n]^T, row i = r1_i e1 + r2_i e2 + r3_i n */
    const fp_v3 e1 = fp_ld(X->e1), e2 = fp_ld(X->e2), nn = fp_ld(X->n);
    for (int i = 0; i < 3; ++i) fp_st(R + 3 * i, fp_madd(fp_madd(fp_scale(e1, r1v[i]), e2, r2v[i]), nn, r3v[i]));
    /* Incidence check, first by a bound from the construction (the exact residual only where the
     * bound does not settle it). With H~ the map H~ e1 = a, H~ e2 = b, H~ n = cb, H~ p_i = C_i
     * (+ H~ (mean p - n)), and R p_i + t' = R (p_i - n) + cb / lambda for t' = cb / lambda - r3, so
     *   R p_i + t' - C_i / lambda = al_i (r1 - a / lambda) + be_i (r2 - b / lambda) - ga_i t' - H~ ec / lambda
     * for p_i - n = al_i e1 + be_i e2 + ga_i n, ec = mean p - n; and d_i × C_i / lambda + m_i =
     * m_i (1 - 1 / lambda) (C_i = x_i + tau_i d_i, d_i × x_i = -m_i). Hence every incidence residual
     * is at most
     *   |1 - 1/lambda| max|m| + max|p - n| |[r1 - a/lambda, r2 - b/lambda]|_F + (max|ga| + |ec|) |t'| + 4 |ec|
     * (|H~| / lambda <= 3 + |t'|, |t'| <= |cb| / lambda + 1), plus the rounding of forming R, t'
     * and C (~1e-14 for points within 8 s, where this is used). At or below 1e-13 that is the "no
     * pose polish" case of the exact residual (and far inside GP3P_INC_TOL); beyond 8 s (the
     * far-point rule) or above it, the exact residual decides as before (tests: test_gp3p
     * test_incidence_bound). */
    const double tb = sqrt(cbn2) * rlam + 1.0; /* >= |t'| */
    const double bound = fabs(1.0 - rlam) * X->mmax + X->prm * sqrt(dl2) + X->gec * tb + X->ecn4;
    const fp_v3 hn = fp_scale(cb, rlam); /* t' + R n: H n / lambda by construction (R n = r3) */
    fp_st(tRn, hn);
    /* the far-point rule on a bound of the depths |R p_i + t'| <= |cb| / lambda + max|p - n| (1 + |D|)
     * + bound: within 8 s here means within 8 s exactly (otherwise the exact test decides) */
    if (use_bound && bound <= GP3P_REFINE_ABOVE && tb - 1.0 + X->prm * (1.0 + sqrt(dl2)) <= GP3P_FAR - 1e-12) {
        /* back to the caller's frames: (p_c - o) / s = R ((p - c) / s + n) + t', R c = sum r_k (E_k . c) */
        const fp_v3 r3 = fp_ld(r3v);
        const fp_v3 Rc = fp_madd(fp_madd(fp_scale(r1, X->Ec[0]), r2, X->Ec[1]), r3, X->Ec[2]);
        fp_st(t_out, fp_madd(fp_sub(fp_ld(X->o), Rc), hn, X->s));
        return 1;
    }
    for (int c = 0; c < 3; ++c) tn[c] = tRn[c] - r3v[c];
    return 2;
}

/* The default route (octic + direct pose), on the depths of cpose__gp3p_depth_space: per root the three
 * camera points C_i = x_i + tau_i d_i = H p_i (normalised frames), and the pose on the known plane as
 * cpose_homography_decompose_known_plane computes it from H (R e = H e / lambda for the in-plane
 * directions e, by the closed-form 2x2 polar factor), with H e1, H e2 read off the camera points
 * instead of forming H: e1 = (p2 - p1) / |p2 - p1|, e2 = n × e1, p3 - p1 = kap e1 + hgt e2, so
 * H e1 = (C2 - C1) / |p2 - p1| and H e2 = (C3 - C1 - kap H e1) / hgt; H n = mean C_i (the points'
 * centroid is n), t' = H n / lambda - R n. R = [r1 r2 r1×r2] [e1 e2 n]^T is a rotation by
 * construction (two orthonormal frames; r1, r2 re-orthonormalised when off by 1e-14). Then, as in
 * gp3p_solve: the incidence check (by a bound from the construction, fast_pose; exactly, with the
 * pose polish, where it does not settle it), the caller's frames, FRONT_ONLY, duplicates. */
static int gp3p_fast(const double pw[9], const double dirs[9], const double moms[9], const double *origins,
                     int front_only, int polish, cpose_pose poses[8])
{
    cpose__gp3p_frame f;
    int st = cpose__gp3p_frame_setup(pw, dirs, moms, &f);
    if (st != CPOSE_OK) return st;
    cpose__gp3p_depths D;
    double k[3][10];
    st = cpose__gp3p_depth_space(&f, &D, k);
    if (st != CPOSE_OK) return st;
    double sol[GP3P_MAX_SOL][3];
    int ns = cpose__quadrics_octic((const double(*)[10])k, sol, GP3P_MAX_SOL);
    if (ns == CPOSE_ERR_SINGULAR) return CPOSE_ERR_DEGENERATE;
    if (ns < 0) return ns;
    if (ns > 0) ns = recentre_far(&f, &D, sol, ns);

    /* In-plane frame: e1 along q1 = p2 - p1 made exactly orthogonal to n (the computed n and the
     * edges agree only to rounding relative to the triangle's shape: nearly collinear points would
     * leave [e1 e2 n] off orthonormal, and R with it), e2 = n × e1. Then q1 = al e1 + be n and
     * q2 = p3 - p1 = kap e1 + hgt e2 + ga n, so H e1 = (H q1 - be H n) / al, H e2 = (H q2 - kap H e1
     * - ga H n) / hgt, with H q1 = C2 - C1, H q2 = C3 - C1 (be, ga are rounding-level). */
    fast_pose_ctx X;
    const double *p = f.p, *n = f.n;
    double *e1 = X.e1, *e2 = X.e2, q1[3], q2[3];
    for (int c = 0; c < 3; ++c) {
        q1[c] = p[3 + c] - p[c];
        q2[c] = p[6 + c] - p[c];
        X.n[c] = n[c];
    }
    X.be = cpose__vec3_dot(n, q1), X.ga = cpose__vec3_dot(n, q2);
    for (int c = 0; c < 3; ++c) e1[c] = q1[c] - X.be * n[c];
    const double al = sqrt(cpose__vec3_dot(e1, e1));
    if (!(al > 0.0)) return CPOSE_ERR_DEGENERATE; /* excluded by the collinearity test */
    X.rl1 = 1.0 / al;
    for (int c = 0; c < 3; ++c) e1[c] *= X.rl1;
    cpose__vec3_cross(n, e1, e2);
    X.kap = cpose__vec3_dot(e1, q2);
    const double hgt = cpose__vec3_dot(e2, q2);
    if (!(hgt > 0.0)) return CPOSE_ERR_DEGENERATE; /* excluded by the collinearity test */
    X.rhgt = 1.0 / hgt;
    /* Constants of the incidence bound (fast_pose): max |p_i - n| (in-plane extent), the points'
     * offsets from the plane max |n.(p_i - n)| and their centroid's from n (rounding-level for
     * regular triangles), and max |m_i| = max |x_i| (the lines' distances from the frame origin). */
    double pr2 = 0.0, gam = 0.0, mm2 = 0.0, ec[3];
    for (int c = 0; c < 3; ++c) ec[c] = (p[c] + p[3 + c] + p[6 + c]) * (1.0 / 3.0) - n[c];
    for (int i = 0; i < 3; ++i) {
        const double v[3] = { p[3 * i] - n[0], p[3 * i + 1] - n[1], p[3 * i + 2] - n[2] };
        pr2 = GP3P_MAX(pr2, cpose__vec3_dot(v, v));
        gam = GP3P_MAX(gam, fabs(cpose__vec3_dot(n, v)));
        mm2 = GP3P_MAX(mm2, cpose__vec3_dot(f.m + 3 * i, f.m + 3 * i));
    }
    const double ecn = sqrt(cpose__vec3_dot(ec, ec));
    X.prm = sqrt(pr2), X.mmax = sqrt(mm2), X.gec = gam + ecn, X.ecn4 = 4.0 * ecn;
    /* The bound assumes unit directions (then d.m = 0 after the Plücker projection, and d × x = -m for
     * x = d × m) and an orthonormal [e1 e2 n] (normalised O(1) vectors here), to rounding. Where the
     * frames did not get unit directions (fuzz: a direction of 1e-162, whose |d|^2 underflows, came
     * out with |d| = 0.5), every pose takes the exact residual. */
    const int use_bound = polish != 2 && f.ddev <= 1e-14;
    X.V[0] = D.V[0][0], X.V[1] = D.V[0][1], X.V[2] = D.V[0][2], X.V[3] = D.V[1][1], X.V[4] = D.V[1][2];
    X.V[5] = D.V[2][2];
    X.x = D.x, X.d = f.d;
    for (int c = 0; c < 3; ++c) X.c4[c] = D.c4[c], X.o[c] = f.o[c];
    X.Ec[0] = cpose__vec3_dot(e1, f.c), X.Ec[1] = cpose__vec3_dot(e2, f.c), X.Ec[2] = cpose__vec3_dot(n, f.c);
    X.s = f.s;
    int count = 0;
    for (int r = 0; r < ns; ++r) {
        /* R and t are built in the next output slot, which counts only once count is incremented */
        cpose_pose *const po = poses + count;
        double t[3], tRn[3];
        const int how = fast_pose(&X, sol[r], po->R, po->t, t, tRn, use_bound);
        if (how == 0) continue;
        if (how == 2) {
            double depth;
            double res = incidence_residual(&f, po->R, t, &depth);
            if (polish == 2 || (polish == 1 && (!(res <= GP3P_REFINE_ABOVE) || depth > GP3P_FAR))) {
                res = refine_pose(&f, po->R, t, res);
                double Rn[3];
                cpose__mat3_vec(po->R, n, Rn);
                for (int c = 0; c < 3; ++c) tRn[c] = t[c] + Rn[c];
            }
            if (!(res <= GP3P_INC_TOL)) continue;
            /* back to the caller's frames: (p_c - o) / s = R ((p - c) / s + n) + t' */
            double Rc[3];
            cpose__mat3_vec(po->R, f.c, Rc);
            for (int c = 0; c < 3; ++c) po->t[c] = f.o[c] - Rc[c] + f.s * tRn[c];
        }
        if (!gp3p_keep_pose(po, pw, origins, dirs, front_only, poses, count, f.s)) continue;
        count++;
    }
    return count;
}

typedef int (*gp3p_root_finder)(const double k[3][10], double sol[][3], int max_sol);

/* The whole solver; origins (may be NULL) only for the FRONT_ONLY test in the caller's frame. */
static int gp3p_solve(const double pw[9], const double dirs[9], const double moms[9], const double *origins,
                      int front_only, int use_svd, gp3p_root_finder finder, int pose_ma, int polish,
                      cpose_pose poses[8])
{
    cpose__gp3p_frame f;
    int st = cpose__gp3p_frame_setup(pw, dirs, moms, &f);
    if (st != CPOSE_OK) return st;

    double F[4][9];
    st = cpose__gp3p_homography_space(&f, use_svd, F);
    if (st != CPOSE_OK) return st;

    double k[3][10];
    cpose__gp3p_quadric_coeffs(&f, F, k);

    double sol[GP3P_MAX_SOL][3];
    int ns = finder((const double(*)[10])k, sol, GP3P_MAX_SOL);
    /* A singular C0 (or elimination matrix) means the three quadrics have no isolated intersection
     * for these data: the geometry is degenerate, whatever kernel noticed it first. The inputs are
     * finite (checked on entry), so a non-finite quadric coefficient is an overflow of the scene's
     * own range (fuzz finding 20: points at 1e52 with subnormal coordinates and directions spanning
     * 1e39..1e-317, where the homography space's products overflow): DEGENERATE as well, the status
     * the default route gives there, not NONFINITE, which is reserved for NaN/Inf input. */
    if (ns == CPOSE_ERR_SINGULAR || ns == CPOSE_ERR_NONFINITE) return CPOSE_ERR_DEGENERATE;
    if (ns < 0) return ns;

    const double plane[4] = { f.n[0], f.n[1], f.n[2], 1.0 };
    int count = 0;
    for (int r = 0; r < ns; ++r) {
        double x[3] = { sol[r][0], sol[r][1], sol[r][2] };
        cpose__quadrics_polish((const double(*)[10])k, x, 3);
        double H[9];
        for (int e = 0; e < 9; ++e) H[e] = x[0] * F[0][e] + x[1] * F[1][e] + x[2] * F[2][e] + F[3][e];
        cpose_pose P;
        if (pose_ma) {
            if (cpose__gp3p_pose_ma(H, f.n, &P) != 1) continue;
        } else {
            if (cpose_homography_decompose_known_plane(H, plane, &P) != 1) continue;
        }
        if (!cpose_mat3_is_rotation(P.R, GP3P_ROT_TOL)) continue;
        double depth;
        double res = incidence_residual(&f, P.R, P.t, &depth);
        if (polish == 2 || (polish == 1 && (!(res <= GP3P_REFINE_ABOVE) || depth > GP3P_FAR)))
            res = refine_pose(&f, P.R, P.t, res);
        if (!(res <= GP3P_INC_TOL)) continue;
        /* back to the caller's frames: (p_c - o) / s = R ((p - c) / s + n) + t' */
        cpose_pose out;
        double Rc[3], Rn[3];
        cpose_mat3_vec(P.R, f.c, Rc);
        cpose_mat3_vec(P.R, f.n, Rn);
        for (int e = 0; e < 9; ++e) out.R[e] = P.R[e];
        for (int kk = 0; kk < 3; ++kk) out.t[kk] = f.o[kk] - Rc[kk] + f.s * (P.t[kk] + Rn[kk]);
        if (!gp3p_keep_pose(&out, pw, origins, dirs, front_only, poses, count, f.s)) continue;
        poses[count++] = out;
    }
    return count;
}

static int check_args(const double *a, const double *b, const double *c, const void *out)
{
    if (!a || !b || !c || !out) return CPOSE_ERR_INVALID_ARG;
    if (!gp3p_finite(a, 9) || !gp3p_finite(b, 9) || !gp3p_finite(c, 9)) return CPOSE_ERR_NONFINITE;
    return CPOSE_OK;
}

static int gp3p_dispatch(const double points_world[9], const double line_dirs[9], const double line_moments[9],
                         const double *origins, unsigned opts, cpose_pose poses[8]);

int cpose__gp3p_ex(const double points_world[9], const double line_dirs[9], const double line_moments[9],
                   const double *origins, unsigned opts, cpose_pose poses[8])
{
    const unsigned known = CPOSE_FRONT_ONLY | CPOSE_GP3P_PEP14 | CPOSE_GP3P_OCTIC | CPOSE__GP3P_SVD_NULLSPACE |
                           CPOSE__GP3P_PEP14_FULL | CPOSE__GP3P_POSE_DIRECT | CPOSE__GP3P_POSE_MA |
                           CPOSE__GP3P_NO_POLISH | CPOSE__GP3P_ALWAYS_POLISH;
    if (opts & ~known) return CPOSE_ERR_INVALID_ARG;
    if ((opts & CPOSE_GP3P_PEP14) && (opts & CPOSE_GP3P_OCTIC)) return CPOSE_ERR_INVALID_ARG;
    if ((opts & CPOSE__GP3P_PEP14_FULL) && (opts & CPOSE_GP3P_OCTIC)) return CPOSE_ERR_INVALID_ARG;
    if ((opts & CPOSE__GP3P_POSE_DIRECT) && (opts & CPOSE__GP3P_POSE_MA)) return CPOSE_ERR_INVALID_ARG;
    if ((opts & CPOSE__GP3P_NO_POLISH) && (opts & CPOSE__GP3P_ALWAYS_POLISH)) return CPOSE_ERR_INVALID_ARG;
    if ((opts & CPOSE_FRONT_ONLY) && !origins) return CPOSE_ERR_INVALID_ARG;
    int st = check_args(points_world, line_dirs, line_moments, poses);
    if (st != CPOSE_OK) return st;
    if (origins && !gp3p_finite(origins, 9)) return CPOSE_ERR_NONFINITE;
    return gp3p_dispatch(points_world, line_dirs, line_moments, origins, opts, poses);
}

/* cpose__gp3p_ex after the argument checks (opts valid, inputs finite) */
static int gp3p_dispatch(const double points_world[9], const double line_dirs[9], const double line_moments[9],
                         const double *origins, unsigned opts, cpose_pose poses[8])
{
    /* Default (no method flag): the octic root finder and the direct known-plane pose, the faster route
     * at the same accuracy (issue 9, tools/bench/results/gp3p.md). CPOSE_GP3P_PEP14 (or the literal
     * 14x14 variant): the paper's four steps, the eigenproblem and Ma et al.'s decomposition. */
    int pep14 = (opts & (CPOSE_GP3P_PEP14 | CPOSE__GP3P_PEP14_FULL)) != 0;
    gp3p_root_finder finder = !pep14 ? cpose__quadrics_octic
                              : (opts & CPOSE__GP3P_PEP14_FULL) ? cpose__quadrics_pep14_full
                                                                 : cpose__quadrics_pep14;
    int pose_ma = (opts & CPOSE__GP3P_POSE_MA) ? 1 : (opts & CPOSE__GP3P_POSE_DIRECT) ? 0 : pep14;
    /* polish: 0 none, 1 when the incidence residual is above 1e-13, 2 always (PEP14 default) */
    int polish = (opts & CPOSE__GP3P_NO_POLISH) ? 0 : (opts & CPOSE__GP3P_ALWAYS_POLISH) ? 2 : pep14 ? 2 : 1;
    const int front_only = (opts & CPOSE_FRONT_ONLY) != 0, use_svd = (opts & CPOSE__GP3P_SVD_NULLSPACE) != 0;
    if (!pep14 && !pose_ma && !use_svd) /* the default route */
        return gp3p_fast(points_world, line_dirs, line_moments, origins, front_only, polish, poses);
    return gp3p_solve(points_world, line_dirs, line_moments, origins, front_only, use_svd, finder, pose_ma, polish,
                      poses);
}

int cpose_gp3p(const double points_world[9], const double line_dirs[9], const double line_moments[9],
               cpose_pose poses[8])
{
    return cpose__gp3p_ex(points_world, line_dirs, line_moments, NULL, 0u, poses);
}

int cpose_gp3p_rays(const double points_world[9], const double ray_origins[9], const double ray_dirs[9],
                    unsigned flags, cpose_pose poses[8])
{
    const unsigned known = CPOSE_FRONT_ONLY | CPOSE_GP3P_PEP14 | CPOSE_GP3P_OCTIC | CPOSE_GP3P_POLISH;
    /* invalid flags first, whatever the data (two method flags at once included) */
    if ((flags & ~known) || (flags & (CPOSE_GP3P_PEP14 | CPOSE_GP3P_OCTIC)) == (CPOSE_GP3P_PEP14 | CPOSE_GP3P_OCTIC))
        return CPOSE_ERR_INVALID_ARG;
    /* the public polish flag is the internal "polish every pose" option */
    if (flags & CPOSE_GP3P_POLISH) flags = (flags & ~(unsigned)CPOSE_GP3P_POLISH) | CPOSE__GP3P_ALWAYS_POLISH;
    if (!points_world || !ray_origins || !ray_dirs || !poses) return CPOSE_ERR_INVALID_ARG;
    if (!gp3p_finite(points_world, 9) || !gp3p_finite(ray_dirs, 9)) return CPOSE_ERR_NONFINITE;
    double m[9];
    for (int i = 0; i < 3; ++i) cpose__vec3_cross(ray_origins + 3 * i, ray_dirs + 3 * i, m + 3 * i); /* m = o × d */
    /* with finite directions, a non-finite origin coordinate o_x enters two entries of o × d as a
     * product with it (o_x d_z, o_x d_y: Inf or NaN even where d_z = 0), so this also checks the origins */
    if (!gp3p_finite(m, 9)) return CPOSE_ERR_NONFINITE;
    /* the flags are a valid subset of cpose__gp3p_ex's options and every input was checked */
    return gp3p_dispatch(points_world, ray_dirs, m, ray_origins, flags, poses);
}

int cpose_gp3p_batch(const double *points_world, const double *line_dirs, const double *line_moments,
                     size_t n, cpose_pose *poses, int *counts)
{
    if (!counts || (n > 0 && (!points_world || !line_dirs || !line_moments || !poses)))
        return CPOSE_ERR_INVALID_ARG;
    for (size_t i = 0; i < n; ++i)
        counts[i] = cpose_gp3p(points_world + 9 * i, line_dirs + 9 * i, line_moments + 9 * i, poses + 8 * i);
    return CPOSE_OK;
}
