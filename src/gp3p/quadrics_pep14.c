/* Intersection of three quadrics by the polynomial eigenvalue problem of Miraldo & Araujo, Sec. III.
 *
 * (C2 a^2 + C1 a + C0) v = 0 (eq. 33) over the 15 monomials of eq. 36, from 15 of the 18 products
 * {b^2, bc, c^2, b, c, 1} x {f12, f13, f23}; inverted to abar = 1/a (eq. 37) so that only C0 is
 * inverted, and reduced from 30x30 to 14x14 by deleting zero columns (three passes, 16 columns).
 * The selection of products, the deletions and the fill are generated and proved by
 * tools/codegen/gp3p_codegen.py (gp3p_pep14_generated.c): the 14x14 matrix has exactly 8 finite
 * eigenvalues (the 8 complex solutions) and 6 exact zeros (a = infinity).
 *
 * Root selection. The six zero eigenvalues come out anywhere from 1e-15 to 1e-3 (they are defective),
 * so a root is never chosen for being "nonzero": every real eigenpair gives a candidate (a, b, c)
 * (a = 1/abar, b and c from the eigenvector), each candidate is Newton-polished on the three quadrics
 * and kept only if its relative residual is at rounding level; candidates converging to the same
 * point are merged. A real double root may surface as a complex pair with a tiny imaginary part:
 * such pairs are tried too (eigenvector by inverse iteration at the real part).
 *
 * Deflation (default). The zero eigenvalue is removed exactly before the QR iteration: the 8-dim
 * invariant subspace of the finite roots is range(A^2) (see deflate), so cpose_eig runs on 8x8
 * (2x faster end to end, and no spurious near-zero eigenvalues). When the numerical rank gap of A^2
 * is not clear the literal 14x14 problem is solved instead (0.85 % of the paper's instances);
 * cpose__quadrics_pep14_full always solves the literal 14x14 problem (reference).
 *
 * Conditioning. C0 = C(a = 0) is singular when a = 0 solves the system, so C0 is badly conditioned
 * when a root has a tiny a. The roles of a, b, c are symmetric: when the pivot ratio of the LU of C0
 * (min |u_kk| / max |u_kk|, a cheap conditioning indicator) is poor, the other two choices of
 * eigenvalue variable are tried and the best one is used.
 */
#include <float.h>
#include <math.h>

#include <cpose/linalg.h>

#include "gp3p_internal.h"

enum { PEP_M = 15, PEP_N = 14, PEP_MAXCAND = 2 * PEP_N };

/* pivot ratio of the LU of C0 below which the other eigenvalue variables are tried */
#define PEP_RCOND_RETRY 1e-7
/* relative quadric residual for accepting a polished candidate */
#define PEP_ACCEPT 1e-10
/* rank gap of A^2 above which the deflation is not trusted (fall back to 14x14) */
#define PEP_DEFLATE_GAP 1e-9
/* |Im| / |lambda| below which a complex pair is also tried as a (near) double real root */
#define PEP_NEAR_REAL 1e-4

static const int sq_idx[3] = { 0, 1, 2 };
static const int lin_idx[3] = { 6, 7, 8 };

static int cross_idx(int u, int v)
{
    int s = u + v; /* u != v: (0,1) ab, (0,2) ac, (1,2) bc */
    return s == 1 ? 3 : (s == 2 ? 4 : 5);
}

/* Quadric coefficients in the permuted unknowns u = (x_perm[0], x_perm[1], x_perm[2]). */
static void permute_k(const double k[3][10], const int perm[3], double kp[3][10])
{
    for (int j = 0; j < 3; ++j) {
        for (int i = 0; i < 3; ++i) {
            kp[j][sq_idx[i]] = k[j][sq_idx[perm[i]]];
            kp[j][lin_idx[i]] = k[j][lin_idx[perm[i]]];
        }
        kp[j][3] = k[j][cross_idx(perm[0], perm[1])];
        kp[j][4] = k[j][cross_idx(perm[0], perm[2])];
        kp[j][5] = k[j][cross_idx(perm[1], perm[2])];
        kp[j][9] = k[j][9];
    }
}

/* Values and scales of the three quadrics at x; returns max_j |f_j| / scale_j. */
static double quad_eval(const double k[3][10], const double x[3], double f[3], double J[9])
{
    const double a = x[0], b = x[1], c = x[2];
    const double mono[10] = { a * a, b * b, c * c, a * b, a * c, b * c, a, b, c, 1.0 };
    double worst = 0.0;
    for (int j = 0; j < 3; ++j) {
        double s = 0.0, sc = 0.0;
        for (int i = 0; i < 10; ++i) {
            double term = k[j][i] * mono[i];
            s += term;
            sc += fabs(term);
        }
        f[j] = s;
        double r = sc > 0.0 ? fabs(s) / sc : (s == 0.0 ? 0.0 : INFINITY);
        if (!(r <= worst)) worst = r;
        if (J) {
            J[3 * j + 0] = 2.0 * k[j][0] * a + k[j][3] * b + k[j][4] * c + k[j][6];
            J[3 * j + 1] = 2.0 * k[j][1] * b + k[j][3] * a + k[j][5] * c + k[j][7];
            J[3 * j + 2] = 2.0 * k[j][2] * c + k[j][4] * a + k[j][5] * b + k[j][8];
        }
    }
    return worst;
}

double cpose__quadrics_polish(const double k[3][10], double x[3], int iters)
{
    double f[3], J[9], Ji[9];
    double res = quad_eval(k, x, f, J);
    /* already at rounding level (a root that was polished before): nothing to gain */
    for (int it = 0; it < iters && res > 4.0 * DBL_EPSILON; ++it) {
        if (cpose_mat3_inv(J, Ji) != CPOSE_OK) break;
        double y[3], fy[3], Jy[9];
        for (int i = 0; i < 3; ++i) y[i] = x[i] - (Ji[3 * i] * f[0] + Ji[3 * i + 1] * f[1] + Ji[3 * i + 2] * f[2]);
        double ry = quad_eval(k, y, fy, Jy);
        if (!(ry < res)) break; /* no progress: keep the better point */
        for (int i = 0; i < 3; ++i) { x[i] = y[i]; f[i] = fy[i]; }
        for (int i = 0; i < 9; ++i) J[i] = Jy[i];
        res = ry;
    }
    return res;
}

/* Eigenvector of the n x n matrix A for a real (approximate) eigenvalue mu by two steps of inverse
 * iteration, with a private LU (partial pivoting; zero pivots replaced by eps |A|, which is what makes
 * the nearly singular A - mu I usable), for near-double roots that came out as a complex pair. The
 * vector only seeds the Newton polish of (a, b, c), so two steps are plenty. */
static int inverse_iteration(const double *A, int n, double mu, double *v)
{
    double M[PEP_N * PEP_N];
    int piv[PEP_N];
    double amax = fabs(mu);
    for (int i = 0; i < n * n; ++i) amax = fmax(amax, fabs(A[i]));
    if (!(amax > 0.0) || !isfinite(amax)) return CPOSE_ERR_SINGULAR;
    const double tiny = DBL_EPSILON * amax;
    for (int i = 0; i < n * n; ++i) M[i] = A[i];
    for (int i = 0; i < n; ++i) M[i * n + i] -= mu;
    for (int k = 0; k < n; ++k) {
        int p = k;
        for (int i = k + 1; i < n; ++i)
            if (fabs(M[i * n + k]) > fabs(M[p * n + k])) p = i;
        piv[k] = p;
        if (p != k)
            for (int j = 0; j < n; ++j) { double t = M[k * n + j]; M[k * n + j] = M[p * n + j]; M[p * n + j] = t; }
        if (fabs(M[k * n + k]) < tiny) M[k * n + k] = M[k * n + k] < 0.0 ? -tiny : tiny;
        double d = M[k * n + k];
        for (int i = k + 1; i < n; ++i) {
            double l = M[i * n + k] / d;
            M[i * n + k] = l;
            for (int j = k + 1; j < n; ++j) M[i * n + j] -= l * M[k * n + j];
        }
    }
    for (int i = 0; i < n; ++i) v[i] = 1.0;
    for (int it = 0; it < 2; ++it) {
        for (int k = 0; k < n; ++k)
            if (piv[k] != k) { double t = v[k]; v[k] = v[piv[k]]; v[piv[k]] = t; }
        for (int i = 1; i < n; ++i)
            for (int j = 0; j < i; ++j) v[i] -= M[i * n + j] * v[j];
        for (int i = n - 1; i >= 0; --i) {
            for (int j = i + 1; j < n; ++j) v[i] -= M[i * n + j] * v[j];
            v[i] /= M[i * n + i];
        }
        double nv = 0.0;
        for (int i = 0; i < n; ++i) nv = fmax(nv, fabs(v[i]));
        if (!(nv > 0.0) || !isfinite(nv)) return CPOSE_ERR_SINGULAR;
        for (int i = 0; i < n; ++i) v[i] /= nv;
    }
    return CPOSE_OK;
}

/* LU with partial pivoting of the 15x15 C0 in place (private: the solve with 14 right-hand sides is
 * the hot loop). Returns min |u_kk| / max |u_kk| (0 when singular), a cheap conditioning indicator
 * used to choose the eigenvalue variable. */
static double lu15(double *A, int *piv)
{
    double umin = INFINITY, umax = 0.0;
    for (int k = 0; k < PEP_M; ++k) {
        int p = k;
        for (int i = k + 1; i < PEP_M; ++i)
            if (fabs(A[i * PEP_M + k]) > fabs(A[p * PEP_M + k])) p = i;
        piv[k] = p;
        if (p != k)
            for (int j = 0; j < PEP_M; ++j) { double t = A[k * PEP_M + j]; A[k * PEP_M + j] = A[p * PEP_M + j]; A[p * PEP_M + j] = t; }
        double d = A[k * PEP_M + k];
        double ad = fabs(d);
        umin = fmin(umin, ad);
        umax = fmax(umax, ad);
        if (d == 0.0) return 0.0;
        for (int i = k + 1; i < PEP_M; ++i) {
            double l = A[i * PEP_M + k] / d;
            A[i * PEP_M + k] = l;
            if (l != 0.0)
                for (int j = k + 1; j < PEP_M; ++j) A[i * PEP_M + j] -= l * A[k * PEP_M + j];
        }
    }
    return umax > 0.0 && isfinite(umax) ? umin / umax : 0.0;
}

/* B (15 x 14) <- C0^-1 B with the factors of lu15 */
static void lu15_solve(const double *LU, const int *piv, double *B)
{
    for (int k = 0; k < PEP_M; ++k)
        if (piv[k] != k)
            for (int c = 0; c < PEP_N; ++c) { double t = B[k * PEP_N + c]; B[k * PEP_N + c] = B[piv[k] * PEP_N + c]; B[piv[k] * PEP_N + c] = t; }
    for (int i = 1; i < PEP_M; ++i)
        for (int j = 0; j < i; ++j) {
            double l = LU[i * PEP_M + j];
            if (l != 0.0)
                for (int c = 0; c < PEP_N; ++c) B[i * PEP_N + c] -= l * B[j * PEP_N + c];
        }
    for (int i = PEP_M - 1; i >= 0; --i) {
        for (int j = i + 1; j < PEP_M; ++j) {
            double u = LU[i * PEP_M + j];
            if (u != 0.0)
                for (int c = 0; c < PEP_N; ++c) B[i * PEP_N + c] -= u * B[j * PEP_N + c];
        }
        double d = LU[i * PEP_M + i];
        for (int c = 0; c < PEP_N; ++c) B[i * PEP_N + c] /= d;
    }
}

/* Factor C0 for the variable order perm; returns the pivot ratio (0 on failure). */
static double factor_c0(const double k[3][10], const int perm[3], double kp[3][10], double C0[PEP_M * PEP_M],
                        int piv[PEP_M])
{
    permute_k(k, perm, kp);
    cpose__pep14_fill_c0((const double(*)[10])kp, C0);
    return lu15(C0, piv);
}

/* Deflation of the six zero eigenvalues. The zero eigenvalue of the 14x14 A is defective (Jordan
 * blocks of sizes 2, 2, 1, 1: rank A = 10, rank A^2 = 8 = the number of finite roots), and range(A^2)
 * is the invariant subspace of the eight nonzero eigenvalues. With Q (14 x 8) an orthonormal basis of
 * it (Householder QR with column pivoting of A^2, 8 steps), T = Q^T A Q is 8x8 with exactly the
 * eigenvalues 1/a of the eight solutions, and A Q y = lambda Q y for T y = lambda y. This removes the
 * spurious near-zero eigenvalues (which perturbed defective zeros put anywhere up to 1e-3) instead of
 * filtering them, and cuts the QR iteration from 14x14 to 8x8. Returns the numerical rank gap
 * (remaining column norm / 8th pivot of the QR): when it is not small (eigenvalues 1/a spread over many
 * orders of magnitude square badly in A^2), the caller falls back to the full 14x14 problem. */
enum { PEP_R = 8 };
static double deflate(const double A[PEP_N * PEP_N], double Q[PEP_N * PEP_R], double T[PEP_R * PEP_R])
{
    double r8 = 0.0; /* |R_77| of the pivoted QR */
    double B[PEP_N * PEP_N], V[PEP_R][PEP_N], beta[PEP_R];
    for (int i = 0; i < PEP_N; ++i)
        for (int j = 0; j < PEP_N; ++j) {
            double s = 0.0;
            for (int l = 0; l < PEP_N; ++l) s += A[i * PEP_N + l] * A[l * PEP_N + j];
            B[i * PEP_N + j] = s;
        }
    double cn[PEP_N];
    for (int j = 0; j < PEP_N; ++j) {
        double s = 0.0;
        for (int i = 0; i < PEP_N; ++i) s += B[i * PEP_N + j] * B[i * PEP_N + j];
        cn[j] = s;
    }
    for (int k = 0; k < PEP_R; ++k) {
        int p = k;
        for (int j = k + 1; j < PEP_N; ++j)
            if (cn[j] > cn[p]) p = j;
        if (p != k) {
            for (int i = 0; i < PEP_N; ++i) { double t = B[i * PEP_N + k]; B[i * PEP_N + k] = B[i * PEP_N + p]; B[i * PEP_N + p] = t; }
            double t = cn[k]; cn[k] = cn[p]; cn[p] = t;
        }
        /* Householder v with (I - beta v v^T) x = -sign(x_k) |x| e_k on rows k.. */
        double nx = 0.0;
        for (int i = k; i < PEP_N; ++i) nx += B[i * PEP_N + k] * B[i * PEP_N + k];
        nx = sqrt(nx);
        for (int i = 0; i < PEP_N; ++i) V[k][i] = 0.0;
        if (nx == 0.0) { beta[k] = 0.0; continue; }
        double alpha = B[k * PEP_N + k] >= 0.0 ? -nx : nx;
        r8 = nx;
        for (int i = k; i < PEP_N; ++i) V[k][i] = B[i * PEP_N + k];
        V[k][k] -= alpha;
        double vv = 0.0;
        for (int i = k; i < PEP_N; ++i) vv += V[k][i] * V[k][i];
        beta[k] = vv > 0.0 ? 2.0 / vv : 0.0;
        for (int j = k; j < PEP_N; ++j) {
            double s = 0.0;
            for (int i = k; i < PEP_N; ++i) s += V[k][i] * B[i * PEP_N + j];
            s *= beta[k];
            for (int i = k; i < PEP_N; ++i) B[i * PEP_N + j] -= s * V[k][i];
        }
        /* downdate the remaining column norms (recomputed: 14 rows, cheap and exact) */
        for (int j = k + 1; j < PEP_N; ++j) {
            double s = 0.0;
            for (int i = k + 1; i < PEP_N; ++i) s += B[i * PEP_N + j] * B[i * PEP_N + j];
            cn[j] = s;
        }
    }
    /* Q = H_0 ... H_7 [e_0 .. e_7] */
    for (int i = 0; i < PEP_N; ++i)
        for (int j = 0; j < PEP_R; ++j) Q[i * PEP_R + j] = (i == j) ? 1.0 : 0.0;
    for (int k = PEP_R - 1; k >= 0; --k)
        for (int j = 0; j < PEP_R; ++j) {
            double s = 0.0;
            for (int i = k; i < PEP_N; ++i) s += V[k][i] * Q[i * PEP_R + j];
            s *= beta[k];
            for (int i = k; i < PEP_N; ++i) Q[i * PEP_R + j] -= s * V[k][i];
        }
    double AQ[PEP_N * PEP_R];
    for (int i = 0; i < PEP_N; ++i)
        for (int j = 0; j < PEP_R; ++j) {
            double s = 0.0;
            for (int l = 0; l < PEP_N; ++l) s += A[i * PEP_N + l] * Q[l * PEP_R + j];
            AQ[i * PEP_R + j] = s;
        }
    for (int i = 0; i < PEP_R; ++i)
        for (int j = 0; j < PEP_R; ++j) {
            double s = 0.0;
            for (int l = 0; l < PEP_N; ++l) s += Q[l * PEP_R + i] * AQ[l * PEP_R + j];
            T[i * PEP_R + j] = s;
        }
    /* rank-8 gap: largest remaining column norm against the 8th pivot */
    double rest = 0.0;
    for (int j = PEP_R; j < PEP_N; ++j) rest = fmax(rest, cn[j]);
    return r8 > 0.0 ? sqrt(rest) / r8 : INFINITY;
}

/* Add candidate x (in original variable order) if new; merge near-duplicates keeping the better. */
static int add_candidate(double cand[][4], int n, const double x[3], double res)
{
    double sx = fmax(1.0, fmax(fabs(x[0]), fmax(fabs(x[1]), fabs(x[2]))));
    for (int i = 0; i < n; ++i) {
        double d = fmax(fabs(cand[i][0] - x[0]), fmax(fabs(cand[i][1] - x[1]), fabs(cand[i][2] - x[2])));
        if (d <= 1e-8 * sx) {
            if (res < cand[i][3]) { cand[i][0] = x[0]; cand[i][1] = x[1]; cand[i][2] = x[2]; cand[i][3] = res; }
            return n;
        }
    }
    if (n >= PEP_MAXCAND) return n;
    cand[n][0] = x[0]; cand[n][1] = x[1]; cand[n][2] = x[2]; cand[n][3] = res;
    return n + 1;
}

/* Shared driver: full = 1 runs the literal 14x14 eigenproblem of the paper (reference path),
 * full = 0 the deflated 8x8 one (default). */
static int pep_solve(const double k[3][10], double sol[][3], int max_sol, int full)
{
    static const int perms[3][3] = { { 0, 1, 2 }, { 1, 2, 0 }, { 2, 0, 1 } };
    if (!k || !sol || max_sol < 0) return CPOSE_ERR_INVALID_ARG;
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 10; ++i)
            if (!isfinite(k[j][i])) return CPOSE_ERR_NONFINITE;

    double kp[3][10], C0[PEP_M * PEP_M];
    int piv[PEP_M];
    int best = 0;
    double rc = factor_c0(k, perms[0], kp, C0, piv);
    if (rc < PEP_RCOND_RETRY) {
        double kb[3][10], Cb[PEP_M * PEP_M];
        int pb[PEP_M];
        for (int p = 1; p < 3; ++p) {
            double r = factor_c0(k, perms[p], kb, Cb, pb);
            if (r > rc) {
                rc = r;
                best = p;
                for (int i = 0; i < PEP_M * PEP_M; ++i) C0[i] = Cb[i];
                for (int i = 0; i < PEP_M; ++i) piv[i] = pb[i];
                for (int j = 0; j < 3; ++j)
                    for (int i = 0; i < 10; ++i) kp[j][i] = kb[j][i];
            }
        }
        if (!(rc > 0.0)) return CPOSE_ERR_SINGULAR;
    }
    const int *perm = perms[best];

    double X[PEP_M * PEP_N], A[PEP_N * PEP_N];
    cpose__pep14_fill_rhs((const double(*)[10])kp, X);
    lu15_solve(C0, piv, X);
    for (int i = 0; i < PEP_M * PEP_N; ++i)
        if (!isfinite(X[i])) return CPOSE_ERR_SINGULAR;
    cpose__pep14_assemble(X, A);

    /* eigenpairs: of A itself (full) or of T = Q^T A Q with nu = Q y */
    double wr[PEP_N], wi[PEP_N], V[PEP_N * PEP_N], Q[PEP_N * PEP_R], T[PEP_R * PEP_R];
    int ne = full ? PEP_N : PEP_R;
    int st;
    if (!full && !(deflate(A, Q, T) <= PEP_DEFLATE_GAP)) full = 1, ne = PEP_N;
    if (full) st = cpose_eig(A, PEP_N, wr, wi, V);
    else st = cpose_eig(T, PEP_R, wr, wi, V);
    if (st != CPOSE_OK) return st;

    double cand[PEP_MAXCAND][4];
    int nc = 0;
    for (int e = 0; e < ne; ++e) {
        double y[PEP_N], v[PEP_N];
        if (wi[e] == 0.0) {
            for (int i = 0; i < ne; ++i) y[i] = V[i * ne + e];
        } else if (wi[e] > 0.0 && fabs(wi[e]) <= PEP_NEAR_REAL * fabs(wr[e])) {
            if (inverse_iteration(full ? A : T, ne, wr[e], y) != CPOSE_OK) continue;
        } else {
            continue;
        }
        if (wr[e] == 0.0) continue; /* a = infinity exactly */
        if (full) {
            for (int i = 0; i < PEP_N; ++i) v[i] = y[i];
        } else {
            for (int i = 0; i < PEP_N; ++i) {
                double s = 0.0;
                for (int j = 0; j < PEP_R; ++j) s += Q[i * PEP_R + j] * y[j];
                v[i] = s;
            }
        }
        double v1 = v[cpose__pep14_pos_1];
        double vmax = 0.0;
        for (int i = 0; i < PEP_N; ++i) vmax = fmax(vmax, fabs(v[i]));
        if (!(fabs(v1) > 1e-14 * vmax)) continue; /* the monomial 1 vanishes: not an affine root */
        double u[3] = { 1.0 / wr[e], v[cpose__pep14_pos_b] / v1, v[cpose__pep14_pos_c] / v1 };
        if (!isfinite(u[0]) || !isfinite(u[1]) || !isfinite(u[2])) continue;
        double res = cpose__quadrics_polish((const double(*)[10])kp, u, 6);
        if (!(res <= PEP_ACCEPT)) continue;
        double x[3];
        for (int i = 0; i < 3; ++i) x[perm[i]] = u[i];
        nc = add_candidate(cand, nc, x, res);
    }
    /* best residual first, so a caller with a small buffer keeps the most reliable roots */
    for (int i = 1; i < nc; ++i)
        for (int j = i; j > 0 && cand[j][3] < cand[j - 1][3]; --j)
            for (int c = 0; c < 4; ++c) { double t = cand[j][c]; cand[j][c] = cand[j - 1][c]; cand[j - 1][c] = t; }
    int n = nc < max_sol ? nc : max_sol;
    for (int i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) sol[i][c] = cand[i][c];
    return n;
}

int cpose__quadrics_pep14(const double k[3][10], double sol[][3], int max_sol)
{
    return pep_solve(k, sol, max_sol, 0);
}

int cpose__quadrics_pep14_full(const double k[3][10], double sol[][3], int max_sol)
{
    return pep_solve(k, sol, max_sol, 1);
}
