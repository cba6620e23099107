#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

void tu_seed(tu_rng *g, uint64_t seed)
{
    for (int i = 0; i < 4; ++i) g->s[i] = splitmix64(&seed);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

uint64_t tu_next(tu_rng *g)
{
    uint64_t *s = g->s;
    uint64_t result = rotl(s[1] * 5, 7) * 9, t = s[1] << 17;
    s[2] ^= s[0]; s[3] ^= s[1]; s[1] ^= s[2]; s[0] ^= s[3];
    s[2] ^= t; s[3] = rotl(s[3], 45);
    return result;
}

double tu_uniform(tu_rng *g) { return (double)(tu_next(g) >> 11) * 0x1.0p-53; }
double tu_range(tu_rng *g, double lo, double hi) { return lo + (hi - lo) * tu_uniform(g); }

double tu_normal(tu_rng *g)
{
    double u1 = tu_uniform(g), u2 = tu_uniform(g);
    if (u1 < 1e-300) u1 = 1e-300;
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

void tu_unit3(tu_rng *g, double v[3])
{
    double n;
    do {
        for (int i = 0; i < 3; ++i) v[i] = tu_normal(g);
        n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    } while (n < 1e-8);
    for (int i = 0; i < 3; ++i) v[i] /= n;
}

static void quat_to_R(const double q[4], double R[9])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    R[0] = 1 - 2 * (y * y + z * z); R[1] = 2 * (x * y - w * z);     R[2] = 2 * (x * z + w * y);
    R[3] = 2 * (x * y + w * z);     R[4] = 1 - 2 * (x * x + z * z); R[5] = 2 * (y * z - w * x);
    R[6] = 2 * (x * z - w * y);     R[7] = 2 * (y * z + w * x);     R[8] = 1 - 2 * (x * x + y * y);
}

void tu_rotation(tu_rng *g, double R[9])
{
    double q[4], n = 0;
    for (int i = 0; i < 4; ++i) { q[i] = tu_normal(g); n += q[i] * q[i]; }
    n = sqrt(n);
    for (int i = 0; i < 4; ++i) q[i] /= n;
    quat_to_R(q, R);
}

void tu_rotation_angle(tu_rng *g, double angle, double R[9])
{
    double a[3], q[4];
    tu_unit3(g, a);
    q[0] = cos(angle / 2);
    for (int i = 0; i < 3; ++i) q[i + 1] = sin(angle / 2) * a[i];
    quat_to_R(q, R);
}

double tu_max_abs_diff(const double *a, const double *b, int n)
{
    double m = 0;
    for (int i = 0; i < n; ++i) {
        double d = fabs(a[i] - b[i]);
        if (d > m || d != d) m = d;
    }
    return m;
}

double tu_maxabs(const double *a, int n)
{
    double m = 0.0;
    for (int i = 0; i < n; ++i) m = fmax(m, fabs(a[i]));
    return m;
}

double tu_fro(const double *A, int n)
{
    double m = tu_maxabs(A, n), s = 0.0;
    if (m == 0.0) return 0.0;
    for (int i = 0; i < n; ++i) s += (A[i] / m) * (A[i] / m);
    return m * sqrt(s);
}

/* Product of n Householder reflections of normal vectors. */
void tu_rand_orth(tu_rng *g, int n, double *Q)
{
    for (int i = 0; i < n * n; ++i) Q[i] = (i % (n + 1) == 0) ? 1.0 : 0.0;
    double v[32];
    for (int r = 0; r < n; ++r) {
        double s = 0.0;
        for (int i = 0; i < n; ++i) { v[i] = tu_normal(g); s += v[i] * v[i]; }
        if (s == 0.0) continue;
        for (int i = 0; i < n; ++i) { /* Q <- Q (I - 2 v v^T / s) */
            double d = 0.0;
            for (int j = 0; j < n; ++j) d += Q[i * n + j] * v[j];
            d *= 2.0 / s;
            for (int j = 0; j < n; ++j) Q[i * n + j] -= d * v[j];
        }
    }
}

void tu_sym_from(const double *Q, const double *d, int n, double *A)
{
    for (int i = 0; i < n; ++i)
        for (int j = 0; j <= i; ++j) {
            double s = 0.0;
            for (int k = 0; k < n; ++k) s += Q[i * n + k] * d[k] * Q[j * n + k];
            A[i * n + j] = A[j * n + i] = s;
        }
}

double tu_orth_err(const double *V, int n, int k, int ldv)
{
    double e = 0.0;
    for (int a = 0; a < k; ++a)
        for (int b = 0; b < k; ++b) {
            double s = 0.0;
            for (int i = 0; i < n; ++i) s += V[i * ldv + a] * V[i * ldv + b];
            e = fmax(e, fabs(s - (a == b ? 1.0 : 0.0)));
        }
    return e;
}

double tu_norm(const double *a, int n)
{
    double s = 0;
    for (int i = 0; i < n; ++i) s += a[i] * a[i];
    return sqrt(s);
}

void tu_worst_update(tu_worst *w, double err)
{
    if (err > w->worst || err != err) w->worst = err;
    w->count++;
}

void tu_worst_report(const tu_worst *w)
{
    printf("worst %-48s %.3e over %ld cases\n", w->name, w->worst, w->count);
    fflush(stdout);
}

void tu_two_view_scene(tu_rng *g, size_t n, double noise, double a0, double a1, double w, double z0, double z1,
                       double R[9], double t[3], double *x1, double *x2)
{
    tu_rotation_angle(g, tu_range(g, a0, a1), R);
    tu_unit3(g, t);
    size_t i = 0;
    while (i < n) {
        double X[3] = {tu_range(g, -w, w), tu_range(g, -w, w), tu_range(g, z0, z1)}, Y[3];
        cpose_mat3_vec(R, X, Y);
        for (int k = 0; k < 3; ++k) Y[k] += t[k];
        if (Y[2] < 0.5) continue;
        x1[3 * i] = X[0] / X[2] + noise * tu_normal(g);
        x1[3 * i + 1] = X[1] / X[2] + noise * tu_normal(g);
        x1[3 * i + 2] = 1.0;
        x2[3 * i] = Y[0] / Y[2] + noise * tu_normal(g);
        x2[3 * i + 1] = Y[1] / Y[2] + noise * tu_normal(g);
        x2[3 * i + 2] = 1.0;
        ++i;
    }
}

int tu_trials(int n)
{
    const char *e = getenv("CPOSE_TEST_TRIALS_SCALE");
    if (!e || !*e) return n;
    double f = strtod(e, NULL);
    if (!(f > 0.0) || f >= 1.0) return n;
    int floor_n = n < 200 ? n : 200;
    int m = (int)(f * (double)n + 0.5);
    return m < floor_n ? floor_n : m;
}

int tu_run_suite(Suite *s)
{
    SRunner *sr = srunner_create(s);
    /* No fork: the sanitizer and valgrind runs see one process, and worst-error lines print in order. */
    srunner_set_fork_status(sr, CK_NOFORK);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

void tu_fuzz18_matrix(tu_rng *g, int permute, double A[256])
{
    static const char *const pattern[16] = {
        ".....x..........", "...........x...x", "txxxxxxx........", "......xx........",
        "...........x....", "............xxxx", "xxxx........xxxx", "xx..............",
        "................", ".......xx.......", ".......x........", "................",
        "...........xx...", "...........x.x..", ".....t..........", "................"};
    static const double small[3] = { 1e-3, 1e-16, 1e-154 };
    int perm[16];
    for (int i = 0; i < 16; ++i) perm[i] = i;
    for (int i = 15; i > 0 && permute; --i) {
        int j = (int)(tu_next(g) % (uint64_t)(i + 1)), q = perm[i];
        perm[i] = perm[j];
        perm[j] = q;
    }
    const double rep = tu_normal(g), sc = pow(10.0, tu_range(g, -3, 3));
    for (int i = 0; i < 16; ++i)
        for (int j = 0; j < 16; ++j) {
            char ch = pattern[perm[i]][perm[j]];
            double v = 0.0;
            if (ch == 'x') v = tu_uniform(g) < 0.4 ? rep : tu_normal(g);
            else if (ch == 't') v = small[tu_next(g) % 3] * tu_normal(g);
            else if (tu_uniform(g) < 0.1) v = tu_uniform(g) < 0.5 ? -4.9406564584124654e-324 : 4.9406564584124654e-324;
            A[16 * i + j] = v * sc;
        }
}
