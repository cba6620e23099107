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
 *  - Default (no method flag) = CPOSE_GP3P_OCTIC, the fast route (issue 9): step 3 by the octic
 *    (quadrics_octic.c), step 4 directly on the known plane (cpose_homography_decompose_known_plane:
 *    R e = H e for in-plane directions, Procrustes; no eigen-decomposition). 4-6x faster, the same
 *    solution sets, the same failures (0 in 1e5); median rotation error 1.14e-15 against 9.1e-16 for
 *    PEP14, a difference due to PEP14's polish of every pose (+44 % instructions if done here too;
 *    tools/bench/results/gp3p.md).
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

/* Step 0: validation and frames. */
int cpose__gp3p_frame_setup(const double pw[9], const double dirs[9], const double moms[9], cpose__gp3p_frame *f)
{
    double e1[3], e2[3], e3[3], nv[3];
    for (int k = 0; k < 3; ++k) {
        f->c[k] = (pw[k] + pw[3 + k] + pw[6 + k]) / 3.0;
        e1[k] = pw[3 + k] - pw[k];
        e2[k] = pw[6 + k] - pw[k];
        e3[k] = pw[6 + k] - pw[3 + k];
    }
    double s2 = 0.0;
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) {
            double v = pw[3 * i + k] - f->c[k];
            s2 += v * v;
        }
    f->s = sqrt(s2 / 3.0);
    if (!(f->s > 0.0) || !isfinite(f->s)) return CPOSE_ERR_DEGENERATE; /* coincident points */
    /* work on edges scaled by 1/s against overflow/underflow */
    for (int k = 0; k < 3; ++k) { e1[k] /= f->s; e2[k] /= f->s; e3[k] /= f->s; }
    cpose_vec3_cross(e1, e2, nv);
    double nn = sqrt(cpose_vec3_dot(nv, nv));
    double emax = fmax(cpose_vec3_dot(e1, e1), fmax(cpose_vec3_dot(e2, e2), cpose_vec3_dot(e3, e3)));
    if (!(nn > GP3P_COLLINEAR * emax)) return CPOSE_ERR_DEGENERATE; /* collinear or coincident */
    for (int k = 0; k < 3; ++k) f->n[k] = nv[k] / nn;
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) f->p[3 * i + k] = (pw[3 * i + k] - f->c[k]) / f->s + f->n[k];

    /* lines: unit directions, moments scaled alike; Plücker condition d.m = 0 to rounding */
    int central = 1;
    for (int i = 0; i < 3; ++i) {
        const double *d = dirs + 3 * i, *m = moms + 3 * i;
        double dn = sqrt(cpose_vec3_dot(d, d));
        if (!(dn > 0.0) || !isfinite(dn)) return CPOSE_ERR_DEGENERATE;
        double du[3] = { d[0] / dn, d[1] / dn, d[2] / dn };
        double mu[3] = { m[0] / dn, m[1] / dn, m[2] / dn };
        double mn = sqrt(cpose_vec3_dot(mu, mu));
        double dm = cpose_vec3_dot(du, mu);
        if (!(fabs(dm) <= GP3P_PLUCKER * fmax(mn, f->s))) return CPOSE_ERR_DEGENERATE;
        for (int k = 0; k < 3; ++k) {
            f->d[3 * i + k] = du[k];
            f->m[3 * i + k] = mu[k] - dm * du[k]; /* project onto d-perp: exact Plücker line */
        }
        if (mn != 0.0) central = 0;
    }
    /* all three directions parallel: translation along them is free */
    {
        double c12[3], c13[3], c23[3];
        cpose_vec3_cross(f->d, f->d + 3, c12);
        cpose_vec3_cross(f->d, f->d + 6, c13);
        cpose_vec3_cross(f->d + 3, f->d + 6, c23);
        double mx = fmax(cpose_vec3_dot(c12, c12), fmax(cpose_vec3_dot(c13, c13), cpose_vec3_dot(c23, c23)));
        if (!(mx > 1e-20)) return CPOSE_ERR_DEGENERATE;
    }
    /* camera origin: least-squares nearest point of the lines, sum (I - d d^T)(o - x0_i) = 0 with
     * x0_i = d_i × m_i the foot of the line; central data keep o = 0 (and m = 0) exactly. */
    f->o[0] = f->o[1] = f->o[2] = 0.0;
    if (!central) {
        double S[9] = { 3, 0, 0, 0, 3, 0, 0, 0, 3 }, b[3] = { 0, 0, 0 }, Si[9];
        for (int i = 0; i < 3; ++i) {
            const double *d = f->d + 3 * i;
            double x0[3];
            cpose_vec3_cross(d, f->m + 3 * i, x0);
            for (int r = 0; r < 3; ++r) {
                b[r] += x0[r];
                for (int q = 0; q < 3; ++q) S[3 * r + q] -= d[r] * d[q];
            }
        }
        if (cpose_mat3_inv(S, Si) == CPOSE_OK) {
            cpose_mat3_vec(Si, b, f->o);
        } else {
            for (int r = 0; r < 3; ++r) f->o[r] = b[r] / 3.0;
        }
    }
    if (!central)
        for (int i = 0; i < 3; ++i) {
            double od[3];
            cpose_vec3_cross(f->o, f->d + 3 * i, od);
            for (int k = 0; k < 3; ++k) f->m[3 * i + k] = (f->m[3 * i + k] - od[k]) / f->s;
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

/* Incidence distance of the three points to their lines, relative to s + |p_c - o| (normalised
 * units: 1 + |p_c'|); returns the worst. */
static double incidence_residual(const cpose__gp3p_frame *f, const double R[9], const double t[3], double *depth)
{
    double worst = 0.0, dmax = 0.0;
    for (int i = 0; i < 3; ++i) {
        double pc[3], r[3];
        cpose_mat3_vec(R, f->p + 3 * i, pc);
        for (int k = 0; k < 3; ++k) pc[k] += t[k];
        cpose_vec3_cross(f->d + 3 * i, pc, r);
        for (int k = 0; k < 3; ++k) r[k] += f->m[3 * i + k];
        double dp = sqrt(cpose_vec3_dot(pc, pc));
        double e = sqrt(cpose_vec3_dot(r, r)) / (1.0 + dp);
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
 *    rule); polishing every pose there would cost +42 % instructions for a median of 9.2e-16 instead
 *    of 1.13e-15. */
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
     * for these data: the geometry is degenerate, whatever kernel noticed it first. */
    if (ns == CPOSE_ERR_SINGULAR) return CPOSE_ERR_DEGENERATE;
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
        if (!cpose__all_finite(out.t, 3)) continue;
        if (front_only) {
            int ok = 1;
            for (int i = 0; i < 3 && ok; ++i) {
                double pc[3];
                cpose_mat3_vec(out.R, pw + 3 * i, pc);
                for (int kk = 0; kk < 3; ++kk) pc[kk] += out.t[kk] - origins[3 * i + kk];
                if (!(cpose_vec3_dot(dirs + 3 * i, pc) > 0.0)) ok = 0;
            }
            if (!ok) continue;
        }
        /* two roots giving the same pose (a near-double root split by rounding): keep one */
        int dup = 0;
        double tn = sqrt(cpose_vec3_dot(out.t, out.t));
        for (int q = 0; q < count && !dup; ++q) {
            double dr = 0.0, dt = 0.0;
            for (int e = 0; e < 9; ++e) dr = fmax(dr, fabs(poses[q].R[e] - out.R[e]));
            for (int e = 0; e < 3; ++e) dt = fmax(dt, fabs(poses[q].t[e] - out.t[e]));
            if (dr <= 1e-9 && dt <= 1e-9 * (f.s + tn)) dup = 1;
        }
        if (dup) continue;
        poses[count++] = out;
    }
    return count;
}

static int check_args(const double *a, const double *b, const double *c, const void *out)
{
    if (!a || !b || !c || !out) return CPOSE_ERR_INVALID_ARG;
    if (!cpose__all_finite(a, 9) || !cpose__all_finite(b, 9) || !cpose__all_finite(c, 9)) return CPOSE_ERR_NONFINITE;
    return CPOSE_OK;
}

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
    if (origins && !cpose__all_finite(origins, 9)) return CPOSE_ERR_NONFINITE;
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
    return gp3p_solve(points_world, line_dirs, line_moments, origins, (opts & CPOSE_FRONT_ONLY) != 0,
                      (opts & CPOSE__GP3P_SVD_NULLSPACE) != 0, finder, pose_ma, polish, poses);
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
    if (flags & ~known) return CPOSE_ERR_INVALID_ARG;
    /* the public polish flag is the internal "polish every pose" option */
    if (flags & CPOSE_GP3P_POLISH) flags = (flags & ~(unsigned)CPOSE_GP3P_POLISH) | CPOSE__GP3P_ALWAYS_POLISH;
    int st = check_args(points_world, ray_origins, ray_dirs, poses);
    if (st != CPOSE_OK) return st;
    double m[9];
    for (int i = 0; i < 3; ++i) cpose_vec3_cross(ray_origins + 3 * i, ray_dirs + 3 * i, m + 3 * i); /* m = o × d */
    if (!cpose__all_finite(m, 9)) return CPOSE_ERR_NONFINITE;
    return cpose__gp3p_ex(points_world, ray_dirs, m, ray_origins, flags, poses);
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
