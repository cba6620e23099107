/* Tests of the octic (hidden-variable resultant) route for three quadrics, quadrics_octic.c and its
 * generated part, and of the closed-form null space of N used by the gP3P fast path.
 *  - known-answer vectors from exact arithmetic (tools/codegen/octic_kat_codegen.py): the eliminant
 *    and the real solutions;
 *  - random systems through 7 planted points (the 8th intersection follows by Cayley-Bacharach):
 *    all planted points recovered;
 *  - hidden-variable bookkeeping (permuted variables), roots near infinity and at |h| = 1 (the
 *    boundary between the direct and the reversed polynomial), a solution at infinity (degree drop),
 *    central (+-) systems;
 *  - agreement with the 14x14 eigenproblem path (cpose__quadrics_pep14) on random and gP3P systems;
 *  - statuses.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "gp3p/gp3p_internal.h"
#include "octic_kat_generated.h"

static void monomials(const double z[3], double m[10])
{
    const double a = z[0], b = z[1], c = z[2];
    m[0] = a * a, m[1] = b * b, m[2] = c * c, m[3] = a * b, m[4] = a * c, m[5] = b * c;
    m[6] = a, m[7] = b, m[8] = c, m[9] = 1.0;
}

/* relative residual max_j |f_j(z)| / sum_i |k_ji m_i(z)| */
static double rel_residual(const double k[3][10], const double z[3])
{
    double m[10], worst = 0.0;
    monomials(z, m);
    for (int j = 0; j < 3; ++j) {
        double f = 0.0, s = 0.0;
        for (int i = 0; i < 10; ++i)
            f += k[j][i] * m[i], s += fabs(k[j][i] * m[i]);
        worst = fmax(worst, fabs(f) / (s > 0 ? s : 1.0));
    }
    return worst;
}

static double dist3(const double *a, const double *b)
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

/* smallest distance of z to the n solutions, relative to max(1, |z|) */
static double nearest(const double sol[][3], int n, const double z[3])
{
    double best = INFINITY, s = fmax(1.0, sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]));
    for (int i = 0; i < n; ++i)
        best = fmin(best, dist3(sol[i], z) / s);
    return best;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Three random combinations of a basis of the quadrics through npts points given as rows of the
 * monomial matrix A (npts x 10, npts <= 7). */
static int quadrics_through(tu_rng *g, const double *A, int npts, double k[3][10])
{
    double basis[10 * 10], sv[10], Ap[100] = {0};
    int nk = 10 - npts;
    memcpy(Ap, A, sizeof(double) * 10 * (size_t)npts); /* zero rows: a square SVD */
    for (int r = 0; r < npts; ++r) { /* unit rows: same null space, no scale disparity */
        double n = tu_norm(Ap + 10 * r, 10);
        for (int i = 0; i < 10; ++i)
            Ap[10 * r + i] /= n;
    }
    if (cpose_nullspace(Ap, 10, 10, nk, basis, sv) != CPOSE_OK || !(sv[npts - 1] > 1e-9 * sv[0]))
        return 0;
    double coef[3][10];
    for (int j = 0; j < 3; ++j)
        for (int l = 0; l < nk; ++l)
            coef[j][l] = tu_normal(g);
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 10; ++i) {
            double s = 0.0;
            for (int l = 0; l < nk; ++l)
                s += basis[i * nk + l] * coef[j][l];
            k[j][i] = s;
        }
    return 1;
}

static void planted_system(tu_rng *g, double pts[7][3], double k[3][10], double lo, double hi)
{
    double A[70];
    for (int p = 0; p < 7; ++p) {
        for (int c = 0; c < 3; ++c)
            pts[p][c] = tu_range(g, lo, hi);
        monomials(pts[p], A + 10 * p);
    }
    ck_assert(quadrics_through(g, A, 7, k));
}

static int solve(const double k[3][10], double sol[8][3])
{
    return cpose__quadrics_octic(k, sol, 8);
}

/* ---- known answers ------------------------------------------------------------ */

START_TEST(test_kat_eliminant)
{
    /* hidden variable a: (x, y) = (b, c). Normalise by the inverse of the (b^2, bc, c^2) block and
     * call the generated code; the result must be the exact monic eliminant up to rounding. */
    tu_worst w = {"octic KAT eliminant coefficient (rel. to max)", 0, 0};
    for (int t = 0; t < OCTIC_N_KAT; ++t) {
        const octic_kat *kt = &octic_kats[t];
        double Q[9], Qi[9];
        for (int j = 0; j < 3; ++j)
            Q[3 * j] = kt->k[j][1], Q[3 * j + 1] = kt->k[j][5], Q[3 * j + 2] = kt->k[j][2];
        ck_assert_int_eq(cpose_mat3_inv(Q, Qi), CPOSE_OK);
        /* e[i] = {A0, A1, B0, B1, G0, G1, G2}: x = b: b (7), ab (3); y = c: c (8), ac (4); 1, a, a^2 */
        static const int src[7] = {7, 3, 8, 4, 9, 6, 0};
        double e[3][7], rows[3][3][5], p[9];
        for (int i = 0; i < 3; ++i)
            for (int m = 0; m < 7; ++m)
                e[i][m] = Qi[3 * i] * kt->k[0][src[m]] + Qi[3 * i + 1] * kt->k[1][src[m]] +
                          Qi[3 * i + 2] * kt->k[2][src[m]];
        cpose__octic_rows((const double(*)[7])e, rows);
        cpose__octic_det((const double(*)[3][5])rows, p);
        ck_assert(fabs(p[8]) > 0.0);
        double mx = 0.0;
        for (int d = 0; d <= 8; ++d)
            mx = fmax(mx, fabs(kt->elim[d]));
        for (int d = 0; d <= 8; ++d) {
            double err = fabs(p[d] / p[8] - kt->elim[d]) / mx;
            tu_worst_update(&w, err);
            ck_assert_msg(err < 1e-12, "%s: coefficient %d: %.17g vs %.17g", kt->name, d, p[d] / p[8],
                          kt->elim[d]);
        }
    }
    tu_worst_report(&w);
}
END_TEST

START_TEST(test_kat_solutions)
{
    tu_worst w = {"octic KAT solution error", 0, 0};
    for (int t = 0; t < OCTIC_N_KAT; ++t) {
        const octic_kat *kt = &octic_kats[t];
        double sol[8][3];
        int n = solve(kt->k, sol);
        ck_assert_msg(n == kt->nsol, "%s: %d solutions, expected %d", kt->name, n, kt->nsol);
        for (int i = 0; i < kt->nsol; ++i) {
            double e = nearest((const double(*)[3])sol, n, kt->sol[i]);
            tu_worst_update(&w, e);
            ck_assert_msg(e < 1e-12, "%s: solution %d off by %.3e", kt->name, i, e);
        }
        /* no two returned solutions coincide */
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < i; ++j)
                ck_assert(dist3(sol[i], sol[j]) > 1e-6);
    }
    tu_worst_report(&w);
}
END_TEST

/* ---- planted random systems --------------------------------------------------- */

START_TEST(test_planted_random)
{
    tu_rng g;
    tu_seed(&g, 8001);
    enum { T = 3000 };
    static double errs[7 * T];
    int ne = 0, miss_sys = 0, eight = 0;
    tu_worst w = {"octic planted point error (recovered)", 0, 0};
    tu_worst wr = {"octic returned-solution relative residual", 0, 0};
    for (int t = 0; t < T; ++t) {
        double pts[7][3], k[3][10], sol[8][3];
        planted_system(&g, pts, k, -2.0, 2.0);
        int n = solve((const double(*)[10])k, sol);
        ck_assert_int_ge(n, 0);
        eight += n == 8;
        int miss = 0;
        for (int p = 0; p < 7; ++p) {
            double e = nearest((const double(*)[3])sol, n, pts[p]);
            if (e > 1e-8)
                miss = 1;
            else
                tu_worst_update(&w, e);
            errs[ne++] = e;
        }
        miss_sys += miss;
        for (int i = 0; i < n; ++i) {
            double r = rel_residual((const double(*)[10])k, sol[i]);
            tu_worst_update(&wr, r);
            ck_assert_msg(r < 1e-9, "system %d: returned solution with residual %.3e", t, r);
        }
    }
    qsort(errs, (size_t)ne, sizeof errs[0], cmp_double);
    printf("octic planted: %d/%d systems with a missed point, %d with 8 real solutions, median error %.3e, "
           "99th percentile %.3e\n", miss_sys, T, eight, errs[ne / 2], errs[(ne * 99) / 100]);
    tu_worst_report(&w);
    tu_worst_report(&wr);
    /* near-double roots of the octic (two solutions with nearly equal hidden coordinate) are the
     * known weakness of any univariate route: allow a few per mille */
    ck_assert_int_le(miss_sys, T / 500);
    ck_assert_int_ge(eight, T - T / 200);
    ck_assert(errs[ne / 2] < 1e-13);
}
END_TEST

START_TEST(test_permuted_variables)
{
    /* the same system with the unknowns permuted must give the permuted solutions: checks the
     * coefficient bookkeeping for each choice of hidden variable */
    static const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    static const int sq[3] = {0, 1, 2}, lin[3] = {6, 7, 8};
    static const int cr[3][3] = {{-1, 3, 4}, {3, -1, 5}, {4, 5, -1}};
    tu_rng g;
    tu_seed(&g, 8002);
    for (int t = 0; t < 200; ++t) {
        double pts[7][3], k[3][10];
        planted_system(&g, pts, k, -2.0, 2.0);
        /* make the chosen hidden variable differ: scale one variable's quadratic block down */
        for (int pi = 0; pi < 6; ++pi) {
            const int *s = perms[pi]; /* new variable v = old variable s[v] */
            double kp[3][10], sol[8][3];
            for (int j = 0; j < 3; ++j) {
                for (int v = 0; v < 3; ++v) {
                    kp[j][sq[v]] = k[j][sq[s[v]]];
                    kp[j][lin[v]] = k[j][lin[s[v]]];
                    for (int u = 0; u < v; ++u)
                        kp[j][cr[u][v]] = k[j][cr[s[u]][s[v]]];
                }
                kp[j][9] = k[j][9];
            }
            int n = solve((const double(*)[10])kp, sol);
            int found = 0;
            for (int p = 0; p < 7; ++p) {
                double zp[3] = {pts[p][s[0]], pts[p][s[1]], pts[p][s[2]]};
                found += nearest((const double(*)[3])sol, n, zp) < 1e-8;
            }
            ck_assert_msg(found >= 6, "system %d perm %d: %d of 7 planted points", t, pi, found);
        }
    }
}
END_TEST

START_TEST(test_roots_near_infinity)
{
    /* one planted point with a huge hidden coordinate (reversed polynomial) and two at a = +-1 (the
     * boundary between the two searches): each recovered exactly once */
    tu_rng g;
    tu_seed(&g, 8003);
    tu_worst w = {"octic large-root relative error", 0, 0};
    int ok_sys = 0;
    enum { T = 300 };
    for (int t = 0; t < T; ++t) {
        double pts[7][3], A[70], k[3][10], sol[8][3];
        for (int p = 0; p < 7; ++p)
            for (int c = 0; c < 3; ++c)
                pts[p][c] = tu_range(&g, -2.0, 2.0);
        const double big = pow(10.0, tu_range(&g, 2.0, 6.0));
        for (int c = 0; c < 3; ++c)
            pts[0][c] *= big / 2.0;   /* far away in every coordinate: infinite in any hidden variable */
        pts[1][0] = 1.0, pts[2][0] = -1.0; /* a = +-1 */
        for (int p = 0; p < 7; ++p)
            monomials(pts[p], A + 10 * p);
        ck_assert(quadrics_through(&g, A, 7, k));
        int n = solve((const double(*)[10])k, sol);
        ck_assert_int_ge(n, 0);
        int all = 1;
        for (int p = 0; p < 7; ++p) {
            double e = nearest((const double(*)[3])sol, n, pts[p]);
            if (e < 1e-7)
                tu_worst_update(&w, e);
            else
                all = 0;
        }
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < i; ++j)
                ck_assert_msg(dist3(sol[i], sol[j]) > 1e-9 * fmax(1.0, fabs(sol[i][0])), "duplicate root");
        ok_sys += all;
        if (!all)
            for (int p = 0; p < 7; ++p)
                printf("  sys %d planted %d (%.3g %.3g %.3g): err %.3e\n", t, p, pts[p][0], pts[p][1], pts[p][2],
                       nearest((const double(*)[3])sol, n, pts[p]));
    }
    tu_worst_report(&w);
    printf("octic near-infinity: %d/%d systems with all 7 planted points\n", ok_sys, T);
    ck_assert_int_ge(ok_sys, T - T / 100);
}
END_TEST

START_TEST(test_solution_at_infinity)
{
    /* The quadratic parts share a zero direction (1, u, v): one of the 8 solutions is at infinity,
     * det M loses its leading coefficient (degree drop). 6 planted points must still be found and
     * nothing non-finite or spurious returned. */
    tu_rng g;
    tu_seed(&g, 8004);
    int ok_sys = 0;
    enum { T = 300 };
    for (int t = 0; t < T; ++t) {
        double pts[6][3], A[70], k[3][10], sol[8][3];
        for (int p = 0; p < 6; ++p) {
            for (int c = 0; c < 3; ++c)
                pts[p][c] = tu_range(&g, -2.0, 2.0);
            monomials(pts[p], A + 10 * p);
        }
        double dir[3] = {1.0, tu_range(&g, -2, 2), tu_range(&g, -2, 2)}, md[10];
        monomials(dir, md);
        for (int i = 0; i < 10; ++i)
            A[60 + i] = i < 6 ? md[i] : 0.0; /* the quadratic form vanishes on dir */
        ck_assert(quadrics_through(&g, A, 7, k));
        int n = solve((const double(*)[10])k, sol);
        ck_assert_int_ge(n, 0);
        ck_assert_int_le(n, 7);
        int found = 0;
        for (int p = 0; p < 6; ++p)
            found += nearest((const double(*)[3])sol, n, pts[p]) < 1e-8;
        for (int i = 0; i < n; ++i) {
            ck_assert(isfinite(sol[i][0]) && isfinite(sol[i][1]) && isfinite(sol[i][2]));
            ck_assert(rel_residual((const double(*)[10])k, sol[i]) < 1e-9);
        }
        ok_sys += found == 6;
    }
    printf("octic degree drop: %d/%d systems with all 6 planted points\n", ok_sys, T);
    ck_assert_int_ge(ok_sys, T - T / 100);
}
END_TEST

START_TEST(test_central_pairs)
{
    /* no linear terms (the central gP3P case): the solutions come in +- pairs, the octic is even */
    tu_rng g;
    tu_seed(&g, 8005);
    int ok_sys = 0;
    enum { T = 500 };
    for (int t = 0; t < T; ++t) {
        double pts[4][3], A[70], k[3][10], sol[8][3];
        int r = 0;
        for (int p = 0; p < 4; ++p) {
            for (int c = 0; c < 3; ++c)
                pts[p][c] = tu_range(&g, -2.0, 2.0);
            monomials(pts[p], A + 10 * r++);
        }
        for (int l = 0; l < 3; ++l, ++r)
            for (int i = 0; i < 10; ++i)
                A[10 * r + i] = i == 6 + l ? 1.0 : 0.0; /* linear coefficients vanish */
        ck_assert(quadrics_through(&g, A, 7, k));
        for (int j = 0; j < 3; ++j)
            k[j][6] = k[j][7] = k[j][8] = 0.0; /* exactly */
        int n = solve((const double(*)[10])k, sol);
        int found = 0;
        for (int p = 0; p < 4; ++p) {
            double mp[3] = {-pts[p][0], -pts[p][1], -pts[p][2]};
            found += nearest((const double(*)[3])sol, n, pts[p]) < 1e-8;
            found += nearest((const double(*)[3])sol, n, mp) < 1e-8;
        }
        ok_sys += (n == 8 && found == 8);
    }
    printf("octic central: %d/%d systems with all 8 (+-) solutions\n", ok_sys, T);
    ck_assert_int_ge(ok_sys, T - T / 100);
}
END_TEST

/* ---- against the 14x14 eigenproblem ------------------------------------------- */

static int same_sets(const double a[][3], int na, const double b[][3], int nb, double tol)
{
    if (na != nb)
        return 0;
    for (int i = 0; i < na; ++i)
        if (!(nearest(b, nb, a[i]) < tol))
            return 0;
    return 1;
}

START_TEST(test_vs_pep14_planted)
{
    tu_rng g;
    tu_seed(&g, 8006);
    enum { T = 1000 };
    int same = 0;
    for (int t = 0; t < T; ++t) {
        double pts[7][3], k[3][10], so[8][3], sp[8][3];
        planted_system(&g, pts, k, -2.0, 2.0);
        int no = cpose__quadrics_octic((const double(*)[10])k, so, 8);
        int np = cpose__quadrics_pep14((const double(*)[10])k, sp, 8);
        ck_assert_int_ge(no, 0);
        ck_assert_int_ge(np, 0);
        same += same_sets((const double(*)[3])so, no, (const double(*)[3])sp, np, 1e-7);
    }
    printf("octic vs pep14 (planted systems): same solution sets on %d/%d\n", same, T);
    ck_assert_int_ge(same, T - T / 100);
}
END_TEST

/* gP3P quadrics through the module's own setup (frames, closed-form null space, coefficients) */
static void gp3p_instance(tu_rng *g, double pw[9], double dirs[9], double moms[9])
{
    double R[9], t[3], pc[9];
    tu_rotation(g, R);
    for (int c = 0; c < 3; ++c)
        t[c] = tu_range(g, -250, 250);
    for (int i = 0; i < 3; ++i) {
        double o[3], d[3];
        for (int c = 0; c < 3; ++c) {
            pc[3 * i + c] = tu_range(g, -250, 250);
            o[c] = tu_range(g, -250, 250);
            d[c] = pc[3 * i + c] - o[c];
        }
        double n = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (int c = 0; c < 3; ++c)
            dirs[3 * i + c] = d[c] / n;
        cpose_vec3_cross(pc + 3 * i, dirs + 3 * i, moms + 3 * i); /* m = x × d */
        /* p_w = R^T (p_c - t) */
        for (int c = 0; c < 3; ++c)
            pw[3 * i + c] = R[c] * (pc[3 * i] - t[0]) + R[3 + c] * (pc[3 * i + 1] - t[1]) +
                            R[6 + c] * (pc[3 * i + 2] - t[2]);
    }
}

START_TEST(test_vs_pep14_gp3p)
{
    tu_rng g;
    tu_seed(&g, 8007);
    enum { T = 2000 };
    int same = 0, usable = 0;
    for (int t = 0; t < T; ++t) {
        double pw[9], dirs[9], moms[9], F[4][9], k[3][10], so[8][3], sp[8][3];
        gp3p_instance(&g, pw, dirs, moms);
        cpose__gp3p_frame fr;
        if (cpose__gp3p_frame_setup(pw, dirs, moms, &fr) != CPOSE_OK)
            continue;
        if (cpose__gp3p_homography_space(&fr, 0, F) != CPOSE_OK)
            continue;
        cpose__gp3p_quadric_coeffs(&fr, F, k);
        usable++;
        int no = cpose__quadrics_octic((const double(*)[10])k, so, 8);
        int np = cpose__quadrics_pep14((const double(*)[10])k, sp, 8);
        ck_assert_int_ge(no, 0);
        ck_assert_int_ge(np, 0);
        same += same_sets((const double(*)[3])so, no, (const double(*)[3])sp, np, 1e-7);
    }
    printf("octic vs pep14 (gP3P systems): same solution sets on %d/%d\n", same, usable);
    ck_assert_int_ge(usable, T - 10);
    ck_assert_int_ge(same, usable - usable / 200);
}
END_TEST

/* ---- closed-form null space of N ----------------------------------------------- */

START_TEST(test_nullspace_fast)
{
    /* against cpose_nullspace (Jacobi SVD) on N built literally (column-stacked vec(H), w = -m):
     * orthonormality, residual |N B|, and the angle between the two subspaces */
    tu_rng g;
    tu_seed(&g, 8008);
    tu_worst wo = {"nullspace_fast |B^T B - I|", 0, 0};
    tu_worst wn = {"nullspace_fast |N B| / |N|", 0, 0};
    tu_worst ws = {"nullspace_fast vs SVD subspace distance", 0, 0};
    tu_worst wsv = {"SVD null space |N B| / |N| (reference)", 0, 0};
    for (int t = 0; t < 2000; ++t) {
        double pw[9], dirs[9], moms[9];
        gp3p_instance(&g, pw, dirs, moms);
        cpose__gp3p_frame fr;
        if (cpose__gp3p_frame_setup(pw, dirs, moms, &fr) != CPOSE_OK)
            continue;
        double N[90], w[9], B[40], E[40], sv[10];
        for (int i = 0; i < 9; ++i)
            w[i] = -fr.m[i];
        for (int i = 0; i < 3; ++i) {
            double D[9];
            cpose_mat3_skew(fr.d + 3 * i, D);
            for (int r = 0; r < 3; ++r) {
                double *row = N + 10 * (3 * i + r);
                for (int c = 0; c < 3; ++c)     /* column c of H: p_c D */
                    for (int rr = 0; rr < 3; ++rr)
                        row[3 * c + rr] = fr.p[3 * i + c] * D[3 * r + rr];
                row[9] = -w[3 * i + r];
            }
        }
        ck_assert_int_eq(cpose__gp3p_nullspace_fast(fr.p, fr.d, w, B), CPOSE_OK);
        ck_assert_int_eq(cpose_nullspace(N, 9, 10, 4, E, sv), CPOSE_OK);
        double nN = tu_norm(N, 90);
        double orth = 0.0, res = 0.0, res_svd = 0.0;
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b) {
                double s = 0.0;
                for (int r = 0; r < 10; ++r)
                    s += B[4 * r + a] * B[4 * r + b];
                orth = fmax(orth, fabs(s - (a == b)));
            }
        for (int j = 0; j < 4; ++j)
            for (int r = 0; r < 9; ++r) {
                double s = 0.0, s2 = 0.0;
                for (int c = 0; c < 10; ++c)
                    s += N[10 * r + c] * B[4 * c + j], s2 += N[10 * r + c] * E[4 * c + j];
                res = fmax(res, fabs(s) / nN);
                res_svd = fmax(res_svd, fabs(s2) / nN);
            }
        /* subspace distance |B B^T - E E^T|_max */
        double sd = 0.0;
        for (int r = 0; r < 10; ++r)
            for (int c = 0; c < 10; ++c) {
                double pb = 0.0, pe = 0.0;
                for (int j = 0; j < 4; ++j)
                    pb += B[4 * r + j] * B[4 * c + j], pe += E[4 * r + j] * E[4 * c + j];
                sd = fmax(sd, fabs(pb - pe));
            }
        for (int j = 0; j < 3; ++j)
            ck_assert(B[36 + j] == 0.0); /* homogeneous part: entry 10 exactly 0 */
        ck_assert(B[39] > 0.0);
        tu_worst_update(&wo, orth);
        tu_worst_update(&wn, res);
        tu_worst_update(&ws, sd);
        tu_worst_update(&wsv, res_svd);
        ck_assert(orth < 1e-14);
        ck_assert(res < 1e-13);
        ck_assert(sd < 1e-9);
    }
    tu_worst_report(&wo);
    tu_worst_report(&wn);
    tu_worst_report(&wsv);
    tu_worst_report(&ws);
    /* degenerate: points on a plane through the origin (P singular) */
    double p[9] = {1, 0, 0, 0, 1, 0, 1, 1, 0}, d[9] = {0, 0, 1, 0, 1, 1, 1, 0, 1}, w[9] = {0}, B[40];
    ck_assert_int_eq(cpose__gp3p_nullspace_fast(p, d, w, B), CPOSE_ERR_DEGENERATE);
}
END_TEST

/* ---- statuses -------------------------------------------------------------------- */

START_TEST(test_status)
{
    double sol[8][3];
    const octic_kat *kt = &octic_kats[1];
    ck_assert_int_eq(cpose__quadrics_octic(NULL, sol, 8), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose__quadrics_octic(kt->k, NULL, 8), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose__quadrics_octic(kt->k, sol, -1), CPOSE_ERR_INVALID_ARG);
    /* fewer slots than solutions: the best max_sol are kept (test_more_solutions_than_slots) */
    ck_assert_int_eq(cpose__quadrics_octic(kt->k, sol, 0), 0);
    double k[3][10];
    memcpy(k, kt->k, sizeof k);
    k[2][4] = NAN;
    ck_assert_int_eq(cpose__quadrics_octic((const double(*)[10])k, sol, 8), CPOSE_ERR_NONFINITE);
    k[2][4] = INFINITY;
    ck_assert_int_eq(cpose__quadrics_octic((const double(*)[10])k, sol, 8), CPOSE_ERR_NONFINITE);
    memset(k, 0, sizeof k);
    ck_assert_int_eq(cpose__quadrics_octic((const double(*)[10])k, sol, 8), CPOSE_ERR_DEGENERATE);
    /* three copies of one quadric: not zero-dimensional */
    for (int j = 0; j < 3; ++j)
        memcpy(k[j], kt->k[0], sizeof k[j]);
    ck_assert_int_eq(cpose__quadrics_octic((const double(*)[10])k, sol, 8), CPOSE_ERR_DEGENERATE);
    /* deterministic: bitwise identical on a repeat */
    double s1[8][3], s2[8][3];
    int n1 = cpose__quadrics_octic(octic_kats[2].k, s1, 8), n2 = cpose__quadrics_octic(octic_kats[2].k, s2, 8);
    ck_assert_int_eq(n1, n2);
    ck_assert(memcmp(s1, s2, sizeof(double) * 3 * (size_t)n1) == 0);
}
END_TEST

/* More accepted candidates than output slots (issue 7: the octic path returned
 * CPOSE_ERR_BUFFER_TOO_SMALL, which no caller documents): the max_sol with the smallest residual are
 * kept, each a genuine solution of the full set. */
START_TEST(test_more_solutions_than_slots)
{
    tu_rng g;
    tu_seed(&g, 77);
    int tested = 0;
    for (int trial = 0; trial < 200; ++trial) {
        double pts[7][3], k[3][10], all[8][3], few[8][3];
        planted_system(&g, pts, k, -2.0, 2.0);
        const int na = solve((const double(*)[10])k, all);
        ck_assert_int_ge(na, 7);
        for (int m = 0; m <= 3; ++m) {
            const int nf = cpose__quadrics_octic((const double(*)[10])k, few, m);
            ck_assert_msg(nf == (m < na ? m : na), "trial %d, %d slots: returned %d of %d", trial, m, nf, na);
            for (int i = 0; i < nf; ++i) {
                ck_assert_msg(nearest((const double(*)[3])all, na, few[i]) <= 1e-9, "trial %d: kept a non-solution", trial);
                ck_assert(rel_residual((const double(*)[10])k, few[i]) <= 1e-9);
            }
        }
        tested++;
    }
    ck_assert_int_eq(tested, 200);
    /* the fuzz input of issue 7 (nearly collinear points 1e9 from the origin) through the gP3P entry */
    const double pw[9] = {3053452016.537282, -1526726734.5639775, -1526725141.0052483,
                          2097151.1102591222, -1048576.0539587757, -1048574.9594816266,
                          2097154.3506624908, -1048579.3853905115, -1048574.4976812899};
    const double d[9] = {6641995.8724153442, -422485.43386460724, 12478399.842236085,
                         4308429.0216714833, -274044.49098581931, 8094289.9238644466,
                         3808625.1213004622, -242254.48711097174, 7155299.9173997343};
    const double o[9] = {-0.91627536954858668, -0.34156047853642968, -0.41015162786276566,
                         -1.0099738951283004, 1.4484188302855538, 2.3964949818611121,
                         1.3937782406094976, -0.14019195871569351, 0.72647315042314198};
    cpose_pose P[8];
    const int r = cpose_gp3p_rays(pw, o, d, CPOSE_GP3P_OCTIC, P);
    ck_assert_msg(r >= 0 || r == CPOSE_ERR_DEGENERATE, "status %d", r);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("octic");
    TCase *tc = tcase_create("octic");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_kat_eliminant);
    tcase_add_test(tc, test_kat_solutions);
    tcase_add_test(tc, test_planted_random);
    tcase_add_test(tc, test_permuted_variables);
    tcase_add_test(tc, test_roots_near_infinity);
    tcase_add_test(tc, test_solution_at_infinity);
    tcase_add_test(tc, test_central_pairs);
    tcase_add_test(tc, test_vs_pep14_planted);
    tcase_add_test(tc, test_vs_pep14_gp3p);
    tcase_add_test(tc, test_nullspace_fast);
    tcase_add_test(tc, test_status);
    tcase_add_test(tc, test_more_solutions_than_slots);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
