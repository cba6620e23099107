/* C micro-benchmark of gP3P (and central P3P): median ns per solve.
 *
 * usage: bench_gp3p [--calls N] [--method default|pep14|full|octic|svd|p3p] [--opts BITS] [--central]
 *                   [--callgrind N] [--accuracy N]
 *   method: default = no method flag (octic roots, direct known-plane pose); pep14 = CPOSE_GP3P_PEP14
 *   (the paper's eigenproblem and Ma et al.'s decomposition); octic = CPOSE_GP3P_OCTIC; full = the
 *   literal 14x14 eigenproblem; svd = PEP14 with the SVD null space; --opts ORs internal option bits of
 *   src/gp3p/gp3p_internal.h (1024 direct pose, 2048 Ma pose, 4096 no polish, 8192 always polish).
 *   default: 200000 timed calls over 1000 distinct seeded instances of the paper's protocol
 *   (cube of side 500, random lines through random points, random rigid motion); each call is timed
 *   individually with CLOCK_MONOTONIC (blocks of 8 calls, to keep the clock overhead < 5 %).
 *   --callgrind N: no timing, just N solves (run under valgrind --tool=callgrind with N and 2N and
 *   divide the difference of the instruction counts by N for a noise-free cost per call).
 *   --accuracy N: N fresh seeded instances with their ground truth: failures (no pose within 1e-6 in
 *   angle and |dt|/500), median / p99 / max rotation error of the best pose, worst incidence of any
 *   returned pose (distance to the line / (500 + |p_c|)), mean number of poses.
 *   --far D: instances with far points instead (rig of size 50, points at depth D with spread 500;
 *   translation errors relative to D).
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

typedef struct { double pw[9], d[9], m[9], b[9], R[9], t[3]; } instance;

static void random_motion(instance *I, double R[9], double t[3])
{
    random_rotation(R);
    for (int k = 0; k < 3; ++k) t[k] = 500.0 * urand() - 250.0;
    memcpy(I->R, R, 9 * sizeof R[0]);
    memcpy(I->t, t, 3 * sizeof t[0]);
}

/* Far points (--far D): a rig of size 50 (ray origins in [-25, 25]^3) looking at points (0, 0, D) +
 * U[-250, 250]^3 (spread 500), rays from the origins through the points; random rigid motion. */
static double far_depth = 0.0;

static void make_far_instance(instance *I)
{
    double R[9], t[3];
    random_motion(I, R, t);
    for (int i = 0; i < 3; ++i) {
        double pc[3], o[3], d[3];
        for (int k = 0; k < 3; ++k) {
            pc[k] = 500.0 * urand() - 250.0 + (k == 2 ? far_depth : 0.0);
            o[k] = 50.0 * urand() - 25.0;
            d[k] = pc[k] - o[k];
        }
        double n = cpose_vec3_norm(d);
        for (int k = 0; k < 3; ++k) {
            d[k] /= n;
            I->d[3 * i + k] = d[k];
            I->b[3 * i + k] = pc[k];
            I->pw[3 * i + k] = R[k] * (pc[0] - t[0]) + R[3 + k] * (pc[1] - t[1]) + R[6 + k] * (pc[2] - t[2]);
        }
        cpose_vec3_cross(o, d, I->m + 3 * i);
    }
}

static void make_instance(instance *I, int central)
{
    if (far_depth > 0.0) {
        make_far_instance(I);
        return;
    }
    double R[9], t[3];
    random_motion(I, R, t);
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

static unsigned method_opts(const char *method)
{
    if (!strcmp(method, "pep14")) return CPOSE_GP3P_PEP14;
    if (!strcmp(method, "octic")) return CPOSE_GP3P_OCTIC;
    if (!strcmp(method, "svd")) return CPOSE_GP3P_PEP14 | SVD_NULLSPACE;
    if (!strcmp(method, "full")) return PEP14_FULL;
    return 0u;
}

static int solve(const instance *I, const char *method, unsigned opts, cpose_pose *P)
{
    if (!strcmp(method, "p3p")) return cpose_p3p(I->pw, I->b, P);
    return cpose__gp3p_ex(I->pw, I->d, I->m, NULL, opts, P);
}

static int accuracy(long n, int central, const char *method, unsigned opts)
{
    double *rot = malloc(sizeof(double) * (size_t)n);
    if (!rot) return 1;
    long fail = 0, sols = 0, errs = 0;
    double worst_inc = 0.0;
    for (long c = 0; c < n; ++c) {
        instance I;
        make_instance(&I, central);
        cpose_pose P[8];
        int ns = solve(&I, method, opts, P);
        if (ns < 0) { ++errs; ns = 0; }
        sols += ns;
        double best = INFINITY, bt = INFINITY;
        for (int j = 0; j < ns; ++j) {
            double a = cpose_rotation_angle(P[j].R, I.R), dt = 0.0;
            for (int k = 0; k < 3; ++k) dt += (P[j].t[k] - I.t[k]) * (P[j].t[k] - I.t[k]);
            dt = sqrt(dt) / fmax(500.0, far_depth);
            if (fmax(a, dt) < fmax(best, bt)) { best = a; bt = dt; }
            for (int i = 0; i < 3; ++i) { /* incidence: d x p_c = -m (m = x x d) */
                double pc[3], r[3];
                cpose_mat3_vec(P[j].R, I.pw + 3 * i, pc);
                for (int k = 0; k < 3; ++k) pc[k] += P[j].t[k];
                const double *d = I.d + 3 * i, *m = I.m + 3 * i;
                cpose_vec3_cross(d, pc, r);
                for (int k = 0; k < 3; ++k) r[k] += m[k];
                double e = cpose_vec3_norm(r) / cpose_vec3_norm(d) / (500.0 + cpose_vec3_norm(pc));
                if (e > worst_inc) worst_inc = e;
            }
        }
        if (!(best <= 1e-6 && bt <= 1e-6)) ++fail;
        rot[c] = best;
    }
    qsort(rot, (size_t)n, sizeof(double), cmp_double);
    printf("%-6s opts %5u %-8s trials %ld  failures %ld (%.2e)  rot median %.3g  p99 %.3g  p99.9 %.3g  "
           "worst incidence %.2g  mean poses %.4f  errors %ld\n",
           method, opts, central ? "central" : "general", n, fail, (double)fail / (double)n, rot[n / 2],
           rot[(99 * n) / 100], rot[(999 * n) / 1000], worst_inc, (double)sols / (double)n, errs);
    free(rot);
    return 0;
}

int main(int argc, char **argv)
{
    long calls = 200000, cg = 0, acc = 0;
    unsigned extra = 0u;
    int central = 0;
    const char *method = "default";
    for (int a = 1; a < argc; ++a) {
        if (!strcmp(argv[a], "--calls") && a + 1 < argc) calls = atol(argv[++a]);
        else if (!strcmp(argv[a], "--method") && a + 1 < argc) method = argv[++a];
        else if (!strcmp(argv[a], "--central")) central = 1;
        else if (!strcmp(argv[a], "--far") && a + 1 < argc) far_depth = atof(argv[++a]);
        else if (!strcmp(argv[a], "--callgrind") && a + 1 < argc) cg = atol(argv[++a]);
        else if (!strcmp(argv[a], "--accuracy") && a + 1 < argc) acc = atol(argv[++a]);
        else if (!strcmp(argv[a], "--opts") && a + 1 < argc) extra = (unsigned)strtoul(argv[++a], NULL, 0);
        else {
            fprintf(stderr, "usage: %s [--calls N] [--method default|pep14|full|octic|svd|p3p] [--opts BITS] [--central] [--callgrind N] [--accuracy N] [--far D]\n", argv[0]);
            return 2;
        }
    }
    if (!strcmp(method, "p3p")) central = 1;
    unsigned opts = method_opts(method) | extra;
    if (acc > 0) return accuracy(acc, central, method, opts);
    static instance inst[NINST];
    for (int i = 0; i < NINST; ++i) make_instance(&inst[i], central);
    cpose_pose P[8];
    long sols = 0;
    if (cg > 0) {
        for (long c = 0; c < cg; ++c) {
            int n = solve(&inst[c % NINST], method, opts, P);
            sols += n > 0 ? n : 0;
        }
        printf("callgrind mode: %ld solves (%s%s), %ld poses\n", cg, method, central ? ", central" : "", sols);
        return 0;
    }
    long nblocks = (calls + BLOCK - 1) / BLOCK;
    double *per = malloc(sizeof(double) * (size_t)nblocks);
    if (!per) return 1;
    for (int i = 0; i < 2000; ++i) solve(&inst[i % NINST], method, opts, P); /* warm up */
    long idx = 0;
    for (long b = 0; b < nblocks; ++b) {
        double t0 = now_ns();
        for (int j = 0; j < BLOCK; ++j) {
            int n = solve(&inst[idx], method, opts, P);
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
