/* Dual certificates for the LMI of eq. 34 in the canonical frame of a candidate minimiser:
 * first-order (alternating projections, Anderson-accelerated) and second-order (log-det barrier
 * Newton, the interior-point fallback for the instances where the first-order search stalls).
 *
 * Canonical frame. For A (4 x 4) and B (3 x 3) orthogonal, y(A r', B t') = T y(r', t') with
 * T = Sym2(A) (x) B (Sym2(A): the action of A on the 10 products r_a r_b). A Gram matrix G of a
 * polynomial p maps to T^T G T, a Gram matrix of p(A r', B t') in the same basis: the zero-polynomial
 * space (class sums zero) is invariant and G >= 0 iff T^T G T >= 0. With A = (right multiplication by
 * r*) diag(1, B) and B = [u v t*], A e1 = r* and A e4 = (0, t*) (x) r* (the twisted pair, rotation by
 * pi about t* after R*), so the two minimisers become y1' = e_2 and y2' = e_29. Any certificate has
 * y^T G y = 0 at both, hence G y1 = G y2 = 0: in the frame, rows 2 and 29 of G' = T^T G T vanish and
 * the unknown is the 28 x 28 block
 *     W = C + D,  C = block of B0' = T^T (P / eta* - S) T,
 *     D symmetric with  sum over class c of D_ij = dc := sum over the entries of class c in rows 2, 29
 *     of B0'  (so that Q' = G' - B0' has zero class sums).
 * Free directions: E_k = M_u - M_v for two block pairs u, v of one class (M_p = sym(e_i e_j^T)), 208 of
 * them. Classes with no block entry only constrain B0' (first-order optimality of (R*, t*)); their
 * rounding-level residual nfix is left in G' (a second-order effect on lambda_min) so that Q stays an
 * exact zero polynomial.
 * First order: alternating projections between {W >= delta I} (the eigenpairs of W below delta only,
 * sdp_eig_low.c) and the admissible D (one constant per class), from the least-norm admissible D, so
 * G y1 = G y2 = 0 holds throughout (the earlier 30 x 30 version started at Q = 0 and needed two
 * Householder reflections per iteration).
 * Second order: maximise tau s.t. F = C + D(beta) - tau I > 0 by the barrier method (Newton on
 * -kappa tau - log det F, kappa x 10 per centring). Every E_k has four nonzeros, so the Schur matrix
 * H_kl = tr(F^-1 E_k F^-1 E_l) costs O(m^2) from the entries of F^-1; it is factored by a dense
 * Cholesky (m + 1 = 209). It stops as soon as tau > 0 with a margin: a feasibility problem, well
 * conditioned, unlike the full LMI whose optimum sits on the boundary with lambda_max(P) / eta* ~ 1e8.
 * The certificate itself is always rebuilt in the original frame (Q = T^-T Q' T^-1) by the caller. */
#include <math.h>

#include <cpose/linalg.h>

#include "sdp/sdp_internal.h"

enum { NB = CPOSE__SDP_NB, NBB = CPOSE__SDP_NBB, MMAX = CPOSE__SDP_MFREE, I1 = 2, I2 = 29, NVB = 406, MA = 5 }; /* Anderson depth (3 and 8 tried: slower) */

/* Right multiplication by the quaternion r (p -> p (x) r, Hamilton product, r[0] scalar). */
static void right_mul(const double r[4], double M[16])
{
    const double w = r[0], x = r[1], y = r[2], z = r[3];
    const double m[16] = {w, -x, -y, -z, x, w, z, -y, y, -z, w, x, z, y, -x, w};
    for (int i = 0; i < 16; ++i) M[i] = m[i];
}

/* Sym2(A)[k][m]: q_k(A r) = sum_m Sym2(A)[k][m] q_m(r), q the 10 products r_a r_b (a <= b). */
static void sym2(const double A[16], double Sy[100])
{
    for (int k = 0; k < 10; ++k) {
        int a = cpose__sdp_qpair[k][0], b = cpose__sdp_qpair[k][1];
        for (int m = 0; m < 10; ++m) {
            int c = cpose__sdp_qpair[m][0], d = cpose__sdp_qpair[m][1];
            double v = A[4 * a + c] * A[4 * b + d];
            if (c != d) v += A[4 * a + d] * A[4 * b + c];
            Sy[10 * k + m] = v;
        }
    }
}

static void kron(const double Sy[100], const double B[9], double T[900])
{
    for (int k = 0; k < 10; ++k)
        for (int m = 0; m < 10; ++m)
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) T[30 * (3 * k + i) + 3 * m + j] = Sy[10 * k + m] * B[3 * i + j];
}

/* Out = T^T A T for symmetric A (symmetrised). */
static void congruence(const double T[900], const double A[900], double Out[900])
{
    double AT[900];
    for (int i = 0; i < 30; ++i)
        for (int j = 0; j < 30; ++j) {
            double s = 0.0;
            for (int k = 0; k < 30; ++k) s += A[30 * i + k] * T[30 * k + j];
            AT[30 * i + j] = s;
        }
    for (int i = 0; i < 30; ++i)
        for (int j = i; j < 30; ++j) {
            double s = 0.0;
            for (int k = 0; k < 30; ++k) s += T[30 * k + i] * AT[30 * k + j];
            Out[30 * i + j] = s;
            Out[30 * j + i] = s;
        }
}

int cpose__sdp_frame_init(const double P[900], const double r[4], const double t[3], double eta,
                          const cpose__sdp_backend *be, cpose__sdp_frame *f, double D0[NBB])
{
    f->be = be;
    if (!(eta > 0.0) || !isfinite(eta)) return CPOSE_ERR_DEGENERATE;
    double u[3], v[3], B[9], Bt[9], Rm[16], A[16], At[16], Sy[100];
    int k = (fabs(t[0]) <= fabs(t[1]) && fabs(t[0]) <= fabs(t[2])) ? 0 : (fabs(t[1]) <= fabs(t[2]) ? 1 : 2);
    double e[3] = {0.0, 0.0, 0.0};
    e[k] = 1.0;
    cpose_vec3_cross(e, t, u);
    double nu = cpose_vec3_norm(u);
    if (!(nu > 0.0)) return CPOSE_ERR_DEGENERATE;
    for (int i = 0; i < 3; ++i) u[i] /= nu;
    cpose_vec3_cross(t, u, v); /* (u, v, t) right-handed orthonormal */
    for (int i = 0; i < 3; ++i) { B[3 * i] = u[i]; B[3 * i + 1] = v[i]; B[3 * i + 2] = t[i]; }
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) Bt[3 * i + j] = B[3 * j + i];
    right_mul(r, Rm);
    for (int i = 0; i < 4; ++i) {
        A[4 * i] = Rm[4 * i];
        for (int j = 1; j < 4; ++j) {
            double s = 0.0;
            for (int l = 1; l < 4; ++l) s += Rm[4 * i + l] * B[3 * (l - 1) + j - 1];
            A[4 * i + j] = s;
        }
    }
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) At[4 * i + j] = A[4 * j + i];
    sym2(A, Sy);
    kron(Sy, B, f->T);
    sym2(At, Sy);
    kron(Sy, Bt, f->Ti);

    for (int i = 0; i < 900; ++i) f->B0[i] = P[i] / eta;
    for (int i = 0; i < 30; ++i) f->B0[31 * i] -= cpose__sdp_S_diag[i];
    congruence(f->T, f->B0, f->Bc);

    for (int i = 0, b = 0; i < 30; ++i) f->blk[i] = (i == I1 || i == I2) ? -1 : (signed char)b++;
    for (int i = 0; i < 30; ++i)
        for (int j = 0; j < 30; ++j)
            if (f->blk[i] >= 0 && f->blk[j] >= 0) f->C[NB * f->blk[i] + f->blk[j]] = f->Bc[30 * i + j];
    if (D0)
        for (int i = 0; i < NBB; ++i) D0[i] = 0.0;
    f->m = 0;
    int nb = 0;
    for (int c = 0; c < CPOSE__SDP_NCLASS; ++c) {
        f->bstart[c] = (unsigned short)nb;
        for (int q = cpose__sdp_class_start[c]; q < cpose__sdp_class_start[c + 1]; ++q) {
            int p = cpose__sdp_class_pair[q], i = f->blk[p / 30], j = f->blk[p % 30];
            if (i >= 0 && j >= 0) f->bidx[nb++] = (unsigned short)(NB * i + j);
        }
    }
    f->bstart[CPOSE__SDP_NCLASS] = (unsigned short)nb;
    for (int c = 0; c < CPOSE__SDP_NCLASS; ++c) {
        double dc = 0.0, wb = 0.0, wf = 0.0;
        int first = -1;
        for (int q = cpose__sdp_class_start[c]; q < cpose__sdp_class_start[c + 1]; ++q) {
            int p = cpose__sdp_class_pair[q], i = p / 30, j = p % 30;
            double w = (i == j) ? 1.0 : 2.0;
            if (f->blk[i] < 0 || f->blk[j] < 0) { dc += w * f->Bc[p]; wf += w; continue; }
            wb += w;
            if (first < 0) { first = p; continue; }
            if (f->m >= MMAX) return CPOSE_ERR_DEGENERATE; /* cannot happen with the generated tables */
            f->pu[f->m][0] = (unsigned char)f->blk[i];
            f->pu[f->m][1] = (unsigned char)f->blk[j];
            f->pv[f->m][0] = (unsigned char)f->blk[first / 30];
            f->pv[f->m][1] = (unsigned char)f->blk[first % 30];
            ++f->m;
        }
        f->nfix[c] = 0.0;
        if (first < 0) { /* only entries in rows 2, 29 */
            f->dc[c] = 0.0;
            f->winv[c] = 0.0;
            f->nfix[c] = wf > 0.0 ? dc / wf : 0.0;
            continue;
        }
        f->dc[c] = dc;
        f->winv[c] = 1.0 / wb;
        if (D0)
            for (int q = cpose__sdp_class_start[c]; q < cpose__sdp_class_start[c + 1]; ++q) {
                int p = cpose__sdp_class_pair[q], i = p / 30, j = p % 30;
                if (f->blk[i] < 0 || f->blk[j] < 0) continue;
                D0[NB * f->blk[i] + f->blk[j]] = dc / wb; /* least-norm admissible D */
                D0[NB * f->blk[j] + f->blk[i]] = dc / wb;
            }
    }
    return CPOSE_OK;
}

void cpose__sdp_frame_project(const cpose__sdp_frame *f, double D[NBB])
{
    for (int c = 0; c < CPOSE__SDP_NCLASS; ++c) {
        if (f->winv[c] == 0.0) continue;
        double s = 0.0;
        for (int q = f->bstart[c]; q < f->bstart[c + 1]; ++q) {
            int p = f->bidx[q], i = p / NB, j = p % NB;
            s += (i == j) ? D[p] : 2.0 * D[p];
        }
        double mu = (f->dc[c] - s) * f->winv[c];
        for (int q = f->bstart[c]; q < f->bstart[c + 1]; ++q) {
            int p = f->bidx[q], i = p / NB, j = p % NB;
            D[p] += mu;
            if (i != j) D[NB * j + i] += mu;
        }
    }
}

/* In-place Cholesky of the 28 x 28 A + shift I (lower triangle); 0 if not positive definite. */
static int chol28(double A[NBB])
{
    for (int j = 0; j < NB; ++j) {
        double s = A[NB * j + j];
        for (int l = 0; l < j; ++l) s -= A[NB * j + l] * A[NB * j + l];
        if (!(s > 0.0)) return 0;
        s = sqrt(s);
        A[NB * j + j] = s;
        for (int i = j + 1; i < NB; ++i) {
            double x = A[NB * i + j];
            for (int l = 0; l < j; ++l) x -= A[NB * i + l] * A[NB * j + l];
            A[NB * i + j] = x / s;
        }
    }
    return 1;
}

/* F = C + D - tau I, factored (lower) into Lc; 1 if positive definite. */
static int factor(const double C[NBB], const double D[NBB], double tau, double Lc[NBB])
{
    for (int i = 0; i < NBB; ++i) Lc[i] = C[i] + D[i];
    for (int i = 0; i < NB; ++i) Lc[(NB + 1) * i] -= tau;
    return chol28(Lc);
}

static void pack(const double D[NBB], double x[NVB])
{
    int k = 0;
    for (int i = 0; i < NB; ++i) {
        x[k++] = D[(NB + 1) * i];
        for (int j = i + 1; j < NB; ++j) x[k++] = 1.4142135623730951 * D[NB * i + j];
    }
}

static void unpack(const double x[NVB], double D[NBB])
{
    int k = 0;
    for (int i = 0; i < NB; ++i) {
        D[(NB + 1) * i] = x[k++];
        for (int j = i + 1; j < NB; ++j) {
            double g = 0.7071067811865476 * x[k++];
            D[NB * i + j] = g;
            D[NB * j + i] = g;
        }
    }
}

/* Anderson (type II) coefficients: min |f - dF g| by the regularised normal equations; Gm holds the
 * Gram matrix dF dF^T of the m rows (updated one row per iteration by the caller). */
static int anderson_coeffs(double dF[MA][NVB], const double Gm[MA][MA], int m, const double fx[NVB], double g[MA])
{
    double A[MA * MA], b[MA], Lc[MA * MA], tr = 0.0;
    for (int a = 0; a < m; ++a) {
        double s = 0.0;
        for (int k = 0; k < NVB; ++k) s += dF[a][k] * fx[k];
        b[a] = s;
        for (int c = 0; c <= a; ++c) {
            A[MA * a + c] = Gm[a][c];
            A[MA * c + a] = Gm[a][c];
        }
        tr += A[(MA + 1) * a];
    }
    if (!(tr > 0.0)) return 0;
    for (int a = 0; a < m; ++a) A[(MA + 1) * a] += 1e-12 * tr;
    for (int i = 0; i < m; ++i)
        for (int j = 0; j <= i; ++j) {
            double s = A[MA * i + j];
            for (int k = 0; k < j; ++k) s -= Lc[MA * i + k] * Lc[MA * j + k];
            if (i == j) {
                if (!(s > 0.0)) return 0;
                Lc[(MA + 1) * i] = sqrt(s);
            } else {
                Lc[MA * i + j] = s / Lc[(MA + 1) * j];
            }
        }
    for (int i = 0; i < m; ++i) {
        double s = b[i];
        for (int k = 0; k < i; ++k) s -= Lc[MA * i + k] * g[k];
        g[i] = s / Lc[(MA + 1) * i];
    }
    for (int i = m - 1; i >= 0; --i) {
        double s = g[i];
        for (int k = i + 1; k < m; ++k) s -= Lc[MA * k + i] * g[k];
        g[i] = s / Lc[(MA + 1) * i];
    }
    return 1;
}

int cpose__sdp_frame_ap(const cpose__sdp_frame *f, double delta, int max_it, double D[NBB], int *iters)
{
    double W[NBB], w[NB], V[NBB], Dn[NBB], Lc[NBB];
    double x[NVB], fx[NVB], xprev[NVB], fprev[NVB], dX[MA][NVB], dF[MA][NVB], gam[MA], Gm[MA][MA];
    int hist = 0, head = 0, have_prev = 0;
    double best_f = HUGE_VAL;
    *iters = 0;
    if (max_it < 1) max_it = 1;
    for (int it = 0; it < max_it; ++it) {
        /* Pi_K: raise the eigenvalues of W = C + D below delta to delta; Dn = Pi_K(W) - C formed as
         * D + correction (C is ~1e8, D ~1e2: no cancellation) */
        for (int i = 0; i < NBB; ++i) W[i] = f->C[i] + D[i];
        int nlow = 0;
        int st = f->be->eig_below(W, NB, delta, w, V, &nlow);
        if (st < 0) return st;
        for (int i = 0; i < NBB; ++i) Dn[i] = D[i];
        for (int c = 0; c < nlow; ++c) {
            double dl = delta - w[c];
            for (int a = 0; a < NB; ++a) {
                double va = dl * V[NB * a + c];
                for (int b = 0; b < NB; ++b) Dn[NB * a + b] += va * V[NB * b + c];
            }
        }
        cpose__sdp_frame_project(f, Dn); /* Pi_A(Pi_K(D)) */
        *iters = it + 1;
        if (nlow == 0 || factor(f->C, Dn, 1e-2 * delta, Lc)) {
            for (int i = 0; i < NBB; ++i) D[i] = Dn[i];
            return 1;
        }
        /* Anderson mixing on the fixed-point map D -> Pi_A(Pi_K(D)) */
        pack(D, x);
        pack(Dn, fx);
        double fn = 0.0;
        for (int k = 0; k < NVB; ++k) {
            fx[k] -= x[k];
            fn += fx[k] * fx[k];
        }
        if (fn > 100.0 * best_f) { hist = 0; head = 0; have_prev = 0; } /* restart on divergence */
        if (fn < best_f) best_f = fn;
        if (have_prev) {
            for (int k = 0; k < NVB; ++k) {
                dX[head][k] = x[k] - xprev[k];
                dF[head][k] = fx[k] - fprev[k];
            }
            if (hist < MA) ++hist; /* rows 0 .. hist-1 are filled (head restarts at 0 with hist) */
            for (int c = 0; c < hist; ++c) {
                double u = 0.0;
                for (int k = 0; k < NVB; ++k) u += dF[head][k] * dF[c][k];
                Gm[head][c] = u;
                Gm[c][head] = u;
            }
            head = (head + 1) % MA;
        }
        for (int k = 0; k < NVB; ++k) { xprev[k] = x[k]; fprev[k] = fx[k]; }
        have_prev = 1;
        if (hist > 0 && anderson_coeffs(dF, (const double (*)[MA])Gm, hist, fx, gam)) {
            for (int k = 0; k < NVB; ++k) {
                double s = x[k] + fx[k];
                for (int a = 0; a < hist; ++a) s -= gam[a] * (dX[a][k] + dF[a][k]);
                x[k] = s;
            }
            unpack(x, D);
            cpose__sdp_frame_project(f, D);
        } else {
            for (int i = 0; i < NBB; ++i) D[i] = Dn[i];
        }
    }
    return 0;
}

/* Inverse of an SPD 28 x 28 from its Cholesky factor (lower, in Lc): X = L^-T L^-1. */
static void chol_inverse(const double Lc[NBB], double X[NBB])
{
    double Li[NBB];
    for (int i = 0; i < NBB; ++i) Li[i] = 0.0;
    for (int j = 0; j < NB; ++j) {
        Li[NB * j + j] = 1.0 / Lc[NB * j + j];
        for (int i = j + 1; i < NB; ++i) {
            double s = 0.0;
            for (int l = j; l < i; ++l) s += Lc[NB * i + l] * Li[NB * l + j];
            Li[NB * i + j] = -s / Lc[NB * i + i];
        }
    }
    for (int i = 0; i < NB; ++i)
        for (int j = 0; j <= i; ++j) {
            double s = 0.0;
            for (int l = i; l < NB; ++l) s += Li[NB * l + i] * Li[NB * l + j];
            X[NB * i + j] = s;
            X[NB * j + i] = s;
        }
}

/* Column-packed lower storage: column j holds rows j..n-1 from offset cs(j) = j n - j (j - 1) / 2. */
static int cs(int j, int n) { return j * n - j * (j - 1) / 2; }

/* Right-looking Cholesky (contiguous axpy updates) and solve H x = b in place; 0 if not PD. */
static int packed_chol_solve(double *H, int n, double *b)
{
    for (int j = 0; j < n; ++j) {
        double *cj = H + cs(j, n);
        if (!(cj[0] > 0.0)) return 0;
        const double dj = sqrt(cj[0]), inv = 1.0 / dj;
        cj[0] = dj;
        for (int i = 1; i < n - j; ++i) cj[i] *= inv;
        for (int k = j + 1; k < n; ++k) {
            double *ck = H + cs(k, n);
            const double fk = cj[k - j];
            const double *src = cj + (k - j);
            const int len = n - k;
            for (int i = 0; i < len; ++i) ck[i] -= fk * src[i];
        }
    }
    for (int j = 0; j < n; ++j) { /* L z = b */
        const double *cj = H + cs(j, n);
        b[j] /= cj[0];
        const double bj = b[j];
        for (int i = 1; i < n - j; ++i) b[j + i] -= cj[i] * bj;
    }
    for (int j = n - 1; j >= 0; --j) { /* L^T x = z */
        const double *cj = H + cs(j, n);
        double s = b[j];
        for (int i = 1; i < n - j; ++i) s -= cj[i] * b[j + i];
        b[j] = s / cj[0];
    }
    return 1;
}

static double log_det(const double Lc[NBB])
{
    double s = 0.0;
    for (int i = 0; i < NB; ++i) s += log(Lc[(NB + 1) * i]);
    return 2.0 * s;
}

/* D += s * sum_k dz_k (M_u - M_v). */
static void add_dirs(const cpose__sdp_frame *f, double D[NBB], const double *dz, double s)
{
    for (int k = 0; k < f->m; ++k) {
        double a = s * dz[k];
        int i = f->pu[k][0], j = f->pu[k][1];
        if (i == j) D[NB * i + i] += a;
        else { D[NB * i + j] += 0.5 * a; D[NB * j + i] += 0.5 * a; }
        i = f->pv[k][0];
        j = f->pv[k][1];
        if (i == j) D[NB * i + i] -= a;
        else { D[NB * i + j] -= 0.5 * a; D[NB * j + i] -= 0.5 * a; }
    }
}

int cpose__sdp_frame_newton(const cpose__sdp_frame *f, double margin, int max_it, double D[NBB], int *iters)
{
    const int m = f->m, n = m + 1;
    double Lc[NBB], X[NBB], X2[NBB], w[NB], Dn[NBB];
    double Hp[(MMAX + 1) * (MMAX + 2) / 2], g[MMAX + 1], dz[MMAX + 1];
    *iters = 0;
    for (int i = 0; i < NBB; ++i) Lc[i] = f->C[i] + D[i];
    int st = f->be->sym_eig(Lc, NB, w, NULL);
    if (st < 0) return st;
    /* start: tau below lambda_min by max(1, |lambda_min|), kappa so that the start is near-central */
    const double scale = fmax(1.0, fabs(w[0]));
    double tau = w[0] - scale, kappa = NB / scale;
    if (!factor(f->C, D, tau, Lc)) return 0;
    double fval = -kappa * tau - log_det(Lc);
    int it = 0;
    while (it < max_it) {
        if (tau > margin) { *iters = it; return 1; }
        ++it;
        chol_inverse(Lc, X);
        for (int i = 0; i < NB; ++i)
            for (int j = 0; j <= i; ++j) {
                double s = 0.0;
                for (int l = 0; l < NB; ++l) s += X[NB * i + l] * X[NB * l + j];
                X2[NB * i + j] = s;
                X2[NB * j + i] = s;
            }
        /* gradient of -kappa tau - log det F: -tr(X E_k) for beta_k, tr(X) - kappa for tau */
        double trX = 0.0, trX2 = 0.0;
        for (int i = 0; i < NB; ++i) trX += X[(NB + 1) * i];
        for (int i = 0; i < NBB; ++i) trX2 += X[i] * X[i];
        for (int k = 0; k < m; ++k) g[k] = -(X[NB * f->pu[k][0] + f->pu[k][1]] - X[NB * f->pv[k][0] + f->pv[k][1]]);
        g[m] = trX - kappa;
        /* Hessian tr(X F_a X F_b), column-packed lower: for M_a, M_b with a = (i, j), b = (k, l):
         * (X_ik X_jl + X_il X_jk) / 2; the tau column is -tr(X E_k X) and tr(X^2). */
        for (int l = 0; l < m; ++l) {
            const int c0 = f->pu[l][0], c1 = f->pu[l][1], d0 = f->pv[l][0], d1 = f->pv[l][1];
            const double *xc0 = X + NB * c0, *xc1 = X + NB * c1, *xd0 = X + NB * d0, *xd1 = X + NB * d1;
            double *col = Hp + cs(l, n) - l;
            for (int k = l; k < m; ++k) {
                const int a0 = f->pu[k][0], a1 = f->pu[k][1], b0 = f->pv[k][0], b1 = f->pv[k][1];
                double huu = xc0[a0] * xc1[a1] + xc0[a1] * xc1[a0];
                double huv = xc0[b0] * xc1[b1] + xc0[b1] * xc1[b0];
                double hvu = xd0[a0] * xd1[a1] + xd0[a1] * xd1[a0];
                double hvv = xd0[b0] * xd1[b1] + xd0[b1] * xd1[b0];
                col[k] = 0.5 * (huu - huv - hvu + hvv);
            }
            col[m] = -(X2[NB * c0 + c1] - X2[NB * d0 + d1]);
        }
        Hp[cs(m, n)] = trX2;
        /* tiny ridge: the Schur matrix is positive definite in exact arithmetic */
        double dmax = 0.0;
        for (int k = 0; k < n; ++k) dmax = fmax(dmax, Hp[cs(k, n)]);
        for (int k = 0; k < n; ++k) Hp[cs(k, n)] += 1e-13 * dmax;
        for (int k = 0; k < n; ++k) dz[k] = -g[k];
        if (!packed_chol_solve(Hp, n, dz)) break;
        double lam2 = 0.0;
        for (int k = 0; k < n; ++k) lam2 -= g[k] * dz[k];
        if (!(lam2 >= 0.0) || !isfinite(lam2)) break;
        /* damped Newton step (self-concordant barrier: 1 / (1 + lambda) keeps F > 0), backtracking */
        double lam = sqrt(lam2), s = lam > 0.25 ? 1.0 / (1.0 + lam) : 1.0, fn = fval;
        int accepted = 0;
        for (int bt = 0; bt < 40; ++bt, s *= 0.5) {
            for (int i = 0; i < NBB; ++i) Dn[i] = D[i];
            add_dirs(f, Dn, dz, s);
            double tn = tau + s * dz[m];
            if (!factor(f->C, Dn, tn, Lc)) continue;
            fn = -kappa * tn - log_det(Lc);
            if (fn <= fval - 0.25 * s * lam2 + 1e-12 * fabs(fval)) {
                for (int i = 0; i < NBB; ++i) D[i] = Dn[i];
                tau = tn;
                accepted = 1;
                break;
            }
        }
        if (!accepted) { /* at the numerical floor of this centring: tighten or stop */
            factor(f->C, D, tau, Lc);
            if (lam2 >= 1e-6) break;
        } else {
            fval = fn;
        }
        if (lam2 < 1e-2) {
            /* (near-)central for this kappa: max tau <= tau + nu / kappa (nu = 28, the barrier
             * parameter of log det on 28 x 28; factor 2 for the inexact centring). Below zero: no
             * dual point at this eta* (a local minimum, or a relaxation gap). Else tighten. */
            if (tau > margin) break;
            if (tau + 2.0 * NB / kappa < 0.0) break;
            kappa *= 10.0;
            fval = -kappa * tau - log_det(Lc);
        }
    }
    *iters = it;
    return tau > margin;
}

int cpose__sdp_frame_certificate(const cpose__sdp_frame *f, const double D[NBB], double Q[900],
                                 cpose__sdp_cert *cert)
{
    /* Q' = G' - B0': D on the block, nfix - B0' on rows 2, 29; then Q = T^-T Q' T^-1. */
    double Qc[900], G[900];
    for (int i = 0; i < 30; ++i)
        for (int j = 0; j < 30; ++j) {
            int bi = f->blk[i], bj = f->blk[j];
            Qc[30 * i + j] = (bi >= 0 && bj >= 0) ? D[NB * bi + bj]
                                                  : f->nfix[cpose__sdp_class_of[i][j]] - f->Bc[30 * i + j];
        }
    congruence(f->Ti, Qc, Q);
    for (int i = 0; i < 900; ++i) G[i] = f->B0[i] + Q[i];
    double w[30];
    int st = f->be->sym_eig(G, 30, w, NULL);
    if (st < 0) return st;
    cert->lambda_min = w[0];
    cert->residual = cpose__sdp_zero_residual(Q);
    return CPOSE_OK;
}
