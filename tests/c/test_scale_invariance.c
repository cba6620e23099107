/* Scale invariance: data scaled by 1e-6 ... 1e6 and translated far from the origin (1e4 x the scene
 * size) give the same results, up to the scaling, for every solver.
 *   gP3P / rays: world p -> s p + c_w, camera frame x -> s x + c_c: R' = R, t' = s t + c_c - R c_w.
 *   P3P: world p -> s p + c_w (the camera centre stays the origin): t' = s t - R c_w.
 *   DLT: pixels x -> A x, x' -> B x' (scale and shift): H' ~ B H A^-1.
 *   decompose: H -> s H: the same motions.  known plane: source X -> s X + c: t' = s t - R c.
 *   normalize_points: K -> T K, p -> T p (T scale + shift of the pixel frame): the same x.
 *   relative pose (8pt, 7pt, from_essential, EMMG, LIN, 7pt rule, SDP): homogeneous x -> s x (the same
 *   projective points): the same R, t, E; eta -> s^4 eta.
 *   kernels: eigen/singular values scale by s, rotations (nearest, Kabsch with shifted points) do not.
 * Worst relative deviations are printed (tu_worst). */
#include <math.h>
#include <string.h>

#include "testutil.h"
#include "rel_instances.h"

static const double scales[] = {1e-6, 1e-3, 1.0, 1e3, 1e6};
enum { NS = 5 };
static const double FAR = 1e4;

static void poses_match(const cpose_pose *A, int na, const cpose_pose *B, int nb, const char *what, double tscale, tu_worst *w)
{
    ck_assert_msg(na == nb, "%s: %d poses scaled vs %d unscaled", what, na, nb);
    for (int q = 0; q < nb; ++q) { /* every expected pose must be found (the order may differ) */
        double best = 1e300;
        for (int p = 0; p < na; ++p) {
            double d = fmax(ri_maxdiff(A[p].R, B[q].R, 9), ri_maxdiff(A[p].t, B[q].t, 3) / tscale);
            if (d < best) best = d;
        }
        tu_worst_update(w, best);
        ck_assert_msg(best <= 1e-7, "%s: pose %d deviates by %.3e", what, q, best);
    }
}

START_TEST(test_gp3p_family)
{
    tu_worst w1 = {"gp3p: pose deviation (rel)", 0, 0}, w2 = {"gp3p_rays: pose deviation (rel)", 0, 0},
             w3 = {"p3p: pose deviation (rel)", 0, 0}, w4 = {"gp3p_rays OCTIC: pose deviation (rel)", 0, 0};
    ri_rng g = {5150};
    for (int trial = 0; trial < 20; ++trial) {
        ri_gp3p I, Ic;
        ri_make_gp3p(&g, 0, &I);
        ri_make_gp3p(&g, 1, &Ic);
        cpose_pose P0[8], P1[8], P2[8], P3[8], Q[8], E[8];
        int n0 = cpose_gp3p(I.pw, I.d, I.m, P0), n1 = cpose_gp3p_rays(I.pw, I.o, I.d, 0, P1);
        int n2 = cpose_p3p(Ic.pw, Ic.d, P2), n3 = cpose_gp3p_rays(I.pw, I.o, I.d, CPOSE_GP3P_OCTIC, P3);
        ck_assert(n0 > 0 && n1 > 0 && n2 > 0 && n3 > 0);
        for (int si = 0; si < NS; ++si) {
            double s = scales[si], cw[3] = {FAR * s, -2 * FAR * s, 0.5 * FAR * s}, cc[3] = {-FAR * s, 0.3 * FAR * s, FAR * s};
            ri_gp3p J = I, Jc = Ic;
            for (int i = 0; i < 3; ++i)
                for (int k = 0; k < 3; ++k) {
                    J.pw[3 * i + k] = s * I.pw[3 * i + k] + cw[k];
                    J.o[3 * i + k] = s * I.o[3 * i + k] + cc[k];
                    Jc.pw[3 * i + k] = s * Ic.pw[3 * i + k] + cw[k];
                }
            for (int i = 0; i < 3; ++i) ri_cross(J.o + 3 * i, J.d + 3 * i, J.m + 3 * i);
            /* expected: t' = s t + c_c - R c_w (P3P: s t - R c_w) */
            const struct { const cpose_pose *P; int n; int central; tu_worst *w; const char *name; } cases[4] = {
                {P0, n0, 0, &w1, "gp3p"}, {P1, n1, 0, &w2, "gp3p_rays"}, {P2, n2, 1, &w3, "p3p"}, {P3, n3, 0, &w4, "rays octic"}};
            for (int c = 0; c < 4; ++c) {
                for (int q = 0; q < cases[c].n; ++q) {
                    double Rc[3];
                    cpose_mat3_vec(cases[c].P[q].R, cw, Rc);
                    E[q] = cases[c].P[q];
                    for (int k = 0; k < 3; ++k) E[q].t[k] = s * cases[c].P[q].t[k] + (cases[c].central ? 0 : cc[k]) - Rc[k];
                }
                int nq;
                if (c == 0) nq = cpose_gp3p(J.pw, J.d, J.m, Q);
                else if (c == 1) nq = cpose_gp3p_rays(J.pw, J.o, J.d, 0, Q);
                else if (c == 2) nq = cpose_p3p(Jc.pw, Jc.d, Q);
                else nq = cpose_gp3p_rays(J.pw, J.o, J.d, CPOSE_GP3P_OCTIC, Q);
                poses_match(Q, nq, E, cases[c].n, cases[c].name, s * (1 + FAR), cases[c].w);
            }
        }
    }
    tu_worst_report(&w1);
    tu_worst_report(&w2);
    tu_worst_report(&w3);
    tu_worst_report(&w4);
}
END_TEST

static double prop_res(const double *A, const double *B, int n)
{
    double ab = 0, bb = 0, aa = 0;
    for (int i = 0; i < n; ++i) { ab += A[i] * B[i]; bb += B[i] * B[i]; aa += A[i] * A[i]; }
    double mu = ab / bb, r = 0;
    for (int i = 0; i < n; ++i) r += (A[i] - mu * B[i]) * (A[i] - mu * B[i]);
    return sqrt(r / aa);
}

START_TEST(test_homography_family)
{
    tu_worst wd = {"homography_dlt: |pi(H' A x) - B pi(H x)| / s", 0, 0}, wc = {"homography_decompose: motion deviation", 0, 0},
             wk = {"known_plane: pose deviation (rel)", 0, 0}, wn = {"normalize_points: x deviation", 0, 0};
    ri_rng g = {6160};
    for (int trial = 0; trial < 20; ++trial) {
        ri_homog I;
        ri_make_homog(&g, 12, &I);
        for (size_t i = 0; i < 3 * I.np; ++i) I.x2[i] += (i % 3 != 2) * 1e-4 * ri_normal(&g); /* noisy: least squares */
        double H0[9];
        ck_assert_int_eq(cpose_homography_dlt(I.x1, I.x2, I.np, H0), 0);
        cpose_homography_motion M0[4], M1[4];
        int m0 = cpose_homography_decompose(I.H, NULL, NULL, 0, M0);
        ck_assert_int_eq(m0, 4);
        cpose_pose K0;
        ck_assert_int_eq(cpose_homography_decompose_known_plane(I.H, I.plane, &K0), 1);
        for (int si = 0; si < NS; ++si) {
            double s = scales[si], sh = FAR * s;
            /* pixel frames: A = [s 0 sh; 0 s -sh; 0 0 1], B = [s 0 -sh; 0 s 2 sh; 0 0 1] */
            const double A[9] = {s, 0, sh, 0, s, -sh, 0, 0, 1}, B[9] = {s, 0, -sh, 0, s, 2 * sh, 0, 0, 1};
            double y1[3 * RI_H_MAX], y2[3 * RI_H_MAX], H[9], Ai[9], BH[9], Hexp[9];
            for (size_t i = 0; i < I.np; ++i) {
                cpose_mat3_vec(A, I.x1 + 3 * i, y1 + 3 * i);
                cpose_mat3_vec(B, I.x2 + 3 * i, y2 + 3 * i);
            }
            ck_assert_int_eq(cpose_homography_dlt(y1, y2, I.np, H), 0);
            /* Compare the mappings, not the entries (those of B H A^-1 are ill-conditioned in far-shifted
             * frames): pi(H y1_i) must equal B pi(H0 x1_i), relative to the pixel scale s. */
            double r = 0;
            for (size_t i = 0; i < I.np; ++i) {
                double z[3], z0[3], zb[3];
                cpose_mat3_vec(H, y1 + 3 * i, z);
                cpose_mat3_vec(H0, I.x1 + 3 * i, z0);
                for (int k = 0; k < 3; ++k) z0[k] /= z0[2];
                cpose_mat3_vec(B, z0, zb);
                r = fmax(r, fmax(fabs(z[0] / z[2] - zb[0]), fabs(z[1] / z[2] - zb[1])) / s);
            }
            (void)Ai; (void)BH; (void)Hexp; (void)prop_res;
            tu_worst_update(&wd, r);
            ck_assert_msg(r <= 1e-6, "dlt: scale %g: mapped points deviate by %.3e (relative)", s, r);
            /* decompose s H */
            double Hs[9];
            for (int i = 0; i < 9; ++i) Hs[i] = s * I.H[i];
            int m1 = cpose_homography_decompose(Hs, NULL, NULL, 0, M1);
            ck_assert_int_eq(m1, m0);
            for (int q = 0; q < m0; ++q) {
                double d = fmax(ri_maxdiff(M1[q].R, M0[q].R, 9), fmax(ri_maxdiff(M1[q].t_over_d, M0[q].t_over_d, 3), ri_maxdiff(M1[q].normal, M0[q].normal, 3)));
                tu_worst_update(&wc, d);
                ck_assert_msg(d <= 1e-9, "decompose: scale %g: motion %d deviates by %.3e", s, q, d);
            }
            /* known plane: source X -> s X + c; X2 -> s X2 */
            double c[3] = {sh, -0.5 * sh, 0.25 * sh}, Rc[3], plane[4], Hk[9], tk[3];
            cpose_mat3_vec(I.R, c, Rc);
            for (int k = 0; k < 3; ++k) { plane[k] = I.plane[k]; tk[k] = s * I.t[k] - Rc[k]; }
            plane[3] = s * I.plane[3] + ri_dot(I.plane, c);
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) Hk[3 * i + j] = I.R[3 * i + j] + tk[i] * plane[j] / plane[3];
            cpose_pose K1;
            ck_assert_int_eq(cpose_homography_decompose_known_plane(Hk, plane, &K1), 1);
            double d = fmax(ri_maxdiff(K1.R, K0.R, 9), ri_maxdiff(K1.t, tk, 3) / (s * (1 + FAR)));
            tu_worst_update(&wk, d);
            ck_assert_msg(d <= 1e-7, "known plane: scale %g: deviation %.3e", s, d);
            /* normalize: K -> T K, p -> T p with T = [s 0 sh; 0 s sh; 0 0 1] */
            const double K[9] = {520, 0.5, 320, 0, 515, 240, 0, 0, 1}, T[9] = {s, 0, sh, 0, s, sh, 0, 0, 1};
            double TK[9], p[8] = {10, 20, 300, 200, 640, 480, 5, 470}, q2[8], x0[12], x1[12];
            cpose_mat3_mul(T, K, TK);
            for (int i = 0; i < 4; ++i) { q2[2 * i] = s * p[2 * i] + sh; q2[2 * i + 1] = s * p[2 * i + 1] + sh; }
            ck_assert_int_eq(cpose_normalize_points(K, p, 4, x0), 0);
            ck_assert_int_eq(cpose_normalize_points(TK, q2, 4, x1), 0);
            double dn = ri_maxdiff(x0, x1, 12);
            tu_worst_update(&wn, dn);
            ck_assert_msg(dn <= 1e-9, "normalize: scale %g: deviation %.3e", s, dn);
        }
    }
    tu_worst_report(&wd);
    tu_worst_report(&wc);
    tu_worst_report(&wk);
    tu_worst_report(&wn);
}
END_TEST

static int same_sign_E(const double *a, const double *b, double tol)
{
    double m[9];
    for (int i = 0; i < 9; ++i) m[i] = -b[i];
    return ri_maxdiff(a, b, 9) <= tol || ri_maxdiff(a, m, 9) <= tol;
}

START_TEST(test_relpose_family)
{
    tu_worst w8 = {"essential_8pt: E deviation", 0, 0}, w7 = {"essential_7pt: E deviation", 0, 0},
             wf = {"relpose_from_essential: pose deviation", 0, 0}, we = {"relpose_emmg: pose deviation", 0, 0},
             wl = {"relpose_lin: pose deviation", 0, 0}, wr = {"relpose_7pt: pose deviation", 0, 0},
             wa = {"algebraic_error: eta / s^4 deviation (rel)", 0, 0}, ws = {"relpose_sdp: pose deviation", 0, 0};
    ri_rng g = {7170};
    for (int trial = 0; trial < 10; ++trial) {
        ri_rel I, I7;
        ri_make_rel(&g, 20, 1.0, 0, &I);
        ri_make_rel(&g, 7, 1.0, 0, &I7);
        for (size_t i = 0; i < 3 * I.n; ++i) I.x2[i] += (i % 3 != 2) * 1e-3 * ri_normal(&g);
        double E0[9], E70[3][9], eta0;
        cpose_pose F0;
        cpose_relpose_result em0, li0, r70, sd0;
        ck_assert_int_eq(cpose_essential_8pt(I.x1, I.x2, I.n, E0), 1);
        int n7 = cpose_essential_7pt(I7.x1, I7.x2, E70);
        ck_assert(n7 >= 1);
        ck_assert(cpose_relpose_from_essential(E0, I.x1, I.x2, I.n, &F0) > 0);
        ck_assert_int_eq(cpose_relpose_emmg(I.x1, I.x2, I.n, NULL, NULL, &em0), 0);
        ck_assert_int_eq(cpose_relpose_lin(I.x1, I.x2, I.n, &li0), 0);
        int s70 = cpose_relpose_7pt(I7.x1, I7.x2, CPOSE_RELPOSE_7PT_MIN_COST, &r70);
        ck_assert_int_eq(cpose_relpose_algebraic_error(I.x1, I.x2, I.n, E0, &eta0), 0);
        int sdp0 = trial < 3 ? cpose_relpose_sdp(I.x1, I.x2, I.n, NULL, &sd0, NULL) : -1;
        for (int si = 0; si < NS; ++si) {
            double s = scales[si], y1[3 * RI_REL_MAX], y2[3 * RI_REL_MAX], z1[21], z2[21];
            for (size_t i = 0; i < 3 * I.n; ++i) { y1[i] = s * I.x1[i]; y2[i] = s * I.x2[i]; }
            for (int i = 0; i < 21; ++i) { z1[i] = s * I7.x1[i]; z2[i] = s * I7.x2[i]; }
            double E[9], E7[3][9], eta;
            cpose_pose F;
            cpose_relpose_result em, li, r7, sd;
            ck_assert_int_eq(cpose_essential_8pt(y1, y2, I.n, E), 1);
            double d = same_sign_E(E, E0, 1e-9) ? ri_maxdiff(E, E0, 9) : 1.0;
            if (d > 0.5) { double m[9]; for (int i = 0; i < 9; ++i) m[i] = -E0[i]; d = ri_maxdiff(E, m, 9); }
            tu_worst_update(&w8, d);
            ck_assert_msg(d <= 1e-9, "8pt: scale %g: E deviates by %.3e", s, d);
            ck_assert_int_eq(cpose_essential_7pt(z1, z2, E7), n7);
            for (int q = 0; q < n7; ++q) {
                int ok = same_sign_E(E7[q], E70[q], 1e-8);
                tu_worst_update(&w7, ok ? 0.0 : 1.0);
                ck_assert_msg(ok, "7pt: scale %g: solution %d differs", s, q);
            }
            ck_assert(cpose_relpose_from_essential(E0, y1, y2, I.n, &F) > 0);
            d = fmax(ri_maxdiff(F.R, F0.R, 9), ri_maxdiff(F.t, F0.t, 3));
            tu_worst_update(&wf, d);
            ck_assert_msg(d <= 1e-12, "from_essential: scale %g: %.3e", s, d);
            ck_assert_int_eq(cpose_relpose_emmg(y1, y2, I.n, NULL, NULL, &em), 0);
            d = fmax(ri_maxdiff(em.R, em0.R, 9), ri_maxdiff(em.t, em0.t, 3));
            tu_worst_update(&we, d);
            ck_assert_msg(d <= 1e-8, "emmg: scale %g: %.3e", s, d);
            ck_assert_int_eq(cpose_relpose_lin(y1, y2, I.n, &li), 0);
            d = fmax(ri_maxdiff(li.R, li0.R, 9), ri_maxdiff(li.t, li0.t, 3));
            tu_worst_update(&wl, d);
            ck_assert_msg(d <= 1e-8, "lin: scale %g: %.3e", s, d);
            ck_assert_int_eq(cpose_relpose_7pt(z1, z2, CPOSE_RELPOSE_7PT_MIN_COST, &r7), s70);
            if (s70 >= 0) {
                d = fmax(ri_maxdiff(r7.R, r70.R, 9), ri_maxdiff(r7.t, r70.t, 3));
                tu_worst_update(&wr, d);
                ck_assert_msg(d <= 1e-8, "relpose_7pt: scale %g: %.3e", s, d);
            }
            ck_assert_int_eq(cpose_relpose_algebraic_error(y1, y2, I.n, E0, &eta), 0);
            d = fabs(eta / (s * s * s * s) - eta0) / eta0;
            tu_worst_update(&wa, d);
            ck_assert_msg(d <= 1e-12, "algebraic error: scale %g: %.3e", s, d);
            if (sdp0 >= 0) {
                ck_assert_int_eq(cpose_relpose_sdp(y1, y2, I.n, NULL, &sd, NULL), sdp0);
                d = fmax(ri_maxdiff(sd.R, sd0.R, 9), ri_maxdiff(sd.t, sd0.t, 3));
                tu_worst_update(&ws, d);
                ck_assert_msg(d <= 1e-7, "sdp: scale %g: %.3e", s, d);
            }
        }
    }
    tu_worst_report(&w8);
    tu_worst_report(&w7);
    tu_worst_report(&wf);
    tu_worst_report(&we);
    tu_worst_report(&wl);
    tu_worst_report(&wr);
    tu_worst_report(&wa);
    tu_worst_report(&ws);
}
END_TEST

START_TEST(test_kernels)
{
    tu_worst we = {"sym3_eig / sym_eig / eig / svd: value deviation (rel)", 0, 0},
             wr = {"nearest_rotation / kabsch: rotation deviation", 0, 0};
    ri_rng g = {8180};
    for (int trial = 0; trial < 50; ++trial) {
        double A[36], S[9], w0[6], w1[6], wi0[6], wi1[6], s0[6], R0[9], R1[9], P[30], Q[30], t0[3], t1[3], Rt[9];
        for (int i = 0; i < 36; ++i) A[i] = ri_normal(&g);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) S[3 * i + j] = A[3 * i + j] + A[3 * j + i];
        ri_rotation(&g, Rt);
        for (int i = 0; i < 30; ++i) P[i] = ri_normal(&g);
        double tt[3] = {1, -2, 0.5};
        for (int i = 0; i < 10; ++i) ri_apply(Rt, tt, P + 3 * i, Q + 3 * i);
        ck_assert_int_eq(cpose_sym3_eig(S, w0, NULL), 0);
        ck_assert_int_eq(cpose_sym_eig(A, 6, s0, NULL), 0);
        ck_assert_int_eq(cpose_eig(A, 6, wi0, wi1, NULL), 0);
        double ev0r[6], ev0i[6];
        memcpy(ev0r, wi0, sizeof ev0r);
        memcpy(ev0i, wi1, sizeof ev0i);
        double sv0[6];
        ck_assert_int_eq(cpose_svd_jacobi(A, 6, 6, sv0, NULL), 0);
        ck_assert_int_eq(cpose_mat3_nearest_rotation(A, R0), 0);
        for (int si = 0; si < NS; ++si) {
            double s = scales[si], B[36], Sb[9], sw[6], sv[6], er[6], ei[6], Pb[30], Qb[30], c[3] = {FAR * s, FAR * s, -FAR * s};
            for (int i = 0; i < 36; ++i) B[i] = s * A[i];
            for (int i = 0; i < 9; ++i) Sb[i] = s * S[i];
            ck_assert_int_eq(cpose_sym3_eig(Sb, w1, NULL), 0);
            ck_assert_int_eq(cpose_sym_eig(B, 6, sw, NULL), 0);
            ck_assert_int_eq(cpose_eig(B, 6, er, ei, NULL), 0);
            ck_assert_int_eq(cpose_svd_jacobi(B, 6, 6, sv, NULL), 0);
            double d = 0;
            for (int k = 0; k < 3; ++k) d = fmax(d, fabs(w1[k] / s - w0[k]) / fabs(w0[2] - w0[0] + fabs(w0[2])));
            for (int k = 0; k < 6; ++k) {
                d = fmax(d, fabs(sw[k] / s - s0[k]) / (fabs(s0[5]) + fabs(s0[0])));
                d = fmax(d, fabs(sv[k] / s - sv0[k]) / sv0[0]);
                d = fmax(d, (fabs(er[k] / s - ev0r[k]) + fabs(ei[k] / s - ev0i[k])) / sv0[0]);
            }
            tu_worst_update(&we, d);
            ck_assert_msg(d <= 1e-10, "eigen/singular values: scale %g: %.3e", s, d);
            ck_assert_int_eq(cpose_mat3_nearest_rotation(B, R1), 0);
            double dr = ri_maxdiff(R0, R1, 9);
            for (int i = 0; i < 10; ++i)
                for (int k = 0; k < 3; ++k) { Pb[3 * i + k] = s * P[3 * i + k] + c[k]; Qb[3 * i + k] = s * Q[3 * i + k] - c[k]; }
            ck_assert_int_eq(cpose_kabsch(Pb, Qb, 10, R1, t1), 0);
            dr = fmax(dr, ri_maxdiff(R1, Rt, 9));
            double Rc[3];
            cpose_mat3_vec(Rt, c, Rc);
            for (int k = 0; k < 3; ++k) t0[k] = s * tt[k] - c[k] - Rc[k];
            dr = fmax(dr, ri_maxdiff(t1, t0, 3) / (s * FAR));
            tu_worst_update(&wr, dr);
            ck_assert_msg(dr <= 1e-9, "rotations: scale %g: %.3e", s, dr);
        }
    }
    tu_worst_report(&we);
    tu_worst_report(&wr);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("scale_invariance");
    TCase *tc = tcase_create("scale_invariance");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_gp3p_family);
    tcase_add_test(tc, test_homography_family);
    tcase_add_test(tc, test_relpose_family);
    tcase_add_test(tc, test_kernels);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
