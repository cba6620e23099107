/* libFuzzer harness: cpose_homography_dlt, cpose_homography_decompose (without and with points) and
 * cpose_homography_decompose_known_plane (include/cpose/homography.h).
 * Valid instances: H = lambda (R + t n^T / d) with a random pose and plane, n image points on the
 * plane seen in both views; fz_perturb() makes them coincident, collinear, at infinity, NaN, ...
 * Contract: the count is in range or a documented status; non-finite input gives NONFINITE; on
 * success every output is finite, R is a rotation, |H|_F = 1 for the DLT (and the algebraic
 * transfer residual vanishes on exact data), every decomposition recomposes, mu (R + t n^T) = H for
 * some scalar mu (mu > 0 without points: the caller's sign), normals are unit, and the known-plane
 * pose recomposes on exact data. */
#include "fuzz_common.h"

static const char *const names[] = {"homography_dlt", "homography_decompose", "homography_decompose_points",
                                    "homography_decompose_known_plane"};
enum { NENT = (int)(sizeof names / sizeof names[0]) };

FZ_HARNESS_INIT(names, NENT)

enum { NMAX = 300 };
static double X1[3 * NMAX], X2[3 * NMAX];

typedef struct {
    double R[9], t[3], n[3], d, H[9]; /* H = R + t n^T / d (metric) */
} truth;

static void make_truth(fz_in *in, uint64_t *seed, truth *T)
{
    fz_rotation(seed, T->R);
    double tn = (fz_u8(in) & 1) ? fz_unif(seed) : ldexp(1.0, -(fz_u8(in) % 50)); /* small baselines too */
    for (int k = 0; k < 3; ++k) T->t[k] = fz_normal(seed) * tn;
    double nn[3] = {0.3 * fz_normal(seed), 0.3 * fz_normal(seed), 1.0};
    double l = fz_norm3(nn);
    for (int k = 0; k < 3; ++k) T->n[k] = nn[k] / l;
    T->d = 1 + 4 * fz_unif(seed);
    if (fz_u8(in) < 16) T->d = ldexp(1.0, -(fz_u8(in) % 40)); /* plane approaching the camera centre */
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) T->H[3 * i + j] = T->R[3 * i + j] + T->t[i] * T->n[j] / T->d;
}

/* n points on the plane n^T X = d seen from view 1 (x1 = X / X_z) and view 2 (x2 = H x1, z-normalised). */
static void make_points(uint64_t *seed, const truth *T, size_t n)
{
    for (size_t i = 0; i < n; ++i) {
        double x[3] = {0.5 * fz_normal(seed), 0.5 * fz_normal(seed), 1.0}, y[3];
        for (int k = 0; k < 3; ++k) X1[3 * i + k] = x[k];
        for (int r = 0; r < 3; ++r) y[r] = T->H[3 * r] * x[0] + T->H[3 * r + 1] * x[1] + T->H[3 * r + 2] * x[2];
        double w = fabs(y[2]) > 1e-3 ? y[2] : 1.0;
        for (int k = 0; k < 3; ++k) X2[3 * i + k] = y[k] / w;
    }
}

/* |H - mu M|_F / |H|_F minimised over mu; returns the residual and mu. */
static double proportional(const double H[9], const double M[9], double *mu)
{
    double hm = fz_maxabs(H, 9), mm = fz_maxabs(M, 9);
    if (hm == 0 || mm == 0) { *mu = 0; return 1; }
    double hh = 0, hM = 0, MM = 0;
    for (int i = 0; i < 9; ++i) {
        double a = H[i] / hm, b = M[i] / mm;
        hh += a * a; hM += a * b; MM += b * b;
    }
    double m = hM / MM, r = 0;
    for (int i = 0; i < 9; ++i) {
        double e = H[i] / hm - m * M[i] / mm;
        r += e * e;
    }
    *mu = m * hm / mm;
    return sqrt(r / hh);
}

#define RECOMP_TOL 1e-6

static void check_motion(const double H[9], const cpose_homography_motion *m, int caller_sign, int idx)
{
    FZ_REQUIRE(fz_finite(m->R, 9) && fz_finite(m->t_over_d, 3) && fz_finite(m->normal, 3), "motion %d not finite", idx);
    fz_check_rotation(m->R);
    double M[9];
    if (m->pure_rotation) {
        FZ_REQUIRE(fz_maxabs(m->t_over_d, 3) == 0 && fz_maxabs(m->normal, 3) == 0, "pure rotation with t/n != 0");
    } else {
        double nl = fz_norm3(m->normal);
        FZ_REQUIRE(fabs(nl - 1) <= 1e-9, "motion %d: normal not unit (%.17g)", idx, nl);
    }
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) M[3 * i + j] = m->R[3 * i + j] + m->t_over_d[i] * m->normal[j];
    double mu, res = proportional(H, M, &mu);
    fz_note_res(res);
    FZ_REQUIRE(res <= RECOMP_TOL, "motion %d does not recompose H: relative residual %.3e", idx, res);
    if (caller_sign) FZ_REQUIRE(mu > 0, "motion %d recomposes -H (mu = %g) although the caller's sign is kept", idx, mu);
}

static void fill_points(fz_in *in, int mode, uint64_t *seed, const truth *T, size_t n)
{
    if (mode < 2) {
        fz_fill(in, mode, X1, (int)(3 * n));
        fz_fill(in, mode, X2, (int)(3 * n));
    } else {
        make_points(seed, T, n);
        if (mode == 2 && n > 0) {
            uint8_t w = fz_u8(in);
            fz_perturb(in, (w & 1) ? X1 : X2, (int)n, 3);
            if (w & 2) fz_perturb(in, (w & 4) ? X2 : X1, (int)n, 3);
        }
    }
    fz_track("x1", X1, (int)n, 3);
    fz_track("x2", X2, (int)n, 3);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_in in;
    fz_init(&in, data, size);
    int sel = fz_select(&in);
    int mode = fz_u8(&in) & 3;
    uint64_t seed = fz_u64(&in);
    uint8_t nullsel = fz_u8(&in);
    int null_arg = nullsel < 4 ? 1 + nullsel % 3 : 0;
    truth T;
    make_truth(&in, &seed, &T);
    double H[9];

    if (sel == 0) {
        size_t n = 4 + fz_u8(&in) % 28;
        uint8_t nb = fz_u8(&in);
        if (nb < 12) n = nb % 4;            /* too few */
        else if (nb < 20) n = 32 + nb * 2; /* many (least squares, streaming) */
        if (n > NMAX) n = NMAX;
        fill_points(&in, mode, &seed, &T, n);
        int r = cpose_homography_dlt(null_arg == 1 ? NULL : X1, null_arg == 2 ? NULL : X2, n, null_arg == 3 ? NULL : H);
        static const int ok[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_TOO_FEW_POINTS, CPOSE_ERR_NONFINITE, CPOSE_ERR_DEGENERATE, 0};
        fz_check_ret(r, 0, 0, ok);
        if (null_arg) { FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG, "NULL gave %d", r); return 0; }
        if (n < 4) { FZ_REQUIRE(r == CPOSE_ERR_TOO_FEW_POINTS, "n = %zu gave %d", n, r); return 0; }
        int fin = fz_finite(X1, (int)(3 * n)) && fz_finite(X2, (int)(3 * n));
        if (!fin) { fz_nonfinite_ret(r); return 0; }
        if (r < 0) return 0;
        fz_ok_count[sel]++;
        FZ_REQUIRE(fz_finite(H, 9), "non-finite H");
        double f = 0;
        for (int i = 0; i < 9; ++i) f += H[i] * H[i];
        FZ_REQUIRE(fabs(sqrt(f) - 1) <= 1e-12, "|H|_F = %.17g", sqrt(f));
        int pos = 0, neg = 0;
        double worst = 0;
        for (size_t i = 0; i < n; ++i) {
            double y[3], c[3];
            for (int r2 = 0; r2 < 3; ++r2) y[r2] = H[3 * r2] * X1[3 * i] + H[3 * r2 + 1] * X1[3 * i + 1] + H[3 * r2 + 2] * X1[3 * i + 2];
            double s = fz_dot(X2 + 3 * i, y);
            pos += s > 0;
            neg += s < 0;
            fz_cross(X2 + 3 * i, y, c);
            double den = fz_norm3(X2 + 3 * i) * fz_norm3(X1 + 3 * i);
            if (den > 0 && fz_norm3(c) / den > worst) worst = fz_norm3(c) / den;
        }
        FZ_REQUIRE(pos >= neg, "sign of H: %d pairs with x2^T H x1 > 0, %d < 0", pos, neg);
        if (mode == 3) { /* exact data: every pair transfers */
            fz_note_res(worst);
            FZ_REQUIRE(worst <= 1e-8, "exact data: transfer residual %.3e", worst);
        }
        return 0;
    }

    if (sel == 1 || sel == 2) {
        if (mode < 2) fz_fill(&in, mode, H, 9);
        else {
            double lam = (fz_u8(&in) & 1 ? 1 : -1) * ldexp(1.0 + fz_unif(&seed), (int)(int8_t)fz_u8(&in) % 60);
            for (int i = 0; i < 9; ++i) H[i] = lam * T.H[i];
            if (mode == 2) fz_perturb(&in, H, 3, 3);
        }
        fz_track("H", H, 3, 3);
        cpose_homography_motion out[4];
        size_t n = 0;
        int r;
        if (sel == 1) {
            r = cpose_homography_decompose(null_arg == 1 ? NULL : H, NULL, NULL, (size_t)fz_u8(&in), null_arg == 3 ? NULL : out);
        } else {
            n = fz_u8(&in) % 40;
            fill_points(&in, mode == 3 ? 3 : (mode == 2 ? 3 : mode), &seed, &T, n);
            int half = null_arg == 2 ? 1 + (fz_u8(&in) & 1) : 0; /* one of x1/x2 NULL: invalid */
            r = cpose_homography_decompose(null_arg == 1 ? NULL : H, half == 1 ? NULL : X1, half == 2 ? NULL : X2, n,
                                           null_arg == 3 ? NULL : out);
        }
        static const int ok[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_NONFINITE, CPOSE_ERR_DEGENERATE, CPOSE_ERR_NO_SOLUTION,
                                 CPOSE_ERR_TOO_FEW_POINTS, 0};
        fz_check_ret(r, 0, 4, ok);
        if (null_arg && !(sel == 1 && null_arg == 2)) { FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG, "NULL gave %d", r); return 0; }
        int fin = fz_finite(H, 9) && (sel == 1 || (fz_finite(X1, (int)(3 * n)) && fz_finite(X2, (int)(3 * n))));
        if (!fin) { if (!(sel == 2 && n == 0)) fz_nonfinite_ret(r); return 0; }
        if (r < 0) return 0;
        FZ_REQUIRE(r >= 1, "decompose returned 0 solutions as success");
        fz_ok_count[sel]++;
        if (fz_skip_extreme(H, 9)) return 0;
        for (int q = 0; q < r; ++q) check_motion(H, &out[q], sel == 1, q);
        if (sel == 1 && r > 1) FZ_REQUIRE(r == 4, "without points: 4 solutions (or 1 pure rotation), got %d", r);
        return 0;
    }

    /* known plane: plane (pi_bar, pi_0) with pi_bar = n * a, pi_0 = d * a (any scale a, any sign) */
    double plane[4];
    if (mode < 2) {
        fz_fill(&in, mode, H, 9);
        fz_fill(&in, mode, plane, 4);
    } else {
        double a = (fz_u8(&in) & 1 ? 1 : -1) * ldexp(1.0 + fz_unif(&seed), (int)(int8_t)fz_u8(&in) % 40);
        for (int k = 0; k < 3; ++k) plane[k] = T.n[k] * a;
        plane[3] = T.d * a;
        double lam = ldexp(1.0 + fz_unif(&seed), (int)(int8_t)fz_u8(&in) % 60); /* positive: the caller's sign */
        for (int i = 0; i < 9; ++i) H[i] = lam * T.H[i];
        if (mode == 2) {
            if (fz_u8(&in) & 1) fz_perturb(&in, H, 3, 3);
            else fz_perturb(&in, plane, 1, 4);
        }
    }
    fz_track("H", H, 3, 3);
    fz_track("plane", plane, 1, 4);
    cpose_pose P;
    int r = cpose_homography_decompose_known_plane(null_arg == 1 ? NULL : H, null_arg == 2 ? NULL : plane, null_arg == 3 ? NULL : &P);
    static const int ok[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_NONFINITE, CPOSE_ERR_DEGENERATE, 0};
    fz_check_ret(r, 1, 1, ok);
    if (null_arg) { FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG, "NULL gave %d", r); return 0; }
    int fin = fz_finite(H, 9) && fz_finite(plane, 4);
    if (!fin) { fz_nonfinite_ret(r); return 0; }
    if (plane[3] == 0) FZ_REQUIRE(r == CPOSE_ERR_DEGENERATE, "pi_0 = 0 gave %d", r);
    if (r < 0) return 0;
    FZ_REQUIRE(r == 1, "known plane returned %d", r);
    fz_ok_count[sel]++;
    FZ_REQUIRE(fz_finite(P.R, 9) && fz_finite(P.t, 3), "pose not finite");
    if (fz_skip_extreme(H, 9) || fz_skip_extreme(plane, 4)) return 0;
    fz_check_rotation(P.R);
    if (mode == 3) { /* exact: H ~ lambda (R + t pi_bar^T / pi_0), lambda > 0 */
        double M[9], mu;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) M[3 * i + j] = P.R[3 * i + j] + P.t[i] * plane[j] / plane[3];
        double res = proportional(H, M, &mu);
        fz_note_res(res);
        FZ_REQUIRE(res <= RECOMP_TOL && mu > 0, "known plane: exact H not recomposed (res %.3e, mu %g)", res, mu);
    }
    return 0;
}
