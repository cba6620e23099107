/* Reentrancy and thread safety: 4 threads call each solver concurrently on shared read-only inputs;
 * every call must give a result bit-identical to the single-threaded reference (tests/c/rel_thread_jobs.h).
 * Short counts here (each ctest executable <= 30 s); the full 4 x 1e5 calls per solver are run by
 * tools/bench/thread_stress.c (figures in tools/bench/results/reliability.md).
 * CPOSE_THREAD_CALLS overrides the base count per thread (divided by each job's relative cost). */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <stdio.h>
#include <stdlib.h>

#include "testutil.h"
#include "rel_thread_jobs.h"

START_TEST(test_threads_bit_identical)
{
    rj_init();
    long base = 8000;
    const char *e = getenv("CPOSE_THREAD_CALLS");
    if (e && atol(e) > 0) base = atol(e);
    long total_mism = 0;
    for (int j = 0; j < RJ_NJOBS; ++j) {
        long calls = base / rj_jobs[j].cost;
        if (calls < 16) calls = 16;
        double secs;
        int st;
        long m = rj_run(&rj_jobs[j], 4, calls, &secs, &st);
        printf("threads %-40s 4 x %6ld calls  status %3d  mismatches %ld  %.2f s\n", rj_jobs[j].name, calls, st, m, secs);
        ck_assert_msg(m >= 0, "%s: could not start 4 threads", rj_jobs[j].name);
        ck_assert_msg(st >= 0, "%s: the shared instance should be solvable (status %d)", rj_jobs[j].name, st);
        total_mism += m;
    }
    fflush(stdout);
    ck_assert_int_eq(total_mism, 0);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("threads");
    TCase *tc = tcase_create("threads");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_threads_bit_identical);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
