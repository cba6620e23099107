/* Instruction counts and wall time per call of the minimal solvers (issue 9).
 *
 *   bench_minimal_callgrind METHOD NCALLS          run NCALLS calls (for callgrind: the per-call count
 *                                                  is (Ir(2N) - Ir(N)) / N, tools/bench/callgrind_minimal.sh)
 *   bench_minimal_callgrind METHOD NCALLS --time   median wall time per call over rounds
 *   bench_minimal_callgrind METHOD NCALLS --dump F write the instances (per instance the doubles X, O,
 *                                                  D, F: 4 x 9, row i = item i) to file F, for the peer
 *                                                  counts of tools/bench/callgrind_peers.py
 * METHOD: p3p | gp3p_octic | gp3p_pep14 | gp3p_default | octic_only | pep14_only | p3p_persp
 * (p3p_persp: the central case with the points in front of a pinhole camera, z in [100, 600]).
 * (octic_only / pep14_only time the root finders alone on the quadrics of the same instances).
 *
 * The instances follow the paper's protocol (Sec. V-A): camera-frame points and ray origins uniform in
 * a cube of side 500, rays through the points, a uniform random rotation and a translation in the
 * cube; for p3p the rays pass through the centre (bearings = points). They are generated once, up
 * front, by a fixed-seed generator, so runs of N and 2N calls differ only by N solver calls.
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cpose/cpose.h>

#include "../../src/gp3p/gp3p_internal.h"

enum { NINST = 1000 };

static uint64_t rng_state = 0x9e3779b97f4a7c15ULL;
static double urand(void) /* splitmix64 -> [0, 1) */
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return (double)(z >> 11) * 0x1.0p-53;
}
static double nrand(void)
{
    double u1 = urand(), u2 = urand();
    if (u1 < 1e-300)
        u1 = 1e-300;
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

typedef struct {
    double X[9], O[9], D[9], F[9], M[9];
    double k[3][10];
} instance;

static instance inst[NINST];

static void make_instances(int central, int persp)
{
    for (int n = 0; n < NINST; ++n) {
        instance *I = &inst[n];
        double q[4], s = 0.0, R[9], t[3], P[9];
        for (int i = 0; i < 4; ++i)
            q[i] = nrand(), s += q[i] * q[i];
        s = sqrt(s);
        for (int i = 0; i < 4; ++i)
            q[i] /= s;
        const double w = q[0], x = q[1], y = q[2], z = q[3];
        const double Rv[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
                              2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                              2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)};
        memcpy(R, Rv, sizeof R);
        for (int c = 0; c < 3; ++c)
            t[c] = 500.0 * urand() - 250.0;
        for (int i = 0; i < 9; ++i) {
            P[i] = 500.0 * urand() - 250.0;
            if (persp && i % 3 == 2)
                P[i] = 100.0 + 500.0 * urand();
            I->O[i] = central ? 0.0 : 500.0 * urand() - 250.0;
        }
        for (int i = 0; i < 3; ++i) {
            for (int c = 0; c < 3; ++c) {
                I->D[3 * i + c] = P[3 * i + c] - I->O[3 * i + c];
                I->F[3 * i + c] = P[3 * i + c];
                I->X[3 * i + c] = R[c] * (P[3 * i] - t[0]) + R[3 + c] * (P[3 * i + 1] - t[1]) +
                                  R[6 + c] * (P[3 * i + 2] - t[2]);
            }
            cpose_vec3_cross(P + 3 * i, I->D + 3 * i, I->M + 3 * i); /* m = x × d */
        }
        /* quadrics for the root-finder-only modes, through gp3p.c's setup */
        cpose__gp3p_frame fr;
        double F[4][9];
        memset(I->k, 0, sizeof I->k);
        if (cpose__gp3p_frame_setup(I->X, I->D, I->M, &fr) == CPOSE_OK &&
            cpose__gp3p_homography_space(&fr, 0, F) == CPOSE_OK)
            cpose__gp3p_quadric_coeffs(&fr, F, I->k);
    }
}

static double run_one(int method, const instance *I)
{
    cpose_pose poses[8];
    double sol[8][3];
    int n = 0;
    switch (method) {
    case 0: n = cpose_p3p(I->X, I->F, poses); break;
    case 1: n = cpose_gp3p_rays(I->X, I->O, I->D, CPOSE_GP3P_OCTIC, poses); break;
    case 2: n = cpose_gp3p_rays(I->X, I->O, I->D, CPOSE_GP3P_PEP14, poses); break;
    case 3: n = cpose_gp3p_rays(I->X, I->O, I->D, 0u, poses); break;
    case 4: n = cpose__quadrics_octic(I->k, sol, 8); return n > 0 ? n + sol[0][0] : n;
    case 5: n = cpose__quadrics_pep14(I->k, sol, 8); return n > 0 ? n + sol[0][0] : n;
    case 6: n = cpose_p3p(I->X, I->F, poses); break;
    default: return 0.0;
    }
    return n > 0 ? n + poses[0].t[0] : n;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    static const char *names[] = {"p3p", "gp3p_octic", "gp3p_pep14", "gp3p_default", "octic_only", "pep14_only",
                                  "p3p_persp"};
    if (argc < 3) {
        fprintf(stderr, "usage: %s METHOD NCALLS [--time]\n", argv[0]);
        return 2;
    }
    int method = -1;
    for (int i = 0; i < 7; ++i)
        if (strcmp(argv[1], names[i]) == 0)
            method = i;
    const long ncalls = atol(argv[2]);
    if (method < 0 || ncalls <= 0) {
        fprintf(stderr, "unknown method or bad count\n");
        return 2;
    }
    make_instances(method == 0 || method == 6, method == 6);
    double check = 0.0;
    if (argc > 4 && strcmp(argv[3], "--dump") == 0) {
        FILE *fp = fopen(argv[4], "wb");
        if (!fp)
            return 1;
        for (int i = 0; i < NINST; ++i)
            if (fwrite(inst[i].X, sizeof(double), 9, fp) != 9 || fwrite(inst[i].O, sizeof(double), 9, fp) != 9 ||
                fwrite(inst[i].D, sizeof(double), 9, fp) != 9 || fwrite(inst[i].F, sizeof(double), 9, fp) != 9)
                return 1;
        return fclose(fp) == 0 ? 0 : 1;
    }
    if (argc > 3 && strcmp(argv[3], "--time") == 0) {
        /* rounds of NINST calls; per-call time of each round; median over rounds */
        long rounds = ncalls / NINST;
        if (rounds < 5)
            rounds = 5;
        double *per = malloc(sizeof(double) * (size_t)rounds);
        if (!per)
            return 1;
        for (long r = 0; r < rounds; ++r) {
            struct timespec t0, t1;
            clock_gettime(CLOCK_MONOTONIC, &t0);
            for (int i = 0; i < NINST; ++i)
                check += run_one(method, &inst[i]);
            clock_gettime(CLOCK_MONOTONIC, &t1);
            per[r] = ((double)(t1.tv_sec - t0.tv_sec) * 1e9 + (double)(t1.tv_nsec - t0.tv_nsec)) / NINST;
        }
        qsort(per, (size_t)rounds, sizeof per[0], cmp_double);
        printf("%s: median %.1f ns per call over %ld rounds of %d calls (min %.1f, max %.1f) check %.6g\n",
               names[method], per[rounds / 2], rounds, NINST, per[0], per[rounds - 1], check);
        free(per);
        return 0;
    }
    for (long c = 0; c < ncalls; ++c)
        check += run_one(method, &inst[c % NINST]);
    printf("%s: %ld calls, check %.6g\n", names[method], ncalls, check);
    return 0;
}
