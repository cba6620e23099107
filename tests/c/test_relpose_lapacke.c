/* Relative pose against LAPACKE: the 8-point null vector and singular values from dgesvd of the
 * stacked n x 9 matrix (any n, the matrix is heap-allocated here in the test), the closest essential
 * matrix from dgesvd of the 3x3, and the 7-point null space. */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>

#include "relpose/relpose_internal.h"
#include "testutil.h"

static void scene(tu_rng *g, size_t n, double noise, double *x1, double *x2)
{
    double R[9], t[3];
    tu_two_view_scene(g, n, noise, 0.05, 0.8, 2, 4, 8, R, t, x1, x2);
}

static double diff_sign(const double *a, const double *b, int n)
{
    double p = 0, m = 0;
    for (int i = 0; i < n; ++i) {
        p = fmax(p, fabs(a[i] - b[i]));
        m = fmax(m, fabs(a[i] + b[i]));
    }
    return fmin(p, m);
}

START_TEST(test_8pt_vs_dgesvd)
{
    tu_rng g;
    tu_seed(&g, 31);
    tu_worst w = { "8pt null vector vs LAPACKE dgesvd (x gap/s1)", 0, 0 };
    tu_worst we = { "8pt E vs LAPACKE projection (x gap/s1)", 0, 0 };
    const size_t ns[] = { 8, 9, 13, 60, 400, 3000 };
    for (int k = 0, nk = tu_trials(120); k < nk; ++k) {
        size_t n = ns[k % 6];
        double noise = (k % 3 == 0) ? 0.0 : (k % 3 == 1 ? 1e-3 : 1e-2);
        double *x1 = malloc(3 * n * sizeof *x1), *x2 = malloc(3 * n * sizeof *x2), *A = malloc(9 * n * sizeof *A);
        ck_assert(x1 && x2 && A);
        scene(&g, n, noise, x1, x2);
        for (size_t i = 0; i < n; ++i)
            for (int p = 0; p < 9; ++p) A[9 * i + p] = x2[3 * i + p / 3] * x1[3 * i + p % 3];
        double s[9] = { 0 }, Vt[81], superb[8];
        ck_assert_int_eq(LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'N', 'A', (lapack_int)n, 9, A, 9, s, NULL, 1, Vt, 9, superb), 0);
        double Rd[81], e[9], s9, s8;
        cpose__relpose_data_sqrt(x1, x2, n, Rd);
        ck_assert_int_eq(cpose__relpose_smallest_vector(Rd, e, &s9, &s8), CPOSE_OK);
        double gap = s[7] - (n > 8 ? s[8] : 0.0);
        double d = diff_sign(e, Vt + 72, 9);
        tu_worst_update(&w, d * gap / s[0]);
        ck_assert_double_le(d, 1e-13 * s[0] / gap);
        ck_assert_double_le(fabs(s9 - (n > 8 ? s[8] : 0.0)), 1e-13 * s[0]);
        ck_assert_double_ge(s8, s[7] / 3.0 * (1 - 1e-12));
        /* closest essential matrix of the LAPACKE vector with LAPACKE's 3x3 SVD */
        double M[9], s3[3], U3[9], V3[9], sb[2], Eref[9], E[9];
        for (int p = 0; p < 9; ++p) M[p] = Vt[72 + p];
        ck_assert_int_eq(LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'A', 'A', 3, 3, M, 3, s3, U3, 3, V3, 3, sb), 0);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) Eref[3 * i + j] = U3[3 * i] * V3[j] + U3[3 * i + 1] * V3[3 + j];
        ck_assert_int_eq(cpose_essential_8pt(x1, x2, n, E), 1);
        double de = diff_sign(E, Eref, 9);
        tu_worst_update(&we, de * gap / s[0]);
        ck_assert_double_le(de, 1e-12 * s[0] / gap + 1e-13 / (s3[1] - s3[2]));
        free(x1);
        free(x2);
        free(A);
    }
    tu_worst_report(&w);
    tu_worst_report(&we);
}
END_TEST

START_TEST(test_7pt_nullspace_vs_dgesvd)
{
    tu_rng g;
    tu_seed(&g, 32);
    for (int k = 0, nk = tu_trials(100); k < nk; ++k) {
        double x1[21], x2[21], A[63], s[7], Vt[81], superb[8];
        scene(&g, 7, 0.0, x1, x2);
        for (int i = 0; i < 7; ++i)
            for (int p = 0; p < 9; ++p) A[9 * i + p] = x2[3 * i + p / 3] * x1[3 * i + p % 3];
        ck_assert_int_eq(LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'N', 'A', 7, 9, A, 9, s, NULL, 1, Vt, 9, superb), 0);
        double E[3][9];
        int m = cpose_essential_7pt(x1, x2, E);
        ck_assert_int_ge(m, 1);
        /* noise-free: the paper's choice E[0] is the true E, so it lies in LAPACKE's 2-D null space */
        double c1 = 0, c2 = 0, res2 = 0, nn = 0;
        for (int p = 0; p < 9; ++p) {
            c1 += E[0][p] * Vt[63 + p];
            c2 += E[0][p] * Vt[72 + p];
        }
        for (int p = 0; p < 9; ++p) {
            double r = E[0][p] - c1 * Vt[63 + p] - c2 * Vt[72 + p];
            res2 += r * r;
            nn += E[0][p] * E[0][p];
        }
        ck_assert_double_le(sqrt(res2 / nn), 1e-10 * s[0] / s[6]);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("relpose_lapacke");
    TCase *tc = tcase_create("relpose_lapacke");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_8pt_vs_dgesvd);
    tcase_add_test(tc, test_7pt_nullspace_vs_dgesvd);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
