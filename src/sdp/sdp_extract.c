/* Extraction of the estimate from a moment matrix X (eq. 35-36 in moment form).
 *
 * At a tight optimum X = (y1 y1^T + y2 y2^T) / 2 has rank 2 (y2: the twisted pair (R_pi R, t), same
 * eta), so the top eigenvector of X mixes two poses and must not be used. Instead:
 *   M_E = L X L^T = e e^T (both poses give E up to sign), rank 1: its top eigenvector is +-vec(E);
 *   T_ab = sum_k S_q[k] X[3k+a][3k+b] = |r|^4 t t^T, rank 1: its top eigenvector is +-t.
 * The four (R, t) of E are resolved by cheirality by the caller. */
#include <math.h>

#include <cpose/linalg.h>

#include "sdp/sdp_internal.h"

int cpose__sdp_extract(const double X[900], double E[9], double t[3], double ratios[2])
{
    for (int i = 0; i < 900; ++i)
        if (!isfinite(X[i])) return CPOSE_ERR_NONFINITE;
    double LX[270], ME[81], w[9], V[81];
    for (int a = 0; a < 9; ++a)
        for (int j = 0; j < 30; ++j) {
            double s = 0.0;
            for (int k = 0; k < 30; ++k) s += cpose__sdp_L[a][k] * X[30 * k + j];
            LX[30 * a + j] = s;
        }
    for (int a = 0; a < 9; ++a)
        for (int b = 0; b <= a; ++b) {
            double s = 0.0;
            for (int k = 0; k < 30; ++k) s += LX[30 * a + k] * cpose__sdp_L[b][k];
            ME[9 * a + b] = s;
            ME[9 * b + a] = s;
        }
    int st = cpose_sym_eig(ME, 9, w, V);
    if (st < 0) return st;
    if (!(w[8] > 0.0)) return CPOSE_ERR_DEGENERATE;
    for (int i = 0; i < 9; ++i) E[i] = V[9 * i + 8];
    double T[9], wt[3], Vt[9];
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
            double s = 0.0;
            for (int k = 0; k < 10; ++k) {
                int p = 3 * k;
                s += cpose__sdp_S_diag[p] * X[30 * (p + a) + p + b];
            }
            T[3 * a + b] = s;
        }
    st = cpose_sym3_eig(T, wt, Vt);
    if (st < 0) return st;
    if (!(wt[2] > 0.0)) return CPOSE_ERR_DEGENERATE;
    for (int i = 0; i < 3; ++i) t[i] = Vt[3 * i + 2];
    if (ratios) {
        ratios[0] = fabs(w[7]) / w[8];
        ratios[1] = fabs(wt[1]) / wt[2];
    }
    return CPOSE_OK;
}
