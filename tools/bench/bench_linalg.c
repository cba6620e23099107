/* Micro-benchmark of the linalg kernels: median ns per call over --trials batches, measured as the
 * thread's CPU time (CLOCK_THREAD_CPUTIME_ID), which time slices lost to other processes on a shared
 * machine do not inflate (wall clock with --wall).
 *
 *   bench_linalg [--trials N] [--only NAME] [--json PATH] [--wall]
 *
 * Each trial times a batch of calls on pre-generated random inputs (so input generation is not
 * timed) and the median over trials is printed, robust to the noise of a shared machine. For a
 * stable figure use instruction counts:
 *   valgrind --tool=callgrind --toggle-collect=cpose_eig ./bench_linalg --only eig --trials 5
 * (collected Ir / calls = instructions per call; calls = trials * batch, printed by the program). */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cpose/cpose.h>

enum { POOL = 64, MAX_TRIALS = 1001 };

static uint64_t rng_state = 0x9e3779b97f4a7c15ULL;
static double rnd(void) /* splitmix64 -> uniform(-1, 1) */
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return (double)(z >> 11) * 0x1.0p-52 - 1.0;
}

static int use_wall;

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(use_wall ? CLOCK_MONOTONIC : CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* inputs */
static double in3[POOL][9], in30[POOL][900], in14[POOL][196], in910[POOL][90], in16[POOL][256];
static volatile double sink;

static void gen(void)
{
    for (int p = 0; p < POOL; ++p) {
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j <= i; ++j) in3[p][3 * i + j] = in3[p][3 * j + i] = rnd();
        for (int i = 0; i < 30; ++i)
            for (int j = 0; j <= i; ++j) in30[p][30 * i + j] = in30[p][30 * j + i] = rnd();
        for (int i = 0; i < 196; ++i) in14[p][i] = rnd();
        /* 9x10 of rank 6 (gP3P-like 4-dimensional null space) */
        double B[54], C[60];
        for (int i = 0; i < 54; ++i) B[i] = rnd();
        for (int i = 0; i < 60; ++i) C[i] = rnd();
        for (int i = 0; i < 9; ++i)
            for (int j = 0; j < 10; ++j) {
                double s = 0;
                for (int k = 0; k < 6; ++k) s += B[6 * i + k] * C[10 * k + j];
                in910[p][10 * i + j] = s;
            }
        for (int i = 0; i < 256; ++i) in16[p][i] = rnd() + (i % 17 == 0 ? 4.0 : 0.0);
    }
}

static void run(const char *name, int batch)
{
    double w[32], wi[32], V[1024], basis[40], sv[16], LU[256], b[16], rc;
    int piv[16];
    for (int c = 0; c < batch; ++c) {
        int p = c % POOL, st = 0;
        if (!strcmp(name, "sym3_eig")) st = cpose_sym3_eig(in3[p], w, V);
        else if (!strcmp(name, "sym_eig30")) st = cpose_sym_eig(in30[p], 30, w, V);
        else if (!strcmp(name, "sym_eig30_novec")) st = cpose_sym_eig(in30[p], 30, w, NULL);
        else if (!strcmp(name, "eig14")) st = cpose_eig(in14[p], 14, w, wi, V);
        else if (!strcmp(name, "eig14_novec")) st = cpose_eig(in14[p], 14, w, wi, NULL);
        else if (!strcmp(name, "nullspace9x10")) st = cpose_nullspace(in910[p], 9, 10, 4, basis, sv);
        else if (!strcmp(name, "lu16_solve")) {
            memcpy(LU, in16[p], sizeof LU);
            for (int i = 0; i < 16; ++i) b[i] = 1.0;
            st = cpose_lu_factor(LU, 16, piv, &rc);
            if (st == 0) st = cpose_lu_solve(LU, 16, piv, b, 1);
            w[0] = b[0];
        }
        if (st < 0) { fprintf(stderr, "%s failed: %s\n", name, cpose_status_str(st)); exit(1); }
        sink = w[0];
    }
}

int main(int argc, char **argv)
{
    int trials = 101;
    const char *only = NULL, *json = NULL;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--trials") && i + 1 < argc) trials = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--only") && i + 1 < argc) only = argv[++i];
        else if (!strcmp(argv[i], "--json") && i + 1 < argc) json = argv[++i];
        else if (!strcmp(argv[i], "--wall")) use_wall = 1;
        else { fprintf(stderr, "usage: %s [--trials N] [--only NAME] [--json PATH] [--wall]\n", argv[0]); return 2; }
    }
    if (trials < 1) trials = 1;
    if (trials > MAX_TRIALS) trials = MAX_TRIALS;
    gen();
    static const struct { const char *name; int batch; } K[] = {
        { "sym3_eig", 2000 }, { "sym_eig30", 20 }, { "sym_eig30_novec", 50 }, { "eig14", 50 },
        { "eig14_novec", 50 }, { "nullspace9x10", 200 }, { "lu16_solve", 500 },
    };
    FILE *jf = json ? fopen(json, "w") : NULL;
    if (jf) fprintf(jf, "{\n  \"trials\": %d,\n  \"clock\": \"%s\",\n  \"median_ns_per_call\": {", trials,
                    use_wall ? "wall" : "thread_cputime");
    int first = 1;
    printf("%-18s %12s %12s %10s\n", "kernel", "median ns", "min ns", "calls");
    for (size_t k = 0; k < sizeof K / sizeof K[0]; ++k) {
        if (only && strcmp(only, K[k].name)) continue;
        static double t[MAX_TRIALS];
        run(K[k].name, K[k].batch); /* warm-up */
        for (int r = 0; r < trials; ++r) {
            double t0 = now_ns();
            run(K[k].name, K[k].batch);
            t[r] = (now_ns() - t0) / K[k].batch;
        }
        qsort(t, (size_t)trials, sizeof t[0], cmp_double);
        printf("%-18s %12.0f %12.0f %10ld\n", K[k].name, t[trials / 2], t[0], (long)(trials + 1) * K[k].batch);
        if (jf) fprintf(jf, "%s\n    \"%s\": %.1f", first ? "" : ",", K[k].name, t[trials / 2]);
        first = 0;
    }
    if (jf) {
        fprintf(jf, "\n  }\n}\n");
        fclose(jf);
    }
    return 0;
}
