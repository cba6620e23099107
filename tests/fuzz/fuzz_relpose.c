/* libFuzzer harness: every function of include/cpose/relpose.h (normalize_points, essential_8pt,
 * essential_7pt, relpose_from_essential, relpose_emmg, relpose_7pt, relpose_lin,
 * relpose_algebraic_error).
 * Valid instances: random relative pose (unit or tiny baseline), points in front of both cameras;
 * fz_perturb() gives coincident points, planar or collinear scenes, pure rotation, NaN/Inf, ...
 * Contract: count in range or a documented status; non-finite input fails (NONFINITE); on success
 * every output is finite, R is a rotation, |t| = 1, E = [t]x R, essential matrices have singular
 * values (1, 1, 0), res->cost is eta of res->E, res->status equals the return value, emmg never
 * increases eta over its start, and on exact data the epipolar residual vanishes (8pt, from_essential,
 * LIN, EMMG; for 7pt at least one of the solutions). */
#include "fuzz_relpose_data.h"

static const char *const names[] = {"normalize_points", "essential_8pt", "essential_7pt", "relpose_from_essential",
                                    "relpose_emmg", "relpose_7pt", "relpose_lin", "relpose_algebraic_error"};
enum { NENT = (int)(sizeof names / sizeof names[0]) };

FZ_HARNESS_INIT(names, NENT)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_in in;
    fz_init(&in, data, size);
    int sel = fz_select(&in);
    int mode = fz_u8(&in) & 3;
    uint64_t seed = fz_u64(&in);
    uint8_t nullsel = fz_u8(&in);
    int null_arg = nullsel < 4 ? 1 + nullsel % 3 : 0;
    rtruth T;
    const double *a1 = null_arg == 1 ? NULL : X1, *a2 = null_arg == 2 ? NULL : X2;
    static const int in_err[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_TOO_FEW_POINTS, CPOSE_ERR_NONFINITE,
                                 CPOSE_ERR_DEGENERATE, 0};

    switch (sel) {
    case 0: { /* normalize_points */
        size_t n = fz_u8(&in) % 40;
        double K[9] = {500 + 100 * fz_unif(&seed), fz_normal(&seed), 320, 0, 500 + 100 * fz_unif(&seed), 240, 0, 0, 1};
        if (mode < 2) fz_fill(&in, mode, K, 9);
        else if (mode == 2) fz_perturb(&in, K, 3, 3);
        static double P[2 * NMAX];
        if (mode < 2) fz_fill(&in, mode, P, (int)(2 * n));
        else for (size_t i = 0; i < 2 * n; ++i) P[i] = 640 * fz_unif(&seed);
        fz_track("K", K, 3, 3);
        fz_track("p", P, (int)n, 2);
        int r = cpose_normalize_points(null_arg == 1 ? NULL : K, null_arg == 2 ? NULL : P, n, null_arg == 3 ? NULL : X1);
        static const int ok[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_NONFINITE, CPOSE_ERR_SINGULAR, CPOSE_ERR_DEGENERATE, 0};
        fz_check_ret(r, 0, 0, ok);
        if (null_arg && (null_arg == 1 || n > 0)) { FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG, "NULL gave %d", r); return 0; }
        if (!fz_finite(K, 9) || !fz_finite(P, (int)(2 * n))) { fz_nonfinite_ret(r); return 0; }
        if (r < 0) return 0;
        fz_ok_count[sel]++;
        if (fz_skip_extreme(K, 9) || fz_skip_extreme(P, (int)(2 * n))) return 0;
        FZ_REQUIRE(fz_finite(X1, (int)(3 * n)), "non-finite x");
        double km = fz_maxabs(K, 9);
        /* tolerance scaled by the condition number of the row-equilibrated K (the accuracy of K^-1 p) */
        double Ke[9], Ki[9], cond = 1e300;
        for (int rr = 0; rr < 3; ++rr) {
            double m = fz_maxabs(K + 3 * rr, 3);
            for (int c = 0; c < 3; ++c) Ke[3 * rr + c] = m > 0 ? K[3 * rr + c] / m : 0;
        }
        if (cpose_mat3_inv(Ke, Ki) == CPOSE_OK) cond = 3 * fz_maxabs(Ke, 9) * 3 * fz_maxabs(Ki, 9);
        double ntol = 1e-5 + 1e-14 * cond;
        for (size_t i = 0; i < n; ++i) {
            /* backward error of x ~ K^-1 (p, 1) (the library scales x to x_3 = 1): |K x - lambda (p, 1)|
             * row by row, relative to max_j |K_rj| max_j |x_j| (the normwise bound of a backward-stable
             * solve on the row-equilibrated K) */
            double y[3], mag[3], want[3] = {P[2 * i], P[2 * i + 1], 1.0};
            for (int rr = 0; rr < 3; ++rr) {
                y[rr] = mag[rr] = 0;
                for (int c = 0; c < 3; ++c) {
                    y[rr] += K[3 * rr + c] * X1[3 * i + c];
                    mag[rr] = fmax(mag[rr], 3 * fz_maxabs(K + 3 * rr, 3) * fz_maxabs(X1 + 3 * i, 3));
                }
            }
            if (!fz_finite(y, 3) || !fz_finite(mag, 3)) continue; /* K x overflows in this check */
            /* lambda from the third row (want_3 = 1): its own rounding enters rows 1, 2 as |p_r| mag_3 */
            double lam = y[2], worst = 0;
            for (int rr = 0; rr < 2; ++rr) {
                double den = mag[rr] + fabs(want[rr]) * mag[2] + 1e-300;
                double e = fabs(y[rr] - lam * want[rr]) / den;
                if (e > worst) worst = e;
            }
            (void)ntol; (void)km;
            fz_note_res(worst);
            FZ_REQUIRE(worst <= 1e-9, "K x != lambda (p, 1): backward error %.3e (point %zu)", worst, i);
        }
        return 0;
    }
    case 1: { /* 8pt */
        size_t n = pick_n(&in, 8);
        int exact = fill_data(&in, mode, &seed, n, &T);
        double E[9];
        int r = cpose_essential_8pt(a1, a2, n, null_arg == 3 ? NULL : E);
        fz_check_ret(r, 1, 1, in_err);
        if (null_arg) { FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG, "NULL gave %d", r); return 0; }
        if (n < 8) { FZ_REQUIRE(r == CPOSE_ERR_TOO_FEW_POINTS, "n = %zu gave %d", n, r); return 0; }
        if (!all_finite_data(n)) { fz_nonfinite_ret(r); return 0; }
        if (r < 0) return 0;
        fz_ok_count[sel]++;
        if (data_extreme(n)) return 0;
        check_essential(E);
        if (exact) {
            double e = epi_res(E, n);
            fz_note_res(e);
            FZ_REQUIRE(e <= 1e-6, "exact data: epipolar residual %.3e", e);
        }
        return 0;
    }
    case 2: { /* 7pt */
        size_t n = 7;
        int exact = fill_data(&in, mode, &seed, n, &T);
        double E[3][9];
        int r = cpose_essential_7pt(a1, a2, null_arg == 3 ? NULL : E);
        static const int ok[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_NONFINITE, CPOSE_ERR_DEGENERATE, 0};
        fz_check_ret(r, 0, 3, ok);
        if (null_arg) { FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG, "NULL gave %d", r); return 0; }
        if (!all_finite_data(n)) { fz_nonfinite_ret(r); return 0; }
        if (r < 0) return 0;
        fz_ok_count[sel]++;
        if (data_extreme(n)) return 0;
        double best = 1e300;
        for (int q = 0; q < r; ++q) {
            check_essential(E[q]);
            double e = epi_res(E[q], n);
            if (e < best) best = e;
        }
        if (exact) {
            fz_note_res(best);
            FZ_REQUIRE(r >= 1 && best <= 1e-6, "exact data: best epipolar residual of %d solutions %.3e", r, best);
        }
        return 0;
    }
    case 3: { /* from_essential */
        size_t n = pick_n(&in, 1);
        int exact = fill_data(&in, mode, &seed, n, &T);
        double E[9];
        if (mode < 2) fz_fill(&in, mode, E, 9);
        else {
            double lam = (fz_u8(&in) & 1 ? -1 : 1) * ldexp(1.0, (int)(int8_t)fz_u8(&in) % 60);
            for (int i = 0; i < 9; ++i) E[i] = lam * T.E[i];
            if (mode == 2 && (fz_u8(&in) & 1)) fz_perturb(&in, E, 3, 3);
        }
        fz_track("E", E, 3, 3);
        cpose_pose P;
        int r = cpose_relpose_from_essential(null_arg == 3 ? NULL : E, a1, a2, n, &P);
        static const int ok[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_TOO_FEW_POINTS, CPOSE_ERR_NONFINITE,
                                 CPOSE_ERR_DEGENERATE, CPOSE_ERR_NO_SOLUTION, 0};
        fz_check_ret(r, 1, (int)n, ok);
        if (null_arg) { FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG, "NULL gave %d", r); return 0; }
        if (n < 1) { FZ_REQUIRE(r == CPOSE_ERR_TOO_FEW_POINTS, "n = 0 gave %d", r); return 0; }
        if (!all_finite_data(n) || !fz_finite(E, 9)) { fz_nonfinite_ret(r); return 0; }
        if (r < 0) return 0;
        fz_ok_count[sel]++;
        if (data_extreme(n) || fz_skip_extreme(E, 9)) return 0;
        check_pose_unit(P.R, P.t);
        if (exact) { /* E exactly essential: [t]x R ~ E, and every point is in front */
            double M[9];
            skew_mul(P.t, P.R, M);
            double e = epi_res(M, n);
            fz_note_res(e);
            FZ_REQUIRE(e <= 1e-6, "exact data: epipolar residual %.3e", e);
            FZ_REQUIRE(r == (int)n, "exact data: %d of %zu points in front", r, n);
        }
        return 0;
    }
    case 4: { /* emmg */
        size_t n = pick_n(&in, 7);
        int exact = fill_data(&in, mode, &seed, n, &T);
        cpose_pose init, *ip = NULL;
        uint8_t ib = fz_u8(&in);
        if (ib & 1) {
            ip = &init;
            memcpy(init.R, T.R, sizeof init.R);
            memcpy(init.t, T.t, sizeof init.t);
            if (ib & 2) { /* a perturbed start */
                double Rn[9], Rp[9];
                fz_rotation(&seed, Rn);
                double f = ldexp(1.0, -(fz_u8(&in) % 30));
                for (int i = 0; i < 9; ++i) Rp[i] = T.R[i] + f * (Rn[i] - (i % 4 == 0));
                cpose_mat3_nearest_rotation(Rp, init.R);
                for (int k = 0; k < 3; ++k) init.t[k] += f * fz_normal(&seed);
            }
            if (ib & 4) fz_fill(&in, 1, init.t, 3);
            if ((ib & 24) == 24) fz_fill(&in, 1, init.R, 9);
        }
        cpose_relpose_options opt, *op = NULL;
        uint8_t ob = fz_u8(&in);
        if (ob & 1) {
            op = &opt;
            opt.max_iterations = (ob & 2) ? (int)(int8_t)fz_u8(&in) : 0;
            opt.rel_tol = (ob & 4) ? fz_double(&in) : 0;
            opt.flags = (ob & 8) ? fz_u8(&in) : 0u;
        }
        cpose_relpose_result res;
        memset(&res, 0xA5, sizeof res);
        if (ip) { fz_track("init.R", ip->R, 3, 3); fz_track("init.t", ip->t, 1, 3); }
        double optv[3] = {op ? op->max_iterations : -999, op ? op->rel_tol : -999, op ? (double)op->flags : -999};
        fz_track("opt(max_it,rel_tol,flags; -999: NULL)", optv, 1, 3);
        int r = cpose_relpose_emmg(a1, a2, n, ip, op, null_arg == 3 ? NULL : &res);
        static const int ok[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_TOO_FEW_POINTS, CPOSE_ERR_NONFINITE,
                                 CPOSE_ERR_DEGENERATE, CPOSE_ERR_NO_SOLUTION, CPOSE_ERR_NO_CONVERGENCE, 0};
        fz_check_ret(r, 0, 0, ok);
        if (null_arg) { FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG, "NULL gave %d", r); return 0; }
        if (op && op->flags) { FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG, "flags %u gave %d", op->flags, r); return 0; }
        int fin = all_finite_data(n) && (!ip || (fz_finite(ip->R, 9) && fz_finite(ip->t, 3)));
        /* TOO_FEW_POINTS precedes NONFINITE (relpose.h): 5 points with a start pose, 7 without */
        if (!fin) { FZ_REQUIRE(r < 0, "non-finite input gave success"); if (n >= (ip ? 5u : 7u)) fz_nonfinite_ret(r); return 0; }
        if (r < 0 && r != CPOSE_ERR_NO_CONVERGENCE && r != CPOSE_ERR_NO_SOLUTION) return 0;
        fz_ok_count[sel]++;
        if (data_extreme(n)) return 0;
        check_result(&res, r, n);
        if (ip) {
            /* t scaled by its largest component first (exact): normalising a subnormal t directly
             * gave |tu| = 0.87 (sqrt(3) DBL_TRUE_MIN rounds to 2 DBL_TRUE_MIN) and a start eta 0.75x
             * too small (a false 'eta increased', CI fuzz run of round 3) */
            double Ei[9], tu[3], tm = fz_maxabs(ip->t, 3);
            for (int k = 0; k < 3; ++k) tu[k] = ip->t[k] / tm;
            const double tn = fz_norm3(tu);
            for (int k = 0; k < 3; ++k) tu[k] /= tn;
            skew_mul(tu, ip->R, Ei);
            double sc, e0 = eta_of(Ei, n, &sc);
            FZ_REQUIRE(res.cost <= e0 * (1 + 1e-9) + 1e-12 * sc, "eta increased: %.17g > start %.17g", res.cost, e0);
        }
        if (exact && r == 0 && !ip) {
            double e = epi_res(res.E, n);
            fz_note_res(e);
            FZ_REQUIRE(e <= 1e-6, "exact data: epipolar residual %.3e", e);
        }
        return 0;
    }
    case 5: { /* relpose_7pt */
        int exact = fill_data(&in, mode, &seed, 7, &T);
        int rule = fz_u8(&in) % 4; /* 2, 3: invalid */
        cpose_relpose_result res;
        int r = cpose_relpose_7pt(a1, a2, rule, null_arg == 3 ? NULL : &res);
        static const int ok[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_NONFINITE, CPOSE_ERR_DEGENERATE, CPOSE_ERR_NO_SOLUTION, 0};
        fz_check_ret(r, 0, 0, ok);
        if (null_arg) { FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG, "NULL gave %d", r); return 0; }
        if (rule > 1) { FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG || (!all_finite_data(7) && r == CPOSE_ERR_NONFINITE), "rule %d gave %d", rule, r); return 0; }
        if (!all_finite_data(7)) { fz_nonfinite_ret(r); return 0; }
        if (r < 0) return 0;
        fz_ok_count[sel]++;
        if (data_extreme(7)) return 0;
        check_result(&res, r, 7);
        (void)exact; /* the chosen solution need not be the true one (up to 3 exist) */
        return 0;
    }
    case 6: { /* relpose_lin */
        size_t n = pick_n(&in, 7);
        int exact = fill_data(&in, mode, &seed, n, &T);
        cpose_relpose_result res;
        int r = cpose_relpose_lin(a1, a2, n, null_arg == 3 ? NULL : &res);
        static const int ok[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_TOO_FEW_POINTS, CPOSE_ERR_NONFINITE,
                                 CPOSE_ERR_DEGENERATE, CPOSE_ERR_NO_SOLUTION, 0};
        fz_check_ret(r, 0, 0, ok);
        if (null_arg) { FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG, "NULL gave %d", r); return 0; }
        if (n < 7) { FZ_REQUIRE(r == CPOSE_ERR_TOO_FEW_POINTS, "n = %zu gave %d", n, r); return 0; }
        if (!all_finite_data(n)) { fz_nonfinite_ret(r); return 0; }
        if (r < 0) return 0;
        fz_ok_count[sel]++;
        if (data_extreme(n)) return 0;
        check_result(&res, r, n);
        if (exact && n >= 8) {
            double e = epi_res(res.E, n);
            fz_note_res(e);
            FZ_REQUIRE(e <= 1e-6, "exact data: epipolar residual %.3e", e);
        }
        return 0;
    }
    default: { /* algebraic error */
        size_t n = pick_n(&in, 1);
        fill_data(&in, mode, &seed, n, &T);
        double E[9], eta = -1;
        if (mode < 2) fz_fill(&in, mode, E, 9);
        else memcpy(E, T.E, sizeof E);
        fz_track("E", E, 3, 3);
        int r = cpose_relpose_algebraic_error(a1, a2, n, null_arg == 3 ? NULL : E, &eta);
        static const int ok[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_NONFINITE, CPOSE_ERR_TOO_FEW_POINTS, 0};
        fz_check_ret(r, 0, 0, ok);
        if (null_arg) { FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG || (n == 0 && null_arg < 3), "NULL gave %d", r); return 0; }
        if (!all_finite_data(n) || !fz_finite(E, 9)) { fz_nonfinite_ret(r); return 0; }
        if (r < 0) return 0;
        fz_ok_count[sel]++;
        if (data_extreme(n) || fz_skip_extreme(E, 9)) return 0;
        double sc, ref = eta_of(E, n, &sc);
        if (!isfinite(ref)) return 0; /* overflowing squares: no reference */
        FZ_REQUIRE(isfinite(eta) && eta >= 0, "eta %g", eta);
        double em = fz_maxabs(E, 9);
        /* eta below 1e-240 is not compared: the library accumulates products of squares */
        double tol = 1e-9 * ref + 1e-12 * sc * em * em * 9 + 1e-240;
        if (isnan(tol)) return 0; /* inf * 0 in the bound: no reference */
        FZ_REQUIRE(fabs(eta - ref) <= tol, "eta %.17g vs %.17g", eta, ref);
        return 0;
    }
    }
}
