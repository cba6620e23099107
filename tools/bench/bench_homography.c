/* bench_homography: exactness on random planar scenes and time per decomposition.
 *
 * Scenes: plane n^T X1 = d (n uniform on S^2, d log-uniform in [0.1, 10]); rotation with angle uniform
 * in [0, pi] about a uniform axis; translation t = |t| u with u uniform on S^2 and |t|/d log-uniform in
 * [1e-6, 1e3] (tiny to large baselines; about a third of the scenes put the cameras on opposite sides
 * of the plane, det H < 0). H = lambda (R + (t/d) n^T) with lambda = +-10^U(-3,3).
 * Modes:
 *   nopts: H with lambda > 0, no points: the true motion must be one of the four solutions;
 *   pts:   H with a random sign, 8 plane points (bearings x1 = X1, x2 = X2): the sign is fixed by the
 *          points and the true motion must be among the (at most 2) returned solutions;
 *   known: cpose_homography_decompose_known_plane with the true plane, lambda > 0.
 * Error of a candidate (scale-aware, i.e. relative to what a rounding of H can determine):
 *   max( angle(R, R0), |t/d - t0/d| / max(1, |t0/d|), angle(n, n0) * min(1, |t0/d|) )
 * for the true (R0, t0, n0); for the known plane, max( angle(R, R0), |t - t0| / (d max(1, |t0/d|)) ).
 * A scene fails when no returned candidate is within --tol (default 1e-9).
 * Usage: bench_homography [--trials N] [--timing N] [--seed S] [--tol T] [--json PATH]
 *        bench_homography --calls N [--mode nopts|pts|known]
 * --calls: only N calls of one entry point over 1000 pre-generated scenes, for instruction counts:
 * valgrind --tool=callgrind with N and 2N calls, (I(2N) - I(N)) / N is the cost of one call.
 */
#define _POSIX_C_SOURCE 199309L
#include <cpose/cpose.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define PI 3.14159265358979323846

typedef struct { uint64_t s[4]; } rng_t;
static uint64_t sm64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}
static void rng_seed(rng_t *g, uint64_t seed)
{
    for (int i = 0; i < 4; ++i) g->s[i] = sm64(&seed);
}
static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
static uint64_t rng_next(rng_t *g)
{
    uint64_t *s = g->s, r = rotl(s[1] * 5, 7) * 9, t = s[1] << 17;
    s[2] ^= s[0]; s[3] ^= s[1]; s[1] ^= s[2]; s[0] ^= s[3];
    s[2] ^= t; s[3] = rotl(s[3], 45);
    return r;
}
static double uni(rng_t *g) { return (double)(rng_next(g) >> 11) * 0x1.0p-53; }
static double gauss(rng_t *g)
{
    double u1 = uni(g), u2 = uni(g);
    if (u1 < 1e-300) u1 = 1e-300;
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}
static void unit3(rng_t *g, double v[3])
{
    double n;
    do {
        for (int i = 0; i < 3; ++i) v[i] = gauss(g);
        n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    } while (n < 1e-8);
    for (int i = 0; i < 3; ++i) v[i] /= n;
}
static void rot_axis_angle(const double a[3], double th, double R[9])
{
    double c = cos(th), s = sin(th), C = 1 - c, x = a[0], y = a[1], z = a[2];
    R[0] = c + x * x * C;     R[1] = x * y * C - z * s; R[2] = x * z * C + y * s;
    R[3] = y * x * C + z * s; R[4] = c + y * y * C;     R[5] = y * z * C - x * s;
    R[6] = z * x * C - y * s; R[7] = z * y * C + x * s; R[8] = c + z * z * C;
}

typedef struct {
    double R[9], t[3], n[3], d, H[9], x1[24], x2[24], plane[4];
} scene;

static void make_scene(rng_t *g, scene *S, int random_sign)
{
    double ax[3];
    unit3(g, S->n);
    S->d = pow(10.0, -1.0 + 2.0 * uni(g));
    unit3(g, ax);
    rot_axis_angle(ax, PI * uni(g), S->R);
    double u[3];
    unit3(g, u);
    double mag = S->d * pow(10.0, -6.0 + 9.0 * uni(g));
    for (int k = 0; k < 3; ++k) S->t[k] = mag * u[k];
    double lam = pow(10.0, -3.0 + 6.0 * uni(g));
    if (random_sign && uni(g) < 0.5) lam = -lam;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) S->H[3 * i + j] = lam * (S->R[3 * i + j] + S->t[i] * S->n[j] / S->d);
    /* 8 plane points in a disc of radius d around the foot point d n */
    double e1[3], e2[3], a[3] = { 1, 0, 0 };
    if (fabs(S->n[0]) > 0.6) { a[0] = 0; a[1] = 1; }
    cpose_vec3_cross(S->n, a, e1);
    double ne = cpose_vec3_norm(e1);
    for (int k = 0; k < 3; ++k) e1[k] /= ne;
    cpose_vec3_cross(S->n, e1, e2);
    for (int i = 0; i < 8; ++i) {
        double r = S->d * sqrt(uni(g)), ph = 6.283185307179586 * uni(g), X[3], Y[3];
        for (int k = 0; k < 3; ++k) X[k] = S->d * S->n[k] + r * (cos(ph) * e1[k] + sin(ph) * e2[k]);
        cpose_mat3_vec(S->R, X, Y);
        for (int k = 0; k < 3; ++k) {
            S->x1[3 * i + k] = X[k];
            S->x2[3 * i + k] = Y[k] + S->t[k];
        }
    }
    for (int k = 0; k < 3; ++k) S->plane[k] = S->n[k];
    S->plane[3] = S->d;
}

static double angle3(const double a[3], const double b[3])
{
    double c[3];
    cpose_vec3_cross(a, b, c);
    return atan2(cpose_vec3_norm(c), cpose_vec3_dot(a, b));
}

static double motion_err(const scene *S, const cpose_homography_motion *m)
{
    double td[3], dt[3];
    for (int k = 0; k < 3; ++k) {
        td[k] = S->t[k] / S->d;
        dt[k] = m->t_over_d[k] - td[k];
    }
    double ntd = cpose_vec3_norm(td);
    double eR = cpose_rotation_angle(m->R, S->R);
    double et = cpose_vec3_norm(dt) / (ntd > 1.0 ? ntd : 1.0);
    double en = m->pure_rotation ? PI : angle3(m->normal, S->n);
    en *= ntd < 1.0 ? ntd : 1.0;
    double e = eR > et ? eR : et;
    return e > en ? e : en;
}

static double best_err(const scene *S, const cpose_homography_motion *m, int k)
{
    double b = HUGE_VAL;
    for (int i = 0; i < k; ++i) {
        double e = motion_err(S, &m[i]);
        if (e < b) b = e;
    }
    return b;
}

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e9 * (double)ts.tv_sec + (double)ts.tv_nsec;
}

static int cmpd(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    long trials = 1000000, timing = 200000;
    uint64_t seed = 20261212;
    double tol = 1e-9;
    const char *json = NULL, *mode = "nopts";
    long calls = -1;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--trials") && i + 1 < argc) trials = atol(argv[++i]);
        else if (!strcmp(argv[i], "--timing") && i + 1 < argc) timing = atol(argv[++i]);
        else if (!strcmp(argv[i], "--seed") && i + 1 < argc) seed = strtoull(argv[++i], NULL, 10);
        else if (!strcmp(argv[i], "--tol") && i + 1 < argc) tol = atof(argv[++i]);
        else if (!strcmp(argv[i], "--json") && i + 1 < argc) json = argv[++i];
        else if (!strcmp(argv[i], "--calls") && i + 1 < argc) calls = atol(argv[++i]);
        else if (!strcmp(argv[i], "--mode") && i + 1 < argc) mode = argv[++i];
        else {
            fprintf(stderr, "usage: %s [--trials N] [--timing N] [--seed S] [--tol T] [--json PATH]\n"
                            "       %s --calls N [--mode nopts|pts|known]\n", argv[0], argv[0]);
            return 2;
        }
    }
    rng_t g;
    rng_seed(&g, seed);
    if (calls >= 0) {
        enum { NS = 1000 };
        static scene SS[NS];
        for (int i = 0; i < NS; ++i) make_scene(&g, &SS[i], 0);
        int md = !strcmp(mode, "pts") ? 1 : !strcmp(mode, "known") ? 2 : 0;
        cpose_homography_motion mm[4];
        cpose_pose P;
        volatile double sink = 0;
        for (long c = 0; c < calls; ++c) {
            const scene *S = &SS[c % NS];
            if (md == 0) sink += cpose_homography_decompose(S->H, NULL, NULL, 0, mm) + mm[0].R[0];
            else if (md == 1) sink += cpose_homography_decompose(S->H, S->x1, S->x2, 8, mm) + mm[0].R[0];
            else sink += cpose_homography_decompose_known_plane(S->H, S->plane, &P) + P.R[0];
        }
        printf("%ld calls (%s), checksum %.6g\n", calls, mode, (double)sink);
        return 0;
    }
    long fail[3] = { 0, 0, 0 }, errs[3] = { 0, 0, 0 }, opposite = 0, nsol_pts[3] = { 0, 0, 0 };
    double worst[3] = { 0, 0, 0 };
    scene S;
    cpose_homography_motion m[4];
    for (long it = 0; it < trials; ++it) {
        make_scene(&g, &S, 0);
        if (cpose_mat3_det(S.H) < 0) ++opposite;
        /* nopts */
        int k = cpose_homography_decompose(S.H, NULL, NULL, 0, m);
        double e = k > 0 ? best_err(&S, m, k) : HUGE_VAL;
        if (k < 0) ++errs[0];
        if (!(e <= tol)) {
            ++fail[0];
            if (fail[0] <= 5)
                printf("nopts fail it=%ld k=%d err=%.3e |t/d|=%.3e det=%.3e\n", it, k, e,
                       cpose_vec3_norm(S.t) / S.d, cpose_mat3_det(S.H));
        }
        if (e > worst[0] && e < HUGE_VAL) worst[0] = e;
        /* known plane */
        cpose_pose P;
        k = cpose_homography_decompose_known_plane(S.H, S.plane, &P);
        if (k < 0) {
            ++errs[2];
            e = HUGE_VAL;
        } else {
            double dt[3], nt = cpose_vec3_norm(S.t) / S.d;
            for (int q = 0; q < 3; ++q) dt[q] = (P.t[q] - S.t[q]) / S.d;
            double et = cpose_vec3_norm(dt) / (nt > 1 ? nt : 1), eR = cpose_rotation_angle(P.R, S.R);
            e = eR > et ? eR : et;
        }
        if (!(e <= tol)) {
            ++fail[2];
            if (fail[2] <= 5) printf("known fail it=%ld k=%d err=%.3e\n", it, k, e);
        }
        if (e > worst[2] && e < HUGE_VAL) worst[2] = e;
        /* pts: same scene, random sign of H */
        if (uni(&g) < 0.5)
            for (int q = 0; q < 9; ++q) S.H[q] = -S.H[q];
        k = cpose_homography_decompose(S.H, S.x1, S.x2, 8, m);
        if (k < 0) ++errs[1];
        else if (k <= 2) ++nsol_pts[k];
        e = k > 0 ? best_err(&S, m, k) : HUGE_VAL;
        if (!(e <= tol)) {
            ++fail[1];
            if (fail[1] <= 5)
                printf("pts fail it=%ld k=%d err=%.3e |t/d|=%.3e\n", it, k, e, cpose_vec3_norm(S.t) / S.d);
        }
        if (e > worst[1] && e < HUGE_VAL) worst[1] = e;
    }
    printf("scenes %ld (det H < 0 in %.1f %%), tol %.0e\n", trials, 100.0 * (double)opposite / (double)trials, tol);
    printf("nopts : failures %ld (status<0: %ld)  worst best-candidate error %.3e\n", fail[0], errs[0], worst[0]);
    printf("pts   : failures %ld (status<0: %ld)  worst %.3e  returned 1 sol: %ld, 2 sols: %ld\n", fail[1], errs[1],
           worst[1], nsol_pts[1], nsol_pts[2]);
    printf("known : failures %ld (status<0: %ld)  worst %.3e\n", fail[2], errs[2], worst[2]);

    /* timing: batches of 1000 decompositions of pre-generated H, median ns per call */
    enum { BATCH = 1000 };
    long nb = timing / BATCH;
    if (nb < 1) nb = 1;
    double *Hs = malloc(sizeof(double) * 9 * BATCH);
    double *X1 = malloc(sizeof(double) * 24 * BATCH), *X2 = malloc(sizeof(double) * 24 * BATCH);
    double *planes = malloc(sizeof(double) * 4 * BATCH);
    double *tb[3];
    for (int q = 0; q < 3; ++q) tb[q] = malloc(sizeof(double) * (size_t)nb);
    if (!Hs || !X1 || !X2 || !planes || !tb[0] || !tb[1] || !tb[2]) return 1;
    for (int i = 0; i < BATCH; ++i) {
        make_scene(&g, &S, 0);
        memcpy(Hs + 9 * i, S.H, sizeof S.H);
        memcpy(X1 + 24 * i, S.x1, sizeof S.x1);
        memcpy(X2 + 24 * i, S.x2, sizeof S.x2);
        memcpy(planes + 4 * i, S.plane, sizeof S.plane);
    }
    volatile double sink = 0;
    for (long b = 0; b < nb; ++b) {
        double t0 = now_ns();
        for (int i = 0; i < BATCH; ++i) {
            cpose_homography_decompose(Hs + 9 * i, NULL, NULL, 0, m);
            sink += m[0].R[0];
        }
        double t1 = now_ns();
        for (int i = 0; i < BATCH; ++i) {
            cpose_homography_decompose(Hs + 9 * i, X1 + 24 * i, X2 + 24 * i, 8, m);
            sink += m[0].R[0];
        }
        double t2 = now_ns();
        cpose_pose P;
        for (int i = 0; i < BATCH; ++i) {
            cpose_homography_decompose_known_plane(Hs + 9 * i, planes + 4 * i, &P);
            sink += P.R[0];
        }
        double t3 = now_ns();
        tb[0][b] = (t1 - t0) / BATCH;
        tb[1][b] = (t2 - t1) / BATCH;
        tb[2][b] = (t3 - t2) / BATCH;
    }
    double med[3], mn[3];
    for (int q = 0; q < 3; ++q) {
        qsort(tb[q], (size_t)nb, sizeof(double), cmpd);
        med[q] = tb[q][nb / 2];
        mn[q] = tb[q][0];
    }
    printf("time per call (median of %ld batches of %d): decompose %.1f ns, decompose+8 pts %.1f ns, known plane %.1f ns\n",
           nb, BATCH, med[0], med[1], med[2]);
    printf("fastest batch (least disturbed by other load): decompose %.1f ns, decompose+8 pts %.1f ns, known plane %.1f ns\n",
           mn[0], mn[1], mn[2]);
    if (json) {
        FILE *f = fopen(json, "w");
        if (f) {
            fprintf(f, "{\"trials\": %ld, \"tol\": %g, \"det_negative_fraction\": %.6f,\n", trials, tol,
                    (double)opposite / (double)trials);
            fprintf(f, " \"failures\": {\"nopts\": %ld, \"pts\": %ld, \"known_plane\": %ld},\n", fail[0], fail[1], fail[2]);
            fprintf(f, " \"worst\": {\"nopts\": %.3e, \"pts\": %.3e, \"known_plane\": %.3e},\n", worst[0], worst[1], worst[2]);
            fprintf(f, " \"median_ns\": {\"decompose\": %.1f, \"decompose_8pts\": %.1f, \"known_plane\": %.1f},\n",
                    med[0], med[1], med[2]);
            fprintf(f, " \"min_batch_ns\": {\"decompose\": %.1f, \"decompose_8pts\": %.1f, \"known_plane\": %.1f}}\n",
                    mn[0], mn[1], mn[2]);
            fclose(f);
        }
    }
    free(Hs); free(X1); free(X2); free(planes);
    for (int q = 0; q < 3; ++q) free(tb[q]);
    (void)sink;
    return (fail[0] || fail[1] || fail[2]) ? 1 : 0;
}
