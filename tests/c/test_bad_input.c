/* The bad-input contract: every public entry point called with each class of bad input returns the
 * documented status (or, for classes that are valid but hard -- a plane through the origin, central
 * rays through the non-central API, data scaled by 1e+-150 -- the correct answer).
 *
 * The test prints the table (markdown) entry point x class -> status; with CPOSE_BAD_INPUT_TABLE=path
 * it also writes it there (tools/bench/bad_input_table.md is produced that way). A cell that differs
 * from the expectation is shown as **STATUS (!)** and fails the test; the list of violations is
 * printed first. Legend of the expectation codes (expect[][] below):
 *   I INVALID_ARG  N NONFINITE  D DEGENERATE  T TOO_FEW_POINTS  S SINGULAR  U NO_SOLUTION
 *   P NOT_SUPPORTED  C NO_CONVERGENCE
 *   K success with the verified correct answer (ground truth, or the unscaled call for the scaled classes)
 *   o success (any count; nothing to verify)    - not applicable (not run)
 *   lower case (k, u, ...): accepted, but the header documents another outcome (shown "(undoc.)")
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "rel_instances.h"

enum {
    C_NULL, C_FEW, C_NAN, C_INF, C_COINC, C_COLLIN, C_ZERO, C_PARALLEL, C_ONE_ORIGIN, C_PLANE_ORIGIN,
    C_PURE_ROT, C_PLANAR, C_DET0, C_MIRROR, C_BADOPT, C_HUGE, C_TINY, NCLASS
};
static const char *const class_names[NCLASS] = {
    "NULL pointer", "n out of range", "NaN", "Inf", "coincident points", "collinear points",
    "zero-norm direction / zero matrix", "parallel rays", "rays through one point (non-central API)",
    "plane through the origin", "pure rotation", "planar scene", "det = 0 (rank 2)", "-R (mirror) / sign",
    "bad flags / options", "data x 1e150", "data x 1e-150"};

enum {
    E_GP3P, E_GP3P_RAYS, E_P3P, E_GP3P_BATCH, E_H_DLT, E_H_DEC, E_H_KNOWN, E_NORMALIZE, E_8PT, E_7PT,
    E_FROM_E, E_EMMG, E_REL7, E_LIN, E_ALG, E_SDP, E_INV, E_NEAREST, E_KABSCH, E_SYM3, E_SVD, E_NULL,
    E_LUF, E_LUS, E_EIG, E_SYMEIG, NENTRY
};
static const char *const entry_names[NENTRY] = {
    "cpose_gp3p", "cpose_gp3p_rays", "cpose_p3p", "cpose_gp3p_batch", "cpose_homography_dlt",
    "cpose_homography_decompose", "cpose_homography_decompose_known_plane", "cpose_normalize_points",
    "cpose_essential_8pt", "cpose_essential_7pt", "cpose_relpose_from_essential", "cpose_relpose_emmg",
    "cpose_relpose_7pt", "cpose_relpose_lin", "cpose_relpose_algebraic_error", "cpose_relpose_sdp",
    "cpose_mat3_inv", "cpose_mat3_nearest_rotation", "cpose_kabsch", "cpose_sym3_eig", "cpose_svd_jacobi",
    "cpose_nullspace", "cpose_lu_factor", "cpose_lu_solve", "cpose_eig", "cpose_sym_eig"};

/* Expected outcome per cell (columns in the order of class_names). */
static const char *const expect[NENTRY][NCLASS] = {
    /*              NULL  few  NaN  Inf  coin  coll zero  par  1orig plane0 purer planar det0 mirror opt  huge  tiny */
    [E_GP3P]       = {"I", "-", "N", "N", "D", "D", "D", "Dk", "KD", "K", "-", "-", "-", "-", "-", "K", "K"},
    [E_GP3P_RAYS]  = {"I", "-", "N", "N", "D", "D", "D", "Dk", "KD", "K", "-", "-", "-", "-", "I", "K", "K"},
    [E_P3P]        = {"I", "-", "N", "N", "D", "D", "D", "D", "-", "K", "-", "-", "-", "-", "-", "K", "K"},
    [E_GP3P_BATCH] = {"I", "o", "N", "N", "D", "D", "D", "Dk", "KD", "K", "-", "-", "-", "-", "-", "K", "K"},
    [E_H_DLT]      = {"I", "T", "N", "N", "D", "D", "D", "-", "-", "-", "K", "-", "D", "-", "-", "K", "K"},
    [E_H_DEC]      = {"I", "T", "N", "N", "-", "-", "D", "-", "-", "-", "K", "-", "DK", "D", "-", "K", "K"},
    [E_H_KNOWN]    = {"I", "-", "N", "N", "-", "-", "D", "-", "-", "D", "K", "-", "DK", "o", "-", "K", "K"},
    [E_NORMALIZE]  = {"I", "o", "N", "N", "-", "-", "SD", "-", "-", "-", "-", "-", "SD", "-", "-", "KSD", "KSD"},
    [E_8PT]        = {"I", "T", "N", "N", "D", "D", "D", "-", "-", "-", "D", "D", "-", "-", "-", "KND", "KND"},
    [E_7PT]        = {"I", "-", "N", "N", "D", "D", "D", "-", "-", "-", "D", "D", "-", "-", "-", "KND", "KND"},
    [E_FROM_E]     = {"I", "T", "N", "N", "-", "-", "D", "-", "-", "-", "D", "-", "D", "-", "-", "KND", "KND"},
    [E_EMMG]       = {"I", "T", "N", "N", "D", "D", "D", "-", "-", "-", "D", "D", "-", "-", "I", "KND", "KND"},
    [E_REL7]       = {"I", "-", "N", "N", "D", "D", "D", "-", "-", "-", "D", "D", "-", "-", "I", "KND", "KND"},
    [E_LIN]        = {"I", "T", "N", "N", "D", "D", "D", "-", "-", "-", "D", "D", "-", "-", "-", "KND", "KND"},
    [E_ALG]        = {"I", "o", "N", "N", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "KN", "KN"},
    [E_SDP]        = {"I", "T", "N", "N", "D", "D", "DK", "-", "-", "-", "D", "Do", "-", "-", "I", "KND", "KND"},
    [E_INV]        = {"I", "-", "N", "N", "-", "-", "S", "-", "-", "-", "-", "-", "S", "-", "-", "K", "K"},
    [E_NEAREST]    = {"I", "-", "N", "N", "-", "-", "D", "-", "-", "-", "-", "-", "K", "-", "-", "K", "K"},
    [E_KABSCH]     = {"I", "T", "N", "N", "D", "D", "-", "-", "-", "-", "-", "-", "-", "-", "-", "K", "K"},
    [E_SYM3]       = {"I", "-", "N", "N", "-", "-", "K", "-", "-", "-", "-", "-", "K", "-", "-", "K", "K"},
    [E_SVD]        = {"I", "I", "N", "N", "-", "-", "K", "-", "-", "-", "-", "-", "K", "-", "-", "K", "K"},
    [E_NULL]       = {"I", "I", "N", "N", "-", "-", "K", "-", "-", "-", "-", "-", "K", "-", "-", "K", "K"},
    [E_LUF]        = {"I", "I", "N", "N", "-", "-", "S", "-", "-", "-", "-", "-", "S", "-", "-", "K", "K"},
    [E_LUS]        = {"I", "I", "N", "N", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "K", "K"},
    [E_EIG]        = {"I", "I", "N", "N", "-", "-", "K", "-", "-", "-", "-", "-", "K", "-", "-", "K", "K"},
    [E_SYMEIG]     = {"I", "I", "N", "N", "-", "-", "K", "-", "-", "-", "-", "-", "K", "-", "-", "K", "K"},
};

/* Result of one cell: the status, and for a success whether the answer was verified (1), wrong (0),
 * or not checkable (-1). NA cells are not run. */
typedef struct { int status, verified, run; } cell;
static cell table[NENTRY][NCLASS];

#define NA 1000
static const double HUGE_S = 1e150, TINY_S = 1e-150;
static double scale_of(int cls) { return cls == C_HUGE ? HUGE_S : TINY_S; }

/* ---- the instances (fixed seed) ----------------------------------------------------------- */
static ri_gp3p G, Gc;      /* non-central, central */
static ri_rel Rel, Rel7;   /* 20 and 7 correspondences */
static ri_rel RelPure;     /* pure rotation (zero baseline), 20 correspondences */
static ri_homog Hom;

static void make_all(void)
{
    ri_rng g = {20261212};
    ri_make_gp3p(&g, 0, &G);
    ri_make_gp3p(&g, 1, &Gc);
    ri_make_rel(&g, 20, 1.0, 0, &Rel);
    ri_make_rel(&g, 7, 1.0, 0, &Rel7);
    ri_make_homog(&g, 12, &Hom);
    ri_make_rel(&g, 20, 0.0, 0, &RelPure);
}

/* ---- gP3P family -------------------------------------------------------------------------- */
/* Recompute consistent rays for world points pw with pose (R, t): direction from origin to point. */
static void rays_through(ri_gp3p *I)
{
    for (int i = 0; i < 3; ++i) {
        double pc[3], *d = I->d + 3 * i;
        ri_apply(I->R, I->t, I->pw + 3 * i, pc);
        for (int k = 0; k < 3; ++k) d[k] = pc[k] - I->o[3 * i + k];
        double n = ri_norm(d);
        if (n > 0)
            for (int k = 0; k < 3; ++k) d[k] /= n;
        ri_cross(I->o + 3 * i, d, I->m + 3 * i);
    }
}

/* Build the gP3P-family instance of a class; returns 0 if the class does not apply. */
static int gp3p_instance(int cls, int central, ri_gp3p *I, double *tscale)
{
    *I = central ? Gc : G;
    *tscale = 1.0;
    switch (cls) {
    case C_NULL: return 1;
    case C_NAN: I->pw[4] = NAN; return 1;
    case C_INF: I->d[2] = INFINITY; I->m[2] = INFINITY; return 1;
    case C_COINC: memcpy(I->pw + 3, I->pw, 3 * sizeof(double)); rays_through(I); return 1;
    case C_COLLIN:
        for (int k = 0; k < 3; ++k) I->pw[6 + k] = 0.25 * I->pw[k] + 0.75 * I->pw[3 + k];
        rays_through(I);
        return 1;
    case C_ZERO: memset(I->d + 3, 0, 3 * sizeof(double)); memset(I->m + 3, 0, 3 * sizeof(double)); return 1;
    case C_PARALLEL: { /* ray 1 gets the direction of ray 0 and an origin that keeps it through its point */
        double pc[3];
        ri_apply(I->R, I->t, I->pw + 3, pc);
        memcpy(I->d + 3, I->d, 3 * sizeof(double));
        for (int k = 0; k < 3; ++k) I->o[3 + k] = pc[k] - 2.0 * I->d[k];
        ri_cross(I->o + 3, I->d + 3, I->m + 3);
        return 1;
    }
    case C_ONE_ORIGIN: /* central data through a common origin c != 0, given as non-central rays */
        if (central) return 0;
        for (int i = 0; i < 3; ++i)
            for (int k = 0; k < 3; ++k) I->o[3 * i + k] = 0.4 * (k + 1);
        rays_through(I);
        return 1;
    case C_PLANE_ORIGIN: { /* p3 = a p1 + b p2 (the plane of the points contains the world origin) */
        for (int k = 0; k < 3; ++k) I->pw[6 + k] = 0.6 * I->pw[k] + 0.5 * I->pw[3 + k];
        rays_through(I);
        return 1;
    }
    case C_HUGE:
    case C_TINY: {
        double s = scale_of(cls);
        for (int i = 0; i < 9; ++i) { I->pw[i] *= s; I->o[i] *= s; I->m[i] *= s; }
        for (int k = 0; k < 3; ++k) I->t[k] *= s;
        *tscale = s;
        return 1;
    }
    case C_BADOPT: return 1;
    default: return 0;
    }
}

static int verify_gp3p(const ri_gp3p *I, const cpose_pose *P, int r, double tscale)
{
    if (r <= 0) return r == 0 ? 0 : -1;
    return ri_find_pose(P, r, I->R, I->t, 1e-6, 1e-6, tscale * (1 + ri_norm(I->t) / tscale)) >= 0;
}

static void row_gp3p(int e, int cls, cell *c)
{
    ri_gp3p I;
    double ts;
    if (!gp3p_instance(cls, e == E_P3P, &I, &ts)) { c->status = NA; return; }
    cpose_pose P[8];
    int r;
    if (cls == C_NULL) { /* every pointer argument in turn: all must be INVALID_ARG */
        int rs[5];
        if (e == E_GP3P) {
            rs[0] = cpose_gp3p(NULL, I.d, I.m, P); rs[1] = cpose_gp3p(I.pw, NULL, I.m, P);
            rs[2] = cpose_gp3p(I.pw, I.d, NULL, P); rs[3] = cpose_gp3p(I.pw, I.d, I.m, NULL);
            r = rs[0]; for (int i = 1; i < 4; ++i) if (rs[i] != r) r = rs[i];
        } else if (e == E_GP3P_RAYS) {
            rs[0] = cpose_gp3p_rays(NULL, I.o, I.d, 0, P); rs[1] = cpose_gp3p_rays(I.pw, NULL, I.d, 0, P);
            rs[2] = cpose_gp3p_rays(I.pw, I.o, NULL, 0, P); rs[3] = cpose_gp3p_rays(I.pw, I.o, I.d, 0, NULL);
            r = rs[0]; for (int i = 1; i < 4; ++i) if (rs[i] != r) r = rs[i];
        } else if (e == E_P3P) {
            rs[0] = cpose_p3p(NULL, I.d, P); rs[1] = cpose_p3p(I.pw, NULL, P); rs[2] = cpose_p3p(I.pw, I.d, NULL);
            r = rs[0]; for (int i = 1; i < 3; ++i) if (rs[i] != r) r = rs[i];
        } else {
            int counts[1];
            rs[0] = cpose_gp3p_batch(NULL, I.d, I.m, 1, P, counts); rs[1] = cpose_gp3p_batch(I.pw, I.d, I.m, 1, NULL, counts);
            rs[2] = cpose_gp3p_batch(I.pw, I.d, I.m, 1, P, NULL);
            r = rs[0]; for (int i = 1; i < 3; ++i) if (rs[i] != r) r = rs[i];
        }
        c->status = r;
        return;
    }
    if (e == E_GP3P) r = cpose_gp3p(I.pw, I.d, I.m, P);
    else if (e == E_GP3P_RAYS) {
        if (cls == C_BADOPT) { /* unknown bit, and both root finders at once */
            int r1 = cpose_gp3p_rays(I.pw, I.o, I.d, 64u, P);
            int r2 = cpose_gp3p_rays(I.pw, I.o, I.d, CPOSE_GP3P_PEP14 | CPOSE_GP3P_OCTIC, P);
            c->status = r1 == r2 ? r1 : (r1 == CPOSE_ERR_INVALID_ARG ? r2 : r1);
            return;
        }
        r = cpose_gp3p_rays(I.pw, I.o, I.d, 0, P);
    } else if (e == E_P3P) r = cpose_p3p(I.pw, I.d, P);
    else {
        int counts[1];
        int rb = cpose_gp3p_batch(I.pw, I.d, I.m, 1, P, counts);
        r = rb < 0 ? rb : counts[0];
    }
    c->status = r;
    if (r >= 0) c->verified = verify_gp3p(&I, P, r, ts);
}

static void row_batch_few(cell *c)
{
    int counts[1] = {12345};
    cpose_pose P[8];
    c->status = cpose_gp3p_batch(G.pw, G.d, G.m, 0, P, counts);
    c->verified = c->status == 0 && counts[0] == 12345 ? -1 : 0;
}

/* ---- homography ----------------------------------------------------------------------------- */
static double prop_res(const double *A, const double *B, int n) /* min_mu |A - mu B| / |A| */
{
    double ab = 0, bb = 0, aa = 0;
    for (int i = 0; i < n; ++i) { ab += A[i] * B[i]; bb += B[i] * B[i]; aa += A[i] * A[i]; }
    if (bb == 0 || aa == 0) return 1;
    double mu = ab / bb, r = 0;
    for (int i = 0; i < n; ++i) r += (A[i] - mu * B[i]) * (A[i] - mu * B[i]);
    return sqrt(r / aa);
}

static void row_dlt(int cls, cell *c)
{
    static double x1[3 * RI_H_MAX], x2[3 * RI_H_MAX];
    size_t n = Hom.np;
    memcpy(x1, Hom.x1, sizeof x1);
    memcpy(x2, Hom.x2, sizeof x2);
    double H[9], Href[9];
    const double *want = Hom.H;
    switch (cls) {
    case C_NULL: {
        int a = cpose_homography_dlt(NULL, x2, n, H), b = cpose_homography_dlt(x1, NULL, n, H), d = cpose_homography_dlt(x1, x2, n, NULL);
        c->status = (a == b && b == d) ? a : (a != CPOSE_ERR_INVALID_ARG ? a : (b != CPOSE_ERR_INVALID_ARG ? b : d));
        return;
    }
    case C_FEW: n = 3; break;
    case C_NAN: x1[7] = NAN; break;
    case C_INF: x2[30] = -INFINITY; break;
    case C_COINC: for (size_t i = 1; i < n; ++i) { memcpy(x1 + 3 * i, x1, 24); memcpy(x2 + 3 * i, x2, 24); } break;
    case C_COLLIN: /* all points on a line in view 1 (and so in view 2) */
        for (size_t i = 0; i < n; ++i) {
            double u = -0.5 + (double)i / (double)n, x[3] = {u, 0.3 * u + 0.1, 1.0}, y[3];
            for (int r = 0; r < 3; ++r) y[r] = Hom.H[3 * r] * x[0] + Hom.H[3 * r + 1] * x[1] + Hom.H[3 * r + 2] * x[2];
            memcpy(x1 + 3 * i, x, sizeof x);
            for (int k = 0; k < 3; ++k) x2[3 * i + k] = y[k] / y[2];
        }
        break;
    case C_ZERO: memset(x1 + 6, 0, 24); break;
    case C_PURE_ROT: /* x2 ~ R x1: H = R (valid: a rotation-only homography) */
        for (size_t i = 0; i < n; ++i) {
            double y[3];
            for (int r = 0; r < 3; ++r) y[r] = Hom.R[3 * r] * x1[3 * i] + Hom.R[3 * r + 1] * x1[3 * i + 1] + Hom.R[3 * r + 2] * x1[3 * i + 2];
            for (int k = 0; k < 3; ++k) x2[3 * i + k] = y[k] / y[2];
        }
        want = Hom.R;
        break;
    case C_DET0: /* view-2 points all on one line: the plane passes through camera 2 (rank-2 H) */
        for (size_t i = 0; i < n; ++i) { x2[3 * i + 1] = 0.2 * x2[3 * i] - 0.1; x2[3 * i + 2] = 1; }
        break;
    case C_HUGE:
    case C_TINY: /* homogeneous scaling of every point: nothing may change */
        for (size_t i = 0; i < 3 * n; ++i) { x1[i] *= scale_of(cls); x2[i] *= scale_of(cls); }
        if (cpose_homography_dlt(Hom.x1, Hom.x2, n, Href) != 0) { c->status = NA; return; }
        want = Href;
        break;
    default: c->status = NA; return;
    }
    c->status = cpose_homography_dlt(x1, x2, n, H);
    if (c->status >= 0) c->verified = prop_res(H, want, 9) <= 1e-8;
}

static int motions_recompose(const double H[9], const cpose_homography_motion *m, int r)
{
    for (int q = 0; q < r; ++q) {
        double M[9];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) M[3 * i + j] = m[q].R[3 * i + j] + m[q].t_over_d[i] * m[q].normal[j];
        if (!(prop_res(H, M, 9) <= 1e-9) || !cpose_mat3_is_rotation(m[q].R, 1e-9)) return 0;
    }
    return r > 0;
}

static void row_decompose(int cls, cell *c)
{
    double H[9];
    memcpy(H, Hom.H, sizeof H);
    cpose_homography_motion out[4], ref[4];
    switch (cls) {
    case C_NULL: {
        int a = cpose_homography_decompose(NULL, NULL, NULL, 0, out), b = cpose_homography_decompose(H, NULL, NULL, 0, NULL);
        int d = cpose_homography_decompose(H, Hom.x1, NULL, Hom.np, out);
        c->status = (a == b && b == d) ? a : (a != CPOSE_ERR_INVALID_ARG ? a : (b != CPOSE_ERR_INVALID_ARG ? b : d));
        return;
    }
    case C_FEW: c->status = cpose_homography_decompose(H, Hom.x1, Hom.x2, 0, out); return;
    case C_NAN: H[4] = NAN; break;
    case C_INF: H[0] = INFINITY; break;
    case C_ZERO: memset(H, 0, sizeof H); break;
    case C_PURE_ROT:
        memcpy(H, Hom.R, sizeof H);
        c->status = cpose_homography_decompose(H, NULL, NULL, 0, out);
        if (c->status >= 0) c->verified = c->status == 1 && out[0].pure_rotation && ri_maxdiff(out[0].R, Hom.R, 9) <= 1e-12;
        return;
    case C_DET0: { /* H = R (I - n n^T): t = -d R n puts camera 2 on the plane */
        double P[9];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) P[3 * i + j] = (i == j) - Hom.n[i] * Hom.n[j];
        cpose_mat3_mul(Hom.R, P, H);
        c->status = cpose_homography_decompose(H, NULL, NULL, 0, out);
        if (c->status >= 0) c->verified = motions_recompose(H, out, c->status);
        return;
    }
    case C_MIRROR: for (int i = 0; i < 9; ++i) H[i] = -Hom.R[i]; break;
    case C_HUGE:
    case C_TINY: {
        for (int i = 0; i < 9; ++i) H[i] *= scale_of(cls);
        int r0 = cpose_homography_decompose(Hom.H, NULL, NULL, 0, ref);
        c->status = cpose_homography_decompose(H, NULL, NULL, 0, out);
        if (c->status >= 0) {
            int same = c->status == r0;
            for (int q = 0; q < c->status && same; ++q)
                same = ri_maxdiff(out[q].R, ref[q].R, 9) <= 1e-12 && ri_maxdiff(out[q].t_over_d, ref[q].t_over_d, 3) <= 1e-12;
            c->verified = same;
        }
        return;
    }
    default: c->status = NA; return;
    }
    c->status = cpose_homography_decompose(H, NULL, NULL, 0, out);
    if (c->status >= 0) c->verified = motions_recompose(H, out, c->status);
}

static void row_known_plane(int cls, cell *c)
{
    double H[9], plane[4];
    memcpy(H, Hom.H, sizeof H);
    memcpy(plane, Hom.plane, sizeof plane);
    const double *R0 = Hom.R, *t0 = Hom.t;
    double tz[3] = {0, 0, 0}, tdet0[3];
    cpose_pose P;
    switch (cls) {
    case C_NULL: {
        int a = cpose_homography_decompose_known_plane(NULL, plane, &P), b = cpose_homography_decompose_known_plane(H, NULL, &P);
        int d = cpose_homography_decompose_known_plane(H, plane, NULL);
        c->status = (a == b && b == d) ? a : (a != CPOSE_ERR_INVALID_ARG ? a : (b != CPOSE_ERR_INVALID_ARG ? b : d));
        return;
    }
    case C_NAN: plane[1] = NAN; break;
    case C_INF: H[5] = INFINITY; break;
    case C_ZERO: plane[0] = plane[1] = plane[2] = 0; break;
    case C_PLANE_ORIGIN: plane[3] = 0; break;
    case C_PURE_ROT: memcpy(H, Hom.R, sizeof H); t0 = tz; break;
    case C_DET0: { /* camera 2 on the plane: t = -d R n, H = R (I - n n^T) (a valid pose) */
        double P2[9];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) P2[3 * i + j] = (i == j) - Hom.n[i] * Hom.n[j];
        cpose_mat3_mul(Hom.R, P2, H);
        double Rn[3];
        cpose_mat3_vec(Hom.R, Hom.n, Rn);
        for (int k = 0; k < 3; ++k) tdet0[k] = -Hom.d * Rn[k];
        t0 = tdet0;
        break;
    }
    case C_MIRROR: for (int i = 0; i < 9; ++i) H[i] = -H[i]; R0 = NULL; break;
    case C_HUGE:
    case C_TINY:
        for (int i = 0; i < 9; ++i) H[i] *= scale_of(cls);
        for (int i = 0; i < 4; ++i) plane[i] *= scale_of(cls) * (cls == C_HUGE ? 1e-140 : 1e140); /* plane x 1e10 / 1e-10 */
        break;
    default: c->status = NA; return;
    }
    c->status = cpose_homography_decompose_known_plane(H, plane, &P);
    if (c->status >= 0)
        c->verified = R0 ? (ri_maxdiff(P.R, R0, 9) <= 1e-9 && ri_maxdiff(P.t, t0, 3) <= 1e-9 * (1 + ri_norm(t0))) : -1;
}

/* ---- relative pose ---------------------------------------------------------------------------- */
static double Y1[3 * RI_REL_MAX], Y2[3 * RI_REL_MAX];

/* Data of a class into Y1/Y2; returns n, or 0 if the class does not apply. base: 20 or 7 points. */
static size_t rel_data(int cls, const ri_rel *B, int *is_scaled)
{
    size_t n = B->n;
    memcpy(Y1, B->x1, sizeof Y1);
    memcpy(Y2, B->x2, sizeof Y2);
    *is_scaled = 0;
    ri_rng g = {777};
    switch (cls) {
    case C_NULL: case C_FEW: case C_BADOPT: return n;
    case C_NAN: Y1[4] = NAN; return n;
    case C_INF: Y2[10] = INFINITY; return n;
    case C_COINC: for (size_t i = 1; i < n; ++i) { memcpy(Y1 + 3 * i, Y1, 24); memcpy(Y2 + 3 * i, Y2, 24); } return n;
    case C_COLLIN: { /* the 3D points on one line */
        for (size_t i = 0; i < n; ++i) {
            double u = (double)i / (double)n, X[3] = {-1 + 2 * u, 0.5 - u, 5 + 2 * u}, Y[3];
            ri_apply(B->R, B->t, X, Y);
            for (int k = 0; k < 3; ++k) { Y1[3 * i + k] = X[k] / X[2]; Y2[3 * i + k] = Y[k] / Y[2]; }
        }
        return n;
    }
    case C_ZERO: memset(Y1 + 9, 0, 24); return n < 8 ? n : 8; /* 8 correspondences, one of them zero */
    case C_PURE_ROT: {
        ri_rel P;
        ri_make_rel(&g, n, 0.0, 0, &P);
        if (n == RelPure.n) P = RelPure;
        memcpy(Y1, P.x1, sizeof Y1);
        memcpy(Y2, P.x2, sizeof Y2);
        return n;
    }
    case C_PLANAR: {
        ri_rel P;
        ri_make_rel(&g, n, 1.0, 1, &P);
        memcpy(Y1, P.x1, sizeof Y1);
        memcpy(Y2, P.x2, sizeof Y2);
        return n;
    }
    case C_HUGE:
    case C_TINY:
        for (size_t i = 0; i < 3 * n; ++i) { Y1[i] *= scale_of(cls); Y2[i] *= scale_of(cls); }
        *is_scaled = 1;
        return n;
    default: return 0;
    }
}

static int same_pose(const double R1[9], const double t1[3], const double R2[9], const double t2[3], double tol)
{
    return ri_maxdiff(R1, R2, 9) <= tol && ri_maxdiff(t1, t2, 3) <= tol;
}

static int same_E(const double E1[9], const double E2[9], double tol)
{
    double m[9];
    for (int i = 0; i < 9; ++i) m[i] = -E2[i];
    return ri_maxdiff(E1, E2, 9) <= tol || ri_maxdiff(E1, m, 9) <= tol;
}

static void row_rel(int e, int cls, cell *c)
{
    const ri_rel *B = (e == E_7PT || e == E_REL7) ? &Rel7 : &Rel;
    int scaled;
    size_t n = rel_data(cls, B, &scaled);
    if (n == 0) { c->status = NA; return; }
    const double *a = cls == C_NULL ? NULL : Y1;
    cpose_relpose_result res, ref;
    double E[9], Eref[9], E3[3][9], E3ref[3][9];
    cpose_pose P, Pref;
    int r = NA;
    switch (e) {
    case E_8PT:
        if (cls == C_FEW) n = 7;
        if (cls == C_NULL) {
            r = cpose_essential_8pt(NULL, Y2, n, E);
            if (r == CPOSE_ERR_INVALID_ARG) r = cpose_essential_8pt(Y1, NULL, n, E);
            if (r == CPOSE_ERR_INVALID_ARG) r = cpose_essential_8pt(Y1, Y2, n, NULL);
            break;
        }
        r = cpose_essential_8pt(Y1, Y2, n, E);
        if (r >= 0 && cls != C_NULL) {
            if (scaled) c->verified = cpose_essential_8pt(B->x1, B->x2, n, Eref) >= 0 && same_E(E, Eref, 1e-9);
            else c->verified = -1;
        }
        break;
    case E_7PT:
        if (cls == C_NULL) { r = cpose_essential_7pt(a, Y2, E3); if (r == CPOSE_ERR_INVALID_ARG) r = cpose_essential_7pt(Y1, Y2, NULL); break; }
        r = cpose_essential_7pt(Y1, Y2, E3);
        if (r >= 0) {
            if (scaled) {
                int r0 = cpose_essential_7pt(B->x1, B->x2, E3ref), same = r0 == r;
                for (int q = 0; q < r && same; ++q) same = same_E(E3[q], E3ref[q], 1e-8);
                c->verified = same;
            } else c->verified = -1;
        }
        break;
    case E_FROM_E: {
        double Ein[9];
        memcpy(Ein, B->E, sizeof Ein);
        if (cls == C_FEW) n = 0;
        if (cls == C_ZERO) { memset(Ein, 0, sizeof Ein); memcpy(Y1, B->x1, sizeof Y1); n = B->n; }
        if (cls == C_PURE_ROT) memcpy(Ein, RelPure.E, sizeof Ein); /* zero-parallax data, E = [t]x R of their R */
        if (cls == C_NAN || cls == C_INF) { /* non-finite data (E stays finite) */ }
        if (cls == C_DET0) { /* rank-1 E */
            memset(Ein, 0, sizeof Ein);
            Ein[0] = 1;
            memcpy(Y1, B->x1, sizeof Y1);
        }
        if (scaled) for (int i = 0; i < 9; ++i) Ein[i] *= scale_of(cls);
        if (cls == C_NULL) { r = cpose_relpose_from_essential(NULL, Y1, Y2, n, &P); if (r == CPOSE_ERR_INVALID_ARG) r = cpose_relpose_from_essential(Ein, NULL, Y2, n, &P); if (r == CPOSE_ERR_INVALID_ARG) r = cpose_relpose_from_essential(Ein, Y1, Y2, n, NULL); break; }
        r = cpose_relpose_from_essential(Ein, Y1, Y2, n, &P);
        if (r >= 0) {
            if (scaled) c->verified = cpose_relpose_from_essential(B->E, B->x1, B->x2, n, &Pref) == r && same_pose(P.R, P.t, Pref.R, Pref.t, 1e-9);
            else c->verified = -1;
        }
        break;
    }
    case E_EMMG: {
        cpose_relpose_options opt = {0, 0.0, 0u};
        if (cls == C_FEW) n = 6;
        if (cls == C_BADOPT) opt.flags = 1u;
        if (cls == C_NULL) { r = cpose_relpose_emmg(a, Y2, n, NULL, NULL, &res); if (r == CPOSE_ERR_INVALID_ARG) r = cpose_relpose_emmg(Y1, Y2, n, NULL, NULL, NULL); break; }
        r = cpose_relpose_emmg(Y1, Y2, n, NULL, &opt, &res);
        if (r >= 0) {
            if (scaled) c->verified = cpose_relpose_emmg(B->x1, B->x2, n, NULL, NULL, &ref) == r && same_pose(res.R, res.t, ref.R, ref.t, 1e-8);
            else c->verified = same_pose(res.R, res.t, B->R, B->t, 1e-6);
        }
        break;
    }
    case E_REL7: {
        int rule = cls == C_BADOPT ? 7 : CPOSE_RELPOSE_7PT_SINGULAR_VALUES;
        if (cls == C_NULL) { r = cpose_relpose_7pt(a, Y2, 0, &res); if (r == CPOSE_ERR_INVALID_ARG) r = cpose_relpose_7pt(Y1, Y2, 0, NULL); break; }
        r = cpose_relpose_7pt(Y1, Y2, rule, &res);
        if (r >= 0) {
            if (scaled) c->verified = cpose_relpose_7pt(B->x1, B->x2, rule, &ref) == r && same_pose(res.R, res.t, ref.R, ref.t, 1e-8);
            else c->verified = -1;
        }
        break;
    }
    case E_LIN:
        if (cls == C_FEW) n = 6;
        if (cls == C_NULL) { r = cpose_relpose_lin(a, Y2, n, &res); if (r == CPOSE_ERR_INVALID_ARG) r = cpose_relpose_lin(Y1, Y2, n, NULL); break; }
        r = cpose_relpose_lin(Y1, Y2, n, &res);
        if (r >= 0) {
            if (scaled) c->verified = cpose_relpose_lin(B->x1, B->x2, n, &ref) == r && same_pose(res.R, res.t, ref.R, ref.t, 1e-8);
            else c->verified = same_pose(res.R, res.t, B->R, B->t, 1e-6);
        }
        break;
    case E_ALG: {
        double eta = -1, eta0 = -1;
        if (cls == C_FEW) { r = cpose_relpose_algebraic_error(Y1, Y2, 0, B->E, &eta); c->verified = r >= 0 ? (eta == 0) : -1; break; }
        if (cls == C_NULL) { r = cpose_relpose_algebraic_error(a, Y2, n, B->E, &eta); if (r == CPOSE_ERR_INVALID_ARG) r = cpose_relpose_algebraic_error(Y1, Y2, n, NULL, &eta); if (r == CPOSE_ERR_INVALID_ARG) r = cpose_relpose_algebraic_error(Y1, Y2, n, B->E, NULL); break; }
        r = cpose_relpose_algebraic_error(Y1, Y2, n, B->E, &eta);
        if (r >= 0 && scaled) { /* eta scales by s^4: compare against the unscaled value */
            double Et[9];
            for (int i = 0; i < 9; ++i) Et[i] = B->E[i] + 1e-3; /* a non-zero eta */
            cpose_relpose_algebraic_error(Y1, Y2, n, Et, &eta);
            cpose_relpose_algebraic_error(B->x1, B->x2, n, Et, &eta0);
            double s4 = scale_of(cls) * scale_of(cls);
            /* s4 = s^2: eta scales by s^4. Below the normal range the correctly rounded value is ~0. */
            if (eta0 * s4 * s4 < 1e-290) c->verified = eta < 1e-280;
            else c->verified = isfinite(eta) && fabs(eta / s4 / s4 - eta0) <= 1e-12 * eta0;
        } else if (r >= 0) c->verified = -1;
        break;
    }
    default: { /* SDP */
        cpose_sdp_options opt = {0, 0, 0, 0};
        cpose_sdp_report rep;
        if (cls == C_FEW) n = 6;
        if (cls == C_NULL) { r = cpose_relpose_sdp(a, Y2, n, NULL, &res, &rep); if (r == CPOSE_ERR_INVALID_ARG) r = cpose_relpose_sdp(Y1, Y2, n, NULL, NULL, &rep); break; }
        if (cls == C_BADOPT) { /* gap_tol NaN: INVALID_ARG; use_lapacke: NOT_SUPPORTED in the core */
            opt.gap_tol = NAN;
            int r1 = cpose_relpose_sdp(Y1, Y2, n, &opt, &res, &rep);
            opt.gap_tol = 0;
            opt.use_lapacke = 1;
            int r2 = cpose_relpose_sdp(Y1, Y2, n, &opt, &res, &rep);
            r = (r2 == CPOSE_ERR_NOT_SUPPORTED || r2 == CPOSE_OK) ? r1 : r2;
            break;
        }
        r = cpose_relpose_sdp(Y1, Y2, n, NULL, &res, &rep);
        if (r >= 0) {
            if (scaled) c->verified = cpose_relpose_sdp(B->x1, B->x2, n, NULL, &ref, NULL) == r && same_pose(res.R, res.t, ref.R, ref.t, 1e-8);
            else if (cls == C_PLANAR) c->verified = -1;
            else c->verified = same_pose(res.R, res.t, B->R, B->t, 1e-6);
        }
        break;
    }
    }
    c->status = r;
}

static void row_normalize(int cls, cell *c)
{
    double K[9] = {520, 0.5, 320, 0, 515, 240, 0, 0, 1}, p[8] = {10, 20, 300, 200, 640, 480, 0, 0}, x[12], xr[12];
    size_t n = 4;
    switch (cls) {
    case C_NULL: {
        int a = cpose_normalize_points(NULL, p, n, x), b = cpose_normalize_points(K, NULL, n, x), d = cpose_normalize_points(K, p, n, NULL);
        c->status = (a == b && b == d) ? a : (a != CPOSE_ERR_INVALID_ARG ? a : (b != CPOSE_ERR_INVALID_ARG ? b : d));
        return;
    }
    case C_FEW: c->status = cpose_normalize_points(K, p, 0, x); c->verified = -1; return;
    case C_NAN: p[3] = NAN; break;
    case C_INF: K[2] = INFINITY; break;
    case C_ZERO: memset(K, 0, sizeof K); break;
    case C_DET0: K[4] = 0; K[5] = 0; break; /* rank 2 */
    case C_HUGE:
    case C_TINY: {
        double s = scale_of(cls);
        for (int i = 0; i < 6; ++i) K[i] *= s;
        for (int i = 0; i < 8; ++i) p[i] *= s;
        double K0[9] = {520, 0.5, 320, 0, 515, 240, 0, 0, 1}, p0[8] = {10, 20, 300, 200, 640, 480, 0, 0};
        c->status = cpose_normalize_points(K, p, n, x);
        if (c->status >= 0) c->verified = cpose_normalize_points(K0, p0, n, xr) >= 0 && ri_maxdiff(x, xr, 12) <= 1e-12;
        return;
    }
    default: c->status = NA; return;
    }
    c->status = cpose_normalize_points(K, p, n, x);
    c->verified = -1;
}

/* ---- linear algebra kernels --------------------------------------------------------------------- */
static void row_linalg(int e, int cls, cell *c)
{
    ri_rng g = {99};
    double A[64], A0[64], w[8], w0[8], V[64], V0[64], s[8], s0[8], B[64];
    int piv[8];
    double R0[9];
    ri_rotation(&g, R0);
    for (int i = 0; i < 64; ++i) A0[i] = ri_normal(&g);
    for (int i = 0; i < 3; ++i) /* a symmetric 3x3 version in A0[0..8] for the symmetric kernels */
        for (int j = 0; j < i; ++j) A0[3 * j + i] = A0[3 * i + j];
    memcpy(A, A0, sizeof A);
    double sc = 1.0;
    switch (cls) {
    case C_NULL: break;
    case C_FEW: break;
    case C_NAN: A[4] = NAN; break;
    case C_INF: A[0] = -INFINITY; break;
    case C_COINC: case C_COLLIN: /* point sets for Kabsch */ break;
    case C_ZERO: memset(A, 0, sizeof A); break;
    case C_DET0: /* rank 2: row 2 = row 0 + row 1 (symmetric kernels: a symmetric rank-2 matrix) */
        for (int k = 0; k < 3; ++k) A[6 + k] = A[k] + A[3 + k];
        if (e == E_SYM3 || e == E_SYMEIG) {
            double u[3] = {1, 2, 3}, v[3] = {-1, 0.5, 2};
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) A[3 * i + j] = u[i] * u[j] + v[i] * v[j];
        }
        if (e == E_NEAREST) { /* rank 2 with a well-defined polar factor: R0 diag(1, 2, 0) */
            double D[9] = {1, 0, 0, 0, 2, 0, 0, 0, 0};
            cpose_mat3_mul(R0, D, A);
        }
        break;
    case C_HUGE: case C_TINY:
        sc = scale_of(cls);
        for (int i = 0; i < 64; ++i) A[i] *= sc;
        break;
    default: c->status = NA; return;
    }
    const int scaled = cls == C_HUGE || cls == C_TINY;
    int r = NA, r0;
    c->verified = -1;
    switch (e) {
    case E_INV:
        if (cls == C_NULL) { r = cpose_mat3_inv(NULL, B); if (r == CPOSE_ERR_INVALID_ARG) r = cpose_mat3_inv(A, NULL); break; }
        r = cpose_mat3_inv(A, B);
        if (r >= 0 && scaled) {
            r0 = cpose_mat3_inv(A0, V0);
            for (int i = 0; i < 9; ++i) B[i] *= sc;
            c->verified = r0 >= 0 && ri_maxdiff(B, V0, 9) <= 1e-12 * (1 + fabs(V0[0]) + fabs(V0[4]));
        }
        break;
    case E_NEAREST:
        if (cls == C_NULL) { r = cpose_mat3_nearest_rotation(NULL, B); if (r == CPOSE_ERR_INVALID_ARG) r = cpose_mat3_nearest_rotation(A, NULL); break; }
        r = cpose_mat3_nearest_rotation(A, B);
        if (r >= 0 && cls == C_DET0) c->verified = ri_maxdiff(B, R0, 9) <= 1e-12;
        if (r >= 0 && scaled) c->verified = cpose_mat3_nearest_rotation(A0, V0) >= 0 && ri_maxdiff(B, V0, 9) <= 1e-13;
        break;
    case E_KABSCH: {
        double P[30], Q[30], t[3], R[9], Rr[9], tr[3];
        size_t np = 10;
        for (int i = 0; i < 30; ++i) P[i] = A0[i];
        if (cls == C_NAN) P[5] = NAN;
        if (cls == C_INF) P[7] = INFINITY;
        if (cls == C_COINC) for (int i = 1; i < 10; ++i) memcpy(P + 3 * i, P, 24);
        if (cls == C_COLLIN) for (int i = 0; i < 10; ++i) for (int k = 0; k < 3; ++k) P[3 * i + k] = (double)i * (k + 1) - 4;
        if (cls == C_FEW) np = 2;
        if (scaled) for (int i = 0; i < 30; ++i) P[i] *= sc;
        double tt[3] = {0.5 * sc, -1 * sc, 2 * sc};
        for (int i = 0; i < 10; ++i) ri_apply(R0, tt, P + 3 * i, Q + 3 * i);
        if (cls == C_NULL) { r = cpose_kabsch(NULL, Q, np, R, t); if (r == CPOSE_ERR_INVALID_ARG) r = cpose_kabsch(P, Q, np, NULL, t); break; }
        r = cpose_kabsch(P, Q, np, R, t);
        if (r >= 0 && scaled) {
            double P0[30], Q0[30], t1[3] = {0.5, -1, 2};
            for (int i = 0; i < 30; ++i) P0[i] = A0[i];
            for (int i = 0; i < 10; ++i) ri_apply(R0, t1, P0 + 3 * i, Q0 + 3 * i);
            c->verified = cpose_kabsch(P0, Q0, np, Rr, tr) >= 0 && ri_maxdiff(R, Rr, 9) <= 1e-12 && ri_maxdiff(R, R0, 9) <= 1e-12;
        }
        break;
    }
    case E_SYM3:
        if (cls == C_NULL) { r = cpose_sym3_eig(NULL, w, V); if (r == CPOSE_ERR_INVALID_ARG) r = cpose_sym3_eig(A, NULL, V); break; }
        r = cpose_sym3_eig(A, w, V);
        if (r >= 0 && cls == C_ZERO) c->verified = w[0] == 0 && w[1] == 0 && w[2] == 0;
        if (r >= 0 && cls == C_DET0) c->verified = fabs(w[0]) <= 1e-14 * fabs(w[2]) && w[1] > 0;
        if (r >= 0 && scaled) {
            cpose_sym3_eig(A0, w0, V0);
            c->verified = fabs(w[0] / sc - w0[0]) <= 1e-13 * fabs(w0[2]) && fabs(w[2] / sc - w0[2]) <= 1e-13 * fabs(w0[2]);
        }
        break;
    case E_SVD: case E_NULL: {
        int m = 5, nn = 4;
        if (cls == C_FEW) m = 0;
        if (cls == C_DET0) for (int i = 0; i < 5; ++i) A[4 * i + 3] = A[4 * i] + A[4 * i + 1];
        if (e == E_SVD) {
            if (cls == C_NULL) { r = cpose_svd_jacobi(NULL, m, nn, s, V); if (r == CPOSE_ERR_INVALID_ARG) r = cpose_svd_jacobi(A, m, nn, NULL, V); break; }
            r = cpose_svd_jacobi(A, m, nn, s, V);
            if (r >= 0 && cls == C_ZERO) c->verified = s[0] == 0;
            if (r >= 0 && cls == C_DET0) c->verified = s[3] <= 1e-14 * s[0];
            if (r >= 0 && scaled) c->verified = cpose_svd_jacobi(A0, m, nn, s0, NULL) >= 0 && fabs(s[0] / sc - s0[0]) <= 1e-13 * s0[0] && fabs(s[3] / sc - s0[3]) <= 1e-13 * s0[0];
        } else {
            int k = cls == C_FEW ? 0 : 1;
            if (cls == C_FEW) m = 5;
            if (cls == C_NULL) { r = cpose_nullspace(NULL, m, nn, k, B, s); if (r == CPOSE_ERR_INVALID_ARG) r = cpose_nullspace(A, m, nn, k, NULL, s); break; }
            r = cpose_nullspace(A, m, nn, k, B, s);
            if (r >= 0 && cls == C_ZERO) c->verified = 1;
            if (r >= 0 && cls == C_DET0) { /* null vector ~ (1, 1, 0, -1) / sqrt 3 */
                double v = fabs(B[0] - B[1]) + fabs(B[2]) + fabs(fabs(B[0]) - fabs(B[3]));
                c->verified = v <= 1e-12;
            }
            if (r >= 0 && scaled) c->verified = cpose_nullspace(A0, m, nn, 1, V0, NULL) >= 0 && (ri_maxdiff(B, V0, 4) <= 1e-12 || fabs(B[0] + V0[0]) + fabs(B[1] + V0[1]) <= 1e-12);
        }
        break;
    }
    case E_LUF: case E_LUS: {
        int nn = cls == C_FEW ? 0 : 4;
        double LU[16], rc;
        memcpy(LU, A, sizeof LU);
        if (cls == C_DET0) for (int k = 0; k < 4; ++k) LU[12 + k] = LU[k] + LU[4 + k];
        if (e == E_LUF) {
            if (cls == C_NULL) { r = cpose_lu_factor(NULL, 4, piv, &rc); if (r == CPOSE_ERR_INVALID_ARG) r = cpose_lu_factor(LU, 4, NULL, &rc); break; }
            r = cpose_lu_factor(LU, nn, piv, &rc);
            if (r >= 0 && scaled) {
                double L0[16], rc0;
                int p0[4];
                memcpy(L0, A0, sizeof L0);
                c->verified = cpose_lu_factor(L0, 4, p0, &rc0) >= 0 && fabs(rc - rc0) <= 1e-12 * rc0;
            }
        } else {
            double L0[16];
            memcpy(L0, A0, sizeof L0);
            cpose_lu_factor(L0, 4, piv, NULL);
            double b[4] = {1, 2, 3, 4};
            if (cls == C_NAN) b[2] = NAN;
            if (cls == C_INF) b[0] = INFINITY;
            if (scaled) for (int k = 0; k < 4; ++k) b[k] *= sc;
            if (cls == C_NULL) { r = cpose_lu_solve(NULL, 4, piv, b, 1); if (r == CPOSE_ERR_INVALID_ARG) r = cpose_lu_solve(L0, 4, NULL, b, 1); if (r == CPOSE_ERR_INVALID_ARG) r = cpose_lu_solve(L0, 4, piv, NULL, 1); break; }
            r = cpose_lu_solve(L0, nn, piv, b, 1);
            if (r >= 0 && scaled) {
                double b0[4] = {1, 2, 3, 4};
                cpose_lu_solve(L0, 4, piv, b0, 1);
                c->verified = fabs(b[0] / sc - b0[0]) <= 1e-12 * (fabs(b0[0]) + 1);
            }
        }
        break;
    }
    case E_EIG: case E_SYMEIG: {
        double wi[8];
        int nn = cls == C_FEW ? 0 : 4;
        if (cls == C_DET0) for (int k = 0; k < 4; ++k) { A[12 + k] = A[k] + A[4 + k]; A[4 * k + 3] = A[4 * k] + A[4 * k + 1]; }
        if (cls == C_DET0 && e == E_SYMEIG) { /* symmetric rank 3: u u^T + v v^T + w w^T */
            const double u[4] = {1, 2, 0, -1}, v[4] = {0.5, -1, 2, 1}, x[4] = {-1, 0.3, 1, 2};
            for (int i = 0; i < 4; ++i)
                for (int j = 0; j < 4; ++j) A[4 * i + j] = u[i] * u[j] + v[i] * v[j] + x[i] * x[j];
        }
        if (e == E_EIG) {
            if (cls == C_NULL) { r = cpose_eig(NULL, 4, w, wi, V); if (r == CPOSE_ERR_INVALID_ARG) r = cpose_eig(A, 4, NULL, wi, V); break; }
            r = cpose_eig(A, nn, w, wi, V);
        } else {
            if (cls == C_NULL) { r = cpose_sym_eig(NULL, 4, w, V); if (r == CPOSE_ERR_INVALID_ARG) r = cpose_sym_eig(A, 4, NULL, V); break; }
            r = cpose_sym_eig(A, nn, w, V);
        }
        if (r >= 0 && cls == C_ZERO) c->verified = w[0] == 0 && w[3] == 0;
        if (r >= 0 && cls == C_DET0) { /* one eigenvalue ~ 0 (relative) */
            double mx = 0, mn = 1e300;
            for (int k = 0; k < 4; ++k) {
                double a2 = e == E_EIG ? hypot(w[k], wi[k]) : fabs(w[k]);
                if (a2 > mx) mx = a2;
                if (a2 < mn) mn = a2;
            }
            c->verified = mn <= 1e-12 * mx;
        }
        if (r >= 0 && scaled) {
            double wi0[8];
            int rr = e == E_EIG ? cpose_eig(A0, 4, w0, wi0, NULL) : cpose_sym_eig(A0, 4, w0, NULL);
            double mx = 0;
            for (int k = 0; k < 4; ++k) mx = fmax(mx, fabs(w0[k]));
            c->verified = rr >= 0;
            for (int k = 0; k < 4; ++k) c->verified &= fabs(w[k] / sc - w0[k]) <= 1e-12 * mx;
        }
        break;
    }
    default: break;
    }
    c->status = r;
}

/* ---- table ---------------------------------------------------------------------------------- */
static const char *short_status(int s)
{
    switch (s) {
    case CPOSE_ERR_INVALID_ARG: return "INVALID_ARG";
    case CPOSE_ERR_NONFINITE: return "NONFINITE";
    case CPOSE_ERR_DEGENERATE: return "DEGENERATE";
    case CPOSE_ERR_NO_CONVERGENCE: return "NO_CONVERGENCE";
    case CPOSE_ERR_BUFFER_TOO_SMALL: return "BUFFER_TOO_SMALL";
    case CPOSE_ERR_TOO_FEW_POINTS: return "TOO_FEW_POINTS";
    case CPOSE_ERR_NO_SOLUTION: return "NO_SOLUTION";
    case CPOSE_ERR_SINGULAR: return "SINGULAR";
    case CPOSE_ERR_NOT_SUPPORTED: return "NOT_SUPPORTED";
    default: return "?";
    }
}

static char code_of(int s)
{
    switch (s) {
    case CPOSE_ERR_INVALID_ARG: return 'I';
    case CPOSE_ERR_NONFINITE: return 'N';
    case CPOSE_ERR_DEGENERATE: return 'D';
    case CPOSE_ERR_TOO_FEW_POINTS: return 'T';
    case CPOSE_ERR_SINGULAR: return 'S';
    case CPOSE_ERR_NO_SOLUTION: return 'U';
    case CPOSE_ERR_NOT_SUPPORTED: return 'P';
    case CPOSE_ERR_NO_CONVERGENCE: return 'C';
    default: return '?';
    }
}

/* 1: documented outcome; 2: accepted but not what the header documents (lower-case code); 0: violation */
static int cell_ok(const char *exp, const cell *c)
{
    if (c->status >= 0) {
        if (strchr(exp, 'o')) return 1;
        if (strchr(exp, 'K') && c->verified == 1) return 1;
        if (strchr(exp, 'k') && c->verified == 1) return 2;
        return 0;
    }
    char code = code_of(c->status);
    if (strchr(exp, code)) return 1;
    if (strchr(exp, code - 'A' + 'a')) return 2;
    return 0;
}

static void format_cell(const char *exp, const cell *c, char *buf, size_t len)
{
    if (!c->run) { snprintf(buf, len, "—"); return; }
    char s[48];
    if (c->status >= 0) snprintf(s, sizeof s, "ok(%d)%s", c->status, c->verified == 1 ? " ✓" : (c->verified == 0 ? " ✗ wrong" : ""));
    else snprintf(s, sizeof s, "%s", short_status(c->status));
    int ok = cell_ok(exp, c);
    if (ok == 1) snprintf(buf, len, "%s", s);
    else if (ok == 2) snprintf(buf, len, "%s (undoc.)", s);
    else snprintf(buf, len, "**%s (!)**", s);
}

static void print_table(FILE *f)
{
    fprintf(f, "| entry point |");
    for (int k = 0; k < NCLASS; ++k) fprintf(f, " %s |", class_names[k]);
    fprintf(f, "\n|---|");
    for (int k = 0; k < NCLASS; ++k) fprintf(f, "---|");
    fprintf(f, "\n");
    for (int e = 0; e < NENTRY; ++e) {
        fprintf(f, "| `%s` |", entry_names[e]);
        for (int k = 0; k < NCLASS; ++k) {
            char buf[96];
            format_cell(expect[e][k], &table[e][k], buf, sizeof buf);
            fprintf(f, " %s |", buf);
        }
        fprintf(f, "\n");
    }
    fprintf(f, "\n`ok(n) ✓`: success, n solutions, the correct answer verified (ground truth, or the unscaled call for "
               "the scaled classes); `—`: class not applicable; (undoc.): an error status, or a correct answer, where the header "
               "documents another status; **(!)**: a contract violation (wrong or non-finite success, or an undocumented "
               "status).\n");
}

START_TEST(test_bad_input_table)
{
    make_all();
    for (int e = 0; e < NENTRY; ++e)
        for (int k = 0; k < NCLASS; ++k) {
            cell *c = &table[e][k];
            c->status = NA;
            c->verified = -1;
            if (strcmp(expect[e][k], "-") == 0) continue;
            switch (e) {
            case E_GP3P: case E_GP3P_RAYS: case E_P3P: case E_GP3P_BATCH:
                if (e == E_GP3P_BATCH && k == C_FEW) row_batch_few(c);
                else row_gp3p(e, k, c);
                break;
            case E_H_DLT: row_dlt(k, c); break;
            case E_H_DEC: row_decompose(k, c); break;
            case E_H_KNOWN: row_known_plane(k, c); break;
            case E_NORMALIZE: row_normalize(k, c); break;
            case E_8PT: case E_7PT: case E_FROM_E: case E_EMMG: case E_REL7: case E_LIN: case E_ALG: case E_SDP:
                row_rel(e, k, c);
                break;
            default: row_linalg(e, k, c); break;
            }
            c->run = c->status != NA;
        }
    int bad = 0;
    for (int e = 0; e < NENTRY; ++e)
        for (int k = 0; k < NCLASS; ++k) {
            const cell *c = &table[e][k];
            if (!c->run) continue;
            if (!cell_ok(expect[e][k], c)) {
                char buf[96];
                format_cell(expect[e][k], c, buf, sizeof buf);
                printf("VIOLATION %s / %s: got %s, expected one of \"%s\"\n", entry_names[e], class_names[k], buf, expect[e][k]);
                ++bad;
            }
        }
    print_table(stdout);
    const char *path = getenv("CPOSE_BAD_INPUT_TABLE");
    if (path && *path) {
        FILE *f = fopen(path, "w");
        if (f) {
            fprintf(f, "<!-- produced by tests/c/test_bad_input.c: CPOSE_BAD_INPUT_TABLE=<this file> build/tests/test_bad_input -->\n");
            print_table(f);
            fclose(f);
        }
    }
    printf("%d violation(s) of the bad-input contract\n", bad);
    fflush(stdout);
    ck_assert_int_eq(bad, 0);
    /* The README links the committed table: under ctest (CPOSE_SOURCE_DIR set) it must be this
     * output, so a change of a status cannot leave it stale. */
    const char *srcdir = getenv("CPOSE_SOURCE_DIR");
    if (srcdir && *srcdir) {
        char fname[4096];
        snprintf(fname, sizeof fname, "%s/tools/bench/bad_input_table.md", srcdir);
        FILE *committed = fopen(fname, "rb"), *now = tmpfile();
        ck_assert_msg(committed != NULL, "cannot read %s", fname);
        ck_assert(now != NULL);
        fprintf(now, "<!-- produced by tests/c/test_bad_input.c: CPOSE_BAD_INPUT_TABLE=<this file> build/tests/test_bad_input -->\n");
        print_table(now);
        rewind(now);
        long line = 1;
        int a, b, same = 1;
        do {
            a = fgetc(committed), b = fgetc(now);
            if (a != b) { same = 0; break; }
            if (a == '\n') ++line;
        } while (a != EOF);
        fclose(committed);
        fclose(now);
        ck_assert_msg(same, "%s is stale from line %ld: regenerate it with CPOSE_BAD_INPUT_TABLE=%s build/tests/test_bad_input",
                      fname, line, fname);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("bad_input");
    TCase *tc = tcase_create("bad_input");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_bad_input_table);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
