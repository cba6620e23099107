/* Homography module against LAPACKE (dgesvd) as an independent oracle.
 *  - DLT: the Hartley-normalised 2n x 9 system solved by dgesvd (full V, so n = 4 works too) must give
 *    the same H as cpose_homography_dlt on noisy data (same least-squares problem), n = 4..200.
 *  - Decomposition: sigma1 / sigma2 and sigma3 / sigma2 implied by each returned solution
 *    (the singular values of R + (t/d) n^T) must match dgesvd's of H, and the true motion is among the
 *    solutions; scenes include |t/d| up to 1e4, where H^T H squares the condition. */
#include <float.h>
#include <math.h>
#include <string.h>

#include <lapacke.h>

#include "testutil.h"

#define PI 3.14159265358979323846

void openblas_set_num_threads(int num_threads); /* OpenBLAS extension: keep the oracle single-threaded */

static void hartley(const double *x, int n, double T[9])
{
    double cx = 0, cy = 0, md = 0;
    for (int i = 0; i < n; ++i) {
        cx += x[3 * i] / x[3 * i + 2] / n;
        cy += x[3 * i + 1] / x[3 * i + 2] / n;
    }
    for (int i = 0; i < n; ++i) md += hypot(x[3 * i] / x[3 * i + 2] - cx, x[3 * i + 1] / x[3 * i + 2] - cy) / n;
    double s = sqrt(2.0) / md;
    double t[9] = { s, 0, -s * cx, 0, s, -s * cy, 0, 0, 1 };
    memcpy(T, t, sizeof t);
}

/* Oracle DLT: dgesvd of the full 2n x 9 normalised system. */
static void oracle_dlt(const double *x1, const double *x2, int n, double H[9])
{
    static double A[2 * 200 * 9];
    double T1[9], T2[9], T2i[9];
    hartley(x1, n, T1);
    hartley(x2, n, T2);
    for (int i = 0; i < n; ++i) {
        double p1[3] = { x1[3 * i] / x1[3 * i + 2], x1[3 * i + 1] / x1[3 * i + 2], 1 };
        double p2[3] = { x2[3 * i] / x2[3 * i + 2], x2[3 * i + 1] / x2[3 * i + 2], 1 }, p[3], q[3];
        cpose_mat3_vec(T1, p1, p);
        cpose_mat3_vec(T2, p2, q);
        double *ra = A + 18 * i, *rb = ra + 9;
        for (int k = 0; k < 3; ++k) {
            ra[k] = 0;
            ra[3 + k] = -p[k];
            ra[6 + k] = q[1] * p[k];
            rb[k] = p[k];
            rb[3 + k] = 0;
            rb[6 + k] = -q[0] * p[k];
        }
    }
    double s[9], U[1], Vt[81], sup[8];
    int info = LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'N', 'A', 2 * n, 9, A, 9, s, U, 1, Vt, 9, sup);
    ck_assert_int_eq(info, 0);
    double Hn[9], tmp[9];
    memcpy(Hn, Vt + 72, sizeof Hn); /* last row of V^T: smallest singular value */
    cpose_mat3_inv(T2, T2i);
    cpose_mat3_mul(Hn, T1, tmp);
    cpose_mat3_mul(T2i, tmp, H);
    double f = tu_norm(H, 9);
    for (int k = 0; k < 9; ++k) H[k] /= f;
}

static void svals(const double M[9], double s[3])
{
    double A[9], U[1], Vt[1], sup[2];
    memcpy(A, M, sizeof A);
    int info = LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'N', 'N', 3, 3, A, 3, s, U, 1, Vt, 1, sup);
    ck_assert_int_eq(info, 0);
}

START_TEST(test_dlt_vs_dgesvd)
{
    openblas_set_num_threads(1);
    tu_rng g;
    tu_seed(&g, 201);
    static double x1[3 * 200], x2[3 * 200];
    tu_worst w = { "DLT vs dgesvd oracle (noisy, n = 4..200)", 0, 0 };
    for (int it = 0, nit = tu_trials(3000); it < nit; ++it) {
        int n = (it % 4 == 0) ? 4 : 5 + (int)(tu_uniform(&g) * 195);
        double Ht[9];
        for (int k = 0; k < 9; ++k) Ht[k] = (k % 4 == 0 ? 1.0 : 0.0) + 0.3 * tu_normal(&g);
        double scale = (it & 1) ? 640.0 : 1.0;
        for (int i = 0; i < n; ++i) {
            double p[3] = { tu_range(&g, 0, scale), tu_range(&g, 0, scale), 1 }, q[3];
            cpose_mat3_vec(Ht, p, q);
            for (int k = 0; k < 3; ++k) x1[3 * i + k] = p[k];
            x2[3 * i] = q[0] / q[2] + 1e-3 * scale * tu_normal(&g);
            x2[3 * i + 1] = q[1] / q[2] + 1e-3 * scale * tu_normal(&g);
            x2[3 * i + 2] = 1;
        }
        double H[9], Ho[9];
        ck_assert_int_eq(cpose_homography_dlt(x1, x2, (size_t)n, H), CPOSE_OK);
        oracle_dlt(x1, x2, n, Ho);
        double ep = 0, en = 0;
        for (int k = 0; k < 9; ++k) {
            ep = fmax(ep, fabs(H[k] - Ho[k]));
            en = fmax(en, fabs(H[k] + Ho[k]));
        }
        double e = fmin(ep, en);
        tu_worst_update(&w, e);
        ck_assert_msg(e < 1e-9, "it %d n %d err %.3e", it, n, e);
    }
    tu_worst_report(&w);
}
END_TEST

START_TEST(test_decompose_singular_values_vs_dgesvd)
{
    openblas_set_num_threads(1);
    tu_rng g;
    tu_seed(&g, 202);
    tu_worst ws = { "decompose: sigma_i(R + t n^T) vs dgesvd, x eps s1/s2", 0, 0 };
    for (int it = 0, nit = tu_trials(20000); it < nit; ++it) {
        double R[9], n[3], u[3], td[3], H[9];
        tu_rotation_angle(&g, PI * tu_uniform(&g), R);
        tu_unit3(&g, n);
        tu_unit3(&g, u);
        double m = pow(10.0, tu_range(&g, -4, 4));
        for (int k = 0; k < 3; ++k) td[k] = m * u[k];
        double lam = pow(10.0, tu_range(&g, -3, 3));
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) H[3 * i + j] = lam * (R[3 * i + j] + td[i] * n[j]);
        cpose_homography_motion sol[4];
        int k = cpose_homography_decompose(H, NULL, NULL, 0, sol);
        ck_assert_int_eq(k, 4);
        double s[3];
        svals(H, s);
        double found = HUGE_VAL;
        for (int j = 0; j < k; ++j) {
            double M[9], sm[3];
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b) M[3 * a + b] = sol[j].R[3 * a + b] + sol[j].t_over_d[a] * sol[j].normal[b];
            svals(M, sm);
            /* Relative to sigma1, in units of eps sigma1 / sigma2: sigma2 itself is only determined to
             * eps sigma1 (absolute), and the normalisation H / sigma2 carries that relative error. */
            double e = fmax(fabs(sm[0] - s[0] / s[1]), fmax(fabs(sm[1] - 1.0), fabs(sm[2] - s[2] / s[1]))) / (s[0] / s[1]);
            e /= DBL_EPSILON * s[0] / s[1];
            tu_worst_update(&ws, e);
            ck_assert_msg(e < 16, "it %d sol %d err %.3e eps sigma1 / sigma2, |t/d| %.3e", it, j, e, m);
            double dt[3];
            for (int q = 0; q < 3; ++q) dt[q] = sol[j].t_over_d[q] - td[q];
            double et = tu_norm(dt, 3) / fmax(1.0, m), eR = cpose_rotation_angle(sol[j].R, R);
            found = fmin(found, fmax(et, eR));
        }
        ck_assert_msg(found < 1e-9, "it %d: true motion not found (%.3e)", it, found);
    }
    tu_worst_report(&ws);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("homography_lapacke");
    TCase *tc = tcase_create("homography_lapacke");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_dlt_vs_dgesvd);
    tcase_add_test(tc, test_decompose_singular_values_vs_dgesvd);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
