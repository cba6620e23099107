/* Local refinement of (R, t) for the certificate: the dual point searched by the fast path must
 * annihilate y(R*, t*) exactly, so the local optimum is polished to the rounding floor (the
 * certificate otherwise plateaus at gaps ~5e-6). Uses the retraction and Jacobian of src/relpose. */
#include <float.h>
#include <math.h>

#include "relpose/relpose_internal.h"
#include "sdp/sdp_internal.h"

/* r = Rd e, J = Rd De (9 x 5), returns eta = |r|^2. */
static double residual(const double Rd[81], const double R[9], const double t[3], double r[9], double J[45])
{
    double E[9], De[45];
    cpose__essential_from_pose(R, t, E);
    double eta = 0.0;
    for (int i = 0; i < 9; ++i) {
        double s = 0.0;
        for (int c = i; c < 9; ++c) s += Rd[9 * i + c] * E[c];
        r[i] = s;
        eta += s * s;
    }
    if (J) {
        cpose__relpose_jacobian(R, t, De, NULL);
        for (int i = 0; i < 9; ++i)
            for (int a = 0; a < 5; ++a) {
                double s = 0.0;
                for (int c = i; c < 9; ++c) s += Rd[9 * i + c] * De[5 * c + a];
                J[5 * i + a] = s;
            }
    }
    return eta;
}

/* Solve (J^T J + mu diag) x = -J^T r by Cholesky; 0 if not positive definite. */
static int normal_step(const double J[45], const double r[9], double mu, double x[5])
{
    double A[25], b[5], Lc[25];
    for (int a = 0; a < 5; ++a) {
        double s = 0.0;
        for (int m = 0; m < 9; ++m) s += J[5 * m + a] * r[m];
        b[a] = -s;
        for (int c = 0; c <= a; ++c) {
            double u = 0.0;
            for (int m = 0; m < 9; ++m) u += J[5 * m + a] * J[5 * m + c];
            A[5 * a + c] = u;
            A[5 * c + a] = u;
        }
    }
    for (int a = 0; a < 5; ++a) A[6 * a] *= 1.0 + mu;
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j <= i; ++j) {
            double s = A[5 * i + j];
            for (int k = 0; k < j; ++k) s -= Lc[5 * i + k] * Lc[5 * j + k];
            if (i == j) {
                if (!(s > 0.0)) return 0;
                Lc[6 * i] = sqrt(s);
            } else {
                Lc[5 * i + j] = s / Lc[6 * j];
            }
        }
    for (int i = 0; i < 5; ++i) {
        double s = b[i];
        for (int k = 0; k < i; ++k) s -= Lc[5 * i + k] * x[k];
        x[i] = s / Lc[6 * i];
    }
    for (int i = 4; i >= 0; --i) {
        double s = x[i];
        for (int k = i + 1; k < 5; ++k) s -= Lc[5 * k + i] * x[k];
        x[i] = s / Lc[6 * i];
    }
    return 1;
}

int cpose__sdp_polish(const double Rd[81], double R[9], double t[3], int max_it, double *eta)
{
    /* Near the minimum eta itself is at its rounding floor (relative ~1e-8 here) long before the
     * point is: accept Gauss-Newton steps while they shrink (the step is computed from the residual
     * r = Rd e and J, whose rounding is relative to |r|, not to eta), stop at ~eps. */
    double r[9], J[45], x[5], Rn[9], tn[3], rn[9], Jn[45];
    double cur = residual(Rd, R, t, r, J), last_step = HUGE_VAL;
    int it = 0;
    for (; it < max_it; ++it) {
        if (!normal_step(J, r, 0.0, x)) break;
        double step = 0.0;
        for (int a = 0; a < 5; ++a) step += x[a] * x[a];
        step = sqrt(step);
        if (!(step < last_step) && step < 1e-6) break; /* no longer contracting: at the floor */
        cpose__relpose_retract(R, t, x, Rn, tn);
        double e = residual(Rd, Rn, tn, rn, Jn);
        if (!(e <= cur * (1.0 + 1e-6) + 1e-300)) break; /* a genuine increase: keep the current point */
        for (int i = 0; i < 9; ++i) R[i] = Rn[i], r[i] = rn[i];
        for (int i = 0; i < 3; ++i) t[i] = tn[i];
        for (int i = 0; i < 45; ++i) J[i] = Jn[i];
        cur = e;
        last_step = step;
        if (step < 2.0 * DBL_EPSILON) { ++it; break; }
    }
    *eta = cur;
    return it;
}

int cpose__sdp_descend(const double Rd[81], double R[9], double t[3], int max_it, double *eta)
{
    double r[9], J[45], x[5], Rn[9], tn[3], rn[9], Jn[45];
    double best = residual(Rd, R, t, r, J), mu = 1e-3;
    int it = 0;
    for (; it < max_it; ++it) {
        if (!normal_step(J, r, mu, x)) { mu *= 10.0; continue; }
        cpose__relpose_retract(R, t, x, Rn, tn);
        double e = residual(Rd, Rn, tn, rn, Jn);
        if (e < best) {
            double rel = (best - e) / best;
            for (int i = 0; i < 9; ++i) R[i] = Rn[i], r[i] = rn[i];
            for (int i = 0; i < 3; ++i) t[i] = tn[i];
            for (int i = 0; i < 45; ++i) J[i] = Jn[i];
            best = e;
            mu = fmax(mu * 0.1, 1e-12);
            if (rel < 1e-10) break;
        } else {
            mu *= 10.0;
            if (mu > 1e8) break;
        }
    }
    *eta = best;
    return it;
}
