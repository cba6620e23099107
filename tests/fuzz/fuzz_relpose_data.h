/* Relative-pose instances and result checks shared by fuzz_relpose.c and fuzz_sdp.c. */
#ifndef CPOSE_FUZZ_RELPOSE_DATA_H
#define CPOSE_FUZZ_RELPOSE_DATA_H

#include "fuzz_common.h"

enum { NMAX = 300 };
static double X1[3 * NMAX], X2[3 * NMAX];

typedef struct {
    double R[9], t[3], E[9];
} rtruth;

static inline void skew_mul(const double t[3], const double R[9], double E[9])
{
    for (int j = 0; j < 3; ++j) {
        E[j] = -t[2] * R[3 + j] + t[1] * R[6 + j];
        E[3 + j] = t[2] * R[j] - t[0] * R[6 + j];
        E[6 + j] = -t[1] * R[j] + t[0] * R[3 + j];
    }
}

/* kind: 0 general, 1 planar scene, 2 pure rotation (t = 0), 3 tiny baseline, 4 forward motion */
static inline int make_data(fz_in *in, uint64_t *seed, size_t n, rtruth *T, int *inexact)
{
    *inexact = 0;
    int kind = fz_u8(in) % 5;
    double ang = fz_unif(seed) * 0.8;
    double ax[3] = {fz_normal(seed), fz_normal(seed), fz_normal(seed)}, an = fz_norm3(ax);
    if (an < 1e-9) { ax[0] = 1; an = 1; }
    double q[4] = {cos(ang / 2), sin(ang / 2) * ax[0] / an, sin(ang / 2) * ax[1] / an, sin(ang / 2) * ax[2] / an};
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double R[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
                   2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                   2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)};
    memcpy(T->R, R, sizeof R);
    double tt[3] = {fz_normal(seed), fz_normal(seed), 0.3 * fz_normal(seed)};
    if (kind == 4) { tt[0] *= 0.01; tt[1] *= 0.01; tt[2] = 1; }
    double tn = fz_norm3(tt);
    for (int k = 0; k < 3; ++k) T->t[k] = tt[k] / tn;
    double base = kind == 2 ? 0.0 : (kind == 3 ? ldexp(1.0, -(fz_u8(in) % 50)) : 1.0);
    double pn[3] = {0.2 * fz_normal(seed), 0.2 * fz_normal(seed), 1}, pd = 4 + fz_unif(seed);
    for (size_t i = 0; i < n; ++i) {
        double X[3], Y[3];
        X[0] = 2 * fz_normal(seed);
        X[1] = 2 * fz_normal(seed);
        X[2] = 4 + 6 * fz_unif(seed);
        if (kind == 1) X[2] = (pd - pn[0] * X[0] - pn[1] * X[1]) / pn[2];
        /* the plane can pass behind camera 1 (pn X > pd): such a point is not in front (inexact datum) */
        if (!(X[2] > 0.5)) { X[2] = fabs(X[2]) + 0.5; *inexact = 1; }
        for (int r = 0; r < 3; ++r) Y[r] = R[3 * r] * X[0] + R[3 * r + 1] * X[1] + R[3 * r + 2] * X[2] + base * T->t[r];
        if (!(Y[2] > 0.5)) { Y[2] = fabs(Y[2]) + 0.5; *inexact = 1; } /* keep it in front (inexact datum) */
        for (int k = 0; k < 3; ++k) { X1[3 * i + k] = X[k] / X[2]; X2[3 * i + k] = Y[k] / Y[2]; }
    }
    skew_mul(T->t, T->R, T->E);
    return kind;
}

/* returns 1 when the data are exact (mode 3, general or planar or forward motion) */
static inline int fill_data(fz_in *in, int mode, uint64_t *seed, size_t n, rtruth *T)
{
    int inexact;
    int kind = make_data(in, seed, n, T, &inexact);
    int exact = 0;
    if (mode < 2) {
        fz_fill(in, mode, X1, (int)(3 * n));
        fz_fill(in, mode, X2, (int)(3 * n));
    } else if (mode == 2 && n > 0) {
        uint8_t w = fz_u8(in);
        fz_perturb(in, (w & 1) ? X1 : X2, (int)n, 3);
    } else {
        exact = kind != 2 && kind != 3 && !inexact;
    }
    fz_track("x1", X1, (int)n, 3);
    fz_track("x2", X2, (int)n, 3);
    return exact;
}

static inline size_t pick_n(fz_in *in, size_t nmin)
{
    uint8_t b = fz_u8(in);
    if (b < 16) return b % (nmin + 1);          /* too few (or exactly the minimum) */
    if (b < 28) return 40 + (size_t)b * 9;      /* many */
    return nmin + b % 24;
}

static inline double eta_of(const double E[9], size_t n, double *scale)
{
    double s = 0, sc = 0;
    for (size_t i = 0; i < n; ++i) {
        double v = 0;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) v += X2[3 * i + r] * E[3 * r + c] * X1[3 * i + c];
        s += v * v;
        double a = fz_norm3(X1 + 3 * i) * fz_norm3(X2 + 3 * i);
        sc += a * a;
    }
    if (scale) *scale = sc;
    return s;
}

/* worst |x2^T E x1| / (|x1| |x2| |E|) */
static inline double epi_res(const double E[9], size_t n)
{
    double en = 0, w = 0;
    for (int i = 0; i < 9; ++i) en += E[i] * E[i];
    en = sqrt(en);
    for (size_t i = 0; i < n; ++i) {
        double v = 0;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) v += X2[3 * i + r] * E[3 * r + c] * X1[3 * i + c];
        double d = fz_norm3(X1 + 3 * i) * fz_norm3(X2 + 3 * i) * en;
        if (d > 0 && fabs(v) / d > w) w = fabs(v) / d;
    }
    return w;
}

/* singular values (1, 1, 0): |E|_F^2 = 2 and E E^T E = E */
static inline void check_essential(const double E[9])
{
    FZ_REQUIRE(fz_finite(E, 9), "non-finite E");
    double f = 0, EEt[9], M[9], d = 0;
    for (int i = 0; i < 9; ++i) f += E[i] * E[i];
    cpose_mat3_mul_nt(E, E, EEt);
    cpose_mat3_mul(EEt, E, M);
    for (int i = 0; i < 9; ++i) d = fmax(d, fabs(M[i] - E[i]));
    FZ_REQUIRE(fabs(f - 2) <= 1e-9 && d <= 1e-9, "E not normalised essential: |E|^2 = %.17g, |E E^T E - E| = %.3e", f, d);
}

static inline void check_pose_unit(const double R[9], const double t[3])
{
    FZ_REQUIRE(fz_finite(R, 9) && fz_finite(t, 3), "non-finite pose");
    fz_check_rotation(R);
    FZ_REQUIRE(fabs(fz_norm3(t) - 1) <= 1e-9, "|t| = %.17g", fz_norm3(t));
}

/* Result struct of the estimators: on the manifold, E = [t]x R, cost = eta(E), status = return. */
static inline void check_result(const cpose_relpose_result *res, int r, size_t n)
{
    FZ_REQUIRE(res->status == r, "res->status %d != return %d", res->status, r);
    check_pose_unit(res->R, res->t);
    double E[9], d = 0;
    skew_mul(res->t, res->R, E);
    for (int i = 0; i < 9; ++i) d = fmax(d, fabs(E[i] - res->E[i]));
    FZ_REQUIRE(d <= 1e-9, "res->E != [t]x R (%.3e)", d);
    double sc, eta = eta_of(res->E, n, &sc);
    FZ_REQUIRE(isfinite(res->cost) && res->cost >= 0, "cost %g", res->cost);
    double tol = 1e-9 * eta + 1e-12 * sc + 1e-300;
    if (isfinite(sc)) FZ_REQUIRE(fabs(res->cost - eta) <= tol, "cost %.17g != eta(E) %.17g", res->cost, eta);
}

static inline int all_finite_data(size_t n) { return fz_finite(X1, (int)(3 * n)) && fz_finite(X2, (int)(3 * n)); }

static inline int data_extreme(size_t n) { return fz_skip_extreme(X1, (int)(3 * n)) || fz_skip_extreme(X2, (int)(3 * n)); }

#endif
