/* Full first-order SDP: ADMM on the moment problem (the dual of eq. 34 in the basis y)
 *     minimise <P~, X>  s.t.  X >= 0,  X constant on each monomial class,  <S, X> = 1,
 * with P~ = P / scale. Splitting X (affine) = Y (PSD cone):
 *     X <- Pi_aff(Y - (P~ + Lam) / rho),  Y <- Pi_psd(X + Lam / rho),  Lam <- Lam + rho (X - Y),
 * the PSD projection by the symmetric eigen kernel of src/linalg (n = 30), rho adapted by residual
 * balancing, warm-started from the caller's X. First-order methods converge slowly here (min eta is
 * ~1e-8 of lambda_max(P)); the result is used to locate the global basin, then polished and
 * certified by the same rigorous certificate as the fast path. */
#include <math.h>

#include <cpose/linalg.h>

#include "sdp/sdp_internal.h"

static void project_affine(double X[900], const double SM[900], double smn)
{
    cpose__sdp_project_moment(X);
    double sx = 0.0;
    for (int i = 0; i < 30; ++i) sx += cpose__sdp_S_diag[i] * X[31 * i];
    double mu = (1.0 - sx) / smn;
    for (int i = 0; i < 900; ++i) X[i] += mu * SM[i];
}

static int project_psd(const cpose__sdp_backend *be, const double A[900], double Y[900])
{
    double w[30], V[900];
    int st = be->sym_eig(A, 30, w, V);
    if (st < 0) return st;
    for (int i = 0; i < 900; ++i) Y[i] = 0.0;
    for (int c = 0; c < 30; ++c) {
        if (w[c] <= 0.0) continue;
        for (int i = 0; i < 30; ++i) {
            double vi = w[c] * V[30 * i + c];
            for (int j = 0; j <= i; ++j) Y[30 * i + j] += vi * V[30 * j + c];
        }
    }
    for (int i = 0; i < 30; ++i)
        for (int j = 0; j < i; ++j) Y[30 * j + i] = Y[30 * i + j];
    return CPOSE_OK;
}

int cpose__sdp_admm(const double P[900], double scale, int max_it, double tol, const cpose__sdp_backend *be,
                    double X[900], double Zs[900], double res[2])
{
    double SM[900], Y[900], Lam[900], T[900], Yo[900];
    /* S restricted to the moment-consistent subspace, for the constraint <S, X> = 1. */
    for (int i = 0; i < 900; ++i) SM[i] = 0.0;
    for (int i = 0; i < 30; ++i) SM[31 * i] = cpose__sdp_S_diag[i];
    cpose__sdp_project_moment(SM);
    double smn = 0.0;
    for (int i = 0; i < 30; ++i) smn += cpose__sdp_S_diag[i] * SM[31 * i];
    for (int i = 0; i < 900; ++i) { Y[i] = X[i]; Lam[i] = 0.0; }
    double rho = 1.0, r = HUGE_VAL, s = HUGE_VAL;
    int it = 0;
    for (; it < max_it; ++it) {
        for (int i = 0; i < 900; ++i) X[i] = Y[i] - (P[i] / scale + Lam[i]) / rho;
        project_affine(X, SM, smn);
        for (int i = 0; i < 900; ++i) { Yo[i] = Y[i]; T[i] = X[i] + Lam[i] / rho; }
        int st = project_psd(be, T, Y);
        if (st < 0) return st;
        double rr = 0.0, ss = 0.0, nx = 0.0;
        for (int i = 0; i < 900; ++i) {
            double d = X[i] - Y[i];
            Lam[i] += rho * d;
            rr += d * d;
            ss += (Y[i] - Yo[i]) * (Y[i] - Yo[i]);
            nx += Y[i] * Y[i];
        }
        r = sqrt(rr / (nx > 0.0 ? nx : 1.0));
        s = rho * sqrt(ss / (nx > 0.0 ? nx : 1.0));
        if (r < tol && s < tol) { ++it; break; }
        if (it % 10 == 9) {
            if (r > 10.0 * s) rho *= 2.0;
            else if (s > 10.0 * r) rho *= 0.5;
        }
    }
    for (int i = 0; i < 900; ++i) { X[i] = Y[i]; Zs[i] = -Lam[i]; }
    res[0] = r;
    res[1] = s;
    return it;
}
