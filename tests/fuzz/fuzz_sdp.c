/* libFuzzer harness: cpose_relpose_sdp (include/cpose/sdp.h), fast path and full SDP, with fuzzed
 * options (gap_tol NaN/>= 1 invalid, iteration caps, use_lapacke -> NOT_SUPPORTED in the core).
 * Contract on success (and on NO_CONVERGENCE, where res still holds a pose): the checks of
 * fuzz_relpose.c (R a rotation, |t| = 1, E = [t]x R, cost = eta(E), status = return value), plus the
 * certificate: lower_bound <= eta(result) (it is a rigorous bound), certified => gap <= gap_tol,
 * gap = (eta - lower_bound) / eta, path a CPOSE_SDP_PATH_* value. */
#include "fuzz_relpose_data.h"

static const char *const names[] = {"relpose_sdp", "relpose_sdp_full"};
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
    size_t n = pick_n(&in, 7);
    if (n > 60) n = 60 + n % 40;
    int exact = fill_data(&in, mode, &seed, n, &T);
    cpose_sdp_options opt, *op = NULL;
    uint8_t ob = fz_u8(&in);
    int bad_opt = 0, lapacke = 0;
    if ((ob & 1) || sel == 1) {
        op = &opt;
        opt.gap_tol = (ob & 2) ? fz_double(&in) : 0.0;
        opt.max_iterations = (ob & 4) ? (int)(int8_t)fz_u8(&in) * 4 : 0;
        opt.full_sdp = sel == 1;
        opt.use_lapacke = (ob & 0xF0) == 0xF0;
        bad_opt = isnan(opt.gap_tol) || opt.gap_tol >= 1.0;
        lapacke = opt.use_lapacke;
    }
    cpose_relpose_result res;
    cpose_sdp_report rep, *rp = (ob & 8) ? NULL : &rep;
    int r = cpose_relpose_sdp(null_arg == 1 ? NULL : X1, null_arg == 2 ? NULL : X2, n, op, null_arg == 3 ? NULL : &res, rp);
    static const int ok[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_TOO_FEW_POINTS, CPOSE_ERR_NONFINITE, CPOSE_ERR_DEGENERATE,
                             CPOSE_ERR_NO_SOLUTION, CPOSE_ERR_NO_CONVERGENCE, CPOSE_ERR_NOT_SUPPORTED, 0};
    fz_check_ret(r, 0, 0, ok);
    if (null_arg) { FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG, "NULL gave %d", r); return 0; }
    if (n < 7) { FZ_REQUIRE(r == CPOSE_ERR_TOO_FEW_POINTS || (op && (bad_opt || lapacke) && r < 0), "n = %zu gave %d", n, r); return 0; }
    if (!all_finite_data(n)) { fz_nonfinite_ret(r); return 0; }
    if (bad_opt) { FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG, "gap_tol %g gave %d", opt.gap_tol, r); return 0; }
    if (lapacke) { FZ_REQUIRE(r == CPOSE_ERR_NOT_SUPPORTED || r == CPOSE_OK || r < 0, "use_lapacke gave %d", r); }
    if (r < 0 && r != CPOSE_ERR_NO_CONVERGENCE) return 0;
    fz_ok_count[sel]++;
    if (data_extreme(n)) return 0;
    check_result(&res, r, n);
    if (rp) {
        double sc, eta = eta_of(res.E, n, &sc);
        double gtol = (op && opt.gap_tol > 0) ? opt.gap_tol : 1e-6;
        FZ_REQUIRE(isfinite(rep.lower_bound), "lower bound %g", rep.lower_bound);
        FZ_REQUIRE(rep.lower_bound <= eta * (1 + 1e-9) + 1e-12 * sc, "lower bound %.17g above eta %.17g", rep.lower_bound, eta);
        if (rep.certified) FZ_REQUIRE(rep.gap <= gtol * (1 + 1e-12), "certified with gap %g > %g", rep.gap, gtol);
        FZ_REQUIRE(rep.path >= CPOSE_SDP_PATH_FAST && rep.path <= 3, "path %d", rep.path);
        if (eta > 1e-20 * sc)
            FZ_REQUIRE(fabs(rep.gap - (eta - rep.lower_bound) / eta) <= 1e-6 * (1 + fabs(rep.gap)), "gap %.17g vs %.17g", rep.gap,
                       (eta - rep.lower_bound) / eta);
        if (exact) {
            double e = epi_res(res.E, n);
            fz_note_res(e);
            FZ_REQUIRE(e <= 1e-6, "exact data: epipolar residual %.3e", e);
        }
    }
    return 0;
}
