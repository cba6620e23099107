/* Shared helpers for the Check suites: a seeded PRNG, random geometry, error reporting. */
#ifndef CPOSE_TESTUTIL_H
#define CPOSE_TESTUTIL_H

#include <stddef.h>
#include <stdint.h>
#include <check.h>
#include <cpose/cpose.h>

/* xoshiro256** seeded by splitmix64: deterministic across platforms. */
typedef struct { uint64_t s[4]; } tu_rng;
void tu_seed(tu_rng *g, uint64_t seed);
uint64_t tu_next(tu_rng *g);
double tu_uniform(tu_rng *g);                 /* [0, 1) */
double tu_range(tu_rng *g, double lo, double hi);
double tu_normal(tu_rng *g);
void tu_unit3(tu_rng *g, double v[3]);
void tu_rotation(tu_rng *g, double R[9]);     /* uniform on SO(3) */
void tu_rotation_angle(tu_rng *g, double angle, double R[9]); /* random axis, given angle */

/* Two views of n points in front of both: rotation by an angle uniform in [a0, a1] about a random axis,
 * |t| = 1 (X2 = R X1 + t), points uniform in [-w, w]^2 x [z0, z1] of view 1 with view-2 depth >= 0.5;
 * normalised coordinates (x, y, 1), each of x, y with Gaussian noise of the given sigma. */
void tu_two_view_scene(tu_rng *g, size_t n, double noise, double a0, double a1, double w, double z0, double z1,
                       double R[9], double t[3], double *x1, double *x2);

double tu_max_abs_diff(const double *a, const double *b, int n);
double tu_maxabs(const double *a, int n);                       /* max |a_i| */
double tu_fro(const double *A, int n);                          /* 2-norm of n entries, no over/underflow */
void tu_rand_orth(tu_rng *g, int n, double *Q);                 /* random n x n orthogonal (n <= 32) */
void tu_sym_from(const double *Q, const double *d, int n, double *A); /* A = Q diag(d) Q^T */
double tu_orth_err(const double *V, int n, int k, int ldv);     /* max |V^T V - I|, V n x k, row stride ldv */
double tu_norm(const double *a, int n);

/* Track and print the worst error of a named quantity (printed once by tu_report). */
typedef struct { const char *name; double worst; long count; } tu_worst;
void tu_worst_update(tu_worst *w, double err);
void tu_worst_report(const tu_worst *w);

/* Trial count of a randomised test: n, scaled by the environment variable CPOSE_TEST_TRIALS_SCALE
 * (a factor in (0, 1], default 1) so that slow runners (valgrind memcheck, ~50x slower) can run
 * every executable to the end on fewer instances. Never fewer than min(n, 200) trials: a test's
 * statistics stay meaningful, and the seeds of the first trials are the same as in the full run. */
int tu_trials(int n);

/* A random member of the 16x16 structured family of fuzz finding 18 (the support of
 * tests/fuzz/regressions/linalg/eig-structured-1169101d: 'x' O(1), 't' small, '.' zero; eigenvalue 0
 * 11-fold with 4 eigenvectors, zero diagonal entries in the Hessenberg form, balancing that isolates
 * 9 eigenvalues): the pattern under a random symmetric permutation (none when permute = 0), 'x'
 * entries Gaussian or (40%) one repeated value, 't' entries 1e-3, 1e-16 or 1e-154 times a Gaussian,
 * '.' zero or (10%) +-DBL_TRUE_MIN, the whole scaled by 10^[-3, 3]. Row-major into A[256]. */
void tu_fuzz18_matrix(tu_rng *g, int permute, double A[256]);

/* Run a suite and return the process exit code (0 when all tests pass). */
int tu_run_suite(Suite *s);

#endif
