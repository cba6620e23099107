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
static const double kDelta = 1e-4; /* margin of W; units of S (the scaled problem has min 1) */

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

/* Q (30 x 30 orthogonal, row-major) whose first two columns span {y1, y2}: product of two Householder
 * reflections. Returns 0 when y1, y2 are (numerically) dependent. */
static int complement_basis(const double y1[30], const double y2[30], double Q[900])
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
    for (int i = 0; i < 900; ++i) Q[i] = (i % 31 == 0) ? 1.0 : 0.0;
    double v[2][30], beta[2];
    /* H1 maps u0 to -+e0; H2 (acting on indices >= 1) maps H1 u1 to -+e1. */
    for (int h = 0; h < 2; ++h) {
        double x[30];
        for (int i = 0; i < 30; ++i) x[i] = u[h][i];
        if (h == 1) { /* x = H1 u1 */
            double s = 0.0;
            for (int i = 0; i < 30; ++i) s += v[0][i] * x[i];
            for (int i = 0; i < 30; ++i) x[i] -= beta[0] * s * v[0][i];
        }
        double nx = 0.0;
        for (int i = h; i < 30; ++i) nx += x[i] * x[i];
        nx = sqrt(nx);
        for (int i = 0; i < 30; ++i) v[h][i] = (i < h) ? 0.0 : x[i];
        v[h][h] += (x[h] >= 0.0) ? nx : -nx;
        double vv = 0.0;
        for (int i = 0; i < 30; ++i) vv += v[h][i] * v[h][i];
        beta[h] = 2.0 / vv;
    }
    /* Q = H1 H2: apply H2 then H1 to the identity from the left. */
    for (int h = 1; h >= 0; --h)
        for (int c = 0; c < 30; ++c) {
            double s = 0.0;
            for (int i = 0; i < 30; ++i) s += v[h][i] * Q[30 * i + c];
            s *= beta[h];
            for (int i = 0; i < 30; ++i) Q[30 * i + c] -= s * v[h][i];
        }
    return 1;
}

/* Y = U max(U^T G U, delta) U^T with U = columns 2..29 of Q. */
static int project_cone(const double Q[900], const double G[900], double Y[900])
{
    double T[30 * NU], W[NU * NU], w[NU], V[NU * NU];
    for (int i = 0; i < 30; ++i) /* T = G U */
        for (int c = 0; c < NU; ++c) {
            double s = 0.0;
            for (int k = 0; k < 30; ++k) s += G[30 * i + k] * Q[30 * k + c + 2];
            T[NU * i + c] = s;
        }
    for (int a = 0; a < NU; ++a) /* W = U^T T */
        for (int b = 0; b <= a; ++b) {
            double s = 0.0;
            for (int k = 0; k < 30; ++k) s += Q[30 * k + a + 2] * T[NU * k + b];
            W[NU * a + b] = s;
            W[NU * b + a] = s;
        }
    int st = cpose_sym_eig(W, NU, w, V);
    if (st < 0) return st;
    /* T = U V sqrt(max(w, delta)), Y = T T^T */
    for (int i = 0; i < 30; ++i)
        for (int c = 0; c < NU; ++c) {
            double s = 0.0;
            for (int k = 0; k < NU; ++k) s += Q[30 * i + k + 2] * V[NU * k + c];
            T[NU * i + c] = s * sqrt(w[c] > kDelta ? w[c] : kDelta);
        }
    for (int i = 0; i < 30; ++i)
        for (int j = 0; j <= i; ++j) {
            double s = 0.0;
            for (int c = 0; c < NU; ++c) s += T[NU * i + c] * T[NU * j + c];
            Y[30 * i + j] = s;
            Y[30 * j + i] = s;
        }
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
                         double tol, int max_it, double Qout[900], cpose__sdp_cert *cert)
{
    /* The state is Q (entries O(1e2)), not G = B0 + Q (entries up to lambda_max(P) / eta ~ 1e8), so
     * the zero-polynomial conditions on Q hold to ~eps |Q| rather than ~eps |G|. */
    static const double zero[210] = {0.0};
    cert->lambda_min = -HUGE_VAL;
    cert->residual = HUGE_VAL;
    cert->iterations = 0;
    if (!(eta > 0.0) || !isfinite(eta)) return CPOSE_ERR_DEGENERATE;
    if (max_it < 1) max_it = 1;
    double U[900], B0[900], G[900], Y[900], Q[900], Qn[900];
    if (!complement_basis(y1, y2, U)) return CPOSE_ERR_DEGENERATE;
    for (int i = 0; i < 900; ++i) B0[i] = P[i] / eta;
    for (int i = 0; i < 30; ++i) B0[31 * i] -= cpose__sdp_S_diag[i];
    for (int i = 0; i < 900; ++i) Q[i] = 0.0;

    double x[NV], fx[NV], xprev[NV], fprev[NV], dX[M][NV], dF[M][NV], gam[M];
    int hist = 0, head = 0, have_prev = 0;
    double best_f = HUGE_VAL;
    for (int it = 0; it < max_it; ++it) {
        for (int i = 0; i < 900; ++i) G[i] = B0[i] + Q[i];
        int st = project_cone(U, G, Y);
        if (st < 0) return st;
        for (int i = 0; i < 900; ++i) Qn[i] = Y[i] - B0[i];
        cpose__sdp_project_gram(Qn, zero);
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
        /* Anderson mixing on the fixed-point map Q -> Pi_0(Pi_K(B0 + Q) - B0). */
        pack(Q, x);
        pack(Qn, fx);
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
            cpose__sdp_project_gram(Q, zero);
        } else {
            for (int i = 0; i < 900; ++i) Q[i] = Qn[i];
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
