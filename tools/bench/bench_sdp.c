/* Timing of cpose_relpose_sdp (full pipeline incl. the certificate), fast path and full-SDP path
 * separately, on the paper's synthetic protocol (Section IV-A; camera placement as in
 * tools/bench/bench_relpose.py).
 *
 *   build-sdp/bench_sdp [--trials T] [--n N]... [--no-full]   (default T = 100, N = 12 and 1000)
 *
 * Times are the thread's CPU time. Prints per N: median time of the default call (and of its answers
 * from the fast path and from the interior-point certificate), of full_sdp = 1, the fraction
 * certified and the path histogram. The machine is shared: quote medians (or callgrind instruction counts). */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cpose/cpose.h>

typedef struct { unsigned long long s; } rng_t;
static double urand(rng_t *g)
{
    g->s = g->s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(g->s >> 11) * (1.0 / 9007199254740992.0);
}
static double uni(rng_t *g, double a, double b) { return a + (b - a) * urand(g); }
static double nrm(rng_t *g)
{
    double u = urand(g) + 1e-300, v = urand(g);
    return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * v);
}

static void rot_axis(const double a[3], double th, double R[9])
{
    double K[9], K2[9];
    cpose_mat3_skew(a, K);
    cpose_mat3_mul(K, K, K2);
    for (int i = 0; i < 9; ++i) R[i] = (i % 4 == 0) + sin(th) * K[i] + (1.0 - cos(th)) * K2[i];
}

/* One configuration: normalised points with perturbed intrinsics (x1: view 1 = the paper's F*). */
static void config(rng_t *g, int n, double *x1, double *x2)
{
    const double K[9] = {800, 20, 400, 0, 600, 300, 0, 0, 1};
    const double c[3] = {0, 0, 400};
    for (;;) {
        double az = uni(g, 0, 6.283185307179586), el = uni(g, 10, 40) * 3.141592653589793 / 180.0;
        double d[3] = {sin(el) * cos(az), sin(el) * sin(az), -cos(el)}, C2[3], z[3], x[3], y[3];
        double dist = uni(g, 300, 500);
        for (int i = 0; i < 3; ++i) C2[i] = c[i] + dist * d[i];
        for (int i = 0; i < 3; ++i) z[i] = c[i] - C2[i];
        double nz = cpose_vec3_norm(z);
        for (int i = 0; i < 3; ++i) z[i] /= nz;
        const double up[3] = {0, 1, 0};
        cpose_vec3_cross(up, z, x);
        double nx = cpose_vec3_norm(x);
        for (int i = 0; i < 3; ++i) x[i] /= nx;
        cpose_vec3_cross(z, x, y);
        double Rw[9] = {x[0], x[1], x[2], y[0], y[1], y[2], z[0], z[1], z[2]}, roll[9], R[9], t[3];
        const double ez[3] = {0, 0, 1};
        rot_axis(ez, uni(g, -15, 15) * 3.141592653589793 / 180.0, roll);
        cpose_mat3_mul(roll, Rw, R);
        cpose_mat3_vec(R, C2, t);
        for (int i = 0; i < 3; ++i) t[i] = -t[i];
        int k = 0, tries = 0;
        double p1[2 * 1000], p2[2 * 1000];
        while (k < n && tries < 200000) {
            ++tries;
            double u[3] = {nrm(g), nrm(g), nrm(g)}, X[3], Y[3];
            double nu = cpose_vec3_norm(u), rr = 150.0 * cbrt(urand(g));
            for (int i = 0; i < 3; ++i) X[i] = c[i] + rr * u[i] / nu;
            cpose_mat3_vec(R, X, Y);
            for (int i = 0; i < 3; ++i) Y[i] += t[i];
            if (X[2] <= 0 || Y[2] <= 0) continue;
            double q1[3], q2[3];
            cpose_mat3_vec(K, X, q1);
            cpose_mat3_vec(K, Y, q2);
            double a0 = q1[0] / q1[2], a1 = q1[1] / q1[2], b0 = q2[0] / q2[2], b1 = q2[1] / q2[2];
            if (a0 < 0 || a0 > 800 || a1 < 0 || a1 > 600 || b0 < 0 || b0 > 800 || b1 < 0 || b1 > 600) continue;
            p1[2 * k] = a0 + uni(g, -1, 1);
            p1[2 * k + 1] = a1 + uni(g, -1, 1);
            p2[2 * k] = b0 + uni(g, -1, 1);
            p2[2 * k + 1] = b1 + uni(g, -1, 1);
            ++k;
        }
        if (k < n) continue;
        double K1[9], K2[9];
        memcpy(K1, K, sizeof K1);
        memcpy(K2, K, sizeof K2);
        const int idx[5] = {0, 4, 1, 2, 5};
        for (int i = 0; i < 5; ++i) K1[idx[i]] *= uni(g, 0.9, 1.1);
        for (int i = 0; i < 5; ++i) K2[idx[i]] *= uni(g, 0.9, 1.1);
        cpose_normalize_points(K1, p1, (size_t)n, x1);
        cpose_normalize_points(K2, p2, (size_t)n, x2);
        return;
    }
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts); /* CPU time: robust on a shared machine */
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    int trials = 100, ns[8], nn = 0, no_full = 0;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--trials") && i + 1 < argc) trials = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--n") && i + 1 < argc && nn < 8) ns[nn++] = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--no-full")) no_full = 1; /* skip the full_sdp = 1 timing */
    }
    if (nn == 0) { ns[0] = 12; ns[1] = 1000; nn = 2; }
    if (trials < 1) trials = 1;
    static double x1[3000], x2[3000], tf[10000], tF[10000];
    for (int a = 0; a < nn; ++a) {
        int n = ns[a];
        if (n < 7 || n > 1000) continue;
        rng_t g = {12345u + (unsigned)n};
        int cert = 0, certF = 0, paths[4] = {0, 0, 0, 0}, fastn = 0, fulln = 0;
        static double fast_only[10000], full_only[10000];
        for (int k = 0; k < trials && k < 10000; ++k) {
            config(&g, n, x1, x2);
            cpose_relpose_result res;
            cpose_sdp_report rep;
            cpose_sdp_options o = {0.0, 0, 0, 0};
            double t0 = now();
            int st = cpose_relpose_sdp(x1, x2, (size_t)n, &o, &res, &rep);
            tf[k] = now() - t0;
            if (st >= 0) {
                cert += rep.certified;
                if (rep.path >= 0 && rep.path < 4) paths[rep.path]++;
                if (rep.path == CPOSE_SDP_PATH_FAST) fast_only[fastn++] = tf[k];
                if (rep.path == CPOSE_SDP_PATH_FULL) full_only[fulln++] = tf[k];
            }
            tF[k] = 0.0;
            if (no_full) continue;
            o.full_sdp = 1;
            t0 = now();
            st = cpose_relpose_sdp(x1, x2, (size_t)n, &o, &res, &rep);
            tF[k] = now() - t0;
            if (st >= 0) certF += rep.certified;
        }
        int T = trials < 10000 ? trials : 10000;
        qsort(tf, (size_t)T, sizeof(double), cmp);
        qsort(tF, (size_t)T, sizeof(double), cmp);
        qsort(fast_only, (size_t)fastn, sizeof(double), cmp);
        qsort(full_only, (size_t)fulln, sizeof(double), cmp);
        printf("N=%4d trials=%d  default: median %.3f ms, max %.1f ms (fast-path answers: median %.3f ms, %d; "
               "interior-point answers: median %.2f ms, %d)  certified %.1f%%  paths fast/full/search %d/%d/%d\n",
               n, T, 1e3 * tf[T / 2], 1e3 * tf[T - 1], fastn ? 1e3 * fast_only[fastn / 2] : 0.0, fastn,
               fulln ? 1e3 * full_only[fulln / 2] : 0.0, fulln, 100.0 * cert / T, paths[1], paths[2], paths[3]);
        if (!no_full)
            printf("N=%4d full_sdp=1: median %.3f ms  certified %.1f%%\n", n, 1e3 * tF[T / 2], 100.0 * certF / T);
    }
    return 0;
}
