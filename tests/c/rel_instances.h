/* Valid problem instances for every cpose solver, shared by the reliability tests
 * (test_bad_input.c, test_threads.c, test_scale_invariance.c) and tools/bench/thread_stress.c.
 * Self-contained (no Check, no testutil): a splitmix64 generator, random poses, and instances with
 * known ground truth. Header-only; every function is static. */
#ifndef CPOSE_REL_INSTANCES_H
#define CPOSE_REL_INSTANCES_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include <cpose/cpose.h>

typedef struct { uint64_t s; } ri_rng;

static inline uint64_t ri_next(ri_rng *g)
{
    uint64_t z = (g->s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}
static inline double ri_unif(ri_rng *g) { return (double)(ri_next(g) >> 11) * 0x1.0p-53; }
static inline double ri_range(ri_rng *g, double lo, double hi) { return lo + (hi - lo) * ri_unif(g); }
static inline double ri_normal(ri_rng *g)
{
    double u1 = ri_unif(g), u2 = ri_unif(g);
    if (u1 < 1e-300) u1 = 1e-300;
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

static inline void ri_quat_R(const double q[4], double R[9])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    R[0] = 1 - 2 * (y * y + z * z); R[1] = 2 * (x * y - w * z);     R[2] = 2 * (x * z + w * y);
    R[3] = 2 * (x * y + w * z);     R[4] = 1 - 2 * (x * x + z * z); R[5] = 2 * (y * z - w * x);
    R[6] = 2 * (x * z - w * y);     R[7] = 2 * (y * z + w * x);     R[8] = 1 - 2 * (x * x + y * y);
}

static inline void ri_rotation(ri_rng *g, double R[9])
{
    double q[4], n = 0;
    for (int i = 0; i < 4; ++i) { q[i] = ri_normal(g); n += q[i] * q[i]; }
    n = sqrt(n);
    for (int i = 0; i < 4; ++i) q[i] /= n;
    ri_quat_R(q, R);
}

/* Rotation of the given angle about a random axis. */
static inline void ri_rotation_angle(ri_rng *g, double angle, double R[9])
{
    double a[3] = {ri_normal(g), ri_normal(g), ri_normal(g)}, n = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    double q[4] = {cos(angle / 2), sin(angle / 2) * a[0] / n, sin(angle / 2) * a[1] / n, sin(angle / 2) * a[2] / n};
    ri_quat_R(q, R);
}

static inline void ri_cross(const double a[3], const double b[3], double c[3])
{
    double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
    c[0] = x; c[1] = y; c[2] = z;
}
static inline double ri_dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline double ri_norm(const double a[3]) { return sqrt(ri_dot(a, a)); }

static inline void ri_apply(const double R[9], const double t[3], const double p[3], double q[3])
{
    for (int i = 0; i < 3; ++i) q[i] = R[3 * i] * p[0] + R[3 * i + 1] * p[1] + R[3 * i + 2] * p[2] + t[i];
}

/* max |A - B| over n entries */
static inline double ri_maxdiff(const double *a, const double *b, int n)
{
    double m = 0;
    for (int i = 0; i < n; ++i) {
        double d = fabs(a[i] - b[i]);
        if (d > m || d != d) m = d;
    }
    return m;
}

/* ---- gP3P / P3P: pose, three world points, rays (origin o_i, unit direction d_i), m = o x d ---- */
typedef struct {
    double pw[9], o[9], d[9], m[9];
    double R[9], t[3];
} ri_gp3p;

/* central: all origins at the camera centre (P3P bearings = d). Scene of size ~1 at distance ~5. */
static inline void ri_make_gp3p(ri_rng *g, int central, ri_gp3p *I)
{
    ri_rotation(g, I->R);
    for (int k = 0; k < 3; ++k) I->t[k] = ri_normal(g);
    for (int i = 0; i < 3; ++i) {
        double pc[3] = {ri_range(g, -1, 1), ri_range(g, -1, 1), ri_range(g, 4, 6)}, *o = I->o + 3 * i, *d = I->d + 3 * i;
        for (int k = 0; k < 3; ++k) o[k] = central ? 0.0 : 0.3 * ri_normal(g);
        for (int k = 0; k < 3; ++k) d[k] = pc[k] - o[k];
        double n = ri_norm(d);
        for (int k = 0; k < 3; ++k) d[k] /= n;
        ri_cross(o, d, I->m + 3 * i);
        for (int k = 0; k < 3; ++k) { /* p_w = R^T (p_c - t) */
            double s = 0;
            for (int j = 0; j < 3; ++j) s += I->R[3 * j + k] * (pc[j] - I->t[j]);
            I->pw[3 * i + k] = s;
        }
    }
}

/* Index of the returned pose closest to (R, t) if within tolerances (rotation entries, |t - t0| relative
 * to scale), else -1. */
static inline int ri_find_pose(const cpose_pose *P, int count, const double R[9], const double t[3], double tolR,
                               double tolt, double scale)
{
    int best = -1;
    double bd = 1e300;
    for (int q = 0; q < count; ++q) {
        double dr = ri_maxdiff(P[q].R, R, 9), dt = ri_maxdiff(P[q].t, t, 3) / scale;
        if (dr <= tolR && dt <= tolt && dr + dt < bd) { bd = dr + dt; best = q; }
    }
    return best;
}

/* ---- relative pose: X2 = R X1 + t, |t| = 1, normalised points with z = 1 ---- */
enum { RI_REL_MAX = 64 };
typedef struct {
    double x1[3 * RI_REL_MAX], x2[3 * RI_REL_MAX];
    size_t n;
    double R[9], t[3], E[9];
} ri_rel;

static inline void ri_skew_mul(const double t[3], const double R[9], double E[9])
{
    for (int j = 0; j < 3; ++j) {
        E[j] = -t[2] * R[3 + j] + t[1] * R[6 + j];
        E[3 + j] = t[2] * R[j] - t[0] * R[6 + j];
        E[6 + j] = -t[1] * R[j] + t[0] * R[3 + j];
    }
}

/* baseline: |t| used to generate the points (0: pure rotation); the stored t is unit. planar: scene on a plane. */
static inline void ri_make_rel(ri_rng *g, size_t n, double baseline, int planar, ri_rel *I)
{
    I->n = n;
    ri_rotation_angle(g, ri_range(g, 0.1, 0.5), I->R);
    double t[3] = {ri_normal(g), ri_normal(g), 0.3 * ri_normal(g)}, tn = ri_norm(t);
    for (int k = 0; k < 3; ++k) I->t[k] = t[k] / tn;
    double pn[3] = {0.1 * ri_normal(g), 0.1 * ri_normal(g), 1.0};
    for (size_t i = 0; i < n; ++i) {
        double X[3], Y[3];
        for (;;) {
            X[0] = ri_range(g, -2, 2);
            X[1] = ri_range(g, -2, 2);
            X[2] = planar ? (5.0 - pn[0] * X[0] - pn[1] * X[1]) : ri_range(g, 4, 8);
            for (int r = 0; r < 3; ++r) Y[r] = I->R[3 * r] * X[0] + I->R[3 * r + 1] * X[1] + I->R[3 * r + 2] * X[2] + baseline * I->t[r];
            if (Y[2] > 1.0) break;
        }
        for (int k = 0; k < 3; ++k) { I->x1[3 * i + k] = X[k] / X[2]; I->x2[3 * i + k] = Y[k] / Y[2]; }
    }
    ri_skew_mul(I->t, I->R, I->E);
}

/* ---- homography: H = R + t n^T / d, points on the plane n^T X = d seen in both views ---- */
enum { RI_H_MAX = 32 };
typedef struct {
    double H[9], R[9], t[3], n[3], d, plane[4];
    double x1[3 * RI_H_MAX], x2[3 * RI_H_MAX];
    size_t np;
} ri_homog;

static inline void ri_make_homog(ri_rng *g, size_t np, ri_homog *I)
{
    ri_rotation_angle(g, ri_range(g, 0.1, 0.6), I->R);
    for (int k = 0; k < 3; ++k) I->t[k] = 0.5 * ri_normal(g);
    double nn[3] = {0.2 * ri_normal(g), 0.2 * ri_normal(g), 1.0}, l = ri_norm(nn);
    for (int k = 0; k < 3; ++k) I->n[k] = nn[k] / l;
    I->d = ri_range(g, 3, 6);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) I->H[3 * i + j] = I->R[3 * i + j] + I->t[i] * I->n[j] / I->d;
    for (int k = 0; k < 3; ++k) I->plane[k] = I->n[k];
    I->plane[3] = I->d;
    I->np = np;
    for (size_t i = 0; i < np; ++i) {
        double y[3];
        for (;;) {
            double x[3] = {ri_range(g, -0.5, 0.5), ri_range(g, -0.5, 0.5), 1.0};
            for (int r = 0; r < 3; ++r) y[r] = I->H[3 * r] * x[0] + I->H[3 * r + 1] * x[1] + I->H[3 * r + 2] * x[2];
            memcpy(I->x1 + 3 * i, x, sizeof x);
            if (y[2] > 0.2) break;
        }
        for (int k = 0; k < 3; ++k) I->x2[3 * i + k] = y[k] / y[2];
    }
}

#endif
