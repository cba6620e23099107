/* Full thread-safety stress run: for every solver, 4 threads x N calls (default 1e5; the SDP solver
 * 1e5 / its cost factor unless --all-full) on shared read-only inputs, each result compared byte for
 * byte with the single-threaded reference (tests/c/rel_thread_jobs.h).
 * Usage: thread_stress [calls_per_thread] [--threads T] [--all-full]
 * Prints one line per solver and exits 1 if any call differed. */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../tests/c/rel_thread_jobs.h"

int main(int argc, char **argv)
{
    long calls = 100000;
    int threads = 4, all_full = 0;
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--threads") == 0 && i + 1 < argc) threads = atoi(argv[++i]);
        else if (strcmp(argv[i], "--all-full") == 0) all_full = 1;
        else calls = atol(argv[i]);
    }
    rj_init();
    long total = 0;
    double tsum = 0;
    printf("| solver | threads x calls | status of instance 0 | mismatches | wall time (s) |\n|---|---|---|---|---|\n");
    for (int j = 0; j < RJ_NJOBS; ++j) {
        long c = calls;
        if (!all_full && rj_jobs[j].cost >= 100) c = calls / rj_jobs[j].cost * 10; /* SDP: 10/cost of the count */
        double secs;
        int st;
        long m = rj_run(&rj_jobs[j], threads, c, &secs, &st);
        printf("| `%s` | %d x %ld | %d | %ld | %.2f |\n", rj_jobs[j].name, threads, c, st, m, secs);
        fflush(stdout);
        total += m < 0 ? 1 : m;
        tsum += secs;
    }
    printf("\ntotal mismatches %ld, total time %.1f s\n", total, tsum);
    return total == 0 ? 0 : 1;
}
