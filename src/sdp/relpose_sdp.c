/* cpose_relpose_sdp: global minimum of eta over R in SO(3), |t| = 1 through Chesi's LMI (eq. 34)
 * with a rigorous lower bound.
 *
 * Pipeline (all O(1) in n after one streaming pass over the data):
 *   1. Rd (9 x 9 square root of the data matrix C), P = (Rd L)^T (Rd L).
 *   2. Local optimum: LIN (8-point; all 7-point solutions for n = 7) -> EMMG -> undamped Gauss-Newton
 *      polish to the rounding floor.
 *   3. Fast path: a dual point of eq. 34 at that optimum by alternating projections in its canonical
 *      frame (sdp_frame.c; only the eigenpairs below the margin, sdp_eig_low.c).
 *   4. Otherwise, from where it stopped, the second-order certificate: a barrier (interior-point)
 *      Newton method on the reduced dual (sdp_frame.c), which either certifies or proves that no dual
 *      point exists at this eta* (a local minimum, or a relaxation gap).
 *   5. Otherwise a deterministic multi-start local search over 60 rotations (binary icosahedral group),
 *      then the moment ADMM (sdp_admm.c, the primal of eq. 34) warm-started at the best point with
 *      extraction (sdp_extract.c); a better point is polished and certified by 3-4 again.
 * full_sdp = 1: the ADMM + extraction first, then the second-order certificate only, then the search.
 * Certificate: Z = P + Q(alpha) - s S with s = eta*, Q(alpha) = eta* Q rebuilt in the original frame
 * from the final multipliers (sdp_frame.c: Q = T^-T Q' T^-1), G = P / eta* - S + Q; on |r| = |t| = 1, y^T S y = 1 and |y| <= 1, so for every feasible (r, t)
 *   eta - s = y^T Z y + y^T (Q(alpha) - Q_exact) y >= min(0, lambda_min(Z)) - sum_c |res_c|,
 * res_c the (rounding-level, ~eps |Q|) class sums of Q(alpha) (each monomial is <= 1 in modulus
 * there). Hence s_cert = eta* (1 + min(0, lambda_min(G)) - sum_c |res_c|) bounds min eta from below,
 * G = P / eta* - S + Q(alpha) formed in floating point (its rounding, ~eps lambda_max(P) / eta* per
 * entry, is the one floating-point caveat left, as for any computed eigenvalue). */
#include <float.h>
#include <math.h>

#include <cpose/linalg.h>

#include "relpose/relpose_internal.h"
#include "sdp/sdp_internal.h"

enum { kPolishIt = 12, kFastIt = 60, kNewtonIt = 120, kAdmmIt = 400, kSearchIt = 40 };

typedef struct {
    double R[9], t[3], eta;
    int valid;
} cand;

typedef struct {
    double lower, gap, lmin, resid;
    int certified, iterations, second_order;
} certificate;

static double eta_of(const double Rd[81], const double R[9], const double t[3])
{
    double E[9];
    cpose__essential_from_pose(R, t, E);
    return cpose__relpose_cost_sqrt(Rd, E);
}

static void y_pair(const double R[9], const double t[3], double y1[30], double y2[30])
{
    double r[4], Rt[9], T[9];
    cpose__sdp_quat_from_rot(R, r);
    cpose__sdp_y(r, t, y1);
    /* twisted pair: rotation by pi about t, 2 t t^T - I (same E up to sign) */
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) T[3 * i + j] = 2.0 * t[i] * t[j] - (i == j ? 1.0 : 0.0);
    cpose_mat3_mul(T, R, Rt);
    cpose__sdp_quat_from_rot(Rt, r);
    cpose__sdp_y(r, t, y2);
}

static void consider(cand *best, const double Rd[81], double R[9], double t[3], int *iters)
{
    double eta;
    *iters += cpose__sdp_polish(Rd, R, t, kPolishIt, &eta);
    if (isfinite(eta) && (!best->valid || eta < best->eta)) {
        for (int i = 0; i < 9; ++i) best->R[i] = R[i];
        for (int i = 0; i < 3; ++i) best->t[i] = t[i];
        best->eta = eta;
        best->valid = 1;
    }
}

/* A pose (any of the four) of the essential matrix nearest to M. */
static int pose_of_essential(const double M[9], double R[9], double t[3])
{
    double U[9], V[9], s[3], UW[9];
    int st = cpose__essential_project(M, U, V, s, NULL);
    if (st < 0) return st;
    for (int i = 0; i < 3; ++i) {
        UW[3 * i] = U[3 * i + 1];
        UW[3 * i + 1] = -U[3 * i];
        UW[3 * i + 2] = U[3 * i + 2];
    }
    cpose_mat3_mul_nt(UW, V, R);
    t[0] = U[2];
    t[1] = U[5];
    t[2] = U[8];
    return CPOSE_OK;
}

static void from_essential(cand *best, const double Rd[81], const double M[9], int *iters)
{
    double R[9], t[3];
    if (pose_of_essential(M, R, t) < 0) return;
    cpose_relpose_result em;
    if (cpose__relpose_emmg_sqrt(Rd, R, t, NULL, &em) >= 0 || em.status == CPOSE_ERR_NO_CONVERGENCE) {
        if (isfinite(em.cost)) {
            for (int i = 0; i < 9; ++i) R[i] = em.R[i];
            for (int i = 0; i < 3; ++i) t[i] = em.t[i];
            *iters += em.iterations;
        }
    }
    consider(best, Rd, R, t, iters);
}

/* margin of W in the first-order search (units of S; 1e-3 and 1e-2 tried: same within the noise) */
static const double kDelta = 1e-4;

static void evaluate(const cpose__sdp_frame *fr, const double D[784], double eta, double tol, certificate *ct)
{
    double Q[900];
    cpose__sdp_cert cert;
    if (cpose__sdp_frame_certificate(fr, D, Q, &cert) < 0) return;
    double s = eta * (1.0 + fmin(0.0, cert.lambda_min) - cert.residual);
    ct->lmin = cert.lambda_min;
    ct->resid = cert.residual;
    ct->lower = s > 0.0 ? s : 0.0;
    ct->gap = (eta - ct->lower) / eta;
    ct->certified = ct->gap <= tol;
}

/* Dual certificate at the candidate c: first-order search (fast_it iterations, 0: none), then the
 * barrier Newton method (newton_it steps, 0: none) from where it stopped. */
static void certify(const double P[900], const cand *c, double tol, int fast_it, int newton_it,
                    double eta_floor, const cpose__sdp_backend *be, certificate *ct)
{
    ct->certified = 0;
    ct->second_order = 0;
    ct->iterations = 0;
    ct->lower = 0.0;
    ct->gap = 1.0;
    ct->lmin = -HUGE_VAL;
    ct->resid = HUGE_VAL;
    /* eta from the square root (|Rd e|^2, relative accuracy ~1e-12), not y^T P y (absolute error
     * ~eps lambda_max(P), i.e. ~1e-8 relative here). */
    double eta = c->eta;
    if (eta <= eta_floor) { /* noise-free data: optimal to working precision (eta >= 0) */
        ct->certified = 1;
        ct->gap = 0.0;
        ct->lmin = 0.0;
        ct->resid = 0.0;
        return;
    }
    double r[4], D[784];
    cpose__sdp_frame fr;
    cpose__sdp_quat_from_rot(c->R, r);
    if (cpose__sdp_frame_init(P, r, c->t, eta, be, &fr, D) < 0) return;
    int it = 0, ok = 0;
    if (fast_it > 0) {
        ok = cpose__sdp_frame_ap(&fr, kDelta, fast_it, D, &it);
        ct->iterations += it;
        if (ok < 0) return;
        if (ok) {
            evaluate(&fr, D, eta, tol, ct);
            if (ct->certified) return;
        }
    }
    if (newton_it > 0) {
        ok = cpose__sdp_frame_newton(&fr, fmax(1e-3 * tol, 1e-9), newton_it, D, &it);
        ct->iterations += it;
        ct->second_order = 1;
        if (ok < 0) return;
    }
    evaluate(&fr, D, eta, tol, ct);
}

/* 60 rotations of the binary icosahedral group (the 600-cell vertices up to sign). */
static void icosahedral_start(int k, double r[4])
{
    static const double phi = 1.6180339887498949, iphi = 0.6180339887498949;
    /* even permutations of (0, 1, 2, 3) */
    static const unsigned char ev[12][4] = {{0, 1, 2, 3}, {0, 2, 3, 1}, {0, 3, 1, 2}, {1, 0, 3, 2},
                                            {1, 2, 0, 3}, {1, 3, 2, 0}, {2, 0, 1, 3}, {2, 1, 3, 0},
                                            {2, 3, 0, 1}, {3, 0, 2, 1}, {3, 1, 0, 2}, {3, 2, 1, 0}};
    for (int i = 0; i < 4; ++i) r[i] = 0.0;
    if (k < 4) { r[k] = 1.0; return; }                 /* (+-1, 0, 0, 0): 4 rotations */
    k -= 4;
    if (k < 8) {                                       /* (+-1/2)^4 with r1 > 0: 8 rotations */
        r[0] = 0.5;
        for (int i = 1; i < 4; ++i) r[i] = ((k >> (i - 1)) & 1) ? -0.5 : 0.5;
        return;
    }
    k -= 8;                                            /* (phi, 1, 1/phi, 0)/2 even perms: 48 rotations */
    int p = k / 4, sg = k % 4;
    double v[4] = {0.5 * phi, 0.5 * ((sg & 1) ? -1.0 : 1.0), 0.5 * ((sg & 2) ? -iphi : iphi), 0.0};
    for (int i = 0; i < 4; ++i) r[ev[p][i]] = v[i];
}

/* Best unit t for a fixed R: eta = t^T M t with M = (Rd A)^T (Rd A), A t = vec([t]x R). */
static int best_t(const double Rd[81], const double R[9], double t[3])
{
    double A[3][9], M[9], w[3], V[9];
    for (int j = 0; j < 3; ++j) {
        double e[3] = {0.0, 0.0, 0.0}, E[9];
        e[j] = 1.0;
        cpose__essential_from_pose(R, e, E);
        for (int i = 0; i < 9; ++i) {
            double s = 0.0;
            for (int c = i; c < 9; ++c) s += Rd[9 * i + c] * E[c];
            A[j][i] = s;
        }
    }
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
            double s = 0.0;
            for (int i = 0; i < 9; ++i) s += A[a][i] * A[b][i];
            M[3 * a + b] = s;
        }
    int st = cpose_sym3_eig(M, w, V);
    if (st < 0) return st;
    t[0] = V[0];
    t[1] = V[3];
    t[2] = V[6];
    return CPOSE_OK;
}

static void search(cand *best, const double Rd[81], int *iters)
{
    for (int k = 0; k < 60; ++k) {
        double r[4], R[9], t[3], eta;
        icosahedral_start(k, r);
        cpose__sdp_omega(r, R);
        if (best_t(Rd, R, t) < 0) continue;
        *iters += cpose__sdp_descend(Rd, R, t, kSearchIt, &eta);
        if (best->valid && eta > 1.5 * best->eta) continue; /* clearly another basin: skip polish */
        consider(best, Rd, R, t, iters);
    }
}

/* The moment ADMM (primal of eq. 34) warm-started at the best point, extraction, EMMG and polish. */
static void admm_relocate(cand *best, const double Rd[81], const double P[900], double trC, double eta_floor,
                          const cpose__sdp_backend *be, int *iters)
{
    double y1[30], y2[30], X[900], Zs[900], res[2];
    y_pair(best->R, best->t, y1, y2);
    for (int i = 0; i < 30; ++i)
        for (int j = 0; j < 30; ++j) X[30 * i + j] = 0.5 * (y1[i] * y1[j] + y2[i] * y2[j]);
    double scale = best->eta > eta_floor ? best->eta : trC;
    int k = cpose__sdp_admm(P, scale, kAdmmIt, 1e-9, be, X, Zs, res);
    if (k < 0) return;
    *iters += k;
    double E[9], t[3];
    if (cpose__sdp_extract(X, E, t, NULL) >= 0) from_essential(best, Rd, E, iters);
}

int cpose__relpose_sdp_run(const double *x1, const double *x2, size_t n, const cpose_sdp_options *opt,
                           cpose_relpose_result *res, cpose_sdp_report *rep, const cpose__sdp_backend *be)
{
    if (!res) return CPOSE_ERR_INVALID_ARG;
    res->status = CPOSE_ERR_INVALID_ARG;
    res->iterations = 0;
    if (rep) {
        rep->lower_bound = 0.0;
        rep->gap = 1.0;
        rep->certified = 0;
        rep->iterations = 0;
        rep->path = 0;
        rep->primal_residual = HUGE_VAL;
        rep->dual_residual = HUGE_VAL;
    }
    int st = cpose__relpose_check_input(x1, x2, n, 7);
    if (st < 0) return res->status = st;
    double gap_tol = 1e-6;
    int newton_it = kNewtonIt, full = 0;
    if (opt) {
        if (isnan(opt->gap_tol) || opt->gap_tol >= 1.0) return res->status = CPOSE_ERR_INVALID_ARG;
        if (opt->gap_tol > 0.0) gap_tol = opt->gap_tol;
        if (opt->max_iterations > 0) newton_it = opt->max_iterations;
        full = opt->full_sdp != 0;
        /* The core is libm-only: the LAPACKE backend is in cpose_lapacke (cpose_relpose_sdp_lapacke). */
        if (opt->use_lapacke && !be->lapacke) return res->status = CPOSE_ERR_NOT_SUPPORTED;
    }

    double Rd[81], P[900];
    cpose__relpose_data_sqrt(x1, x2, n, Rd);
    cpose__sdp_build_P(Rd, P, NULL);
    double trC = 0.0;
    for (int i = 0; i < 81; ++i) trC += Rd[i] * Rd[i];
    if (!(trC > 0.0) || !isfinite(trC)) return res->status = CPOSE_ERR_DEGENERATE;
    const double eta_floor = 1e-24 * trC;

    int iters = 0;
    cand best;
    best.valid = 0;
    best.eta = HUGE_VAL;
    /* 2. local optimum from LIN -> EMMG -> polish. LIN's DEGENERATE verdict is the relpose module's
     * degeneracy check (rank test: a two-dimensional null space of Rd for n >= 8, three-dimensional
     * for n = 7, as for coincident or collinear points and zero parallax), reused as is, as EMMG
     * does: there eta has a continuum of minimisers and a certified answer would be arbitrary.
     * Other LIN failures (e.g. no majority in front) are not degeneracies: the search below copes. */
    if (n == 7) {
        double E7[3][9];
        int m = cpose_essential_7pt(x1, x2, E7);
        if (m == CPOSE_ERR_DEGENERATE) return res->status = CPOSE_ERR_DEGENERATE;
        for (int j = 0; j < m; ++j) from_essential(&best, Rd, E7[j], &iters);
    } else {
        double E8[9];
        int m = cpose__essential_8pt_sqrt(Rd, E8);
        if (m == CPOSE_ERR_DEGENERATE) return res->status = CPOSE_ERR_DEGENERATE;
        if (m >= 0) from_essential(&best, Rd, E8, &iters);
    }
    if (!best.valid) search(&best, Rd, &iters);
    if (!best.valid) return res->status = CPOSE_ERR_DEGENERATE;

    certificate ct;
    int path = CPOSE_SDP_PATH_FAST, cert_it = 0;
    ct.certified = 0;
    ct.iterations = 0;
    /* 3. first-order certificate at the polished local optimum, then (4.) the second-order one (interior
     * point on the reduced dual) from where it stopped. full_sdp: the moment ADMM (the primal of
     * eq. 34) locates the basin first, and the certificate is second-order only. */
    if (full) admm_relocate(&best, Rd, P, trC, eta_floor, be, &iters);
    /* (running the search before the second-order stage: max time 55 -> 36 ms at N = 7, but the
     * median 3.6 -> 7.8 ms, as the search costs ~5 ms and finds nothing on most instances) */
    certify(P, &best, gap_tol, full ? 0 : kFastIt, newton_it, eta_floor, be, &ct);
    cert_it += ct.iterations;
    if (full || ct.second_order) path = CPOSE_SDP_PATH_FULL;
    for (int round = 0; round < 2 && !ct.certified; ++round) {
        /* 5. not tight at this point (a local minimum): multi-start search, then the ADMM */
        cand before = best;
        if (round == 0) search(&best, Rd, &iters);
        else if (!full) admm_relocate(&best, Rd, P, trC, eta_floor, be, &iters);
        if (!(best.eta < before.eta * (1.0 - 1e-9))) continue; /* nothing new to certify */
        path = round == 0 ? CPOSE_SDP_PATH_SEARCH : CPOSE_SDP_PATH_FULL;
        certify(P, &best, gap_tol, kFastIt, newton_it, eta_floor, be, &ct);
        cert_it += ct.iterations;
    }
    iters += cert_it;

    /* Four-fold ambiguity by cheirality (the paper's in-front rule after eq. 36). */
    cpose_pose pose;
    int cnt = cpose__relpose_cheirality(best.R, best.t, x1, x2, n, &pose);
    if (cnt == CPOSE_ERR_DEGENERATE) return res->status = cnt; /* every point without parallax (as EMMG) */
    if (cnt < 0) {
        for (int i = 0; i < 9; ++i) pose.R[i] = best.R[i];
        for (int i = 0; i < 3; ++i) pose.t[i] = best.t[i];
    }
    st = cpose__relpose_finish(Rd, &pose, iters, res);
    if (st < 0) return st;
    if (rep) {
        double eta = eta_of(Rd, pose.R, pose.t);
        rep->lower_bound = ct.lower;
        rep->gap = ct.certified && ct.gap == 0.0 ? 0.0 : (eta > 0.0 ? (eta - ct.lower) / eta : 0.0);
        if (rep->gap < 0.0) rep->gap = 0.0;
        rep->certified = ct.certified;
        rep->iterations = iters;
        rep->path = path;
        rep->primal_residual = ct.resid;
        rep->dual_residual = ct.lmin < 0.0 ? -ct.lmin : 0.0;
    }
    return res->status;
}

int cpose_relpose_sdp(const double *x1, const double *x2, size_t n, const cpose_sdp_options *opt,
                      cpose_relpose_result *res, cpose_sdp_report *rep)
{
    const cpose__sdp_backend core = {cpose_sym_eig, cpose__sdp_eig_below, 0};
    return cpose__relpose_sdp_run(x1, x2, n, opt, res, rep, &core);
}
