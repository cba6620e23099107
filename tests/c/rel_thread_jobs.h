/* Reentrancy / thread-safety jobs shared by tests/c/test_threads.c (short counts, ctest) and
 * tools/bench/thread_stress.c (the full 4 threads x 1e5 calls per solver).
 *
 * Every job calls one public entry point on one of RJ_NINST shared, read-only instances and writes
 * everything the call produced (return value and outputs, into a zeroed buffer) to `out`. The
 * reference output of each instance is computed single-threaded first; then nthreads threads run the
 * same job concurrently on the same shared inputs and compare every call's output byte for byte with
 * the reference. Any difference (a data race through hidden static state, an uninitialised read, ...)
 * counts as a mismatch. */
#ifndef CPOSE_REL_THREAD_JOBS_H
#define CPOSE_REL_THREAD_JOBS_H

#include <pthread.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "rel_instances.h"

enum { RJ_NINST = 8, RJ_OUT = 2048 };

static ri_gp3p rj_g[RJ_NINST], rj_gc[RJ_NINST];
static ri_rel rj_rel[RJ_NINST], rj_rel7[RJ_NINST];
static ri_homog rj_h[RJ_NINST];

static void rj_init(void)
{
    ri_rng g = {424242};
    for (int i = 0; i < RJ_NINST; ++i) {
        ri_make_gp3p(&g, 0, &rj_g[i]);
        ri_make_gp3p(&g, 1, &rj_gc[i]);
        ri_make_rel(&g, 24, 1.0, 0, &rj_rel[i]);
        ri_make_rel(&g, 7, 1.0, 0, &rj_rel7[i]);
        ri_make_homog(&g, 16, &rj_h[i]);
        /* a little noise so the estimators iterate */
        for (size_t k = 0; k < 3 * rj_rel[i].n; ++k) rj_rel[i].x2[k] += 1e-4 * ri_normal(&g) * (k % 3 != 2);
        for (size_t k = 0; k < 3 * rj_h[i].np; ++k) rj_h[i].x2[k] += 1e-4 * ri_normal(&g) * (k % 3 != 2);
    }
}

#define RJ_PUT(out, r) memcpy((out), &(r), sizeof(int))
typedef int (*rj_fn)(int k, unsigned char *out);

static int rj_gp3p(int k, unsigned char *out)
{
    const ri_gp3p *I = &rj_g[k];
    int r = cpose_gp3p(I->pw, I->d, I->m, (cpose_pose *)(void *)(out + 8));
    RJ_PUT(out, r);
    return r;
}
static int rj_rays_flags(int k, unsigned char *out, unsigned flags)
{
    const ri_gp3p *I = &rj_g[k];
    int r = cpose_gp3p_rays(I->pw, I->o, I->d, flags, (cpose_pose *)(void *)(out + 8));
    RJ_PUT(out, r);
    return r;
}
static int rj_rays(int k, unsigned char *out) { return rj_rays_flags(k, out, 0u); }
static int rj_rays_front_pep14(int k, unsigned char *out) { return rj_rays_flags(k, out, CPOSE_FRONT_ONLY | CPOSE_GP3P_PEP14); }
static int rj_rays_octic(int k, unsigned char *out) { return rj_rays_flags(k, out, CPOSE_GP3P_OCTIC); }
static int rj_p3p(int k, unsigned char *out)
{
    const ri_gp3p *I = &rj_gc[k];
    int r = cpose_p3p(I->pw, I->d, (cpose_pose *)(void *)(out + 8));
    RJ_PUT(out, r);
    return r;
}
static int rj_batch(int k, unsigned char *out)
{
    const ri_gp3p *I = &rj_g[k];
    int *counts = (int *)(void *)(out + 8);
    int r = cpose_gp3p_batch(I->pw, I->d, I->m, 1, (cpose_pose *)(void *)(out + 16), counts);
    RJ_PUT(out, r);
    return r;
}
static int rj_dlt(int k, unsigned char *out)
{
    const ri_homog *I = &rj_h[k];
    int r = cpose_homography_dlt(I->x1, I->x2, I->np, (double *)(void *)(out + 8));
    RJ_PUT(out, r);
    return r;
}
/* structs with padding (an int after doubles) are packed field by field: padding bytes are unspecified */
static int rj_decompose(int k, unsigned char *out)
{
    const ri_homog *I = &rj_h[k];
    cpose_homography_motion m[4];
    int r = cpose_homography_decompose(I->H, I->x1, I->x2, I->np, m);
    RJ_PUT(out, r);
    double *o = (double *)(void *)(out + 8);
    for (int q = 0; q < r && q < 4; ++q) {
        memcpy(o, m[q].R, sizeof m[q].R); o += 9;
        memcpy(o, m[q].t_over_d, sizeof m[q].t_over_d); o += 3;
        memcpy(o, m[q].normal, sizeof m[q].normal); o += 3;
        *o++ = (double)m[q].pure_rotation;
    }
    return r;
}
static int rj_known_plane(int k, unsigned char *out)
{
    const ri_homog *I = &rj_h[k];
    int r = cpose_homography_decompose_known_plane(I->H, I->plane, (cpose_pose *)(void *)(out + 8));
    RJ_PUT(out, r);
    return r;
}
static int rj_normalize(int k, unsigned char *out)
{
    const double K[9] = {520 + k, 0.25, 320, 0, 515, 240, 0, 0, 1};
    double p[2 * 24];
    for (int i = 0; i < 24; ++i) { p[2 * i] = rj_rel[k].x1[3 * i] * 500 + 320; p[2 * i + 1] = rj_rel[k].x1[3 * i + 1] * 500 + 240; }
    int r = cpose_normalize_points(K, p, 24, (double *)(void *)(out + 8));
    RJ_PUT(out, r);
    return r;
}
static int rj_8pt(int k, unsigned char *out)
{
    const ri_rel *I = &rj_rel[k];
    int r = cpose_essential_8pt(I->x1, I->x2, I->n, (double *)(void *)(out + 8));
    RJ_PUT(out, r);
    return r;
}
static int rj_7pt(int k, unsigned char *out)
{
    const ri_rel *I = &rj_rel7[k];
    int r = cpose_essential_7pt(I->x1, I->x2, (double(*)[9])(void *)(out + 8));
    RJ_PUT(out, r);
    return r;
}
static int rj_from_e(int k, unsigned char *out)
{
    const ri_rel *I = &rj_rel[k];
    int r = cpose_relpose_from_essential(I->E, I->x1, I->x2, I->n, (cpose_pose *)(void *)(out + 8));
    RJ_PUT(out, r);
    return r;
}
static int rj_emmg(int k, unsigned char *out)
{
    const ri_rel *I = &rj_rel[k];
    int r = cpose_relpose_emmg(I->x1, I->x2, I->n, NULL, NULL, (cpose_relpose_result *)(void *)(out + 8));
    RJ_PUT(out, r);
    return r;
}
static int rj_rel7pt(int k, unsigned char *out)
{
    const ri_rel *I = &rj_rel7[k];
    int r = cpose_relpose_7pt(I->x1, I->x2, CPOSE_RELPOSE_7PT_MIN_COST, (cpose_relpose_result *)(void *)(out + 8));
    RJ_PUT(out, r);
    return r;
}
static int rj_lin(int k, unsigned char *out)
{
    const ri_rel *I = &rj_rel[k];
    int r = cpose_relpose_lin(I->x1, I->x2, I->n, (cpose_relpose_result *)(void *)(out + 8));
    RJ_PUT(out, r);
    return r;
}
static int rj_alg(int k, unsigned char *out)
{
    const ri_rel *I = &rj_rel[k];
    int r = cpose_relpose_algebraic_error(I->x1, I->x2, I->n, I->E, (double *)(void *)(out + 8));
    RJ_PUT(out, r);
    return r;
}
static int rj_sdp(int k, unsigned char *out)
{
    const ri_rel *I = &rj_rel[k];
    cpose_sdp_report rep;
    int r = cpose_relpose_sdp(I->x1, I->x2, I->n, NULL, (cpose_relpose_result *)(void *)(out + 8), &rep);
    RJ_PUT(out, r);
    double *o = (double *)(void *)(out + 8 + sizeof(cpose_relpose_result) + 8);
    o[0] = rep.lower_bound; o[1] = rep.gap; o[2] = rep.certified; o[3] = rep.iterations; o[4] = rep.path;
    o[5] = rep.primal_residual; o[6] = rep.dual_residual;
    return r;
}
static int rj_sym_eig(int k, unsigned char *out)
{
    double A[100];
    for (int i = 0; i < 10; ++i)
        for (int j = 0; j < 10; ++j) A[10 * i + j] = rj_rel[k].x1[(3 * (i + j)) % 72] + (i == j) * k;
    int r = cpose_sym_eig(A, 10, (double *)(void *)(out + 8), (double *)(void *)(out + 8 + 80));
    RJ_PUT(out, r);
    return r;
}
static int rj_eig(int k, unsigned char *out)
{
    double A[100];
    for (int i = 0; i < 100; ++i) A[i] = rj_rel[k].x2[i % 72] - 0.5 * rj_rel[k].x1[(i * 7) % 72];
    int r = cpose_eig(A, 10, (double *)(void *)(out + 8), (double *)(void *)(out + 88), (double *)(void *)(out + 168));
    RJ_PUT(out, r);
    return r;
}
static int rj_svd(int k, unsigned char *out)
{
    double A[90];
    for (int i = 0; i < 90; ++i) A[i] = rj_rel[k].x2[i % 72] * rj_rel[k].x1[(i * 5) % 72];
    int r = cpose_svd_jacobi(A, 10, 9, (double *)(void *)(out + 8), (double *)(void *)(out + 8 + 72));
    RJ_PUT(out, r);
    return r;
}

typedef struct {
    const char *name;
    rj_fn fn;
    int cost; /* rough relative cost: the short test divides its call count by it */
} rj_job;

static const rj_job rj_jobs[] = {
    {"cpose_gp3p", rj_gp3p, 2},
    {"cpose_gp3p_rays", rj_rays, 2},
    {"cpose_gp3p_rays FRONT|PEP14", rj_rays_front_pep14, 2},
    {"cpose_gp3p_rays OCTIC", rj_rays_octic, 1},
    {"cpose_p3p", rj_p3p, 1},
    {"cpose_gp3p_batch", rj_batch, 2},
    {"cpose_homography_dlt", rj_dlt, 1},
    {"cpose_homography_decompose", rj_decompose, 1},
    {"cpose_homography_decompose_known_plane", rj_known_plane, 1},
    {"cpose_normalize_points", rj_normalize, 1},
    {"cpose_essential_8pt", rj_8pt, 1},
    {"cpose_essential_7pt", rj_7pt, 1},
    {"cpose_relpose_from_essential", rj_from_e, 1},
    {"cpose_relpose_emmg", rj_emmg, 4},
    {"cpose_relpose_7pt", rj_rel7pt, 1},
    {"cpose_relpose_lin", rj_lin, 1},
    {"cpose_relpose_algebraic_error", rj_alg, 1},
    {"cpose_relpose_sdp", rj_sdp, 200},
    {"cpose_sym_eig (10x10)", rj_sym_eig, 2},
    {"cpose_eig (10x10)", rj_eig, 4},
    {"cpose_svd_jacobi (10x9)", rj_svd, 2},
};
enum { RJ_NJOBS = (int)(sizeof rj_jobs / sizeof rj_jobs[0]) };

typedef struct {
    const rj_job *job;
    long calls;
    const double (*ref)[RJ_OUT / sizeof(double)];
    long mismatches;
    int thread;
} rj_arg;

static void *rj_worker(void *p)
{
    rj_arg *a = (rj_arg *)p;
    double outd[RJ_OUT / sizeof(double)]; /* double storage: the casts in the jobs are aligned */
    unsigned char *out = (unsigned char *)outd;
    for (long i = 0; i < a->calls; ++i) {
        int k = (int)((i + a->thread) % RJ_NINST); /* threads work on different instances at the same moment */
        memset(out, 0, RJ_OUT);
        a->job->fn(k, out);
        if (memcmp(out, a->ref[k], RJ_OUT) != 0) a->mismatches++;
    }
    return NULL;
}

/* Run one job: reference single-threaded, then nthreads x calls concurrently. Returns the number of
 * mismatching calls (-1 if a thread could not be created); *seconds receives the wall time. */
static long rj_run(const rj_job *job, int nthreads, long calls, double *seconds, int *ref_status)
{
    static double ref[RJ_NINST][RJ_OUT / sizeof(double)];
    for (int k = 0; k < RJ_NINST; ++k) {
        memset(ref[k], 0, RJ_OUT);
        int r = job->fn(k, (unsigned char *)ref[k]);
        if (k == 0) *ref_status = r;
    }
    pthread_t th[16];
    rj_arg args[16];
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    int started = 0;
    for (int t = 0; t < nthreads && t < 16; ++t) {
        args[t].job = job;
        args[t].calls = calls;
        args[t].ref = (const double(*)[RJ_OUT / sizeof(double)])ref;
        args[t].mismatches = 0;
        args[t].thread = t;
        if (pthread_create(&th[t], NULL, rj_worker, &args[t]) != 0) break;
        started++;
    }
    long mism = 0;
    for (int t = 0; t < started; ++t) {
        pthread_join(th[t], NULL);
        mism += args[t].mismatches;
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    *seconds = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    return started == nthreads ? mism : -1;
}

#endif
