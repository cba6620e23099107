/* Fast structure-aware dual certificate for the LMI of eq. 34.
 *
 * If (R*, t*) is the global minimiser with value eta*, and the relaxation is tight, some
 * G = P / eta* - S + Q(alpha) is PSD; then y1 = y(R*, t*) and y2 = y(twisted pair) satisfy
 * y^T G y = 0, so G = U W U^T with U (30 x 28) an orthonormal basis of span{y1, y2}^perp and
 * W >= 0. We search G in the intersection of
 *   K = {U W U^T : W >= delta I}   (projection: clamp the eigenvalues of U^T G U, one 28 x 28
 *                                   symmetric eigendecomposition)
 *   A = {P / eta* - S + Q(alpha)}  (projection: add a constant on each of the 210 monomial classes)
 * by alternating projections accelerated with Anderson mixing (type II, memory M). The iterate is
 * kept in A; the answer is certified when lambda_min(G) >= -tol.
 * Vectors are the 465 upper-triangle entries scaled by sqrt(w) (w = 2 off the diagonal), so the
 * Euclidean inner product is the Frobenius one. */
#include <math.h>

#include <cpose/linalg.h>

#include "sdp/sdp_internal.h"

enum { NV = 465, M = 5, NU = 28 };
static const double kDelta = 1e-4;   /* margin of W; units of S (the scaled problem has min 1) */
static const double kDeltaDR = 1e-4; /* Douglas-Rachford (1e-3, 1e-6 tried: no better) */

static void pack(const double G[900], double v[NV])
{
    int k = 0;
    for (int i = 0; i < 30; ++i) {
        v[k++] = G[31 * i];
        for (int j = i + 1; j < 30; ++j) v[k++] = 1.4142135623730951 * G[30 * i + j];
    }
}

static void unpack(const double v[NV], double G[900])
{
    int k = 0;
    for (int i = 0; i < 30; ++i) {
        G[31 * i] = v[k++];
        for (int j = i + 1; j < 30; ++j) {
            double g = 0.7071067811865476 * v[k++];
            G[30 * i + j] = g;
            G[30 * j + i] = g;
        }
    }
}

/* Two Householder reflections H_h = I - beta_h v_h v_h^T with Q = H0 H1 orthogonal and the first two
 * columns of Q spanning {y1, y2}; U = columns 2..29 of Q. */
typedef struct {
    double v[2][30], beta[2];
} hh_pair;

/* Returns 0 when y1, y2 are (numerically) dependent. */
static int complement_basis(const double y1[30], const double y2[30], hh_pair *h)
{
    double u[2][30], n1 = 0.0;
    for (int i = 0; i < 30; ++i) n1 += y1[i] * y1[i];
    n1 = sqrt(n1);
    if (!(n1 > 0.0)) return 0;
    for (int i = 0; i < 30; ++i) u[0][i] = y1[i] / n1;
    double d = 0.0, n2 = 0.0;
    for (int i = 0; i < 30; ++i) d += u[0][i] * y2[i];
    for (int i = 0; i < 30; ++i) u[1][i] = y2[i] - d * u[0][i];
    for (int i = 0; i < 30; ++i) n2 += u[1][i] * u[1][i];
    n2 = sqrt(n2);
    if (!(n2 > 1e-8 * n1)) return 0;
    for (int i = 0; i < 30; ++i) u[1][i] /= n2;
    /* H0 maps u0 to -+e0; H1 (acting on indices >= 1) maps H0 u1 to -+e1. */
    for (int k = 0; k < 2; ++k) {
        double x[30];
        for (int i = 0; i < 30; ++i) x[i] = u[k][i];
        if (k == 1) {
            double s = 0.0;
            for (int i = 0; i < 30; ++i) s += h->v[0][i] * x[i];
            for (int i = 0; i < 30; ++i) x[i] -= h->beta[0] * s * h->v[0][i];
        }
        double nx = 0.0;
        for (int i = k; i < 30; ++i) nx += x[i] * x[i];
        nx = sqrt(nx);
        for (int i = 0; i < 30; ++i) h->v[k][i] = (i < k) ? 0.0 : x[i];
        h->v[k][k] += (x[k] >= 0.0) ? nx : -nx;
        double vv = 0.0;
        for (int i = 0; i < 30; ++i) vv += h->v[k][i] * h->v[k][i];
        h->beta[k] = 2.0 / vv;
    }
    return 1;
}

/* A <- H A H for symmetric A and H = I - beta v v^T (rank-2 update, O(n^2)). */
static void reflect2(double A[900], const double v[30], double beta)
{
    double p[30], K = 0.0;
    for (int i = 0; i < 30; ++i) {
        double s = 0.0;
        for (int j = 0; j < 30; ++j) s += A[30 * i + j] * v[j];
        p[i] = beta * s;
        K += v[i] * p[i];
    }
    K *= 0.5 * beta;
    for (int i = 0; i < 30; ++i) p[i] -= K * v[i];
    for (int i = 0; i < 30; ++i)
        for (int j = 0; j < 30; ++j) A[30 * i + j] -= v[i] * p[j] + p[i] * v[j];
}

/* Y = U max(U^T G U, delta) U^T: W = (Q^T G Q)[2:, 2:], one 28 x 28 eigendecomposition, eigenvalues
 * below delta raised to delta (a low-rank correction), back-transformed by the reflections. */
static int project_cone(const hh_pair *h, const double G[900], double delta, double Y[900])
{
    double A[900], W[NU * NU], w[NU], V[NU * NU];
    for (int i = 0; i < 900; ++i) A[i] = G[i];
    reflect2(A, h->v[0], h->beta[0]);
    reflect2(A, h->v[1], h->beta[1]);
    for (int a = 0; a < NU; ++a)
        for (int b = 0; b < NU; ++b) W[NU * a + b] = A[30 * (a + 2) + b + 2];
    int st = cpose_sym_eig(W, NU, w, V);
    if (st < 0) return st;
    for (int i = 0; i < 900; ++i) Y[i] = 0.0;
    for (int a = 0; a < NU; ++a)
        for (int b = 0; b < NU; ++b) Y[30 * (a + 2) + b + 2] = W[NU * a + b];
    for (int c = 0; c < NU && w[c] < delta; ++c) { /* ascending: the clipped ones come first */
        double d = delta - w[c];
        for (int a = 0; a < NU; ++a) {
            double va = d * V[NU * a + c];
            for (int b = 0; b < NU; ++b) Y[30 * (a + 2) + b + 2] += va * V[NU * b + c];
        }
    }
    reflect2(Y, h->v[1], h->beta[1]);
    reflect2(Y, h->v[0], h->beta[0]);
    return CPOSE_OK;
}

/* Solve the small least-squares problem min |f - dF g| through the (regularised) normal equations. */
static int anderson_coeffs(double dF[M][NV], int m, const double f[NV], double g[M])
{
    double A[M * M], b[M], Lc[M * M];
    double tr = 0.0;
    for (int a = 0; a < m; ++a) {
        double s = 0.0;
        for (int k = 0; k < NV; ++k) s += dF[a][k] * f[k];
        b[a] = s;
        for (int c = 0; c <= a; ++c) {
            double u = 0.0;
            for (int k = 0; k < NV; ++k) u += dF[a][k] * dF[c][k];
            A[M * a + c] = u;
            A[M * c + a] = u;
        }
        tr += A[(M + 1) * a];
    }
    if (!(tr > 0.0)) return 0;
    for (int a = 0; a < m; ++a) A[(M + 1) * a] += 1e-12 * tr;
    for (int i = 0; i < m; ++i)
        for (int j = 0; j <= i; ++j) {
            double s = A[M * i + j];
            for (int k = 0; k < j; ++k) s -= Lc[M * i + k] * Lc[M * j + k];
            if (i == j) {
                if (!(s > 0.0)) return 0;
                Lc[(M + 1) * i] = sqrt(s);
            } else {
                Lc[M * i + j] = s / Lc[(M + 1) * j];
            }
        }
    for (int i = 0; i < m; ++i) {
        double s = b[i];
        for (int k = 0; k < i; ++k) s -= Lc[M * i + k] * g[k];
        g[i] = s / Lc[(M + 1) * i];
    }
    for (int i = m - 1; i >= 0; --i) {
        double s = g[i];
        for (int k = i + 1; k < m; ++k) s -= Lc[M * k + i] * g[k];
        g[i] = s / Lc[(M + 1) * i];
    }
    return 1;
}

/* Douglas-Rachford (douglas_rachford != 0): x <- x + Pi_A(2 Pi_K(x) - x) - Pi_K(x), the certificate
 * candidate being Pi_A(Pi_K(x)); slower on easy instances, much faster where alternating projections
 * stall (small N). Both are Anderson-accelerated. */

/* Sum over classes of |class sum of Q| (the amount by which Q misses the zero-polynomial space). */
static double zero_residual(const double Q[900])
{
    double s = 0.0;
    for (int c = 0; c < 210; ++c) {
        double d = 0.0;
        for (int k = cpose__sdp_class_start[c]; k < cpose__sdp_class_start[c + 1]; ++k) {
            int p = cpose__sdp_class_pair[k];
            d += (p / 30 == p % 30) ? Q[p] : 2.0 * Q[p];
        }
        s += fabs(d);
    }
    return s;
}

int cpose__sdp_fast_cert(const double P[900], const double y1[30], const double y2[30], double eta,
                         double tol, int max_it, int douglas_rachford, double Qout[900], cpose__sdp_cert *cert)
{
    /* The state is Q (entries O(1e2)), not G = B0 + Q (entries up to lambda_max(P) / eta ~ 1e8), so
     * the zero-polynomial conditions on Q hold to ~eps |Q| rather than ~eps |G|. */
    static const double zero[210] = {0.0};
    cert->lambda_min = -HUGE_VAL;
    cert->residual = HUGE_VAL;
    cert->iterations = 0;
    if (!(eta > 0.0) || !isfinite(eta)) return CPOSE_ERR_DEGENERATE;
    if (max_it < 1) max_it = 1;
    double B0[900], G[900], Y[900], Q[900], Qn[900], Td[900];
    hh_pair U;
    if (!complement_basis(y1, y2, &U)) return CPOSE_ERR_DEGENERATE;
    for (int i = 0; i < 900; ++i) B0[i] = P[i] / eta;
    for (int i = 0; i < 30; ++i) B0[31 * i] -= cpose__sdp_S_diag[i];
    for (int i = 0; i < 900; ++i) Q[i] = 0.0;

    double x[NV], fx[NV], xprev[NV], fprev[NV], dX[M][NV], dF[M][NV], gam[M];
    int hist = 0, head = 0, have_prev = 0;
    double best_f = HUGE_VAL;
    for (int it = 0; it < max_it; ++it) {
        for (int i = 0; i < 900; ++i) G[i] = B0[i] + Q[i];
        int st = project_cone(&U, G, douglas_rachford ? kDeltaDR : kDelta, Y);
        if (st < 0) return st;
        for (int i = 0; i < 900; ++i) Qn[i] = Y[i] - B0[i];                 /* Pi_K(x) - B0 */
        if (douglas_rachford)
            for (int i = 0; i < 900; ++i) Td[i] = 2.0 * Qn[i] - Q[i];          /* reflection */
        cpose__sdp_project_gram(Qn, zero);                                     /* Pi_A(Pi_K(x)) */
        for (int i = 0; i < 900; ++i) G[i] = B0[i] + Qn[i];
        cert->iterations = it + 1;
        if (cpose__sdp_chol_ok(G, 0.25 * tol)) {
            double lm;
            st = cpose__sdp_lambda_min(G, &lm);
            if (st < 0) return st;
            if (lm >= -0.5 * tol) {
                for (int i = 0; i < 900; ++i) Qout[i] = Qn[i];
                cert->lambda_min = lm;
                cert->residual = zero_residual(Qn);
                return CPOSE_OK;
            }
        }
        if (douglas_rachford) { /* T(x) = x + Pi_A(2 Pi_K(x) - x) - Pi_K(x) */
            cpose__sdp_project_gram(Td, zero);
            for (int i = 0; i < 900; ++i) Td[i] += Q[i] - (Y[i] - B0[i]);
        } else {
            for (int i = 0; i < 900; ++i) Td[i] = Qn[i];
        }
        /* Anderson mixing on the fixed-point map Q -> Pi_0(Pi_K(B0 + Q) - B0). */
        pack(Q, x);
        pack(Td, fx);
        double fn = 0.0;
        for (int k = 0; k < NV; ++k) {
            fx[k] -= x[k];
            fn += fx[k] * fx[k];
        }
        if (fn > 100.0 * best_f) { hist = 0; have_prev = 0; } /* restart on divergence */
        if (fn < best_f) best_f = fn;
        if (have_prev) {
            for (int k = 0; k < NV; ++k) {
                dX[head][k] = x[k] - xprev[k];
                dF[head][k] = fx[k] - fprev[k];
            }
            head = (head + 1) % M;
            if (hist < M) ++hist;
        }
        for (int k = 0; k < NV; ++k) { xprev[k] = x[k]; fprev[k] = fx[k]; }
        have_prev = 1;
        if (hist > 0 && anderson_coeffs(dF, hist, fx, gam)) {
            for (int k = 0; k < NV; ++k) {
                double s = x[k] + fx[k];
                for (int a = 0; a < hist; ++a) s -= gam[a] * (dX[a][k] + dF[a][k]);
                x[k] = s;
            }
            unpack(x, Q);
            if (!douglas_rachford) cpose__sdp_project_gram(Q, zero);
        } else {
            for (int i = 0; i < 900; ++i) Q[i] = Td[i];
        }
    }
    /* Not certified: report the last point. */
    for (int i = 0; i < 900; ++i) { Qout[i] = Qn[i]; G[i] = B0[i] + Qn[i]; }
    double lm;
    int st = cpose__sdp_lambda_min(G, &lm);
    if (st < 0) return st;
    cert->lambda_min = lm;
    cert->residual = zero_residual(Qn);
    return CPOSE_OK;
}
