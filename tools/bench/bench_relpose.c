/* Micro-benchmark of the relative-pose solvers: 8-point (n = 8, 100, 1000, 10000), 7-point, LIN,
 * EMMG. Median of --trials timings (each timing averages a batch of calls), in microseconds.
 * Usage: bench_relpose [--trials N] [--json PATH] [--row I]
 * --row I runs only row I (0-based), e.g. under valgrind --tool=callgrind for instruction counts:
 *   valgrind --tool=callgrind --callgrind-out-file=cg.out ./bench_relpose --row 0 --trials 5
 *   callgrind_annotate --inclusive=yes cg.out | grep cpose_essential_8pt   (divide by the calls) */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cpose/cpose.h>

enum { NMAXP = 10000 };

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static uint64_t rng_state = 0x9e3779b97f4a7c15ULL;
static double urand(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * 0x1.0p-53;
}

static void rot_axis_angle(const double a[3], double th, double R[9])
{
    double K[9], K2[9];
    cpose_mat3_skew(a, K);
    cpose_mat3_mul(K, K, K2);
    for (int i = 0; i < 9; ++i) R[i] = (i % 4 == 0) + sin(th) * K[i] + (1 - cos(th)) * K2[i];
}

/* noisy two-view scene, normalised coordinates */
static void scene(size_t n, double noise, double *x1, double *x2)
{
    double a[3] = { urand() - 0.5, urand() - 0.5, urand() - 0.5 }, R[9], t[3] = { urand() - 0.5, urand() - 0.5, urand() - 0.5 };
    double na = cpose_vec3_norm(a), nt = cpose_vec3_norm(t);
    for (int i = 0; i < 3; ++i) { a[i] /= na; t[i] /= nt; }
    rot_axis_angle(a, 0.3, R);
    for (size_t i = 0; i < n;) {
        double X[3] = { 4 * urand() - 2, 4 * urand() - 2, 4 + 4 * urand() }, Y[3];
        cpose_mat3_vec(R, X, Y);
        for (int k = 0; k < 3; ++k) Y[k] += t[k];
        if (Y[2] < 0.5) continue;
        x1[3 * i] = X[0] / X[2] + noise * (urand() - 0.5);
        x1[3 * i + 1] = X[1] / X[2] + noise * (urand() - 0.5);
        x1[3 * i + 2] = 1;
        x2[3 * i] = Y[0] / Y[2] + noise * (urand() - 0.5);
        x2[3 * i + 1] = Y[1] / Y[2] + noise * (urand() - 0.5);
        x2[3 * i + 2] = 1;
        ++i;
    }
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static volatile double sink;

/* method: 0 = 8pt, 1 = 7pt, 2 = LIN, 3 = EMMG (from LIN), 4 = EMMG from a given start */
static double time_method(int method, size_t n, int trials, int *failures, double *best)
{
    static double x1[3 * NMAXP], x2[3 * NMAXP];
    double *ts = malloc(sizeof(double) * (size_t)trials);
    int batch = n <= 10 ? 2000 : (n <= 100 ? 200 : (n <= 1000 ? 20 : 2));
    *failures = 0;
    for (int k = 0; k < trials; ++k) {
        scene(n, 2e-3, x1, x2);
        cpose_relpose_result lin;
        cpose_pose start;
        if (method == 4) {
            cpose_relpose_lin(x1, x2, n, &lin);
            memcpy(start.R, lin.R, sizeof start.R);
            memcpy(start.t, lin.t, sizeof start.t);
        }
        double t0 = now_s();
        for (int b = 0; b < batch; ++b) {
            double E[9], E3[3][9];
            cpose_relpose_result res;
            int st;
            switch (method) {
            case 0: st = cpose_essential_8pt(x1, x2, n, E); sink = E[0]; break;
            case 1: st = cpose_essential_7pt(x1, x2, E3); sink = E3[0][0]; break;
            case 2: st = cpose_relpose_lin(x1, x2, n, &res); sink = res.R[0]; break;
            case 3: st = cpose_relpose_emmg(x1, x2, n, NULL, NULL, &res); sink = res.R[0]; break;
            default: st = cpose_relpose_emmg(x1, x2, n, &start, NULL, &res); sink = res.R[0]; break;
            }
            if (st < 0 && b == 0) ++*failures;
        }
        ts[k] = (now_s() - t0) / batch * 1e6;
    }
    qsort(ts, (size_t)trials, sizeof(double), cmp_d);
    double med = ts[trials / 2];
    *best = ts[0];
    free(ts);
    return med;
}

int main(int argc, char **argv)
{
    int trials = 51, only = -1;
    const char *json = NULL;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--trials") && i + 1 < argc) trials = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--json") && i + 1 < argc) json = argv[++i];
        else if (!strcmp(argv[i], "--row") && i + 1 < argc) only = atoi(argv[++i]);
        else {
            fprintf(stderr, "usage: %s [--trials N] [--json PATH] [--row I]\n", argv[0]);
            return 2;
        }
    }
    if (trials < 1) trials = 1;
    struct { const char *name; int method; size_t n; double us, best; int fail; } rows[] = {
        { "essential_8pt", 0, 8, 0, 0, 0 },    { "essential_8pt", 0, 100, 0, 0, 0 },
        { "essential_8pt", 0, 1000, 0, 0, 0 }, { "essential_8pt", 0, 10000, 0, 0, 0 },
        { "essential_7pt", 1, 7, 0, 0, 0 },    { "relpose_lin", 2, 8, 0, 0, 0 },
        { "relpose_lin", 2, 100, 0, 0, 0 },    { "relpose_emmg(LIN start)", 3, 8, 0, 0, 0 },
        { "relpose_emmg(LIN start)", 3, 100, 0, 0, 0 }, { "relpose_emmg(LIN start)", 3, 1000, 0, 0, 0 },
        { "relpose_emmg(given start)", 4, 100, 0, 0, 0 },
    };
    const int nr = (int)(sizeof rows / sizeof rows[0]);
    printf("%-28s %7s %12s %10s %8s\n", "function", "n", "median_us", "min_us", "fails");
    for (int r = 0; r < nr; ++r) {
        if (only >= 0 && r != only) continue;
        rows[r].us = time_method(rows[r].method, rows[r].n, trials, &rows[r].fail, &rows[r].best);
        printf("%-28s %7zu %12.3f %10.3f %8d\n", rows[r].name, rows[r].n, rows[r].us, rows[r].best, rows[r].fail);
    }
    if (json) {
        FILE *f = fopen(json, "w");
        if (!f) return 1;
        fprintf(f, "{\"trials\": %d, \"rows\": [\n", trials);
        for (int r = 0; r < nr; ++r)
            fprintf(f, "  {\"function\": \"%s\", \"n\": %zu, \"median_us\": %.4f, \"min_us\": %.4f, \"failures\": %d}%s\n",
                    rows[r].name, rows[r].n, rows[r].us, rows[r].best, rows[r].fail, r + 1 < nr ? "," : "");
        fprintf(f, "]}\n");
        fclose(f);
    }
    return 0;
}
