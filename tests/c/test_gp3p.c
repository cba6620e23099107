/* gP3P (Miraldo & Araujo) stage by stage: null space of N, quadric coefficients, the generated
 * eigenproblem fill, the eigen step, the decomposition, and the full solver on the paper's protocol
 * (cube of side 500, random lines through random points, random rigid motion), the central case,
 * a plane through the origin and degenerate inputs. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"
#include "gp3p/gp3p_internal.h"

/* ---- instances ---------------------------------------------------------------------------- */
typedef struct {
    double pw[9], d[9], m[9], x[9]; /* world points, unit directions, moments, a point of each line */
    double R[9], t[3];
} inst;

/* Paper protocol: camera-frame points in the cube [-250, 250]^3, random unit directions, the line's
 * reference point x = p - u d (u in [0, 100], so the point lies ahead), random R and t. Central: x = 0. */
static void make_instance(tu_rng *g, int central, inst *I)
{
    tu_rotation(g, I->R);
    for (int k = 0; k < 3; ++k) I->t[k] = tu_range(g, -250, 250);
    for (int i = 0; i < 3; ++i) {
        double pc[3], *d = I->d + 3 * i, *x = I->x + 3 * i;
        for (int k = 0; k < 3; ++k) pc[k] = tu_range(g, -250, 250);
        if (central) {
            double n = sqrt(cpose_vec3_dot(pc, pc));
            for (int k = 0; k < 3; ++k) { d[k] = pc[k] / n; x[k] = 0.0; }
        } else {
            tu_unit3(g, d);
            double u = tu_range(g, 0, 100);
            for (int k = 0; k < 3; ++k) x[k] = pc[k] - u * d[k];
        }
        cpose_vec3_cross(x, d, I->m + 3 * i);
        if (central) I->m[3 * i] = I->m[3 * i + 1] = I->m[3 * i + 2] = 0.0;
        for (int k = 0; k < 3; ++k) { /* p_w = R^T (p_c - t) */
            double s = 0.0;
            for (int j = 0; j < 3; ++j) s += I->R[3 * j + k] * (pc[j] - I->t[j]);
            I->pw[3 * i + k] = s;
        }
    }
}

/* Moves the third camera point near the line of the first two, p3 = p1 + 0.37 (p2 - p1) + noise N(0, 1)
 * per coordinate, and rebuilds its line (same direction, reference point u in [0, 100] behind) and
 * world point: nearly collinear points for the tests of that degeneracy. */
static void third_point_near_line(tu_rng *g, double noise, inst *I)
{
    double pc[9];
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k)
            pc[3 * i + k] = I->R[3 * k] * I->pw[3 * i] + I->R[3 * k + 1] * I->pw[3 * i + 1] + I->R[3 * k + 2] * I->pw[3 * i + 2] + I->t[k];
    for (int k = 0; k < 3; ++k) pc[6 + k] = pc[k] + 0.37 * (pc[3 + k] - pc[k]) + noise * tu_normal(g);
    const double u = tu_range(g, 0, 100);
    for (int k = 0; k < 3; ++k) I->x[6 + k] = pc[6 + k] - u * I->d[6 + k];
    cpose_vec3_cross(I->x + 6, I->d + 6, I->m + 6);
    for (int k = 0; k < 3; ++k) {
        double s = 0.0;
        for (int j = 0; j < 3; ++j) s += I->R[3 * j + k] * (pc[6 + j] - I->t[j]);
        I->pw[6 + k] = s;
    }
}

/* Independent check of a pose: incidence distance / (500 + |p_c|) and rotation property. */
static double pose_incidence(const inst *I, const cpose_pose *P)
{
    double worst = 0.0;
    for (int i = 0; i < 3; ++i) {
        double pc[3], r[3];
        for (int k = 0; k < 3; ++k)
            pc[k] = P->R[3 * k] * I->pw[3 * i] + P->R[3 * k + 1] * I->pw[3 * i + 1] + P->R[3 * k + 2] * I->pw[3 * i + 2] + P->t[k];
        cpose_vec3_cross(I->d + 3 * i, pc, r);
        for (int k = 0; k < 3; ++k) r[k] += I->m[3 * i + k];
        double e = sqrt(cpose_vec3_dot(r, r)) / (sqrt(cpose_vec3_dot(I->d + 3 * i, I->d + 3 * i)) * (500.0 + sqrt(cpose_vec3_dot(pc, pc))));
        if (e > worst) worst = e;
    }
    return worst;
}

/* Smallest max(rotation angle, max |dt_k| / scale) over the returned poses against (R, t). */
static double best_error_rt(const double R[9], const double t[3], const cpose_pose *P, int n, double scale)
{
    double best = INFINITY;
    for (int s = 0; s < n; ++s) {
        double e = fmax(cpose_rotation_angle(P[s].R, R), tu_max_abs_diff(P[s].t, t, 3) / scale);
        if (e < best) best = e;
    }
    return best;
}

static double best_error(const inst *I, const cpose_pose *P, int n) { return best_error_rt(I->R, I->t, P, n, 500.0); }

/* Ground-truth homography in the normalised frames of f: H = R' + t' n^T (plane n^T p' = 1). */
static void true_homography(const inst *I, const cpose__gp3p_frame *f, double H[9])
{
    /* p_c' = (R p + t - o) / s with p = s (p' - n) + c: R' = R, t' = (R c + t - o) / s - R n */
    double Rc[3], Rn[3], tp[3];
    for (int k = 0; k < 3; ++k) {
        Rc[k] = I->R[3 * k] * f->c[0] + I->R[3 * k + 1] * f->c[1] + I->R[3 * k + 2] * f->c[2];
        Rn[k] = I->R[3 * k] * f->n[0] + I->R[3 * k + 1] * f->n[1] + I->R[3 * k + 2] * f->n[2];
        tp[k] = (Rc[k] + I->t[k] - f->o[k]) / f->s - Rn[k];
    }
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) H[3 * r + c] = I->R[3 * r + c] + tp[r] * f->n[c];
}

/* (a, b, c) of H in the parametrisation F (least squares: F1..F3 orthonormal, F4 orthogonal). */
static void coords_of(double F[4][9], const double H[9], double abc[3])
{
    for (int l = 0; l < 3; ++l) {
        double s = 0.0;
        for (int e = 0; e < 9; ++e) s += F[l][e] * (H[e] - F[3][e]);
        abc[l] = s;
    }
}

/* ---- stage 1: null space of N ------------------------------------------------------------- */
START_TEST(test_nullspace)
{
    tu_rng g;
    tu_seed(&g, 101);
    tu_worst wn = { "N xi (closed form)", 0, 0 }, wo = { "orthonormality F1..F3", 0, 0 },
             wp = { "projector closed form vs SVD", 0, 0 };
    for (int trial = 0; trial < 300; ++trial) {
        inst I;
        make_instance(&g, trial % 5 == 0, &I);
        cpose__gp3p_frame f;
        ck_assert_int_eq(cpose__gp3p_frame_setup(I.pw, I.d, I.m, &f), CPOSE_OK);
        double F[2][4][9];
        for (int use_svd = 0; use_svd < 2; ++use_svd) {
            ck_assert_int_eq(cpose__gp3p_homography_space(&f, use_svd, F[use_svd]), CPOSE_OK);
            /* incidence of eq. 15 with d x p = -m: D H p_i + m_i xi10 = 0 for xi = (F_l, 0), (F4, 1) */
            for (int l = 0; l < 4; ++l)
                for (int i = 0; i < 3; ++i) {
                    double Hp[3], r[3];
                    for (int k = 0; k < 3; ++k)
                        Hp[k] = F[use_svd][l][3 * k] * f.p[3 * i] + F[use_svd][l][3 * k + 1] * f.p[3 * i + 1] +
                                F[use_svd][l][3 * k + 2] * f.p[3 * i + 2];
                    cpose_vec3_cross(f.d + 3 * i, Hp, r);
                    if (l == 3)
                        for (int k = 0; k < 3; ++k) r[k] += f.m[3 * i + k];
                    double sc = 1.0 + sqrt(cpose_vec3_dot(Hp, Hp));
                    tu_worst_update(&wn, sqrt(cpose_vec3_dot(r, r)) / sc);
                    ck_assert_double_le(sqrt(cpose_vec3_dot(r, r)) / sc, 1e-13);
                }
            /* F1..F3 orthonormal, F4 orthogonal to them (minimum-norm particular solution) */
            for (int a = 0; a < 4; ++a)
                for (int b = a; b < 4; ++b) {
                    if (a == 3 && b == 3) continue;
                    double s = 0.0;
                    for (int e = 0; e < 9; ++e) s += F[use_svd][a][e] * F[use_svd][b][e];
                    double want = (a == b) ? 1.0 : 0.0;
                    double sc = (b == 3) ? 1.0 + sqrt(tu_norm(F[use_svd][3], 9)) : 1.0;
                    tu_worst_update(&wo, fabs(s - want) / sc);
                    ck_assert_double_le(fabs(s - want) / sc, 1e-13);
                }
        }
        /* same homogeneous space (projectors) and same F4 (unique minimum-norm solution) */
        for (int e1 = 0; e1 < 9; ++e1)
            for (int e2 = 0; e2 < 9; ++e2) {
                double p0 = 0.0, p1 = 0.0;
                for (int l = 0; l < 3; ++l) { p0 += F[0][l][e1] * F[0][l][e2]; p1 += F[1][l][e1] * F[1][l][e2]; }
                tu_worst_update(&wp, fabs(p0 - p1));
                ck_assert_double_le(fabs(p0 - p1), 1e-12);
            }
        double f4n = tu_norm(F[0][3], 9);
        ck_assert_double_le(tu_max_abs_diff(F[0][3], F[1][3], 9), 1e-12 * (1.0 + f4n));
        /* central data: F4 = 0 exactly (eq. 31) */
        if (trial % 5 == 0) ck_assert_double_eq(f4n, 0.0);
    }
    tu_worst_report(&wn);
    tu_worst_report(&wo);
    tu_worst_report(&wp);
}
END_TEST

/* cpose__gp3p_nullspace_fast against its documented contract: N built literally as the paper does
 * (column-stacked vec(H), rows [p_i^T kron [d_i]x, -w_i]), orthonormal columns, N basis = 0. */
START_TEST(test_nullspace_fast_contract)
{
    tu_rng g;
    tu_seed(&g, 111);
    for (int trial = 0; trial < 200; ++trial) {
        double p[9], d[9], w[9], basis[40], N[90];
        for (int e = 0; e < 9; ++e) { p[e] = tu_normal(&g); d[e] = tu_normal(&g); }
        for (int i = 0; i < 3; ++i) { /* w_i = d_i x y_i is orthogonal to d_i (a Plücker moment, negated) */
            double y[3] = { tu_normal(&g), tu_normal(&g), tu_normal(&g) };
            cpose_vec3_cross(d + 3 * i, y, w + 3 * i);
        }
        for (int i = 0; i < 3; ++i) {
            double D[9];
            cpose_mat3_skew(d + 3 * i, D);
            for (int r = 0; r < 3; ++r) {
                for (int c = 0; c < 3; ++c)      /* vec(H) index 3c + r' : p_c D[r][r'] */
                    for (int rr = 0; rr < 3; ++rr) N[10 * (3 * i + r) + 3 * c + rr] = p[3 * i + c] * D[3 * r + rr];
                N[10 * (3 * i + r) + 9] = -w[3 * i + r];
            }
        }
        ck_assert_int_eq(cpose__gp3p_nullspace_fast(p, d, w, basis), CPOSE_OK);
        for (int j = 0; j < 4; ++j) {
            for (int r = 0; r < 9; ++r) {
                double s = 0.0, sc = 0.0;
                for (int e = 0; e < 10; ++e) { s += N[10 * r + e] * basis[4 * e + j]; sc += fabs(N[10 * r + e] * basis[4 * e + j]); }
                ck_assert_double_le(fabs(s), 1e-13 * (1.0 + sc));
            }
            for (int l = 0; l <= j; ++l) {
                double s = 0.0;
                for (int e = 0; e < 10; ++e) s += basis[4 * e + j] * basis[4 * e + l];
                ck_assert_double_le(fabs(s - (j == l ? 1.0 : 0.0)), 1e-13);
            }
        }
    }
    double p0[9] = { 1, 2, 3, 2, 4, 6, 0, 1, 0 }, d0[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 }, w0[9] = { 0 }, b0[40];
    ck_assert_int_eq(cpose__gp3p_nullspace_fast(p0, d0, w0, b0), CPOSE_ERR_DEGENERATE); /* P singular */
}
END_TEST

/* ---- stage 2: quadric coefficients vs direct evaluation of |H q|^2 - |q|^2 ---------------------- */
START_TEST(test_quadric_coeffs)
{
    tu_rng g;
    tu_seed(&g, 202);
    tu_worst w = { "quadric coefficients vs |Hq|^2-|q|^2", 0, 0 };
    for (int trial = 0; trial < 200; ++trial) {
        cpose__gp3p_frame f;
        memset(&f, 0, sizeof f);
        for (int e = 0; e < 9; ++e) f.p[e] = tu_normal(&g);
        double F[4][9], k[3][10];
        for (int l = 0; l < 4; ++l)
            for (int e = 0; e < 9; ++e) F[l][e] = tu_normal(&g);
        cpose__gp3p_quadric_coeffs(&f, F, k);
        for (int s = 0; s < 10; ++s) {
            double a = tu_normal(&g), b = tu_normal(&g), c = tu_normal(&g);
            double H[9];
            for (int e = 0; e < 9; ++e) H[e] = a * F[0][e] + b * F[1][e] + c * F[2][e] + F[3][e];
            static const int pr[3][2] = { { 0, 1 }, { 0, 2 }, { 1, 2 } };
            for (int j = 0; j < 3; ++j) {
                double q[3], Hq[3];
                for (int r = 0; r < 3; ++r) q[r] = f.p[3 * pr[j][0] + r] - f.p[3 * pr[j][1] + r];
                for (int r = 0; r < 3; ++r) Hq[r] = H[3 * r] * q[0] + H[3 * r + 1] * q[1] + H[3 * r + 2] * q[2];
                double direct = (cpose_vec3_dot(Hq, Hq) - cpose_vec3_dot(q, q)) / cpose_vec3_dot(q, q);
                const double mono[10] = { a * a, b * b, c * c, a * b, a * c, b * c, a, b, c, 1 };
                double val = 0.0, sc = 0.0;
                for (int i = 0; i < 10; ++i) { val += k[j][i] * mono[i]; sc += fabs(k[j][i] * mono[i]); }
                tu_worst_update(&w, fabs(val - direct) / (1.0 + sc));
                ck_assert_double_le(fabs(val - direct) / (1.0 + sc), 1e-13);
            }
        }
    }
    tu_worst_report(&w);
}
END_TEST

/* ---- stages 1-2 of the default route: depths instead of F1..F4 (cpose__gp3p_depth_space) --------
 * Against the explicit closed-form route (cpose__gp3p_homography_space + cpose__gp3p_quadric_coeffs):
 * the same isometric (a, b, c), so the same quadric coefficients to rounding; and for random (a, b, c)
 * the depths reproduce H p_i = x_i + tau_i d_i with H = a F1 + b F2 + c F3 + F4, with x_i on line i. */
START_TEST(test_depth_space)
{
    tu_rng g;
    tu_seed(&g, 203);
    tu_worst wk = { "depth-space quadrics vs F1..F4 quadrics (rel. max)", 0, 0 },
             wh = { "depth-space H p_i = x_i + tau_i d_i", 0, 0 }, wx = { "foot points on their lines", 0, 0 };
    for (int trial = 0; trial < 500; ++trial) {
        inst I;
        make_instance(&g, trial % 5 == 0, &I);
        cpose__gp3p_frame f;
        ck_assert_int_eq(cpose__gp3p_frame_setup(I.pw, I.d, I.m, &f), CPOSE_OK);
        double F[4][9], k0[3][10], k1[3][10];
        ck_assert_int_eq(cpose__gp3p_homography_space(&f, 0, F), CPOSE_OK);
        cpose__gp3p_quadric_coeffs(&f, F, k0);
        cpose__gp3p_depths D;
        ck_assert_int_eq(cpose__gp3p_depth_space(&f, &D, k1), CPOSE_OK);
        for (int j = 0; j < 3; ++j) {
            double mx = 0.0, err = 0.0;
            for (int i = 0; i < 10; ++i) {
                mx = fmax(mx, fabs(k0[j][i]));
                err = fmax(err, fabs(k0[j][i] - k1[j][i]));
            }
            tu_worst_update(&wk, err / mx);
            ck_assert_double_le(err / mx, 1e-12);
        }
        for (int i = 0; i < 3; ++i) { /* d x x_i = -m_i */
            double r[3];
            cpose_vec3_cross(f.d + 3 * i, D.x + 3 * i, r);
            for (int c = 0; c < 3; ++c) r[c] += f.m[3 * i + c];
            tu_worst_update(&wx, sqrt(cpose_vec3_dot(r, r)));
            ck_assert_double_le(sqrt(cpose_vec3_dot(r, r)), 1e-13 * (1.0 + sqrt(cpose_vec3_dot(D.x + 3 * i, D.x + 3 * i))));
        }
        ck_assert(D.V[1][0] == 0.0 && D.V[2][0] == 0.0 && D.V[2][1] == 0.0);
        for (int s = 0; s < 5; ++s) {
            double z[3] = { tu_normal(&g), tu_normal(&g), tu_normal(&g) }, H[9];
            for (int e = 0; e < 9; ++e) H[e] = z[0] * F[0][e] + z[1] * F[1][e] + z[2] * F[2][e] + F[3][e];
            for (int i = 0; i < 3; ++i) {
                double tau = D.c4[i];
                for (int l = 0; l < 3; ++l) tau += D.V[i][l] * z[l];
                double Hp[3], e2 = 0.0, sc = 1.0;
                cpose_mat3_vec(H, f.p + 3 * i, Hp);
                for (int c = 0; c < 3; ++c) {
                    const double v = D.x[3 * i + c] + tau * f.d[3 * i + c];
                    e2 += (Hp[c] - v) * (Hp[c] - v);
                    sc = fmax(sc, fabs(v));
                }
                tu_worst_update(&wh, sqrt(e2) / sc);
                ck_assert_double_le(sqrt(e2) / sc, 1e-12);
            }
        }
    }
    tu_worst_report(&wk);
    tu_worst_report(&wh);
    tu_worst_report(&wx);
}
END_TEST

/* ---- stage 3a: generated C0 / C1 / C2 fill against the polynomial products -------------------- */
/* coefficient of b^i c^j a^p in the product b^mi c^mj f_q (the quadric's 10 terms, eq. 29) */
static double product_coeff(const double k[3][10], int mi, int mj, int q, int i, int j, int p)
{
    static const int ea[10] = { 2, 0, 0, 1, 1, 0, 1, 0, 0, 0 };
    static const int eb[10] = { 0, 2, 0, 1, 0, 1, 0, 1, 0, 0 };
    static const int ec[10] = { 0, 0, 2, 0, 1, 1, 0, 0, 1, 0 };
    double s = 0.0;
    for (int t = 0; t < 10; ++t)
        if (ea[t] == p && eb[t] + mi == i && ec[t] + mj == j) s += k[q][t];
    return s;
}

START_TEST(test_pep14_fill)
{
    tu_rng g;
    tu_seed(&g, 303);
    for (int trial = 0; trial < 50; ++trial) {
        double k[3][10];
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 10; ++i) k[j][i] = tu_normal(&g);
        double C[3][225];
        for (int r = 0; r < 15; ++r)
            for (int c = 0; c < 15; ++c)
                for (int p = 0; p < 3; ++p)
                    C[p][15 * r + c] = product_coeff((const double(*)[10])k, cpose__pep14_rows[r][0], cpose__pep14_rows[r][1],
                                                     cpose__pep14_rows[r][2], cpose__pep14_mono[c][0],
                                                     cpose__pep14_mono[c][1], p);
        /* every product's monomials are among the 15 of eq. 36 (the sum of coefficients is complete) */
        for (int r = 0; r < 15; ++r) {
            double tot = 0.0, want = 0.0;
            for (int c = 0; c < 15; ++c) tot += C[0][15 * r + c] + C[1][15 * r + c] + C[2][15 * r + c];
            for (int t = 0; t < 10; ++t) want += k[cpose__pep14_rows[r][2]][t];
            ck_assert_double_le(fabs(tot - want), 1e-12 * (1 + fabs(want)));
        }
        double C0[225], B[210];
        cpose__pep14_fill_c0((const double(*)[10])k, C0);
        cpose__pep14_fill_rhs((const double(*)[10])k, B);
        ck_assert_double_eq(tu_max_abs_diff(C0, C[0], 225), 0.0);
        for (int r = 0; r < 15; ++r)
            for (int s = 0; s < 14; ++s) {
                int col = cpose__pep14_keep[s];
                double want = col < 15 ? C[2][15 * r + col] : C[1][15 * r + col - 15];
                ck_assert_double_eq(B[14 * r + s], want);
            }
        /* the full inverted companion matrix (eq. 37), built here, has zero columns exactly where
         * entries were deleted, and its kept part equals the generated 14x14 assembly */
        double LU[225], X[15 * 30];
        int piv[15];
        memcpy(LU, C[0], sizeof LU);
        ck_assert_int_eq(cpose_lu_factor(LU, 15, piv, NULL), CPOSE_OK);
        for (int r = 0; r < 15; ++r)
            for (int c = 0; c < 15; ++c) { X[30 * r + c] = C[2][15 * r + c]; X[30 * r + 15 + c] = C[1][15 * r + c]; }
        ck_assert_int_eq(cpose_lu_solve(LU, 15, piv, X, 30), CPOSE_OK);
        static double Cf[30][30];
        memset(Cf, 0, sizeof Cf);
        for (int i = 0; i < 15; ++i) {
            Cf[i][15 + i] = 1.0;
            for (int j = 0; j < 30; ++j) Cf[15 + i][j] = -X[30 * i + j];
        }
        int kept[30] = { 0 };
        for (int s = 0; s < 14; ++s) kept[cpose__pep14_keep[s]] = 1;
        for (int j = 0; j < 30; ++j) {
            if (kept[j]) continue;
            for (int i = 0; i < 30; ++i)
                if (kept[i]) ck_assert_double_le(fabs(Cf[i][j]), 1e-12);
        }
        double Xr[210], A[196];
        for (int r = 0; r < 15; ++r)
            for (int s = 0; s < 14; ++s) Xr[14 * r + s] = X[30 * r + cpose__pep14_keep[s]];
        cpose__pep14_assemble(Xr, A);
        for (int r = 0; r < 14; ++r)
            for (int s = 0; s < 14; ++s)
                ck_assert_double_le(fabs(A[14 * r + s] - Cf[cpose__pep14_keep[r]][cpose__pep14_keep[s]]), 1e-12);
        /* reading b, c and 1 from the reduced vector */
        ck_assert_int_eq(cpose__pep14_keep[cpose__pep14_pos_b], 12);
        ck_assert_int_eq(cpose__pep14_keep[cpose__pep14_pos_c], 13);
        ck_assert_int_eq(cpose__pep14_keep[cpose__pep14_pos_1], 14);
        ck_assert_int_eq(cpose__pep14_mono[12][0] * 10 + cpose__pep14_mono[12][1], 10);
        ck_assert_int_eq(cpose__pep14_mono[13][0] * 10 + cpose__pep14_mono[13][1], 1);
    }
}
END_TEST

/* ---- stage 3b: the eigen step: roots satisfy the quadrics, ground truth among them ------------- */
START_TEST(test_pep14_roots)
{
    tu_rng g;
    tu_seed(&g, 404);
    tu_worst wr = { "PEP14 root quadric residual", 0, 0 }, wt = { "PEP14 ground-truth (a,b,c) error", 0, 0 };
    int missed = 0;
    for (int trial = 0; trial < 500; ++trial) {
        inst I;
        make_instance(&g, trial % 4 == 0, &I);
        cpose__gp3p_frame f;
        ck_assert_int_eq(cpose__gp3p_frame_setup(I.pw, I.d, I.m, &f), CPOSE_OK);
        double F[4][9], k[3][10], H[9], abc[3], sol[8][3];
        ck_assert_int_eq(cpose__gp3p_homography_space(&f, 0, F), CPOSE_OK);
        cpose__gp3p_quadric_coeffs(&f, F, k);
        true_homography(&I, &f, H);
        coords_of(F, H, abc);
        int n = cpose__quadrics_pep14((const double(*)[10])k, sol, 8);
        ck_assert_int_ge(n, 1);
        /* the literal 14x14 eigenproblem finds the same number of roots */
        double solf[8][3];
        int nf = cpose__quadrics_pep14_full((const double(*)[10])k, solf, 8);
        ck_assert_int_eq(nf, n);
        ck_assert_int_le(n, 8);
        double best = INFINITY;
        for (int s = 0; s < n; ++s) {
            double a = sol[s][0], b = sol[s][1], c = sol[s][2];
            const double mono[10] = { a * a, b * b, c * c, a * b, a * c, b * c, a, b, c, 1 };
            for (int j = 0; j < 3; ++j) {
                double v = 0.0, sc = 0.0;
                for (int i = 0; i < 10; ++i) { v += k[j][i] * mono[i]; sc += fabs(k[j][i] * mono[i]); }
                tu_worst_update(&wr, fabs(v) / sc);
                ck_assert_double_le(fabs(v) / sc, 1e-10);
            }
            double e = fmax(fabs(a - abc[0]), fmax(fabs(b - abc[1]), fabs(c - abc[2]))) /
                       (1.0 + fmax(fabs(abc[0]), fmax(fabs(abc[1]), fabs(abc[2]))));
            if (e < best) best = e;
            for (int s2 = 0; s2 < s; ++s2) /* distinct roots */
                ck_assert_double_gt(tu_max_abs_diff(sol[s], sol[s2], 3), 1e-9);
        }
        if (best > 1e-8) ++missed;
        else tu_worst_update(&wt, best);
        /* central: roots in +- pairs */
        if (trial % 4 == 0) {
            ck_assert_int_eq(n % 2, 0);
            for (int s = 0; s < n; ++s) {
                double bp = INFINITY;
                for (int s2 = 0; s2 < n; ++s2)
                    bp = fmin(bp, fabs(sol[s][0] + sol[s2][0]) + fabs(sol[s][1] + sol[s2][1]) + fabs(sol[s][2] + sol[s2][2]));
                ck_assert_double_le(bp, 1e-8 * (1 + fabs(sol[s][0]) + fabs(sol[s][1]) + fabs(sol[s][2])));
            }
        }
    }
    tu_worst_report(&wr);
    tu_worst_report(&wt);
    ck_assert_int_eq(missed, 0);
}
END_TEST

/* Root finder contract on random quadrics: NULL / NaN statuses and a small buffer. */
START_TEST(test_pep14_contract)
{
    double k[3][10] = { { 0 } }, sol[8][3];
    ck_assert_int_eq(cpose__quadrics_pep14(NULL, sol, 8), CPOSE_ERR_INVALID_ARG);
    tu_rng g;
    tu_seed(&g, 505);
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 10; ++i) k[j][i] = tu_normal(&g);
    int n = cpose__quadrics_pep14((const double(*)[10])k, sol, 8);
    ck_assert_int_ge(n, 0);
    if (n > 1) ck_assert_int_eq(cpose__quadrics_pep14((const double(*)[10])k, sol, 1), 1);
    k[1][4] = NAN;
    ck_assert_int_eq(cpose__quadrics_pep14((const double(*)[10])k, sol, 8), CPOSE_ERR_NONFINITE);
}
END_TEST

/* ---- stage 4: decomposition with the known plane (Theorem 1) ----------------------------------- */
START_TEST(test_decomposition)
{
    tu_rng g;
    tu_seed(&g, 606);
    tu_worst w = { "known-plane decomposition of the true H", 0, 0 };
    tu_worst wm = { "Ma decomposition vs known-plane pose, true H", 0, 0 };
    for (int trial = 0; trial < 300; ++trial) {
        inst I;
        make_instance(&g, 0, &I);
        cpose__gp3p_frame f;
        ck_assert_int_eq(cpose__gp3p_frame_setup(I.pw, I.d, I.m, &f), CPOSE_OK);
        double H[9];
        true_homography(&I, &f, H);
        const double plane[4] = { f.n[0], f.n[1], f.n[2], 1.0 };
        cpose_pose P;
        ck_assert_int_eq(cpose_homography_decompose_known_plane(H, plane, &P), 1);
        double e = cpose_rotation_angle(P.R, I.R);
        /* t' = H n - R n */
        for (int k = 0; k < 3; ++k) {
            double tp = H[3 * k] * f.n[0] + H[3 * k + 1] * f.n[1] + H[3 * k + 2] * f.n[2] -
                        (I.R[3 * k] * f.n[0] + I.R[3 * k + 1] * f.n[1] + I.R[3 * k + 2] * f.n[2]);
            e = fmax(e, fabs(P.t[k] - tp) / (1.0 + fabs(tp)));
        }
        tu_worst_update(&w, e);
        ck_assert_double_le(e, 1e-12);
        /* the paper's step 4 (Ma et al.'s decomposition + the known plane) gives the same pose */
        cpose_pose Q;
        ck_assert_int_eq(cpose__gp3p_pose_ma(H, f.n, &Q), 1);
        double eq = fmax(cpose_rotation_angle(Q.R, P.R), tu_max_abs_diff(Q.t, P.t, 3) / (1.0 + tu_norm(P.t, 3)));
        tu_worst_update(&wm, eq);
        ck_assert_double_le(eq, 1e-12);
        /* the normalised points map onto the lines */
        for (int i = 0; i < 3; ++i) {
            double pc[3], r[3];
            for (int k = 0; k < 3; ++k)
                pc[k] = P.R[3 * k] * f.p[3 * i] + P.R[3 * k + 1] * f.p[3 * i + 1] + P.R[3 * k + 2] * f.p[3 * i + 2] + P.t[k];
            cpose_vec3_cross(f.d + 3 * i, pc, r);
            for (int k = 0; k < 3; ++k) r[k] += f.m[3 * i + k];
            ck_assert_double_le(sqrt(cpose_vec3_dot(r, r)), 1e-11 * (1.0 + sqrt(cpose_vec3_dot(pc, pc))));
        }
    }
    tu_worst_report(&w);
    tu_worst_report(&wm);
}
END_TEST

/* ---- full solver -------------------------------------------------------------------------------- */
static void run_protocol(uint64_t seed, int trials, int central, unsigned opts, int max_fail, double med_tol)
{
    tu_rng g;
    tu_seed(&g, seed);
    tu_worst wi = { central ? "incidence, central" : "incidence, generalized", 0, 0 };
    int fails = 0;
    static double err[4000];
    int ne = 0;
    for (int trial = 0; trial < trials; ++trial) {
        inst I;
        make_instance(&g, central, &I);
        cpose_pose P[8];
        int n = cpose__gp3p_ex(I.pw, I.d, I.m, NULL, opts, P);
        ck_assert_int_ge(n, 0);
        ck_assert_int_le(n, 8);
        for (int s = 0; s < n; ++s) {
            ck_assert(cpose_mat3_is_rotation(P[s].R, 1e-9));
            double e = pose_incidence(&I, &P[s]);
            tu_worst_update(&wi, e);
            ck_assert_double_le(e, 1e-9);
        }
        double b = best_error(&I, P, n);
        if (b > 1e-6) ++fails;
        else if (ne < 4000) err[ne++] = b;
        if (central) ck_assert_int_eq(n % 2, 0); /* H and -H */
    }
    tu_worst_report(&wi);
    ck_assert_int_le(fails, max_fail);
    /* median of the best errors (insertion sort is fine for 4000) */
    for (int i = 1; i < ne; ++i)
        for (int j = i; j > 0 && err[j] < err[j - 1]; --j) { double t = err[j]; err[j] = err[j - 1]; err[j - 1] = t; }
    ck_assert_int_gt(ne, 0);
    ck_assert_double_le(err[ne / 2], med_tol);
}

START_TEST(test_full_random) { run_protocol(707, 3000, 0, 0u, 1, 1e-13); }
END_TEST
START_TEST(test_full_random_pep14) { run_protocol(711, 2000, 0, CPOSE_GP3P_PEP14, 1, 1e-13); }
END_TEST
START_TEST(test_full_random_svd_nullspace)
{
    run_protocol(708, 1000, 0, CPOSE_GP3P_PEP14 | CPOSE__GP3P_SVD_NULLSPACE, 1, 1e-13);
}
END_TEST
START_TEST(test_central) { run_protocol(709, 2000, 1, 0u, 1, 1e-13); }
END_TEST
START_TEST(test_central_pep14) { run_protocol(712, 1000, 1, CPOSE_GP3P_PEP14, 1, 1e-13); }
END_TEST
START_TEST(test_full_random_pep14_full) { run_protocol(710, 1000, 0, CPOSE__GP3P_PEP14_FULL, 1, 1e-13); }
END_TEST

/* The default is the OCTIC path (bitwise); the PEP14 path (eigenproblem + Ma decomposition) returns the
 * same solution set on every instance, and both contain the ground truth. */
START_TEST(test_methods)
{
    tu_rng g;
    tu_seed(&g, 808);
    int fail_oct = 0, fail_pep = 0, trials = 1500;
    for (int trial = 0; trial < trials; ++trial) {
        inst I;
        make_instance(&g, trial % 3 == 0, &I);
        cpose_pose P0[8], P1[8], P2[8], P3[8];
        int n0 = cpose_gp3p(I.pw, I.d, I.m, P0);
        int n2 = cpose_gp3p_rays(I.pw, I.x, I.d, CPOSE_GP3P_OCTIC, P2);
        int n3 = cpose_gp3p_rays(I.pw, I.x, I.d, 0u, P3); /* rays, no flag: the same default */
        ck_assert_int_ge(n0, 0);
        ck_assert_int_eq(n0, n2);
        ck_assert_int_eq(n0, n3);
        /* m = x × d computed alike here and in cpose_gp3p_rays: bitwise the same solve */
        ck_assert(n0 == 0 || memcmp(P0, P2, (size_t)n0 * sizeof P0[0]) == 0);
        ck_assert(n0 == 0 || memcmp(P0, P3, (size_t)n0 * sizeof P0[0]) == 0);
        int n1 = cpose_gp3p_rays(I.pw, I.x, I.d, CPOSE_GP3P_PEP14, P1);
        ck_assert_int_eq(n0, n1);
        for (int s = 0; s < n0; ++s) {
            int found = 0;
            for (int s2 = 0; s2 < n1 && !found; ++s2)
                found = tu_max_abs_diff(P0[s].R, P1[s2].R, 9) < 1e-9 && tu_max_abs_diff(P0[s].t, P1[s2].t, 3) < 1e-6;
            ck_assert(found);
        }
        if (best_error(&I, P0, n0) > 1e-6) ++fail_oct;
        if (best_error(&I, P1, n1) > 1e-6) ++fail_pep;
    }
    ck_assert_int_le(fail_oct, 1);
    ck_assert_int_le(fail_pep, 1);
}
END_TEST

/* CPOSE_GP3P_POLISH on the default route: the same solution set, every pose polished to rounding
 * (incidences as the PEP14 route's, far below the unpolished worst case). */
START_TEST(test_polish_flag)
{
    tu_rng g;
    tu_seed(&g, 4242);
    tu_worst w0 = { "default route, max incidence (relative)", 0, 0 };
    tu_worst w1 = { "default route + CPOSE_GP3P_POLISH, max incidence", 0, 0 };
    for (int trial = 0; trial < 1000; ++trial) {
        inst I;
        make_instance(&g, trial % 4 == 0, &I);
        cpose_pose P0[8], P1[8];
        int n0 = cpose_gp3p_rays(I.pw, I.x, I.d, 0u, P0);
        int n1 = cpose_gp3p_rays(I.pw, I.x, I.d, CPOSE_GP3P_POLISH, P1);
        ck_assert_int_ge(n0, 0);
        ck_assert_int_eq(n0, n1);
        for (int s = 0; s < n0; ++s) {
            tu_worst_update(&w0, pose_incidence(&I, &P0[s]));
            tu_worst_update(&w1, pose_incidence(&I, &P1[s]));
            ck_assert(tu_max_abs_diff(P0[s].R, P1[s].R, 9) < 1e-9);
        }
    }
    tu_worst_report(&w0);
    tu_worst_report(&w1);
    ck_assert(w1.worst <= 1e-14);
    ck_assert(w1.worst <= w0.worst);
    cpose_pose P[8];
    inst I;
    make_instance(&g, 0, &I);
    ck_assert_int_eq(cpose_gp3p_rays(I.pw, I.x, I.d, 16u, P), CPOSE_ERR_INVALID_ARG); /* unknown bit */
}
END_TEST

/* Step 4 of the paper (cpose__gp3p_pose_ma): H = R + t n^T with the known plane n^T p = 1, for t of
 * every size and direction, including the regimes where Ma et al.'s decomposition is ill-conditioned:
 * t -> 0 (sigma1 = sigma3, H a rotation) and t along n (sigma1 = 1 or sigma3 = 1, u1 = u2). The
 * selection by the normal must pick the true pose, and -H the pose R Rot(n, pi), t'' = -t - 2 R n
 * (the other sign of H, a different valid pose on the same plane). Errors are printed per regime. */
START_TEST(test_pose_ma)
{
    tu_rng g;
    tu_seed(&g, 1601);
    static const double mags[6] = { 3.0, 1.0, 1e-3, 1e-6, 1e-9, 0.0 };
    static const char *const dname[3] = { "random", "along n", "in the plane" };
    for (int mi = 0; mi < 6; ++mi)
        for (int dir = 0; dir < 3; ++dir) { /* t random, along +-n, orthogonal to n */
            char nm[2][64];
            snprintf(nm[0], sizeof nm[0], "Ma step 4, H, |t| = %g, t %s", mags[mi], dname[dir]);
            snprintf(nm[1], sizeof nm[1], "Ma step 4, -H, |t| = %g, t %s", mags[mi], dname[dir]);
            tu_worst w = { nm[0], 0, 0 }, wm = { nm[1], 0, 0 };
            for (int trial = 0; trial < 200; ++trial) {
                double R[9], n[3], t[3], H[9], Hm[9];
                tu_rotation(&g, R);
                tu_unit3(&g, n);
                tu_unit3(&g, t);
                if (dir == 1) {
                    double sg = trial % 2 ? -1.0 : 1.0;
                    for (int k = 0; k < 3; ++k) t[k] = sg * n[k];
                } else if (dir == 2) {
                    double c = cpose_vec3_dot(t, n), nt;
                    for (int k = 0; k < 3; ++k) t[k] -= c * n[k];
                    nt = cpose_vec3_norm(t);
                    for (int k = 0; k < 3; ++k) t[k] /= nt;
                }
                for (int k = 0; k < 3; ++k) t[k] *= mags[mi];
                for (int r = 0; r < 3; ++r)
                    for (int c = 0; c < 3; ++c) {
                        H[3 * r + c] = R[3 * r + c] + t[r] * n[c];
                        Hm[3 * r + c] = -H[3 * r + c];
                    }
                cpose_pose P, Q;
                ck_assert_int_eq(cpose__gp3p_pose_ma(H, n, &P), 1);
                double e = fmax(cpose_rotation_angle(P.R, R), tu_max_abs_diff(P.t, t, 3) / (1.0 + mags[mi]));
                tu_worst_update(&w, e);
                /* to rounding in every regime, also where the two solutions meet (t along n) and for
                 * H a rotation to rounding (measured worst 4e-14, at |t| = 1e-6 along n) */
                ck_assert_double_le(e, 1e-13);
                /* -H: R Rot(n, pi) = R (2 n n^T - I), t'' = -t - 2 R n */
                int nq = cpose__gp3p_pose_ma(Hm, n, &Q);
                if (mi == 5) { /* -R: the mirror configuration, a 2-parameter family */
                    ck_assert_int_eq(nq, CPOSE_ERR_DEGENERATE);
                    continue;
                }
                ck_assert_int_eq(nq, 1);
                double Rr[9], Rn[3], tq[3];
                for (int r = 0; r < 3; ++r) {
                    Rn[r] = R[3 * r] * n[0] + R[3 * r + 1] * n[1] + R[3 * r + 2] * n[2];
                    tq[r] = -t[r] - 2.0 * Rn[r];
                }
                for (int r = 0; r < 3; ++r)
                    for (int c = 0; c < 3; ++c) Rr[3 * r + c] = 2.0 * Rn[r] * n[c] - R[3 * r + c];
                double eq = fmax(cpose_rotation_angle(Q.R, Rr), tu_max_abs_diff(Q.t, tq, 3) / (3.0 + mags[mi]));
                tu_worst_update(&wm, eq);
                /* -H is -(nearly a rotation) for tiny t, the mirror configuration where the
                 * decomposition is determined only to ~ eps / |t| (measured: 4e-12 at |t| = 1e-3, 8e-8 at
                 * 1e-6, 8e-6 at 1e-9); the direct known-plane route has no such loss */
                ck_assert_double_le(eq, fmax(1e-12, 2e-13 / mags[mi]));
            }
            tu_worst_report(&w);
            if (mi < 5) tu_worst_report(&wm);
        }
    cpose_pose P;
    const double n0[3] = { 0, 0, 1 }, I3[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    ck_assert_int_eq(cpose__gp3p_pose_ma(NULL, n0, &P), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose__gp3p_pose_ma(I3, NULL, &P), CPOSE_ERR_INVALID_ARG);
    const double Z[9] = { 0 };
    ck_assert_int_lt(cpose__gp3p_pose_ma(Z, n0, &P), 0);
}
END_TEST

/* rays with FRONT_ONLY: every pose puts every point ahead, the ground truth is kept */
START_TEST(test_rays_front_only)
{
    tu_rng g;
    tu_seed(&g, 909);
    int fails = 0, nall = 0, nfront = 0;
    for (int trial = 0; trial < 1000; ++trial) {
        inst I;
        make_instance(&g, trial % 2, &I);
        double dir[9]; /* non-unit directions are accepted */
        for (int e = 0; e < 9; ++e) dir[e] = 3.0 * I.d[e];
        cpose_pose P[8], Q[8];
        int n = cpose_gp3p_rays(I.pw, I.x, dir, CPOSE_FRONT_ONLY, P);
        int na = cpose_gp3p_rays(I.pw, I.x, dir, 0u, Q);
        ck_assert_int_ge(n, 1);
        ck_assert_int_le(n, na);
        nall += na;
        nfront += n;
        for (int s = 0; s < n; ++s)
            for (int i = 0; i < 3; ++i) {
                double v[3];
                for (int k = 0; k < 3; ++k)
                    v[k] = P[s].R[3 * k] * I.pw[3 * i] + P[s].R[3 * k + 1] * I.pw[3 * i + 1] + P[s].R[3 * k + 2] * I.pw[3 * i + 2] +
                           P[s].t[k] - I.x[3 * i + k];
                ck_assert_double_gt(cpose_vec3_dot(v, I.d + 3 * i), 0.0);
            }
        if (best_error(&I, P, n) > 1e-6) ++fails;
        if (trial % 2) ck_assert_int_le(n, 4); /* central: one of each +-H pair */
    }
    ck_assert_int_le(fails, 1);
    ck_assert_int_lt(nfront, nall);
}
END_TEST

/* the plane of the points through the world origin (Theorem 2's bad case) and extreme scales */
START_TEST(test_plane_through_origin_and_scale)
{
    tu_rng g;
    tu_seed(&g, 1001);
    for (int trial = 0; trial < 300; ++trial) {
        inst I;
        make_instance(&g, trial % 3 == 0, &I);
        /* move the world frame so that it lies on the plane of the points: origin at their centroid */
        double c[3];
        for (int k = 0; k < 3; ++k) c[k] = (I.pw[k] + I.pw[3 + k] + I.pw[6 + k]) / 3.0;
        for (int i = 0; i < 3; ++i)
            for (int k = 0; k < 3; ++k) I.pw[3 * i + k] -= c[k];
        for (int k = 0; k < 3; ++k) /* t -> t + R c */
            I.t[k] += I.R[3 * k] * c[0] + I.R[3 * k + 1] * c[1] + I.R[3 * k + 2] * c[2];
        cpose_pose P[8];
        int n = cpose_gp3p(I.pw, I.d, I.m, P);
        ck_assert_int_ge(n, 1);
        ck_assert_double_le(best_error(&I, P, n), 1e-9);
        /* units of micrometres and of kilometres */
        const double scales[2] = { 1e6, 1e-6 };
        for (int si = 0; si < 2; ++si) {
            inst J = I;
            double sc = scales[si];
            for (int e = 0; e < 9; ++e) { J.pw[e] *= sc; J.m[e] *= sc; J.x[e] *= sc; }
            for (int k = 0; k < 3; ++k) J.t[k] *= sc;
            n = cpose_gp3p(J.pw, J.d, J.m, P);
            ck_assert_int_ge(n, 1);
            ck_assert_double_le(best_error_rt(J.R, J.t, P, n, 500.0 * sc), 1e-9);
        }
    }
}
END_TEST

/* nearly collinear points (1e-4 of the spread off a line): the quadrics are nearly dependent, the
 * algebraic pose loses digits and the pose Gauss-Newton step must restore the incidences */
START_TEST(test_nearly_collinear)
{
    tu_rng g;
    tu_seed(&g, 1405);
    int found = 0, trials = 300;
    for (int trial = 0; trial < trials; ++trial) {
        inst I;
        make_instance(&g, 0, &I);
        /* rebuild camera points: p3 = p1 + 0.37 (p2 - p1) + 1e-4 * 500 * noise */
        third_point_near_line(&g, 0.05, &I);
        cpose_pose P[8];
        int n = cpose_gp3p(I.pw, I.d, I.m, P);
        ck_assert_int_ge(n, 0);
        for (int s = 0; s < n; ++s) ck_assert_double_le(pose_incidence(&I, &P[s]), 1e-9);
        if (best_error(&I, P, n) <= 1e-6) ++found;
    }
    ck_assert_int_ge(found, trials - 1);
}
END_TEST

/* translating the camera frame far away (large moments) does not hurt */
START_TEST(test_far_camera_origin)
{
    tu_rng g;
    tu_seed(&g, 1102);
    for (int trial = 0; trial < 300; ++trial) {
        inst I;
        make_instance(&g, 0, &I);
        const double sh[3] = { 1e5, -2e5, 3e5 };
        for (int i = 0; i < 3; ++i) { /* camera coordinates shifted by sh: x += sh, t += sh */
            for (int k = 0; k < 3; ++k) I.x[3 * i + k] += sh[k];
            cpose_vec3_cross(I.x + 3 * i, I.d + 3 * i, I.m + 3 * i);
        }
        for (int k = 0; k < 3; ++k) I.t[k] += sh[k];
        cpose_pose P[8];
        int n = cpose_gp3p(I.pw, I.d, I.m, P);
        ck_assert_int_ge(n, 1);
        ck_assert_double_le(best_error_rt(I.R, I.t, P, n, 5e5), 1e-9);
    }
}
END_TEST

/* Two recorded instances (tools/bench/bench_gp3p.c generator) on which the default route once returned
 * fewer poses than PEP14: a near-double root (a pair 6e-6 apart in c, counted wrongly by the Sturm
 * chain when the quadric coefficients changed by rounding only; fixed by the small-remainder cluster
 * test of quadrics_octic.c) and a far-point cluster (rig of size 50, points at 5e4: four roots of
 * every hidden variable within 1e-3 relative; fixed by recentre_far in gp3p.c). Both routes must
 * return the same set of poses, each satisfying the incidences. */
START_TEST(test_recorded_clusters)
{
    static const double cases[2][27] = {
        { -180.26690532091598, -145.10758367916094, -56.004213243008941, -329.81874132445921, -335.57258015767036,
          -16.07424778166444, -124.26910499012462, -96.949793581704668, 174.76712883767044, -0.81023846979609471,
          -0.52187742681727045, -0.26675376930995304, -0.61517349076653682, -0.70455254185503779, 0.35378989813690143,
          -0.30157043188064087, 0.95234577491358885, 0.04574712689951009, 48.419107342459945, -108.85050524288484,
          65.886972046670806, 25.836228595193724, 81.820776511108022, 207.86574005610686, -5.2547693027792528,
          -5.3112932779120978, 75.92836752577476 },
        { 6135.6236463412624, 19986.769144430022, -45317.101816448871, 5961.8866078641295, 20086.218633372977,
          -45293.932610608077, 6060.6923915364523, 20285.901691360628, -45201.286206340308, 0.0045083685539305919,
          0.0049013866291908311, 0.9999778252651873, 0.00050552220168146157, 0.0032791618753804479, 0.9999944957572009,
          0.0021725670693475644, -0.0017481209784549177, 0.99999611200512883, 3.2321924778213167, 15.260173895564042,
          -0.089369908972136869, -15.893705204213001, -9.6702308978848155, 0.039745092100816781, 14.913412893334584,
          -24.731840807842342, -0.075634933563872492 } };
    for (int c = 0; c < 2; ++c) {
        const double *pw = cases[c], *d = cases[c] + 9, *m = cases[c] + 18;
        cpose_pose A[8], B[8];
        const int na = cpose_gp3p(pw, d, m, A);
        const int nb = cpose__gp3p_ex(pw, d, m, NULL, CPOSE_GP3P_PEP14, B);
        ck_assert_int_eq(nb, 4);
        ck_assert_int_eq(na, nb);
        double tn = 1.0;
        for (int j = 0; j < nb; ++j) tn = fmax(tn, sqrt(cpose_vec3_dot(B[j].t, B[j].t)));
        for (int i = 0; i < na; ++i) {
            int found = 0;
            for (int j = 0; j < nb && !found; ++j) {
                double dr = 0.0, dt = 0.0;
                for (int e = 0; e < 9; ++e) dr = fmax(dr, fabs(A[i].R[e] - B[j].R[e]));
                for (int e = 0; e < 3; ++e) dt = fmax(dt, fabs(A[i].t[e] - B[j].t[e]));
                found = dr <= 1e-6 && dt <= 1e-6 * tn;
            }
            ck_assert_msg(found, "case %d: default pose %d not among PEP14's", c, i);
        }
    }
}
END_TEST

/* Far points (rig of size 50, points at depth 5000 with spread 500): the pose polish triggered by the
 * depth keeps the rotation at rounding level (median 1.7e-15 measured; 3.0e-14 without the depth rule). */
START_TEST(test_far_points)
{
    tu_rng g;
    tu_seed(&g, 1701);
    enum { NT = 400 };
    static double err[2][NT];
    int fails[2] = { 0, 0 };
    const unsigned opts[2] = { 0u, CPOSE_GP3P_PEP14 };
    for (int trial = 0; trial < NT; ++trial) {
        inst I;
        tu_rotation(&g, I.R);
        for (int k = 0; k < 3; ++k) I.t[k] = tu_range(&g, -250, 250);
        for (int i = 0; i < 3; ++i) {
            double pc[3], *o = I.x + 3 * i, *d = I.d + 3 * i;
            for (int k = 0; k < 3; ++k) {
                pc[k] = tu_range(&g, -250, 250) + (k == 2 ? 5000.0 : 0.0);
                o[k] = tu_range(&g, -25, 25);
                d[k] = pc[k] - o[k];
            }
            double nd = cpose_vec3_norm(d);
            for (int k = 0; k < 3; ++k) d[k] /= nd;
            cpose_vec3_cross(o, d, I.m + 3 * i);
            for (int k = 0; k < 3; ++k)
                I.pw[3 * i + k] = I.R[k] * (pc[0] - I.t[0]) + I.R[3 + k] * (pc[1] - I.t[1]) + I.R[6 + k] * (pc[2] - I.t[2]);
        }
        for (int mth = 0; mth < 2; ++mth) {
            cpose_pose P[8];
            int n = cpose__gp3p_ex(I.pw, I.d, I.m, NULL, opts[mth], P);
            ck_assert_int_ge(n, 0);
            double best = best_error_rt(I.R, I.t, P, n, 5000.0);
            if (!(best <= 1e-6)) ++fails[mth];
            err[mth][trial] = best;
        }
    }
    for (int mth = 0; mth < 2; ++mth) {
        for (int i = 1; i < NT; ++i)
            for (int j = i; j > 0 && err[mth][j] < err[mth][j - 1]; --j) {
                double t = err[mth][j];
                err[mth][j] = err[mth][j - 1];
                err[mth][j - 1] = t;
            }
        printf("far points (depth 5000), %s: median error %.3g, %d / %d failures\n", mth ? "PEP14" : "default",
               err[mth][NT / 2], fails[mth], NT);
        ck_assert_int_le(fails[mth], 2);
        ck_assert_double_le(err[mth][NT / 2], 6e-15);
    }
}
END_TEST

/* Incidence distance of every point to its line in long double, relative to scale + |p_c| (the
 * contract of gp3p.h); independent of the solver's own check. */
static double pose_incidence_ld(const double pw[9], const double d[9], const double m[9], const cpose_pose *P,
                                double scale)
{
    double worst = 0.0;
    for (int i = 0; i < 3; ++i) {
        long double pc[3], r[3], dn = 0.0L, pn = 0.0L, rn = 0.0L;
        for (int k = 0; k < 3; ++k)
            pc[k] = (long double)P->R[3 * k] * pw[3 * i] + (long double)P->R[3 * k + 1] * pw[3 * i + 1] +
                    (long double)P->R[3 * k + 2] * pw[3 * i + 2] + P->t[k];
        const double *di = d + 3 * i;
        r[0] = di[1] * pc[2] - di[2] * pc[1] + m[3 * i];
        r[1] = di[2] * pc[0] - di[0] * pc[2] + m[3 * i + 1];
        r[2] = di[0] * pc[1] - di[1] * pc[0] + m[3 * i + 2];
        for (int k = 0; k < 3; ++k) dn += (long double)di[k] * di[k], pn += pc[k] * pc[k], rn += r[k] * r[k];
        const double e = (double)(sqrtl(rn / dn) / (scale + sqrtl(pn)));
        if (!(e <= worst)) worst = e;
    }
    return worst;
}

/* The default route accepts most poses by a bound on the incidence residual computed from the
 * construction (fast_pose in gp3p.c) instead of evaluating it. Contract test of that replacement:
 * every returned pose satisfies the three incidences to 1e-9 relative (evaluated independently, in
 * long double) and is a rotation, on families that stress the bound: the paper's protocol, central
 * data, nearly collinear points (the plane offsets ga_i of the bound), points near the far-point
 * threshold of 8 s (the bound's depth test), tiny / huge scales and a far world origin, and random
 * lines with no underlying pose (spurious roots). */
START_TEST(test_incidence_bound)
{
    tu_rng g;
    tu_seed(&g, 2024);
    tu_worst w = { "default route, incidence (long double) / (s + |p_c|)", 0, 0 };
    tu_worst wr = { "default route, |R^T R - I|", 0, 0 };
    int poses = 0;
    for (int fam = 0; fam < 9; ++fam) {
        const int trials = tu_trials(fam < 2 ? 1500 : 400);
        for (int trial = 0; trial < trials; ++trial) {
            inst I;
            make_instance(&g, fam == 1, &I);
            double sc = 500.0;
            if (fam == 2 || fam == 3) { /* third point 1e-4 / 1e-6 of the spread off the line p1 p2 */
                const double off = fam == 2 ? 1e-4 : 1e-6;
                third_point_near_line(&g, off * 500.0, &I);
            } else if (fam == 4 || fam == 5) { /* rig of size 50, points at depth 1500 / 3000 (6-14 s) */
                const double D = fam == 4 ? 1500.0 : 3000.0;
                for (int i = 0; i < 3; ++i) {
                    double pc[3], o[3], *d = I.d + 3 * i;
                    for (int k = 0; k < 3; ++k) {
                        pc[k] = tu_range(&g, -250, 250) + (k == 2 ? D : 0.0);
                        o[k] = tu_range(&g, -25, 25);
                        d[k] = pc[k] - o[k];
                    }
                    cpose_vec3_cross(o, d, I.m + 3 * i);
                    for (int k = 0; k < 3; ++k)
                        I.pw[3 * i + k] = I.R[k] * (pc[0] - I.t[0]) + I.R[3 + k] * (pc[1] - I.t[1]) + I.R[6 + k] * (pc[2] - I.t[2]);
                }
            } else if (fam == 6 || fam == 7) { /* everything scaled by 1e-6 / 1e6, the world moved by 1e3 of it */
                const double f = fam == 6 ? 1e-6 : 1e6;
                for (int e = 0; e < 9; ++e) I.pw[e] = (I.pw[e] + 5e5) * f, I.m[e] *= f;
                sc = 500.0 * f;
            } else if (fam == 8) { /* random lines, random world triangle: no underlying pose */
                for (int e = 0; e < 9; ++e) I.pw[e] = tu_range(&g, -250, 250);
                for (int i = 0; i < 3; ++i) {
                    double x[3];
                    tu_unit3(&g, I.d + 3 * i);
                    for (int k = 0; k < 3; ++k) x[k] = tu_range(&g, -250, 250);
                    cpose_vec3_cross(x, I.d + 3 * i, I.m + 3 * i);
                }
            }
            cpose_pose P[8];
            const int n = cpose_gp3p(I.pw, I.d, I.m, P);
            ck_assert_int_ge(n, 0);
            for (int s = 0; s < n; ++s) {
                const double e = pose_incidence_ld(I.pw, I.d, I.m, &P[s], sc);
                tu_worst_update(&w, e);
                ck_assert_double_le(e, 1e-9);
                double RtR[9], dev = 0.0;
                for (int a = 0; a < 3; ++a)
                    for (int b = 0; b < 3; ++b) {
                        RtR[3 * a + b] = P[s].R[a] * P[s].R[b] + P[s].R[3 + a] * P[s].R[3 + b] + P[s].R[6 + a] * P[s].R[6 + b];
                        dev = fmax(dev, fabs(RtR[3 * a + b] - (a == b)));
                    }
                tu_worst_update(&wr, dev);
                ck_assert_double_le(dev, 1e-9);
                ++poses;
            }
        }
    }
    printf("incidence bound contract: %d poses checked\n", poses);
    tu_worst_report(&w);
    tu_worst_report(&wr);
}
END_TEST

/* Fuzz findings of the incidence bound (tests/fuzz/regressions/gp3p/ *-dirnorm-*): one direction of
 * ~1e-162, whose |d|^2 underflows, normalised by the frames to |d| != 1, which broke the bound's
 * assumption d × (d × m) = -m; a pose off its line by up to 3.5e-2 of the scale was returned. The
 * bound now requires unit directions (and an orthonormal in-plane frame) to rounding, else the exact
 * residual decides. Every returned pose must satisfy the incidences. */
START_TEST(test_tiny_direction_bound)
{
    static const double pw[3][9] = {
        {-3389405.6596437944, -122027.07543664862, 4373181.5963311139, -13027589.985167686, -6429561.9000566248,
         -8143121.4251341494, 19084791.393850394, 7498281.6215716284, 8745683.9207530413},
        {-8.9656401390402876e-07, -4.8902632452317243e-07, 1.2944535358114112e-05, 1.5868396191593636e-07,
         -1.062283246756647e-05, 1.8624492085294567e-06, 6.3970446116051001e-06, -1.1262150613473513e-06,
         6.4507757644649227e-06},
        {-0.028676908599534732, 0.010944446848061232, 0.028553584803530818, 0.0081667668346896705,
         -0.016629016321060657, -0.018015677487431232, -0.0019744732018291238, -0.054137196123083701,
         -0.020585959227819074}};
    static const double d[3][9] = {
        {-3.3948012209354144e-163, 1.9790103686339645e-162, 3.7288166853643832e-162, 8280263.7012718571,
         3367636.6261950424, 2774556.3156453259, -18072603.665599778, -18452091.536711935, 23940395.484468263},
        {0, 1.6357404571262397e-162, 0, 5.8497953569891515e-06, 2.645833539912911e-05, 2.4735729152913838e-05,
         3.7846432814116174e-08, -8.6771305087102384e-06, 3.5259661109726821e-06},
        {-0.014027125668842811, -0.01016278595120346, -0.02894551972528742, -4.2753655917214671e+146,
         4.1255860672157445e+147, -6.4294204845575262e+145, -4.536595480041102e-163, 4.3776642496473588e-162,
         -6.8222656715032031e-164}};
    static const double mo[9] = {-2.4472588827889198e-155, -1.5657144958946689e-155, 6.0817403179763871e-156,
                                 -2547897419287.1602, -34149869205976.184, 49053469221671.883,
                                 -41131089718426.297, 6775127756484.7812, -25827919412648.047};
    static const double o1[9] = {-3.0628873965933426e-07, 9.2917236451689185e-07, -4.4000002677369191e-06,
                                 -3.6620021302756776e-06, 2.4135993042366357e-06, -4.3502156874740226e-06,
                                 2.5630920194719714e-06, 4.8531627393583545e-07, 3.5876467311199733e-06};
    static const double o2[9] = {0.015111914258538006, -0.004889305065650427, 0.011244290707828527,
                                 0.015111914258538006, -0.004889305065650427, 0.011244290707828527,
                                 0.015111914258538006, -0.004889305065650427, 0.011244290707828527};
    for (int c = 0; c < 3; ++c) {
        double m[9], sc = 0.0;
        for (int e = 0; e < 9; ++e) sc = fmax(sc, fabs(pw[c][e]));
        cpose_pose P[8];
        int n;
        if (c == 0) {
            for (int e = 0; e < 9; ++e) m[e] = mo[e];
            n = cpose_gp3p(pw[c], d[c], m, P);
        } else {
            const double *o = c == 1 ? o1 : o2;
            for (int i = 0; i < 3; ++i) cpose_vec3_cross(o + 3 * i, d[c] + 3 * i, m + 3 * i);
            n = cpose_gp3p_rays(pw[c], o, d[c], c == 1 ? 0u : (CPOSE_FRONT_ONLY | CPOSE_GP3P_OCTIC), P);
        }
        ck_assert_int_ge(n, 0);
        for (int s = 0; s < n; ++s) ck_assert_double_le(pose_incidence_ld(pw[c], d[c], m, &P[s], sc), 1e-9);
    }
}
END_TEST

/* The default route's re-orthonormalisation of the polar factor (|r1|, |r2| or r1.r2 off by more than
 * 1e-14) and the bound recomputed from the misfit there: a fuzz-corpus instance with two identical
 * lines (directions of 6.7e7), where it fires on two roots. Every returned pose is a rotation and
 * satisfies the incidences. */
START_TEST(test_polar_reorthonormalised)
{
    static const double pw[9] = {-0.003662464148240049, -0.0019766259492116386, 0.00047261207366573326,
                                 -0.00089695297030545113, -0.0036888951588998973, 7.9892530961817753e-05,
                                 -0.00057651505097774578, 0.0035926531246143027, 0.0013915790184446757};
    static const double d[9] = {67108864.010717452, 32767.997141385673, -0.00079886383943969465,
                                67108864.012928307, 32768.000055103803, 0.0080413461328674492,
                                67108864.010717452, 32767.997141385673, -0.00079886383943969465};
    static const double m[9] = {-16.354892914940965, 33494.824768136452, 47210.660724336529,
                                -16.3549005903051, 33494.824773461594, 47210.660724500907,
                                -16.354892914940965, 33494.824768136452, 47210.660724336529};
    double sc = 0.0;
    for (int e = 0; e < 9; ++e) sc = fmax(sc, fabs(pw[e]));
    cpose_pose P[8];
    const int n = cpose__gp3p_ex(pw, d, m, NULL, CPOSE_GP3P_OCTIC, P);
    ck_assert_int_ge(n, 0);
    for (int s = 0; s < n; ++s) {
        const double e = pose_incidence_ld(pw, d, m, &P[s], sc);
        printf("re-orthonormalised polar factor: pose %d incidence %.3g\n", s, e);
        ck_assert_double_le(e, 1e-9);
        double dev = 0.0;
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                dev = fmax(dev, fabs(P[s].R[a] * P[s].R[b] + P[s].R[3 + a] * P[s].R[3 + b] + P[s].R[6 + a] * P[s].R[6 + b] -
                                     (a == b)));
        ck_assert_double_le(dev, 1e-9);
    }
}
END_TEST

START_TEST(test_deterministic_and_batch)
{
    tu_rng g;
    tu_seed(&g, 1203);
    enum { NB = 40 };
    static double pw[NB * 9], d[NB * 9], m[NB * 9];
    static cpose_pose P[NB * 8];
    int counts[NB];
    for (int b = 0; b < NB; ++b) {
        inst I;
        make_instance(&g, b % 4 == 0, &I);
        memcpy(pw + 9 * b, I.pw, sizeof I.pw);
        memcpy(d + 9 * b, I.d, sizeof I.d);
        memcpy(m + 9 * b, I.m, sizeof I.m);
    }
    d[9 * 5] = NAN; /* one bad problem in the batch */
    ck_assert_int_eq(cpose_gp3p_batch(pw, d, m, NB, P, counts), CPOSE_OK);
    for (int b = 0; b < NB; ++b) {
        cpose_pose Q[8];
        int n = cpose_gp3p(pw + 9 * b, d + 9 * b, m + 9 * b, Q);
        ck_assert_int_eq(n, counts[b]);
        if (b == 5) ck_assert_int_eq(n, CPOSE_ERR_NONFINITE);
        for (int s = 0; s < n; ++s) ck_assert(memcmp(&Q[s], &P[8 * b + s], sizeof Q[s]) == 0); /* bitwise */
    }
    ck_assert_int_eq(cpose_gp3p_batch(NULL, d, m, NB, P, counts), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_gp3p_batch(NULL, NULL, NULL, 0, NULL, counts), CPOSE_OK);
}
END_TEST

START_TEST(test_degenerate_inputs)
{
    tu_rng g;
    tu_seed(&g, 1304);
    inst I;
    make_instance(&g, 0, &I);
    cpose_pose P[8];
    double a[9], b[9];
    ck_assert_int_eq(cpose_gp3p(NULL, I.d, I.m, P), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_gp3p(I.pw, NULL, I.m, P), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_gp3p(I.pw, I.d, NULL, P), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_gp3p(I.pw, I.d, I.m, NULL), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_gp3p_rays(I.pw, I.x, I.d, 64u, P), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_gp3p_rays(I.pw, I.x, I.d, CPOSE_GP3P_PEP14 | CPOSE_GP3P_OCTIC, P), CPOSE_ERR_INVALID_ARG);
    /* internal options: contradictory pairs, and internal bits are not accepted by the public call */
    ck_assert_int_eq(cpose__gp3p_ex(I.pw, I.d, I.m, NULL, CPOSE__GP3P_POSE_DIRECT | CPOSE__GP3P_POSE_MA, P),
                     CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose__gp3p_ex(I.pw, I.d, I.m, NULL, CPOSE__GP3P_NO_POLISH | CPOSE__GP3P_ALWAYS_POLISH, P),
                     CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose__gp3p_ex(I.pw, I.d, I.m, NULL, CPOSE__GP3P_PEP14_FULL | CPOSE_GP3P_OCTIC, P),
                     CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_gp3p_rays(I.pw, I.x, I.d, CPOSE__GP3P_POSE_MA, P), CPOSE_ERR_INVALID_ARG);
    /* every valid combination of the step-4 options still finds the ground truth */
    const unsigned combos[4] = { CPOSE__GP3P_POSE_MA, CPOSE__GP3P_POSE_MA | CPOSE__GP3P_NO_POLISH,
                                 CPOSE_GP3P_PEP14 | CPOSE__GP3P_POSE_DIRECT, CPOSE_GP3P_PEP14 | CPOSE__GP3P_NO_POLISH };
    for (int c = 0; c < 4; ++c) {
        int n = cpose__gp3p_ex(I.pw, I.d, I.m, NULL, combos[c], P);
        ck_assert_int_ge(n, 1);
        ck_assert_double_le(best_error(&I, P, n), 1e-9);
    }
    ck_assert_int_eq(cpose_gp3p_rays(I.pw, NULL, I.d, 0u, P), CPOSE_ERR_INVALID_ARG);
    /* invalid flags are reported before anything about the data: NaN, zero directions */
    memcpy(a, I.pw, sizeof a); a[1] = NAN;
    memcpy(b, I.d, sizeof b); b[3] = b[4] = b[5] = 0.0;
    ck_assert_int_eq(cpose_gp3p_rays(a, I.x, I.d, CPOSE_GP3P_PEP14 | CPOSE_GP3P_OCTIC, P), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_gp3p_rays(I.pw, I.x, b, CPOSE_GP3P_PEP14 | CPOSE_GP3P_OCTIC | CPOSE_FRONT_ONLY, P),
                     CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_gp3p_rays(a, I.x, b, 64u, P), CPOSE_ERR_INVALID_ARG);
    ck_assert_int_eq(cpose_gp3p_rays(NULL, I.x, b, CPOSE_GP3P_PEP14 | CPOSE_GP3P_OCTIC, P), CPOSE_ERR_INVALID_ARG);
    /* non-finite */
    memcpy(a, I.pw, sizeof a); a[4] = NAN;
    ck_assert_int_eq(cpose_gp3p(a, I.d, I.m, P), CPOSE_ERR_NONFINITE);
    memcpy(a, I.d, sizeof a); a[0] = INFINITY;
    ck_assert_int_eq(cpose_gp3p(I.pw, a, I.m, P), CPOSE_ERR_NONFINITE);
    memcpy(a, I.m, sizeof a); a[8] = -INFINITY;
    ck_assert_int_eq(cpose_gp3p(I.pw, I.d, a, P), CPOSE_ERR_NONFINITE);
    memcpy(a, I.x, sizeof a); a[2] = NAN;
    ck_assert_int_eq(cpose_gp3p_rays(I.pw, a, I.d, 0u, P), CPOSE_ERR_NONFINITE);
    /* coincident points */
    memcpy(a, I.pw, sizeof a);
    for (int k = 0; k < 3; ++k) a[3 + k] = a[k];
    ck_assert_int_eq(cpose_gp3p(a, I.d, I.m, P), CPOSE_ERR_DEGENERATE);
    for (int k = 0; k < 9; ++k) a[k] = 7.0;
    ck_assert_int_eq(cpose_gp3p(a, I.d, I.m, P), CPOSE_ERR_DEGENERATE);
    /* collinear points */
    memcpy(a, I.pw, sizeof a);
    for (int k = 0; k < 3; ++k) a[6 + k] = a[k] + 2.5 * (a[3 + k] - a[k]);
    ck_assert_int_eq(cpose_gp3p(a, I.d, I.m, P), CPOSE_ERR_DEGENERATE);
    /* zero direction */
    memcpy(a, I.d, sizeof a);
    a[3] = a[4] = a[5] = 0.0;
    ck_assert_int_eq(cpose_gp3p(I.pw, a, I.m, P), CPOSE_ERR_DEGENERATE);
    ck_assert_int_eq(cpose_gp3p_rays(I.pw, I.x, a, 0u, P), CPOSE_ERR_DEGENERATE);
    /* not a Plücker line: d . m != 0 */
    memcpy(b, I.m, sizeof b);
    for (int k = 0; k < 3; ++k) b[k] += 10.0 * I.d[k];
    ck_assert_int_eq(cpose_gp3p(I.pw, I.d, b, P), CPOSE_ERR_DEGENERATE);
    /* all three rays parallel */
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) a[3 * i + k] = I.d[k] * (i + 1);
    ck_assert_int_eq(cpose_gp3p_rays(I.pw, I.x, a, 0u, P), CPOSE_ERR_DEGENERATE);
    /* the solver still works on the unmodified instance */
    ck_assert_int_ge(cpose_gp3p(I.pw, I.d, I.m, P), 1);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("gp3p");
    TCase *tc = tcase_create("gp3p");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_nullspace);
    tcase_add_test(tc, test_nullspace_fast_contract);
    tcase_add_test(tc, test_quadric_coeffs);
    tcase_add_test(tc, test_depth_space);
    tcase_add_test(tc, test_pep14_fill);
    tcase_add_test(tc, test_pep14_roots);
    tcase_add_test(tc, test_pep14_contract);
    tcase_add_test(tc, test_decomposition);
    tcase_add_test(tc, test_full_random);
    tcase_add_test(tc, test_full_random_pep14);
    tcase_add_test(tc, test_full_random_svd_nullspace);
    tcase_add_test(tc, test_central);
    tcase_add_test(tc, test_central_pep14);
    tcase_add_test(tc, test_full_random_pep14_full);
    tcase_add_test(tc, test_methods);
    tcase_add_test(tc, test_polish_flag);
    tcase_add_test(tc, test_pose_ma);
    tcase_add_test(tc, test_rays_front_only);
    tcase_add_test(tc, test_plane_through_origin_and_scale);
    tcase_add_test(tc, test_far_camera_origin);
    tcase_add_test(tc, test_far_points);
    tcase_add_test(tc, test_recorded_clusters);
    tcase_add_test(tc, test_nearly_collinear);
    tcase_add_test(tc, test_incidence_bound);
    tcase_add_test(tc, test_tiny_direction_bound);
    tcase_add_test(tc, test_polar_reorthonormalised);
    tcase_add_test(tc, test_deterministic_and_batch);
    tcase_add_test(tc, test_degenerate_inputs);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
