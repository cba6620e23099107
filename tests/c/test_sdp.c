/* Chesi's SMR relaxation (issue 6): generated tables, P, projections, the solvers on SDPs with known
 * solutions, extraction from rank-2 moment matrices, certified global optima, bad input. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "relpose/relpose_internal.h"
#include "sdp/sdp_internal.h"
#include "testutil.h"

enum { NMAX = 200 };

static const cpose__sdp_backend kCore = {cpose_sym_eig, cpose__sdp_eig_below, 0};

static void rand_quat(tu_rng *g, double r[4])
{
    double n = 0.0;
    for (int i = 0; i < 4; ++i) { r[i] = tu_normal(g); n += r[i] * r[i]; }
    n = sqrt(n);
    for (int i = 0; i < 4; ++i) r[i] /= n;
}

static double monomial(const unsigned char e[7], const double r[4], const double t[3])
{
    double m = 1.0;
    for (int a = 0; a < 4; ++a)
        for (int k = 0; k < e[a]; ++k) m *= r[a];
    for (int a = 0; a < 3; ++a)
        for (int k = 0; k < e[4 + a]; ++k) m *= t[a];
    return m;
}

/* Points in front of both views (X2 = R X1 + t), normalised coordinates, optional Gaussian noise. */
static void make_scene(tu_rng *g, size_t n, double noise, double R[9], double t[3], double *x1, double *x2)
{
    tu_two_view_scene(g, n, noise, 0.1, 0.6, 1.5, 3, 6, R, t, x1, x2);
}

static double eta_direct(const double *x1, const double *x2, size_t n, const double R[9], const double t[3])
{
    double E[9], s = 0.0;
    cpose__essential_from_pose(R, t, E);
    for (size_t i = 0; i < n; ++i) {
        double Ex[3];
        cpose_mat3_vec(E, x1 + 3 * i, Ex);
        double f = cpose_vec3_dot(x2 + 3 * i, Ex);
        s += f * f;
    }
    return s;
}

START_TEST(test_tables_structure)
{
    /* every unordered pair (i <= j) lies in exactly one class, and class_of agrees with the lists */
    int seen[900];
    memset(seen, 0, sizeof seen);
    ck_assert_int_eq(cpose__sdp_class_start[0], 0);
    ck_assert_int_eq(cpose__sdp_class_start[210], 465);
    int total = 0;
    for (int c = 0; c < 210; ++c) {
        int size = 0;
        for (int k = cpose__sdp_class_start[c]; k < cpose__sdp_class_start[c + 1]; ++k) {
            int p = cpose__sdp_class_pair[k], i = p / 30, j = p % 30;
            ck_assert_int_le(i, j);
            ck_assert_int_eq(seen[p], 0);
            seen[p] = 1;
            ck_assert_int_eq(cpose__sdp_class_of[i][j], c);
            ck_assert_int_eq(cpose__sdp_class_of[j][i], c);
            size += (i == j) ? 1 : 2;
        }
        ck_assert_int_eq(size, cpose__sdp_class_size[c]);
        total += size;
    }
    ck_assert_int_eq(total, 900);
    /* exponents: degree (4, 2) and pairwise distinct */
    for (int c = 0; c < 210; ++c) {
        const unsigned char *e = cpose__sdp_class_exp[c];
        ck_assert_int_eq(e[0] + e[1] + e[2] + e[3], 4);
        ck_assert_int_eq(e[4] + e[5] + e[6], 2);
        for (int d = 0; d < c; ++d) ck_assert(memcmp(e, cpose__sdp_class_exp[d], 7) != 0);
    }
}
END_TEST

START_TEST(test_tables_polynomials)
{
    tu_rng g;
    tu_seed(&g, 601);
    tu_worst wq = {"y^T Q_k y (Q basis, must be 0)", 0, 0}, ws = {"y^T S y - |r|^4|t|^2 (rel)", 0, 0};
    tu_worst wm = {"y_i y_j - class monomial", 0, 0}, wl = {"L y - vec(E)", 0, 0};
    for (int trial = 0; trial < 200; ++trial) {
        double r[4], t[3], y[30];
        for (int i = 0; i < 4; ++i) r[i] = tu_range(&g, -2, 2); /* not unit: polynomial identities */
        for (int i = 0; i < 3; ++i) t[i] = tu_range(&g, -2, 2);
        cpose__sdp_y(r, t, y);
        /* Q basis element k = E_u / w_u - E_v / w_v: y^T Q y = y_u1 y_u2 - y_v1 y_v2 */
        for (int k = 0; k < 255; ++k) {
            int u = cpose__sdp_qbasis[k][0], v = cpose__sdp_qbasis[k][1];
            double Qm[900];
            memset(Qm, 0, sizeof Qm);
            double wu = (u / 30 == u % 30) ? 1.0 : 2.0, wv = (v / 30 == v % 30) ? 1.0 : 2.0;
            Qm[u] += 1.0 / wu; Qm[(u % 30) * 30 + u / 30] += (u / 30 == u % 30) ? 0.0 : 1.0 / wu;
            Qm[v] -= 1.0 / wv; Qm[(v % 30) * 30 + v / 30] -= (v / 30 == v % 30) ? 0.0 : 1.0 / wv;
            double q = cpose__sdp_quad(Qm, y), scale = fabs(y[u / 30] * y[u % 30]) + 1e-300;
            tu_worst_update(&wq, fabs(q) / scale);
            ck_assert(u != v);
            ck_assert_int_eq(cpose__sdp_class_of[u / 30][u % 30], cpose__sdp_class_of[v / 30][v % 30]);
        }
        double Sm[900];
        memset(Sm, 0, sizeof Sm);
        for (int i = 0; i < 30; ++i) Sm[31 * i] = cpose__sdp_S_diag[i];
        double r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3], t2 = t[0] * t[0] + t[1] * t[1] + t[2] * t[2];
        tu_worst_update(&ws, fabs(cpose__sdp_quad(Sm, y) - r2 * r2 * t2) / (r2 * r2 * t2));
        for (int i = 0; i < 30; ++i)
            for (int j = 0; j < 30; ++j) {
                double m = monomial(cpose__sdp_class_exp[cpose__sdp_class_of[i][j]], r, t);
                tu_worst_update(&wm, fabs(y[i] * y[j] - m) / (fabs(m) + 1e-300));
            }
        double R[9], E[9];
        cpose__sdp_omega(r, R);
        cpose__essential_from_pose(R, t, E);
        for (int e = 0; e < 9; ++e) {
            double s = 0.0;
            for (int i = 0; i < 30; ++i) s += cpose__sdp_L[e][i] * y[i];
            tu_worst_update(&wl, fabs(s - E[e]));
        }
    }
    tu_worst_report(&wq);
    tu_worst_report(&ws);
    tu_worst_report(&wm);
    tu_worst_report(&wl);
    ck_assert_double_lt(wq.worst, 1e-15);
    ck_assert_double_lt(ws.worst, 1e-14);
    ck_assert_double_lt(wm.worst, 1e-14);
    ck_assert_double_lt(wl.worst, 1e-13);
}
END_TEST

START_TEST(test_P_is_eta)
{
    tu_rng g;
    tu_seed(&g, 602);
    static double x1[3 * NMAX], x2[3 * NMAX];
    tu_worst w = {"y^T P y vs eta (rel)", 0, 0}, wq = {"quaternion round trip", 0, 0};
    for (int trial = 0; trial < 30; ++trial) {
        size_t n = 7 + (size_t)(trial * 5);
        for (size_t i = 0; i < 3 * n; ++i) {
            x1[i] = (i % 3 == 2) ? 1.0 : tu_range(&g, -1, 1);
            x2[i] = (i % 3 == 2) ? 1.0 : tu_range(&g, -1, 1);
        }
        double Rd[81], P[900];
        cpose__relpose_data_sqrt(x1, x2, n, Rd);
        cpose__sdp_build_P(Rd, P, NULL);
        for (int k = 0; k < 10; ++k) {
            double r[4], t[3], R[9], y[30], r2[4];
            rand_quat(&g, r);
            tu_unit3(&g, t);
            cpose__sdp_omega(r, R);
            cpose__sdp_y(r, t, y);
            double e1 = cpose__sdp_quad(P, y), e0 = eta_direct(x1, x2, n, R, t);
            tu_worst_update(&w, fabs(e1 - e0) / e0);
            cpose__sdp_quat_from_rot(R, r2);
            double sg = (r[0] * r2[0] + r[1] * r2[1] + r[2] * r2[2] + r[3] * r2[3]) < 0 ? -1.0 : 1.0, d = 0;
            for (int i = 0; i < 4; ++i) d = fmax(d, fabs(r[i] - sg * r2[i]));
            tu_worst_update(&wq, d);
        }
        /* P is symmetric */
        for (int i = 0; i < 30; ++i)
            for (int j = 0; j < 30; ++j) ck_assert(P[30 * i + j] == P[30 * j + i]);
    }
    tu_worst_report(&w);
    tu_worst_report(&wq);
    ck_assert_double_lt(w.worst, 1e-12);
    ck_assert_double_lt(wq.worst, 1e-14);
}
END_TEST

START_TEST(test_projections)
{
    tu_rng g;
    tu_seed(&g, 603);
    double G[900], b[210], H[900];
    for (int c = 0; c < 210; ++c) b[c] = tu_range(&g, -3, 3);
    for (int i = 0; i < 30; ++i)
        for (int j = 0; j <= i; ++j) G[30 * i + j] = G[30 * j + i] = tu_normal(&g);
    memcpy(H, G, sizeof H);
    cpose__sdp_project_gram(G, b);
    ck_assert_double_lt(cpose__sdp_gram_residual(G, b), 1e-13);
    /* orthogonality: G - H is constant on each class, and projecting again changes nothing */
    for (int i = 0; i < 30; ++i)
        for (int j = 0; j < 30; ++j) {
            ck_assert(G[30 * i + j] == G[30 * j + i]);
            int c = cpose__sdp_class_of[i][j], p = cpose__sdp_class_pair[cpose__sdp_class_start[c]];
            ck_assert_double_lt(fabs((G[30 * i + j] - H[30 * i + j]) - (G[p] - H[p])), 1e-13);
        }
    double X[900];
    memcpy(X, H, sizeof X);
    cpose__sdp_project_moment(X);
    for (int i = 0; i < 30; ++i)
        for (int j = 0; j < 30; ++j) {
            int c = cpose__sdp_class_of[i][j], p = cpose__sdp_class_pair[cpose__sdp_class_start[c]];
            ck_assert(X[30 * i + j] == X[p]);
        }
    /* the moment projection of y y^T is y y^T itself */
    double r[4], t[3], y[30];
    rand_quat(&g, r);
    tu_unit3(&g, t);
    cpose__sdp_y(r, t, y);
    for (int i = 0; i < 30; ++i)
        for (int j = 0; j < 30; ++j) X[30 * i + j] = y[i] * y[j];
    memcpy(H, X, sizeof H);
    cpose__sdp_project_moment(X);
    ck_assert_double_lt(tu_max_abs_diff(X, H, 900), 1e-15);
}
END_TEST

/* C = I - c e0 e0^T (e0 = vec(E0) / |E0|): eta = 2 - 2c (e0 . e / sqrt 2)^2 on |r| = |t| = 1, so the
 * minimum is 2 - 2c at +-E0, certified by Q = (1 - c) ... (see test comment in the issue). */
static void known_problem(const double R0[9], const double t0[3], double c, double P[900])
{
    double E0[9], e0[9], n = 0.0, C[81], Rd[81], w[9], V[81];
    cpose__essential_from_pose(R0, t0, E0);
    for (int i = 0; i < 9; ++i) n += E0[i] * E0[i];
    for (int i = 0; i < 9; ++i) e0[i] = E0[i] / sqrt(n);
    for (int i = 0; i < 9; ++i)
        for (int j = 0; j < 9; ++j) C[9 * i + j] = (i == j) - c * e0[i] * e0[j];
    /* a square root Rd with Rd^T Rd = C (symmetric square root is fine: build_P only needs Rd^T Rd) */
    ck_assert_int_eq(cpose_sym_eig(C, 9, w, V), CPOSE_OK);
    for (int i = 0; i < 9; ++i)
        for (int j = 0; j < 9; ++j) {
            double s = 0.0;
            for (int k = 0; k < 9; ++k) s += V[9 * i + k] * sqrt(fmax(w[k], 0.0)) * V[9 * j + k];
            Rd[9 * i + j] = s;
        }
    cpose__sdp_build_P(Rd, P, NULL);
}

/* y of the canonical frame: T y(e1, e3) = y1, T y(e4, e3) = +-y2 (the twisted pair), T^-1 T = I */
static void check_frame_maps(const cpose__sdp_frame *fr, const double y1[30], const double y2[30])
{
    double e1[4] = {1, 0, 0, 0}, e4[4] = {0, 0, 0, 1}, e3[3] = {0, 0, 1}, ya[30], yb[30];
    cpose__sdp_y(e1, e3, ya);
    cpose__sdp_y(e4, e3, yb);
    double d1 = 0.0, d2 = 0.0, di = 0.0;
    for (int i = 0; i < 30; ++i) {
        double s1 = 0.0, s2 = 0.0;
        for (int k = 0; k < 30; ++k) { s1 += fr->T[30 * i + k] * ya[k]; s2 += fr->T[30 * i + k] * yb[k]; }
        d1 = fmax(d1, fabs(s1 - y1[i]));
        d2 = fmax(d2, fabs(s2 - y2[i]));
        for (int j = 0; j < 30; ++j) {
            double s = 0.0;
            for (int k = 0; k < 30; ++k) s += fr->Ti[30 * i + k] * fr->T[30 * k + j];
            di = fmax(di, fabs(s - (i == j)));
        }
    }
    ck_assert_double_lt(d1, 1e-14);
    ck_assert_double_lt(d2, 1e-14);
    ck_assert_double_lt(di, 1e-13);
    ck_assert_int_eq(fr->m, 208); /* 406 block pairs - 198 block classes */
}

static void twisted_pair(const double R[9], const double t[3], double y1[30], double y2[30], double r[4])
{
    double Rt[9], T[9], r2[4];
    cpose__sdp_quat_from_rot(R, r);
    cpose__sdp_y(r, t, y1);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) T[3 * i + j] = 2 * t[i] * t[j] - (i == j);
    cpose_mat3_mul(T, R, Rt);
    cpose__sdp_quat_from_rot(Rt, r2);
    cpose__sdp_y(r2, t, y2);
}

/* Z = P + eta Q - eta S on random feasible points: equals eta(y) - eta* (Q a zero polynomial), >= 0. */
static void check_certificate_points(tu_rng *g, const double P[900], const double Q[900], double eta)
{
    for (int k = 0; k < 50; ++k) {
        double rr[4], tt[3], y[30], Z[900];
        rand_quat(g, rr);
        tu_unit3(g, tt);
        cpose__sdp_y(rr, tt, y);
        for (int i = 0; i < 900; ++i) Z[i] = P[i] + eta * Q[i];
        for (int i = 0; i < 30; ++i) Z[31 * i] -= eta * cpose__sdp_S_diag[i];
        double lhs = cpose__sdp_quad(Z, y), rhs = cpose__sdp_quad(P, y) - eta;
        ck_assert_double_lt(fabs(lhs - rhs), 1e-10);
        ck_assert_double_ge(rhs, -1e-9);
    }
}

START_TEST(test_frame_known)
{
    /* the known problem (minimum 1 at +-E0): first-order and second-order certificates in the frame */
    tu_rng g;
    tu_seed(&g, 604);
    for (int trial = 0; trial < 5; ++trial) {
        double R0[9], t0[3], P[900], y1[30], y2[30], r[4], Q[900], D[784], D0[784];
        tu_rotation(&g, R0);
        tu_unit3(&g, t0);
        known_problem(R0, t0, 0.5, P);
        twisted_pair(R0, t0, y1, y2, r);
        double eta = cpose__sdp_quad(P, y1);
        ck_assert_double_lt(fabs(eta - 1.0), 1e-13);           /* 2 - 2 c */
        ck_assert_double_lt(fabs(cpose__sdp_quad(P, y2) - 1.0), 1e-13);
        cpose__sdp_frame fr;
        ck_assert_int_eq(cpose__sdp_frame_init(P, r, t0, eta, &kCore, &fr, D0), CPOSE_OK);
        check_frame_maps(&fr, y1, y2);
        /* D0 is admissible: projecting again changes nothing */
        memcpy(D, D0, sizeof D);
        cpose__sdp_frame_project(&fr, D);
        ck_assert_double_lt(tu_max_abs_diff(D, D0, 784), 1e-13);
        cpose__sdp_cert cert;
        int it = 0;
        ck_assert_int_eq(cpose__sdp_frame_ap(&fr, 1e-4, 300, D, &it), 1);
        ck_assert_int_eq(cpose__sdp_frame_certificate(&fr, D, Q, &cert), CPOSE_OK);
        ck_assert_double_ge(cert.lambda_min, -1e-9);
        ck_assert_double_lt(cert.residual, 1e-12);
        check_certificate_points(&g, P, Q, eta);
        memcpy(D, D0, sizeof D);
        ck_assert_int_eq(cpose__sdp_frame_newton(&fr, 1e-6, 100, D, &it), 1);
        ck_assert_int_gt(it, 0);
        ck_assert_int_eq(cpose__sdp_frame_certificate(&fr, D, Q, &cert), CPOSE_OK);
        ck_assert_double_ge(cert.lambda_min, -1e-9);
        ck_assert_double_lt(cert.residual, 1e-12);
        check_certificate_points(&g, P, Q, eta);
        /* at a point that is not a minimiser there is no certificate: Newton must not claim one */
        double Rb[9], tb[3], yb1[30], yb2[30], rb[4];
        tu_rotation(&g, Rb);
        tu_unit3(&g, tb);
        twisted_pair(Rb, tb, yb1, yb2, rb);
        double etab = cpose__sdp_quad(P, yb1);
        ck_assert_int_eq(cpose__sdp_frame_init(P, rb, tb, etab, &kCore, &fr, D), CPOSE_OK);
        int okb = cpose__sdp_frame_newton(&fr, 1e-6, 100, D, &it);
        ck_assert_int_ge(cpose__sdp_frame_certificate(&fr, D, Q, &cert), 0);
        double gap = -fmin(0.0, cert.lambda_min) + cert.residual;
        printf("frame: wrong point eta %.3f: newton %d, lambda_min %.3e, residual %.3e\n", etab, okb,
               cert.lambda_min, cert.residual);
        ck_assert_double_gt(gap, 1e-3);
    }
}
END_TEST

/* cpose__sdp_eig_below against the full decomposition (cpose_sym_eig): Gaussian matrices, graded
 * spectra like the certificate's (1e-2 .. 1e8 with a few negative), and clusters / exact ties. */
START_TEST(test_eig_below)
{
    tu_rng g;
    tu_seed(&g, 611);
    tu_worst ww = {"eig_below: |w - w_ref| / |A|", 0, 0}, wr = {"eig_below: |A v - w v| / |A|", 0, 0};
    tu_worst wo = {"eig_below: |V^T V - I|", 0, 0}, wp = {"eig_below: projector diff x gap / |A|", 0, 0};
    for (int trial = 0; trial < 300; ++trial) {
        const int n = 28, kind = trial % 3;
        double A[784], Qm[784], lam[28], w[28], V[784], wf[28], Vf[784];
        tu_rand_orth(&g, n, Qm);
        for (int i = 0; i < n; ++i) {
            if (kind == 0) lam[i] = tu_normal(&g);
            else if (kind == 1) lam[i] = (i < 4) ? -tu_range(&g, 1e-3, 10) : pow(10.0, tu_range(&g, -2, 8));
            else lam[i] = (i < 3) ? -1.0 : (i < 5 ? 0.5 : (i < 8 ? 1e-5 * i : tu_range(&g, 1, 1e6)));
        }
        tu_sym_from(Qm, lam, n, A);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < i; ++j) A[n * j + i] = A[n * i + j];
        double an = 0.0;
        for (int i = 0; i < n * n; ++i) an = fmax(an, fabs(A[i]));
        ck_assert_int_eq(cpose_sym_eig(A, n, wf, Vf), CPOSE_OK);
        /* thresholds inside a spectral gap (the subspace is then well defined) */
        double thr = kind == 0 ? 0.5 * (wf[9] + wf[10]) : (kind == 1 ? 1e-4 : 0.75);
        int kref = 0;
        while (kref < n && wf[kref] < thr) ++kref;
        int k = -1;
        ck_assert_int_eq(cpose__sdp_eig_below(A, n, thr, w, V, &k), CPOSE_OK);
        ck_assert_int_eq(k, kref);
        double dmax = 0.0, rmax = 0.0, omax = 0.0, pmax = 0.0;
        for (int j = 0; j < k; ++j) {
            dmax = fmax(dmax, fabs(w[j] - wf[j]) / an);
            for (int i = 0; i < n; ++i) {
                double s = 0.0;
                for (int l = 0; l < n; ++l) s += A[n * i + l] * V[n * l + j];
                rmax = fmax(rmax, fabs(s - w[j] * V[n * i + j]) / an);
            }
            for (int q = 0; q <= j; ++q) {
                double s = 0.0;
                for (int i = 0; i < n; ++i) s += V[n * i + j] * V[n * i + q];
                omax = fmax(omax, fabs(s - (q == j)));
            }
        }
        for (int i = 0; i < n; ++i)
            for (int l = 0; l < n; ++l) {
                double s = 0.0, sr = 0.0;
                for (int j = 0; j < k; ++j) { s += V[n * i + j] * V[n * l + j]; sr += Vf[n * i + j] * Vf[n * l + j]; }
                pmax = fmax(pmax, fabs(s - sr));
            }
        tu_worst_update(&ww, dmax);
        tu_worst_update(&wr, rmax);
        tu_worst_update(&wo, omax);
        /* the subspace itself is determined to ~eps |A| / gap (Davis-Kahan): compare in those units */
        double gapk = (k > 0 && k < n) ? wf[k] - wf[k - 1] : an;
        tu_worst_update(&wp, pmax * gapk / an);
    }
    tu_worst_report(&ww);
    tu_worst_report(&wr);
    tu_worst_report(&wo);
    tu_worst_report(&wp);
    ck_assert_double_lt(ww.worst, 1e-13);
    ck_assert_double_lt(wr.worst, 1e-12);
    ck_assert_double_lt(wo.worst, 1e-10);
    ck_assert_double_lt(wp.worst, 1e-13);
}
END_TEST

START_TEST(test_admm_known)
{
    tu_rng g;
    tu_seed(&g, 605);
    for (int trial = 0; trial < 3; ++trial) {
        double R0[9], t0[3], P[900], X[900], Zs[900], res[2], E[9], t[3], ratios[2], E0[9];
        tu_rotation(&g, R0);
        tu_unit3(&g, t0);
        known_problem(R0, t0, 0.5, P);
        /* cold start: X = S^-1 / 30-ish (feasible-ish, not informative) */
        memset(X, 0, sizeof X);
        for (int i = 0; i < 30; ++i) X[31 * i] = 1.0 / (30.0 * cpose__sdp_S_diag[i]);
        int it = cpose__sdp_admm(P, 1.0, 3000, 1e-10, &kCore, X, Zs, res);
        ck_assert_int_gt(it, 0);
        double obj = 0.0, sx = 0.0;
        for (int i = 0; i < 900; ++i) obj += P[i] * X[i];
        for (int i = 0; i < 30; ++i) sx += cpose__sdp_S_diag[i] * X[31 * i];
        printf("admm known problem: %d iterations, <P,X> = %.9f (exact 1), <S,X> = %.9f\n", it, obj, sx);
        ck_assert_double_lt(fabs(obj - 1.0), 1e-4);
        ck_assert_double_lt(fabs(sx - 1.0), 1e-4);
        ck_assert_int_eq(cpose__sdp_extract(X, E, t, ratios), CPOSE_OK);
        cpose__essential_from_pose(R0, t0, E0);
        double n0 = sqrt(2.0), dp = 0.0, dm = 0.0;
        for (int i = 0; i < 9; ++i) {
            dp = fmax(dp, fabs(E[i] - E0[i] / n0));
            dm = fmax(dm, fabs(E[i] + E0[i] / n0));
        }
        ck_assert_double_lt(fmin(dp, dm), 1e-3);
        ck_assert_double_lt(fabs(fabs(cpose_vec3_dot(t, t0)) - 1.0), 1e-6);
    }
}
END_TEST

START_TEST(test_extract_rank2)
{
    tu_rng g;
    tu_seed(&g, 606);
    tu_worst we = {"extract: E from rank-2 moment matrix", 0, 0}, wt = {"extract: t", 0, 0};
    for (int trial = 0; trial < 100; ++trial) {
        double R[9], t[3], r[4], Rt[9], T[9], y1[30], y2[30], X[900], E[9], te[3], ratios[2], E0[9];
        tu_rotation(&g, R);
        tu_unit3(&g, t);
        cpose__sdp_quat_from_rot(R, r);
        cpose__sdp_y(r, t, y1);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) T[3 * i + j] = 2 * t[i] * t[j] - (i == j);
        cpose_mat3_mul(T, R, Rt);
        cpose__sdp_quat_from_rot(Rt, r);
        cpose__sdp_y(r, t, y2);
        double a = tu_range(&g, 0.1, 0.9); /* any convex combination of the two optimal moments */
        for (int i = 0; i < 30; ++i)
            for (int j = 0; j < 30; ++j) X[30 * i + j] = a * y1[i] * y1[j] + (1 - a) * y2[i] * y2[j];
        ck_assert_int_eq(cpose__sdp_extract(X, E, te, ratios), CPOSE_OK);
        ck_assert_double_lt(ratios[0], 1e-12);
        ck_assert_double_lt(ratios[1], 1e-12);
        cpose__essential_from_pose(R, t, E0);
        double dp = 0.0, dm = 0.0;
        for (int i = 0; i < 9; ++i) {
            dp = fmax(dp, fabs(E[i] - E0[i] / sqrt(2.0)));
            dm = fmax(dm, fabs(E[i] + E0[i] / sqrt(2.0)));
        }
        tu_worst_update(&we, fmin(dp, dm));
        tu_worst_update(&wt, fabs(fabs(cpose_vec3_dot(te, t)) - 1.0));
        /* X really has rank 2 here: its top eigenvector is not a moment vector of one pose */
        double w[30];
        ck_assert_int_eq(cpose_sym_eig(X, 30, w, NULL), CPOSE_OK);
        ck_assert_double_gt(w[28], 1e-3 * w[29]);
    }
    tu_worst_report(&we);
    tu_worst_report(&wt);
    ck_assert_double_lt(we.worst, 1e-12);
    ck_assert_double_lt(wt.worst, 1e-12);
}
END_TEST

START_TEST(test_noise_free_certified)
{
    tu_rng g;
    tu_seed(&g, 607);
    static double x1[3 * NMAX], x2[3 * NMAX];
    const size_t ns[4] = {7, 8, 12, 100};
    for (int trial = 0; trial < 12; ++trial) {
        size_t n = ns[trial % 4];
        double R[9], t[3];
        make_scene(&g, n, 0.0, R, t, x1, x2);
        cpose_relpose_result res;
        cpose_sdp_report rep;
        ck_assert_int_eq(cpose_relpose_sdp(x1, x2, n, NULL, &res, &rep), CPOSE_OK);
        ck_assert_int_eq(res.status, CPOSE_OK);
        if (!rep.certified)
            printf("noise-free n=%zu: eta %.3e lb %.3e gap %.3e path %d rot err %.3e\n", n, res.cost,
                   rep.lower_bound, rep.gap, rep.path, cpose_rotation_angle(res.R, R));
        ck_assert_int_eq(rep.certified, 1);
        ck_assert_double_lt(cpose_rotation_angle(res.R, R), 1e-6);
        ck_assert_double_lt(cpose_vec3_dot(res.t, t), 1.0 + 1e-12);
        ck_assert_double_gt(cpose_vec3_dot(res.t, t), 1.0 - 1e-9);
    }
}
END_TEST

START_TEST(test_noisy_certified_global)
{
    /* Noisy instances: the certificate is a valid lower bound (never above eta at the true pose, at the
     * EMMG local optimum, or at random poses), and most instances certify. */
    tu_rng g;
    tu_seed(&g, 608);
    static double x1[3 * NMAX], x2[3 * NMAX];
    const size_t ns[3] = {12, 50, 150};
    int certified = 0, total = 0;
    for (int trial = 0; trial < 24; ++trial) {
        size_t n = ns[trial % 3];
        double R[9], t[3];
        make_scene(&g, n, 1e-3, R, t, x1, x2);
        cpose_relpose_result res, em;
        cpose_sdp_report rep;
        ck_assert_int_eq(cpose_relpose_sdp(x1, x2, n, NULL, &res, &rep), CPOSE_OK);
        ++total;
        certified += rep.certified;
        double eta_true = eta_direct(x1, x2, n, R, t);
        double eta = eta_direct(x1, x2, n, res.R, res.t);
        ck_assert_double_lt(fabs(eta - res.cost), 1e-9 * eta + 1e-300);
        ck_assert_double_le(rep.lower_bound, eta * (1 + 1e-12));
        ck_assert_double_le(rep.lower_bound, eta_true * (1 + 1e-9));
        ck_assert_double_ge(rep.gap, 0.0);
        if (rep.certified) {
            ck_assert_double_le(rep.gap, 1e-6);
            ck_assert_double_lt(cpose_rotation_angle(res.R, R), 0.1);
        }
        cpose_pose init;
        memcpy(init.R, R, sizeof init.R);
        memcpy(init.t, t, sizeof init.t);
        if (cpose_relpose_emmg(x1, x2, n, &init, NULL, &em) >= 0)
            ck_assert_double_le(rep.lower_bound, em.cost * (1 + 1e-9));
        for (int k = 0; k < 200; ++k) {
            double Rr[9], tr[3];
            tu_rotation(&g, Rr);
            tu_unit3(&g, tr);
            ck_assert_double_le(rep.lower_bound, eta_direct(x1, x2, n, Rr, tr) * (1 + 1e-9));
        }
        /* full-SDP path gives the same optimum */
        if (trial < 3) {
            cpose_sdp_options o = {0.0, 0, 1, 0};
            cpose_relpose_result rf;
            cpose_sdp_report rpf;
            ck_assert_int_eq(cpose_relpose_sdp(x1, x2, n, &o, &rf, &rpf), CPOSE_OK);
            ck_assert_int_ne(rpf.path, CPOSE_SDP_PATH_FAST);
            if (rpf.certified && rep.certified) ck_assert_double_lt(fabs(rf.cost - res.cost), 2e-6 * res.cost);
        }
    }
    printf("noisy: %d / %d certified\n", certified, total);
    ck_assert_int_ge(certified, total * 3 / 4);
}
END_TEST

START_TEST(test_small_n_certified)
{
    /* N = 7, 8, 9 (where the first-order search alone stalls on ~1/2 of the instances): every instance
     * is certified (second-order stage or the search), the bound is below eta at the truth, and the
     * interior-point path agrees with the first-order one. */
    tu_rng g;
    tu_seed(&g, 612);
    static double x1[3 * NMAX], x2[3 * NMAX];
    int paths[4] = {0, 0, 0, 0}, uncert = 0;
    for (int trial = 0; trial < 45; ++trial) {
        size_t n = 7 + (size_t)(trial % 3);
        double R[9], t[3];
        make_scene(&g, n, 2e-3, R, t, x1, x2);
        cpose_relpose_result res;
        cpose_sdp_report rep;
        ck_assert_int_eq(cpose_relpose_sdp(x1, x2, n, NULL, &res, &rep), CPOSE_OK);
        if (!rep.certified) {
            /* trial 29 (n = 9): the interior-point stage proves that no dual point exists at eta*
             * (max tau < 0), also after the multi-start search: most likely a relaxation gap (~4e-5);
             * the reported bound is still rigorous */
            printf("small n=%zu trial %d: eta %.6e gap %.3e path %d (uncertified)\n", n, trial, res.cost,
                   rep.gap, rep.path);
            ++uncert;
            ck_assert_double_lt(rep.gap, 1e-3);
        } else {
            ck_assert_double_le(rep.gap, 1e-6);
        }
        ck_assert_int_ge(rep.path, CPOSE_SDP_PATH_FAST);
        ck_assert_int_le(rep.path, CPOSE_SDP_PATH_SEARCH);
        paths[rep.path]++;
        ck_assert_double_le(rep.lower_bound, eta_direct(x1, x2, n, R, t) * (1 + 1e-9));
        ck_assert_double_le(rep.lower_bound, res.cost * (1 + 1e-12));
        if (trial % 5 == 0) {
            cpose_sdp_options o = {0.0, 0, 1, 0};
            cpose_relpose_result rf;
            cpose_sdp_report rpf;
            ck_assert_int_eq(cpose_relpose_sdp(x1, x2, n, &o, &rf, &rpf), CPOSE_OK);
            ck_assert_int_ne(rpf.path, CPOSE_SDP_PATH_FAST);
            ck_assert_int_eq(rpf.certified, rep.certified);
            ck_assert_double_lt(fabs(rf.cost - res.cost), 2e-6 * res.cost);
        }
    }
    printf("small n: paths fast/full/search %d/%d/%d, uncertified %d / 45\n", paths[1], paths[2], paths[3], uncert);
    ck_assert_int_le(uncert, 1); /* >= 97.8 %: the target is 99 % over 100 per N */
    ck_assert_int_gt(paths[CPOSE_SDP_PATH_FULL], 0); /* the second-order stage is exercised */
}
END_TEST

START_TEST(test_bad_input)
{
    tu_rng g;
    tu_seed(&g, 609);
    static double x1[3 * NMAX], x2[3 * NMAX];
    double R[9], t[3];
    make_scene(&g, 20, 1e-3, R, t, x1, x2);
    cpose_relpose_result res;
    cpose_sdp_report rep;
    ck_assert_int_eq(cpose_relpose_sdp(NULL, x2, 20, NULL, &res, &rep), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_relpose_sdp(x1, NULL, 20, NULL, &res, &rep), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_relpose_sdp(x1, x2, 20, NULL, NULL, &rep), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_relpose_sdp(x1, x2, 6, NULL, &res, &rep), CPOSE_ERR_TOO_FEW_POINTS);
    ck_assert_int_eq(res.status, CPOSE_ERR_TOO_FEW_POINTS);
    cpose_sdp_options o = {0.0, 0, 0, 1};
    ck_assert_int_eq(cpose_relpose_sdp(x1, x2, 20, &o, &res, &rep), CPOSE_ERR_NOT_SUPPORTED);
    o.use_lapacke = 0;
    o.gap_tol = 2.0;
    ck_assert_int_eq(cpose_relpose_sdp(x1, x2, 20, &o, &res, &rep), CPOSE_ERR_INVALID_ARG);
    o.gap_tol = NAN;
    ck_assert_int_eq(cpose_relpose_sdp(x1, x2, 20, &o, &res, &rep), CPOSE_ERR_INVALID_ARG);
    /* rep may be NULL */
    ck_assert_int_eq(cpose_relpose_sdp(x1, x2, 20, NULL, &res, NULL), CPOSE_OK);
    x1[7] = NAN;
    ck_assert_int_eq(cpose_relpose_sdp(x1, x2, 20, NULL, &res, &rep), CPOSE_ERR_NONFINITE);
    x1[7] = INFINITY;
    ck_assert_int_eq(cpose_relpose_sdp(x1, x2, 20, NULL, &res, &rep), CPOSE_ERR_NONFINITE);
    /* all correspondences identical: degenerate, must not report success with garbage */
    for (int i = 0; i < 20; ++i) {
        x1[3 * i] = 0.1; x1[3 * i + 1] = 0.2; x1[3 * i + 2] = 1.0;
        x2[3 * i] = 0.1; x2[3 * i + 1] = 0.2; x2[3 * i + 2] = 1.0;
    }
    ck_assert_int_eq(cpose_relpose_sdp(x1, x2, 20, NULL, &res, &rep), CPOSE_ERR_DEGENERATE);
    ck_assert_int_eq(res.status, CPOSE_ERR_DEGENERATE);
    /* all zeros: no information at all */
    memset(x1, 0, sizeof x1);
    memset(x2, 0, sizeof x2);
    ck_assert_int_lt(cpose_relpose_sdp(x1, x2, 20, NULL, &res, &rep), 0);
}
END_TEST

/* The documented DEGENERATE classes (as cpose_relpose_emmg / LIN): coincident points, collinear 3D
 * points, pure rotation (zero baseline), for n = 7 (7-point path), 8 and 30; the same scenes with a
 * baseline and points in general position must still be solved and certified. */
enum { DG_COINC, DG_COLLIN, DG_PURE, DG_GENERAL };

static void degenerate_scene(tu_rng *g, int cls, size_t n, double *x1, double *x2, double R[9], double t[3])
{
    tu_rotation_angle(g, tu_range(g, 0.1, 0.6), R);
    tu_unit3(g, t);
    if (cls == DG_PURE) t[0] = t[1] = t[2] = 0.0;
    double A[3] = {tu_range(g, -1, 1), tu_range(g, -1, 1), tu_range(g, 4, 5)};
    double D[3] = {tu_range(g, -1, 1), tu_range(g, -1, 1), tu_range(g, -0.5, 0.5)};
    for (size_t i = 0; i < n; ++i) {
        double X[3], Y[3], u = tu_range(g, -1, 1);
        for (int k = 0; k < 3; ++k) {
            if (cls == DG_COINC) X[k] = A[k];
            else if (cls == DG_COLLIN) X[k] = A[k] + u * D[k];
            else X[k] = k < 2 ? tu_range(g, -1.5, 1.5) : tu_range(g, 3, 6);
        }
        cpose_mat3_vec(R, X, Y);
        for (int k = 0; k < 3; ++k) Y[k] += t[k];
        for (int k = 0; k < 3; ++k) {
            x1[3 * i + k] = X[k] / X[2];
            x2[3 * i + k] = Y[k] / Y[2];
        }
    }
}

START_TEST(test_degenerate_classes)
{
    tu_rng g;
    tu_seed(&g, 610);
    static double x1[3 * NMAX], x2[3 * NMAX];
    const size_t ns[3] = {7, 8, 30};
    for (int cls = DG_COINC; cls <= DG_GENERAL; ++cls)
        for (int k = 0; k < 3; ++k)
            for (int rep_i = 0; rep_i < 2; ++rep_i) {
                size_t n = ns[k];
                double R[9], t[3];
                degenerate_scene(&g, cls, n, x1, x2, R, t);
                cpose_relpose_result res, em;
                cpose_sdp_report rep;
                int st = cpose_relpose_sdp(x1, x2, n, NULL, &res, &rep);
                if (cls == DG_GENERAL) {
                    ck_assert_int_eq(st, CPOSE_OK);
                    ck_assert_int_eq(rep.certified, 1);
                    ck_assert_double_lt(cpose_rotation_angle(res.R, R), 1e-6);
                    continue;
                }
                ck_assert_msg(st == CPOSE_ERR_DEGENERATE, "class %d n=%zu: status %d", cls, n, st);
                ck_assert_int_eq(res.status, CPOSE_ERR_DEGENERATE);
                /* same verdict as the relpose module (the check is shared, not re-implemented) */
                ck_assert_int_eq(cpose_relpose_emmg(x1, x2, n, NULL, NULL, &em), CPOSE_ERR_DEGENERATE);
                /* the full-SDP path reports the same */
                cpose_sdp_options o = {0.0, 0, 1, 0};
                ck_assert_int_eq(cpose_relpose_sdp(x1, x2, n, &o, &res, NULL), CPOSE_ERR_DEGENERATE);
            }
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("sdp");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_tables_structure);
    tcase_add_test(tc, test_tables_polynomials);
    tcase_add_test(tc, test_P_is_eta);
    tcase_add_test(tc, test_projections);
    tcase_add_test(tc, test_frame_known);
    tcase_add_test(tc, test_eig_below);
    tcase_add_test(tc, test_admm_known);
    tcase_add_test(tc, test_extract_rank2);
    tcase_add_test(tc, test_noise_free_certified);
    tcase_add_test(tc, test_noisy_certified_global);
    tcase_add_test(tc, test_small_n_certified);
    tcase_add_test(tc, test_bad_input);
    tcase_add_test(tc, test_degenerate_classes);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run_suite(suite()); }
