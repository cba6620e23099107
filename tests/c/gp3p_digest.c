/* Digest of the minimal solvers' outputs on fixed-seed instances, for comparing two builds bit for
 * bit: the two-lane kernels of gp3p_internal.h (SSE2 vector type with GNU C) against their portable
 * form (-DCPOSE__GP3P_NO_VEC, the code a compiler without GNU vector extensions runs). The header
 * promises that both do the same IEEE operations in the same order; ctest builds this file both
 * ways and fails when the two printed digests differ (tests/CMakeLists.txt, gp3p_portable_identical).
 * Instances: generic generalized cameras, central ones, a small rig with far points, nearly parallel
 * rays, and noisy data (so that poses are dropped by the validation and the polish runs). */
#include <stdio.h>
#include <stdlib.h>

#include "testutil.h"

typedef struct {
    uint64_t h;
    long calls, poses;
} digest;

static void feed(digest *d, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; ++i) d->h = (d->h ^ b[i]) * 0x100000001b3ULL; /* FNV-1a */
}
static void feed_result(digest *d, int r, const cpose_pose *P)
{
    feed(d, &r, sizeof r);
    d->calls++;
    for (int q = 0; q < r; ++q) feed(d, &P[q], sizeof P[q]), d->poses++;
}

int main(int argc, char **argv)
{
    long n = argc > 1 ? strtol(argv[1], NULL, 10) : 20000;
    tu_rng g;
    tu_seed(&g, 20261212);
    digest d = {0xcbf29ce484222325ULL, 0, 0};
    static const unsigned flags[4] = {0u, CPOSE_FRONT_ONLY, CPOSE_GP3P_POLISH, CPOSE_FRONT_ONLY | CPOSE_GP3P_POLISH};
    for (long it = 0; it < n; ++it) {
        const int kind = (int)(it % 5); /* 0 generic, 1 central, 2 far points, 3 nearly parallel, 4 noisy */
        double R[9], t[3], pw[9], o[9], dir[9], m[9];
        tu_rotation(&g, R);
        for (int k = 0; k < 3; ++k) t[k] = tu_range(&g, -1, 1);
        const double rig = kind == 1 ? 0.0 : kind == 2 ? 0.05 : 1.0, depth = kind == 2 ? 200.0 : 6.0;
        for (int i = 0; i < 3; ++i) {
            double pc[3];
            for (int k = 0; k < 3; ++k) o[3 * i + k] = rig * tu_range(&g, -1, 1);
            if (kind == 3) /* three points in a narrow cone around one direction */
                pc[0] = tu_range(&g, -1e-4, 1e-4) * depth, pc[1] = tu_range(&g, -1e-4, 1e-4) * depth, pc[2] = depth;
            else
                pc[0] = tu_range(&g, -2, 2), pc[1] = tu_range(&g, -2, 2), pc[2] = tu_range(&g, 0.5 * depth, 1.5 * depth);
            for (int k = 0; k < 3; ++k) dir[3 * i + k] = pc[k] - o[3 * i + k];
            if (kind == 4)
                for (int k = 0; k < 3; ++k) dir[3 * i + k] += tu_range(&g, -0.05, 0.05);
            /* world point: p_w = R^T (p_c - t) */
            for (int k = 0; k < 3; ++k)
                pw[3 * i + k] = R[k] * (pc[0] - t[0]) + R[3 + k] * (pc[1] - t[1]) + R[6 + k] * (pc[2] - t[2]);
            const double *a = o + 3 * i, *b = dir + 3 * i;
            m[3 * i] = a[1] * b[2] - a[2] * b[1], m[3 * i + 1] = a[2] * b[0] - a[0] * b[2],
                  m[3 * i + 2] = a[0] * b[1] - a[1] * b[0];
        }
        cpose_pose P[8];
        for (int f = 0; f < 4; ++f) feed_result(&d, cpose_gp3p_rays(pw, o, dir, flags[f], P), P);
        feed_result(&d, cpose_gp3p(pw, dir, m, P), P);
        /* the central solver on the same points, bearings from the camera centre */
        double bearing[9];
        for (int i = 0; i < 3; ++i)
            for (int k = 0; k < 3; ++k) bearing[3 * i + k] = dir[3 * i + k] + o[3 * i + k];
        feed_result(&d, cpose_p3p(pw, bearing, P), P);
    }
    printf("digest %016llx calls %ld poses %ld\n", (unsigned long long)d.h, d.calls, d.poses);
    return 0;
}
