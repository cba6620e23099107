/* C micro-benchmark of gP3P (and central P3P): median ns per solve.
 *
 * usage: bench_gp3p [--calls N] [--method pep14|full|octic|svd|p3p] [--central] [--callgrind N]
 *   default: 200000 timed calls over 1000 distinct seeded instances of the paper's protocol
 *   (cube of side 500, random lines through random points, random rigid motion); each call is timed
 *   individually with CLOCK_MONOTONIC (blocks of 8 calls, to keep the clock overhead < 5 %).
 *   --callgrind N: no timing, just N solves (run under valgrind --tool=callgrind with N and 2N and
 *   divide the difference of the instruction counts by N for a noise-free cost per call).
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cpose/cpose.h>

/* cpose__gp3p_ex is internal (src/gp3p/gp3p_internal.h); its option bit for the SVD null space: */
int cpose__gp3p_ex(const double points_world[9], const double line_dirs[9], const double line_moments[9],
                   const double *origins, unsigned opts, cpose_pose poses[8]);
enum { SVD_NULLSPACE = 256u, PEP14_FULL = 512u };

enum { NINST = 1000, BLOCK = 8 };

static uint64_t rng_state = 0x9E3779B97F4A7C15ull;
static double urand(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * 0x1.0p-53;
}

static void random_rotation(double R[9])
{
    double q[4], n = 0.0;
    do {
        n = 0.0;
        for (int i = 0; i < 4; ++i) { q[i] = 2.0 * urand() - 1.0; n += q[i] * q[i]; }
    } while (n > 1.0 || n < 1e-6);
    n = sqrt(n);
    double w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
    double M[9] = { 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
                    2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                    2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y) };
    memcpy(R, M, sizeof M);
}

typedef struct { double pw[9], d[9], m[9], b[9]; } instance;

static void make_instance(instance *I, int central)
{
    double R[9], t[3];
    random_rotation(R);
    for (int k = 0; k < 3; ++k) t[k] = 500.0 * urand() - 250.0;
    for (int i = 0; i < 3; ++i) {
        double pc[3], d[3], x[3], n = 0.0;
        for (int k = 0; k < 3; ++k) { pc[k] = 500.0 * urand() - 250.0; d[k] = 2.0 * urand() - 1.0; n += d[k] * d[k]; }
        n = sqrt(n);
        double u = 100.0 * urand();
        for (int k = 0; k < 3; ++k) {
            d[k] /= n;
            x[k] = central ? 0.0 : pc[k] - u * d[k];
            if (central) d[k] = pc[k];
            I->d[3 * i + k] = d[k];
            I->b[3 * i + k] = pc[k];
        }
        I->m[3 * i] = x[1] * d[2] - x[2] * d[1];
        I->m[3 * i + 1] = x[2] * d[0] - x[0] * d[2];
        I->m[3 * i + 2] = x[0] * d[1] - x[1] * d[0];
        for (int k = 0; k < 3; ++k) {
            double s = 0.0;
            for (int j = 0; j < 3; ++j) s += R[3 * j + k] * (pc[j] - t[j]);
            I->pw[3 * i + k] = s;
        }
    }
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e9 * (double)ts.tv_sec + (double)ts.tv_nsec;
}

static int solve(const instance *I, const char *method, cpose_pose *P)
{
    if (!strcmp(method, "p3p")) return cpose_p3p(I->pw, I->b, P);
    if (!strcmp(method, "octic")) return cpose__gp3p_ex(I->pw, I->d, I->m, NULL, CPOSE_GP3P_OCTIC, P);
    if (!strcmp(method, "svd")) return cpose__gp3p_ex(I->pw, I->d, I->m, NULL, SVD_NULLSPACE, P);
    if (!strcmp(method, "full")) return cpose__gp3p_ex(I->pw, I->d, I->m, NULL, PEP14_FULL, P);
    return cpose__gp3p_ex(I->pw, I->d, I->m, NULL, CPOSE_GP3P_PEP14, P);
}

int main(int argc, char **argv)
{
    long calls = 200000, cg = 0;
    int central = 0;
    const char *method = "pep14";
    for (int a = 1; a < argc; ++a) {
        if (!strcmp(argv[a], "--calls") && a + 1 < argc) calls = atol(argv[++a]);
        else if (!strcmp(argv[a], "--method") && a + 1 < argc) method = argv[++a];
        else if (!strcmp(argv[a], "--central")) central = 1;
        else if (!strcmp(argv[a], "--callgrind") && a + 1 < argc) cg = atol(argv[++a]);
        else {
            fprintf(stderr, "usage: %s [--calls N] [--method pep14|full|octic|svd|p3p] [--central] [--callgrind N]\n", argv[0]);
            return 2;
        }
    }
    if (!strcmp(method, "p3p")) central = 1;
    static instance inst[NINST];
    for (int i = 0; i < NINST; ++i) make_instance(&inst[i], central);
    cpose_pose P[8];
    long sols = 0;
    if (cg > 0) {
        for (long c = 0; c < cg; ++c) {
            int n = solve(&inst[c % NINST], method, P);
            sols += n > 0 ? n : 0;
        }
        printf("callgrind mode: %ld solves (%s%s), %ld poses\n", cg, method, central ? ", central" : "", sols);
        return 0;
    }
    long nblocks = (calls + BLOCK - 1) / BLOCK;
    double *per = malloc(sizeof(double) * (size_t)nblocks);
    if (!per) return 1;
    for (int i = 0; i < 2000; ++i) solve(&inst[i % NINST], method, P); /* warm up */
    long idx = 0;
    for (long b = 0; b < nblocks; ++b) {
        double t0 = now_ns();
        for (int j = 0; j < BLOCK; ++j) {
            int n = solve(&inst[idx], method, P);
            sols += n > 0 ? n : 0;
            idx = (idx + 1) % NINST;
        }
        per[b] = (now_ns() - t0) / BLOCK;
    }
    double mean = 0.0;
    for (long b = 0; b < nblocks; ++b) mean += per[b];
    mean /= (double)nblocks;
    qsort(per, (size_t)nblocks, sizeof(double), cmp_double);
    printf("%-6s %-8s calls %ld  median %.0f ns/solve  p10 %.0f  p90 %.0f  mean %.0f  (mean poses %.3f)\n", method,
           central ? "central" : "general", nblocks * BLOCK, per[nblocks / 2], per[nblocks / 10],
           per[(9 * nblocks) / 10], mean, (double)sols / (double)(nblocks * BLOCK));
    free(per);
    return 0;
}
