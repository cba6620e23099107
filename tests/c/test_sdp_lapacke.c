/* cpose_relpose_sdp_lapacke (library cpose_lapacke): the SDP pipeline with its eigen-decompositions
 * through LAPACKE dsyevr gives the same certified optimum as the core; without use_lapacke it is the
 * core call, bit for bit. */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include <cpose/sdp_lapacke.h>

#include "testutil.h"

enum { NMAX = 120 };

/* Points in front of both views (X2 = R X1 + t), normalised coordinates, Gaussian noise. */
static void scene(tu_rng *g, size_t n, double noise, double *x1, double *x2)
{
    double R[9], t[3];
    tu_two_view_scene(g, n, noise, 0.1, 0.6, 1.5, 3, 6, R, t, x1, x2);
}

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

START_TEST(test_sdp_lapacke_matches_core)
{
    tu_rng g;
    tu_seed(&g, 631);
    static double x1[3 * NMAX], x2[3 * NMAX];
    const size_t ns[5] = {7, 8, 9, 12, 100};
    tu_worst wr = {"lapacke vs core: rotation angle", 0, 0}, we = {"lapacke vs core: |eta| rel", 0, 0};
    int cert_core = 0, cert_lap = 0, total = 0;
    double t_core = 0.0, t_lap = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
        size_t n = ns[trial % 5];
        scene(&g, n, 2e-3, x1, x2);
        cpose_sdp_options o = {0.0, 0, 0, 0};
        cpose_relpose_result a, b, c;
        cpose_sdp_report ra, rb, rc;
        double t0 = cpu_now();
        int sa = cpose_relpose_sdp(x1, x2, n, &o, &a, &ra);
        double t1 = cpu_now();
        /* use_lapacke = 0 through the backend library: the core call, bit for bit */
        int sc = cpose_relpose_sdp_lapacke(x1, x2, n, &o, &c, &rc);
        o.use_lapacke = 1;
        double t2 = cpu_now();
        int sb = cpose_relpose_sdp_lapacke(x1, x2, n, &o, &b, &rb);
        double t3 = cpu_now();
        t_core += t1 - t0;
        t_lap += t3 - t2;
        ck_assert_int_eq(sa, CPOSE_OK);
        ck_assert_int_eq(sb, CPOSE_OK);
        ck_assert_int_eq(sc, CPOSE_OK);
        ck_assert(memcmp(a.R, c.R, sizeof a.R) == 0 && memcmp(a.t, c.t, sizeof a.t) == 0);
        ck_assert(ra.lower_bound == rc.lower_bound && ra.certified == rc.certified && ra.path == rc.path);
        ++total;
        cert_core += ra.certified;
        cert_lap += rb.certified;
        /* the LAPACKE route is a rigorous bound too, and certifies the same optimum */
        ck_assert_double_le(rb.lower_bound, b.cost * (1 + 1e-12));
        ck_assert_double_le(rb.lower_bound, a.cost * (1 + 1e-9));
        ck_assert_double_le(ra.lower_bound, b.cost * (1 + 1e-9));
        if (ra.certified && rb.certified) {
            tu_worst_update(&wr, cpose_rotation_angle(a.R, b.R));
            tu_worst_update(&we, fabs(a.cost - b.cost) / a.cost);
            ck_assert_double_lt(cpose_rotation_angle(a.R, b.R), 1e-6);
            ck_assert_double_lt(fabs(a.cost - b.cost), 2e-6 * a.cost);
        }
        /* full_sdp through LAPACKE (the moment ADMM's 30 x 30 projections) */
        if (trial < 3) {
            o.full_sdp = 1;
            ck_assert_int_eq(cpose_relpose_sdp_lapacke(x1, x2, n, &o, &b, &rb), CPOSE_OK);
            ck_assert_double_le(rb.lower_bound, a.cost * (1 + 1e-9));
            if (rb.certified && ra.certified) ck_assert_double_lt(fabs(a.cost - b.cost), 2e-6 * a.cost);
        }
    }
    tu_worst_report(&wr);
    tu_worst_report(&we);
    printf("sdp lapacke: certified core %d / %d, dsyevr %d / %d; CPU time per call core %.3f ms, dsyevr %.3f ms\n",
           cert_core, total, cert_lap, total, 1e3 * t_core / total, 1e3 * t_lap / total);
    ck_assert_int_eq(cert_core, total);
    ck_assert_int_eq(cert_lap, total);
}
END_TEST

START_TEST(test_sdp_lapacke_bad_input)
{
    static double x1[3 * 20], x2[3 * 20];
    tu_rng g;
    tu_seed(&g, 632);
    scene(&g, 20, 1e-3, x1, x2);
    cpose_sdp_options o = {0.0, 0, 0, 1};
    cpose_relpose_result r;
    cpose_sdp_report rep;
    ck_assert_int_eq(cpose_relpose_sdp_lapacke(NULL, x2, 20, &o, &r, &rep), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_relpose_sdp_lapacke(x1, x2, 6, &o, &r, &rep), CPOSE_ERR_TOO_FEW_POINTS);
    x1[4] = NAN;
    ck_assert_int_eq(cpose_relpose_sdp_lapacke(x1, x2, 20, &o, &r, &rep), CPOSE_ERR_NONFINITE);
    /* the libm-only core refuses the option */
    x1[4] = 0.1;
    ck_assert_int_eq(cpose_relpose_sdp(x1, x2, 20, &o, &r, &rep), CPOSE_ERR_NOT_SUPPORTED);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("sdp_lapacke");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_sdp_lapacke_matches_core);
    tcase_add_test(tc, test_sdp_lapacke_bad_input);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run_suite(suite()); }
