/* libFuzzer harness: every public kernel of include/cpose/linalg.h and the core (types.h).
 * Selector byte (or FZ_ONLY=<name>) picks the kernel; see fuzz_common.h for the input layout.
 * Checks: the return value is OK or a documented status, non-finite input of a status-returning
 * kernel gives CPOSE_ERR_NONFINITE (or INVALID_ARG for bad sizes), and on success the defining
 * equations hold (A V = V W, V^T V = I, A X = B, P A = L U through the solve, optimality of Kabsch,
 * ...), all relative to the data scale. */
#include "fuzz_common.h"

#ifndef DBL_TRUE_MIN /* C11; the harnesses are C99 */
#define DBL_TRUE_MIN 4.9406564584124654e-324
#endif

static const char *const names[] = {
    "vec3_cross", "vec3_dot", "vec3_norm", "mat3_skew", "mat3_mul", "mat3_mul_tn", "mat3_mul_nt",
    "mat3_vec", "mat3_transpose", "mat3_det", "mat3_inv", "mat3_is_rotation", "rotation_angle",
    "mat3_nearest_rotation", "kabsch", "sym3_eig", "svd_jacobi", "nullspace", "lu_factor", "lu_solve",
    "eig", "sym_eig", "core_status"};
enum { NENT = (int)(sizeof names / sizeof names[0]) };

FZ_HARNESS_INIT(names, NENT)

#define EPS DBL_EPSILON

/* Fill a[0..n) for the given mode; modes 2/3 use Gaussian entries (then optionally perturbed). */
static void fill_mat(fz_in *in, int mode, uint64_t *seed, double *a, int rows, int cols)
{
    int n = rows * cols;
    if (mode < 2) {
        fz_fill(in, mode, a, n);
        fz_track("input", a, rows, cols);
        return;
    }
    double sc = ldexp(1.0, (int)(int8_t)fz_u8(in) % 40);
    for (int i = 0; i < n; ++i) a[i] = fz_normal(seed) * sc;
    if (mode == 2) fz_perturb(in, a, rows, cols);
    fz_track("input", a, rows, cols);
}

/* Compare a computed value with a reference when the reference and its error bound are finite. */
static void near(double got, double ref, double bound, const char *what)
{
    if (!isfinite(ref) || !isfinite(bound)) return;
    FZ_REQUIRE(fabs(got - ref) <= bound, "%s: got %.17g, ref %.17g, bound %.3e", what, got, ref, bound);
}

static void mat3_products(fz_in *in, int mode, uint64_t *seed, int which)
{
    double A[9], B[9], C[9];
    fill_mat(in, mode, seed, A, 3, 3);
    fill_mat(in, mode, seed, B, 3, 3);
    if (which == 0) cpose_mat3_mul(A, B, C);
    else if (which == 1) cpose_mat3_mul_tn(A, B, C);
    else cpose_mat3_mul_nt(A, B, C);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double s = 0, b = 0;
            for (int k = 0; k < 3; ++k) {
                double a = which == 1 ? A[3 * k + i] : A[3 * i + k];
                double bb = which == 2 ? B[3 * j + k] : B[3 * k + j];
                s += a * bb;
                b += fabs(a * bb);
            }
            near(C[3 * i + j], s, 4 * EPS * b, "mat3 product");
        }
}

static void check_orthonormal_cols(const double *V, int n, int k, double tol, const char *what)
{
    for (int a = 0; a < k; ++a)
        for (int b = 0; b < k; ++b) {
            double s = 0;
            for (int i = 0; i < n; ++i) s += V[i * k + a] * V[i * k + b];
            FZ_REQUIRE(fabs(s - (a == b ? 1.0 : 0.0)) <= tol, "%s: columns %d,%d not orthonormal (%.3e)", what, a, b,
                       s - (a == b ? 1.0 : 0.0));
        }
}

static void do_kabsch(fz_in *in, int mode, uint64_t *seed)
{
    static double P[3 * 300], Q[3 * 300];
    size_t n = fz_u8(in) % 40;
    if (fz_u8(in) < 8) n = 40 + fz_u8(in); /* sometimes many points */
    double R0[9], t0[3];
    fz_rotation(seed, R0);
    for (int i = 0; i < 3; ++i) t0[i] = fz_normal(seed) * 3;
    if (mode < 2) {
        fz_fill(in, mode, P, (int)(3 * n));
        fz_fill(in, mode, Q, (int)(3 * n));
    } else {
        for (size_t i = 0; i < 3 * n; ++i) P[i] = fz_normal(seed);
        for (size_t i = 0; i < n; ++i) fz_rot_apply(R0, t0, P + 3 * i, Q + 3 * i);
        if (mode == 2 && n > 0) { fz_perturb(in, P, (int)n, 3); fz_perturb(in, Q, (int)n, 3); }
    }
    double R[9], t[3];
    int r = cpose_kabsch(fz_u8(in) == 0 ? NULL : P, Q, n, R, t);
    static const int ok[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_TOO_FEW_POINTS, CPOSE_ERR_NONFINITE,
                             CPOSE_ERR_DEGENERATE, CPOSE_ERR_NO_CONVERGENCE, 0};
    fz_check_ret(r, 0, 0, ok);
    if (r < 0) return;
    fz_ok_count[14]++;
    if (fz_skip_extreme(P, (int)(3 * n)) || fz_skip_extreme(Q, (int)(3 * n))) return;
    FZ_REQUIRE(n >= 3, "success with n = %zu", n);
    FZ_REQUIRE(fz_finite(P, (int)(3 * n)) && fz_finite(Q, (int)(3 * n)), "success on non-finite input");
    fz_check_rotation(R);
    FZ_REQUIRE(fz_finite(t, 3), "non-finite t");
    /* Optimality: the returned (R, t) is no worse than (I, best t) nor (R0, best t). Work in units
     * of the data scale so no square overflows. */
    double sc = fz_maxabs(P, (int)(3 * n));
    double sq = fz_maxabs(Q, (int)(3 * n));
    if (sq > sc) sc = sq;
    if (sc == 0) return;
    double pc[3] = {0, 0, 0}, qc[3] = {0, 0, 0};
    for (size_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) { pc[k] += P[3 * i + k] / sc / (double)n; qc[k] += Q[3 * i + k] / sc / (double)n; }
    const double I3[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const double *cand[3] = {R, I3, R0};
    double cost[3], spread = 0;
    for (int c = 0; c < 3; ++c) {
        double tc[3], Rp[3], z[3] = {0, 0, 0};
        fz_rot_apply(cand[c], z, pc, Rp);
        for (int k = 0; k < 3; ++k) tc[k] = qc[k] - Rp[k];
        if (c == 0)
            for (int k = 0; k < 3; ++k) tc[k] = t[k] / sc;
        cost[c] = 0;
        for (size_t i = 0; i < n; ++i) {
            double p[3], q[3];
            for (int k = 0; k < 3; ++k) p[k] = P[3 * i + k] / sc;
            fz_rot_apply(cand[c], tc, p, q);
            for (int k = 0; k < 3; ++k) {
                double d = Q[3 * i + k] / sc - q[k];
                cost[c] += d * d;
                if (c == 0) spread += (p[k] - pc[k]) * (p[k] - pc[k]) + (Q[3 * i + k] / sc - qc[k]) * (Q[3 * i + k] / sc - qc[k]);
            }
        }
    }
    double far = fz_maxabs(pc, 3) + fz_maxabs(qc, 3) + 1e-300;
    double tol = 1e-9 * spread + 100.0 * (double)n * EPS * (far + sqrt(spread)) * (far + sqrt(spread));
    FZ_REQUIRE(cost[0] <= cost[1] + tol && cost[0] <= cost[2] + tol,
               "Kabsch not optimal: cost %.17g vs identity %.17g vs truth %.17g (tol %.3e, n %zu)", cost[0], cost[1],
               cost[2], tol, n);
}

static void do_sym3(fz_in *in, int mode, uint64_t *seed)
{
    double A[9], w[3], V[9];
    fill_mat(in, mode, seed, A, 3, 3);
    if (fz_u8(in) & 1) /* symmetric input (the documented domain); else any matrix: crash-only */
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < i; ++j) A[3 * j + i] = A[3 * i + j];
    else if (mode == 3) { /* repeated eigenvalues: Q diag(a, a, b) Q^T */
        double Qr[9], d[3] = {fz_normal(seed), 0, fz_normal(seed)};
        d[1] = (fz_u8(in) & 1) ? d[0] : d[0] * (1 + ldexp(1.0, -(fz_u8(in) % 52)));
        fz_rotation(seed, Qr);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                A[3 * i + j] = 0;
                for (int k = 0; k < 3; ++k) A[3 * i + j] += Qr[3 * i + k] * d[k] * Qr[3 * j + k];
            }
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < i; ++j) A[3 * j + i] = A[3 * i + j];
    }
    int sym = A[1] == A[3] && A[2] == A[6] && A[5] == A[7];
    int withV = fz_u8(in) & 1;
    int r = cpose_sym3_eig(A, w, withV ? V : NULL);
    static const int ok[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_NONFINITE, CPOSE_ERR_NO_CONVERGENCE, 0};
    fz_check_ret(r, 0, 0, ok);
    if (!fz_finite(A, 9)) { fz_nonfinite_ret(r); return; }
    if (r < 0 || !sym) return;
    fz_ok_count[15]++;
    if (fz_skip_extreme(A, 9)) return;
    FZ_REQUIRE(fz_finite(w, 3) && w[0] <= w[1] && w[1] <= w[2], "eigenvalues not finite ascending: %g %g %g", w[0],
               w[1], w[2]);
    double m = fz_maxabs(A, 9);
    if (m == 0) m = 1;
    if (m < 1e-290) return; /* subnormal entries carry fewer than 53 bits: no relative accuracy to check */
    near(w[0] / m + w[1] / m + w[2] / m, A[0] / m + A[4] / m + A[8] / m, 1e-12 * 3, "trace / max|a|");
    if (!withV) return;
    check_orthonormal_cols(V, 3, 3, 1e-12, "sym3_eig V");
    double det;
    fz_orth_err(V, &det);
    FZ_REQUIRE(det > 0, "sym3_eig V not right-handed (det %g)", det);
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
            double s = 0;
            for (int k = 0; k < 3; ++k) s += A[3 * i + k] / m * V[3 * k + j];
            FZ_REQUIRE(fabs(s - w[j] / m * V[3 * i + j]) <= 1e-11, "sym3_eig residual %.3e (col %d)",
                       fabs(s - w[j] / m * V[3 * i + j]), j);
        }
}

static int dims(fz_in *in, int max)
{
    uint8_t b = fz_u8(in);
    if (b < 6) return (int)(int8_t)fz_u8(in); /* out of range, negative */
    return 1 + b % max;
}

static void do_svd(fz_in *in, int mode, uint64_t *seed, int nullsp)
{
    double A[CPOSE_SVD_MAX_M * CPOSE_SVD_MAX_N + 64], s[CPOSE_SVD_MAX_N + 8], V[(CPOSE_SVD_MAX_N + 8) * (CPOSE_SVD_MAX_N + 8)];
    double basis[(CPOSE_SVD_MAX_N + 8) * (CPOSE_SVD_MAX_N + 8)];
    int m = dims(in, CPOSE_SVD_MAX_M + 1), n = dims(in, CPOSE_SVD_MAX_N + 1);
    int mm = m < 1 ? 1 : (m > CPOSE_SVD_MAX_M ? CPOSE_SVD_MAX_M : m);
    int nn = n < 1 ? 1 : (n > CPOSE_SVD_MAX_N ? CPOSE_SVD_MAX_N : n);
    fill_mat(in, mode, seed, A, mm, nn);
    if (mode == 3 && nn > 1) { /* exact rank deficiency: duplicate / combine columns */
        int c = fz_u8(in) % nn, d = fz_u8(in) % nn;
        for (int i = 0; i < mm; ++i) A[i * nn + c] = 2 * A[i * nn + d] - A[i * nn + (d + 1) % nn];
    }
    int valid = m >= 1 && n >= 1 && m <= CPOSE_SVD_MAX_M && n <= CPOSE_SVD_MAX_N;
    int r, k = 0;
    static const int ok[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_NONFINITE, CPOSE_ERR_NO_CONVERGENCE, 0};
    int withV = fz_u8(in) & 1;
    if (!valid) { m = mm; n = nn; valid = 0; }
    if (nullsp) {
        k = dims(in, n + 1);
        r = cpose_nullspace(A, valid ? m : (fz_u8(in) & 1 ? -m : 99), n, k, basis, withV ? s : NULL);
        fz_check_ret(r, 0, 0, ok);
        if (!valid || k < 1 || k > n) { FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG, "bad size gave %d", r); return; }
    } else {
        r = cpose_svd_jacobi(A, valid ? m : (fz_u8(in) & 1 ? -m : 99), n, s, withV ? V : NULL);
        fz_check_ret(r, 0, 0, ok);
        if (!valid) { FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG, "bad size gave %d", r); return; }
    }
    if (!fz_finite(A, m * n)) { fz_nonfinite_ret(r); return; }
    if (r < 0) return;
    fz_ok_count[nullsp ? 17 : 16]++;
    if (fz_skip_extreme(A, m * n)) return;
    double am = fz_maxabs(A, m * n);
    if (am == 0) am = 1;
    if (nullsp) {
        check_orthonormal_cols(basis, n, k, 1e-12 * n, "nullspace basis");
        double smax = withV ? s[0] : 0;
        for (int j = 0; j < k; ++j) {
            double nr = 0;
            for (int i = 0; i < m; ++i) {
                double acc = 0;
                for (int l = 0; l < n; ++l) acc += A[i * n + l] / am * basis[l * k + j];
                nr += acc * acc;
            }
            nr = sqrt(nr);
            if (withV) {
                /* + ulp of the subnormal range: a returned s below DBL_MIN carries an absolute
                 * rounding of up to DBL_TRUE_MIN / 2 (all-subnormal input) */
                FZ_REQUIRE(nr <= s[n - k + j] / am * (1 + 1e-8) + 1e-12 * (smax / am) * n + DBL_TRUE_MIN / am,
                           "null vector %d: |A b| = %.3e > s = %.3e", j, nr, s[n - k + j] / am);
            } else {
                (void)smax;
            }
        }
        return;
    }
    double fro = 0, ss = 0;
    for (int i = 0; i < m * n; ++i) fro += (A[i] / am) * (A[i] / am);
    for (int j = 0; j < n; ++j) {
        FZ_REQUIRE(isfinite(s[j]) && s[j] >= 0 && (j == 0 || s[j] <= s[j - 1]), "singular values not descending >= 0");
        if (j >= m) FZ_REQUIRE(s[j] == 0, "s[%d] = %g should be 0 for m = %d", j, s[j], m);
        ss += (s[j] / am) * (s[j] / am);
    }
    /* singular values in the subnormal range are rounded to multiples of DBL_TRUE_MIN */
    double sub = DBL_TRUE_MIN / am;
    near(ss, fro, 1e-12 * fro * n + 1e-300 + n * sub * (2.0 * sqrt(fro) + sub), "sum s^2 = |A|_F^2");
    if (!withV) return;
    check_orthonormal_cols(V, n, n, 1e-12 * n, "svd V");
    for (int j = 0; j < n; ++j) {
        double nr = 0;
        for (int i = 0; i < m; ++i) {
            double acc = 0;
            for (int l = 0; l < n; ++l) acc += A[i * n + l] / am * V[l * n + j];
            nr += acc * acc;
        }
        near(sqrt(nr), s[j] / am, 1e-11 * (s[0] / am) * n + 1e-300 + sub, "|A v_j| = s_j");
    }
}

static void do_lu(fz_in *in, int mode, uint64_t *seed, int solve)
{
    double A[CPOSE_LU_MAX_N * CPOSE_LU_MAX_N + 64], LU[CPOSE_LU_MAX_N * CPOSE_LU_MAX_N + 64];
    double B[CPOSE_LU_MAX_N * 4 + 64], X[CPOSE_LU_MAX_N * 4 + 64], rcond = -1;
    int piv[CPOSE_LU_MAX_N + 8];
    int n = dims(in, CPOSE_LU_MAX_N + 1);
    int nn = n < 1 ? 1 : (n > CPOSE_LU_MAX_N ? CPOSE_LU_MAX_N : n);
    int valid = n >= 1 && n <= CPOSE_LU_MAX_N;
    fill_mat(in, mode, seed, A, nn, nn);
    memcpy(LU, A, sizeof(double) * (size_t)(nn * nn));
    int withr = fz_u8(in) & 1;
    int r = cpose_lu_factor(LU, valid ? n : (n < 1 ? n : 99), piv, withr ? &rcond : NULL);
    static const int ok[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_NONFINITE, CPOSE_ERR_SINGULAR, 0};
    fz_check_ret(r, 0, 0, ok);
    if (!valid) { FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG, "bad n gave %d", r); return; }
    if (!fz_finite(A, n * n)) { fz_nonfinite_ret(r); return; }
    if (r < 0) return;
    if (!solve) fz_ok_count[18]++;
    if (fz_skip_extreme(A, n * n)) return;
    FZ_REQUIRE(fz_finite(LU, n * n), "non-finite factors");
    for (int i = 0; i < n; ++i) FZ_REQUIRE(piv[i] >= i && piv[i] < n, "pivot %d out of range: %d", i, piv[i]);
    if (withr) FZ_REQUIRE(rcond >= 0 && rcond <= 1 + 1e-12, "rcond %g outside [0, 1]", rcond);
    int nrhs = 1 + fz_u8(in) % 4;
    fill_mat(in, mode == 3 ? 3 : 2, seed, B, n, nrhs);
    if (!fz_finite(B, n * nrhs)) for (int i = 0; i < n * nrhs; ++i) B[i] = fz_normal(seed);
    memcpy(X, B, sizeof(double) * (size_t)(n * nrhs));
    r = cpose_lu_solve(LU, n, piv, X, nrhs);
    static const int oks[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_NONFINITE, CPOSE_ERR_SINGULAR, 0};
    fz_check_ret(r, 0, 0, oks);
    if (r < 0 || !solve) return;
    fz_ok_count[19]++;
    if (!fz_finite(X, n * nrhs)) return; /* overflow of an ill-conditioned solve: allowed */
    if (fz_extreme(X, n * nrhs) || fz_extreme(B, n * nrhs)) return; /* denormal range: no relative accuracy */
    /* Normwise backward error |A X - B| <= c n eps (|A| |X| + |B|), growth factor <= 2^(n-1). */
    double am = fz_maxabs(A, n * n), xm = fz_maxabs(X, n * nrhs), bm = fz_maxabs(B, n * nrhs);
    if (!(am > 0) || !isfinite(am * xm)) return;
    for (int i = 0; i < n; ++i)
        for (int c = 0; c < nrhs; ++c) {
            double acc = 0;
            for (int k = 0; k < n; ++k) acc += (A[i * n + k] / am) * (X[k * nrhs + c] / xm);
            double res = fabs(acc - B[i * nrhs + c] / am / xm);
            double tol = 1e-9 * n * (1.0 + bm / am / xm) * ldexp(1.0, n > 8 ? 8 : n);
            FZ_REQUIRE(res <= tol || !isfinite(tol), "LU solve backward error %.3e > %.3e (n %d)", res, tol, n);
        }
}

static void do_eig(fz_in *in, int mode, uint64_t *seed, int sym)
{
    enum { NM = CPOSE_SYMEIG_MAX_N };
    static double A[NM * NM + 64], V[NM * NM + 64];
    double wr[NM + 8], wi[NM + 8];
    int lim = sym ? CPOSE_SYMEIG_MAX_N : CPOSE_EIG_MAX_N;
    int n = dims(in, lim + 1);
    int nn = n < 1 ? 1 : (n > lim ? lim : n);
    int valid = n >= 1 && n <= lim;
    fill_mat(in, mode, seed, A, nn, nn);
    if (mode == 3 && nn > 2 && (fz_u8(in) & 1)) { /* companion-like / defective structure */
        for (int i = 0; i < nn * nn; ++i) A[i] = 0;
        for (int i = 1; i < nn; ++i) A[i * nn + i - 1] = 1;
        for (int i = 0; i < nn; ++i) A[i] = fz_normal(seed);
    }
    int withV = fz_u8(in) & 1;
    int r;
    int nc = valid ? n : (n < 1 ? n : lim + 5);
    if (sym) r = cpose_sym_eig(A, nc, wr, withV ? V : NULL);
    else r = cpose_eig(A, nc, wr, wi, withV ? V : NULL);
    static const int ok[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_NONFINITE, CPOSE_ERR_NO_CONVERGENCE, 0};
    fz_check_ret(r, 0, 0, ok);
    if (!valid) { FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG, "bad n gave %d", r); return; }
    /* sym_eig reads the lower triangle only: finiteness is judged there. */
    int fin = 1;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < (sym ? i + 1 : n); ++j) fin &= isfinite(A[i * n + j]) != 0;
    if (!fin) { fz_nonfinite_ret(r); return; }
    if (r < 0) return;
    fz_ok_count[sym ? 21 : 20]++;
    if (fz_skip_extreme(A, n * n)) return;
    double am = 0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < (sym ? i + 1 : n); ++j) if (fabs(A[i * n + j]) > am) am = fabs(A[i * n + j]);
    if (am == 0) am = 1;
    if (am < 1e-290) return; /* subnormal entries: no relative accuracy to check */
    double tr = 0, sw = 0;
    for (int i = 0; i < n; ++i) { tr += A[i * n + i] / am; sw += wr[i] / am; }
    FZ_REQUIRE(fz_finite(wr, n), "non-finite eigenvalues");
    near(sw, tr, 1e-9 * n + 1e-300, "sum of eigenvalues = trace");
    if (sym) {
        for (int i = 1; i < n; ++i) FZ_REQUIRE(wr[i - 1] <= wr[i], "sym_eig eigenvalues not ascending");
    } else {
        FZ_REQUIRE(fz_finite(wi, n), "non-finite imaginary parts");
        for (int i = 0; i < n; ++i)
            if (wi[i] != 0) {
                FZ_REQUIRE(i + 1 < n && wi[i] > 0 && wi[i + 1] == -wi[i] && wr[i + 1] == wr[i],
                           "complex pair %d not adjacent/conjugate (positive first)", i);
                ++i;
            }
    }
    if (!withV) return;
    FZ_REQUIRE(fz_finite(V, n * n), "non-finite eigenvectors");
    if (sym) check_orthonormal_cols(V, n, n, 1e-11 * n, "sym_eig V");
    for (int j = 0; j < n; ++j) {
        if (!sym && wi[j] != 0) {
            for (int i = 0; i < n; ++i) FZ_REQUIRE(V[i * n + j] == 0, "complex eigenvector column not zero");
            continue;
        }
        double nv = 0, res = 0;
        for (int i = 0; i < n; ++i) {
            double acc = 0;
            for (int k = 0; k < n; ++k) {
                double a = sym ? (k <= i ? A[i * n + k] : A[k * n + i]) : A[i * n + k];
                acc += a / am * V[k * n + j];
            }
            acc -= wr[j] / am * V[i * n + j];
            res += acc * acc;
            nv += V[i * n + j] * V[i * n + j];
        }
        if (sym || nv > 0) {
            if (sqrt(res) > (sym ? 1e-11 : 1e-8) * n) {
                fz_dump("A", A, n, n); fz_dump("wr", wr, 1, n); if (!sym) fz_dump("wi", wi, 1, n); fz_dump("V", V, n, n);
            }
            FZ_REQUIRE(fabs(sqrt(nv) - 1) <= 1e-10, "eigenvector %d not unit (%.17g)", j, sqrt(nv));
            FZ_REQUIRE(sqrt(res) <= (sym ? 1e-11 : 1e-8) * n, "eigen residual %.3e (col %d, n %d)", sqrt(res), j, n);
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_in in;
    fz_init(&in, data, size);
    int sel = fz_select(&in);
    int mode = fz_u8(&in) & 3;
    uint64_t seed = fz_u64(&in);
    double a[9], b[9], c[9], d;
    switch (sel) {
    case 0: /* cross, also in place (documented aliasing) */
        fill_mat(&in, mode, &seed, a, 1, 3);
        fill_mat(&in, mode, &seed, b, 1, 3);
        cpose_vec3_cross(a, b, c);
        for (int i = 0; i < 3; ++i) {
            int j = (i + 1) % 3, k = (i + 2) % 3;
            near(c[i], a[j] * b[k] - a[k] * b[j], 2 * EPS * (fabs(a[j] * b[k]) + fabs(a[k] * b[j])), "cross");
        }
        memcpy(c, a, sizeof a[0] * 3);
        cpose_vec3_cross(c, b, c);
        for (int i = 0; i < 3; ++i) {
            int j = (i + 1) % 3, k = (i + 2) % 3;
            near(c[i], a[j] * b[k] - a[k] * b[j], 2 * EPS * (fabs(a[j] * b[k]) + fabs(a[k] * b[j])), "cross in place");
        }
        fz_ok_count[sel]++;
        break;
    case 1:
        fill_mat(&in, mode, &seed, a, 1, 3);
        fill_mat(&in, mode, &seed, b, 1, 3);
        d = cpose_vec3_dot(a, b);
        near(d, a[0] * b[0] + a[1] * b[1] + a[2] * b[2], 3 * EPS * (fabs(a[0] * b[0]) + fabs(a[1] * b[1]) + fabs(a[2] * b[2])), "dot");
        fz_ok_count[sel]++;
        break;
    case 2:
        fill_mat(&in, mode, &seed, a, 1, 3);
        d = cpose_vec3_norm(a);
        if (fz_finite(a, 3)) {
            double ref = fz_norm3(a);
            FZ_REQUIRE(isfinite(d) || !isfinite(ref), "norm overflowed: %g", d);
            near(d, ref, 4 * EPS * ref, "norm");
            FZ_REQUIRE(d >= 0, "negative norm");
        }
        fz_ok_count[sel]++;
        break;
    case 3:
        fill_mat(&in, mode, &seed, a, 1, 3);
        cpose_mat3_skew(a, b);
        {
            const double S[9] = {0, -a[2], a[1], a[2], 0, -a[0], -a[1], a[0], 0};
            for (int i = 0; i < 9; ++i) FZ_REQUIRE(b[i] == S[i] || (b[i] != b[i] && S[i] != S[i]), "skew entry %d", i);
        }
        fz_ok_count[sel]++;
        break;
    case 4: case 5: case 6:
        mat3_products(&in, mode, &seed, sel - 4);
        fz_ok_count[sel]++;
        break;
    case 7:
        fill_mat(&in, mode, &seed, a, 3, 3);
        fill_mat(&in, mode, &seed, b, 1, 3);
        cpose_mat3_vec(a, b, c);
        for (int i = 0; i < 3; ++i)
            near(c[i], a[3 * i] * b[0] + a[3 * i + 1] * b[1] + a[3 * i + 2] * b[2],
                 3 * EPS * (fabs(a[3 * i] * b[0]) + fabs(a[3 * i + 1] * b[1]) + fabs(a[3 * i + 2] * b[2])), "mat3_vec");
        fz_ok_count[sel]++;
        break;
    case 8:
        fill_mat(&in, mode, &seed, a, 3, 3);
        cpose_mat3_transpose(a, b);
        memcpy(c, a, sizeof c);
        cpose_mat3_transpose(c, c); /* in place is documented */
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                FZ_REQUIRE(memcmp(&b[3 * i + j], &a[3 * j + i], sizeof(double)) == 0, "transpose");
                FZ_REQUIRE(memcmp(&c[3 * i + j], &a[3 * j + i], sizeof(double)) == 0, "transpose in place");
            }
        fz_ok_count[sel]++;
        break;
    case 9:
        fill_mat(&in, mode, &seed, a, 3, 3);
        d = cpose_mat3_det(a);
        {
            double t1 = a[0] * (a[4] * a[8] - a[5] * a[7]), t2 = a[1] * (a[3] * a[8] - a[5] * a[6]),
                   t3 = a[2] * (a[3] * a[7] - a[4] * a[6]);
            double bnd = 0;
            for (int i = 0; i < 3; ++i) {
                int j = (i + 1) % 3, k = (i + 2) % 3;
                bnd += fabs(a[i]) * (fabs(a[3 + j] * a[6 + k]) + fabs(a[3 + k] * a[6 + j]));
            }
            near(d, t1 - t2 + t3, 8 * EPS * bnd, "det");
        }
        fz_ok_count[sel]++;
        break;
    case 10: {
        fill_mat(&in, mode, &seed, a, 3, 3);
        int r = cpose_mat3_inv(fz_u8(&in) == 0 ? NULL : a, b);
        static const int ok[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_NONFINITE, CPOSE_ERR_SINGULAR, 0};
        fz_check_ret(r, 0, 0, ok);
        if (r == 0 && !fz_finite(a, 9)) FZ_REQUIRE(0, "success on non-finite input");
        if (r == 0 && !fz_skip_extreme(a, 9)) {
            fz_ok_count[sel]++;
            FZ_REQUIRE(fz_finite(b, 9), "non-finite inverse");
            double am = fz_maxabs(a, 9), bm = fz_maxabs(b, 9);
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) {
                    double s = 0;
                    for (int k = 0; k < 3; ++k) s += (a[3 * i + k] / am) * (b[3 * k + j] / bm);
                    FZ_REQUIRE(fabs(s - (i == j ? 1.0 / (am * bm) : 0.0)) <= 1e-9 || !isfinite(1.0 / (am * bm)),
                               "A inv(A) != I (entry %d,%d: %.3e)", i, j, fabs(s - (i == j ? 1.0 / (am * bm) : 0.0)));
                }
        }
        break;
    }
    case 11: {
        if (mode >= 2) fz_rotation(&seed, a);
        else fz_fill(&in, mode, a, 9);
        if (mode == 2) fz_perturb(&in, a, 3, 3);
        double tol = fz_double(&in);
        if (fz_u8(&in) & 1) tol = ldexp(1.0, -(fz_u8(&in) % 60));
        int r = cpose_mat3_is_rotation(a, tol);
        FZ_REQUIRE(r == 0 || r == 1, "is_rotation returned %d", r);
        double det, e = fz_orth_err(a, &det);
        if (r == 1 && isfinite(tol)) {
            fz_ok_count[sel]++;
            FZ_REQUIRE(fz_finite(a, 9) && e <= tol * (1 + 1e-9) + 8 * EPS && fabs(det - 1) <= tol * (1 + 1e-9) + 8 * EPS,
                       "is_rotation accepted |R^T R - I| = %.3e, det %.17g at tol %.3e", e, det, tol);
        } else if (fz_finite(a, 9) && isfinite(tol)) {
            FZ_REQUIRE(!(e <= tol * 0.5 - 16 * EPS && fabs(det - 1) <= tol * 0.5 - 16 * EPS),
                       "is_rotation rejected a rotation (err %.3e, det %.17g, tol %.3e)", e, det, tol);
        }
        break;
    }
    case 12: {
        double th = 0;
        if (mode >= 2) {
            double ax[3] = {fz_normal(&seed), fz_normal(&seed), fz_normal(&seed)}, nrm = fz_norm3(ax);
            if (nrm < 1e-9) { ax[0] = 1; ax[1] = ax[2] = 0; nrm = 1; }
            th = fz_unif(&seed) * 3.141592653589793;
            if (fz_u8(&in) & 1) th = ldexp(1.0, -(fz_u8(&in) % 60));
            if (fz_u8(&in) < 32) th = 3.141592653589793 - ldexp(1.0, -(fz_u8(&in) % 50));
            double q[4] = {cos(th / 2), sin(th / 2) * ax[0] / nrm, sin(th / 2) * ax[1] / nrm, sin(th / 2) * ax[2] / nrm};
            double w = q[0], x = q[1], y = q[2], z = q[3];
            double Rr[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
                            2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                            2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)};
            fz_rotation(&seed, a);
            cpose_mat3_mul(a, Rr, b); /* b = a Rr: angle(a, b) = th */
        } else {
            fz_fill(&in, mode, a, 9);
            fz_fill(&in, mode, b, 9);
        }
        d = cpose_rotation_angle(a, b);
        if (fz_finite(a, 9) && fz_finite(b, 9) && isfinite(d)) FZ_REQUIRE(d >= 0 && d <= 3.1415926535897936, "angle %g", d);
        if (mode >= 2) FZ_REQUIRE(fabs(d - th) <= 1e-7 * (th > 3.1 ? 100 : 1) + 1e-15, "angle %.17g vs %.17g", d, th);
        fz_ok_count[sel]++;
        break;
    }
    case 13: {
        double R0[9];
        fz_rotation(&seed, R0);
        if (mode >= 2) { /* A = R0 S, S symmetric positive definite: the polar factor is R0 */
            double S[9], Qs[9], e3[3];
            fz_rotation(&seed, Qs);
            for (int i = 0; i < 3; ++i) e3[i] = 0.5 + 1.5 * fz_unif(&seed);
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) {
                    S[3 * i + j] = 0;
                    for (int k = 0; k < 3; ++k) S[3 * i + j] += Qs[3 * i + k] * e3[k] * Qs[3 * j + k];
                }
            cpose_mat3_mul(R0, S, a);
            double sc = ldexp(1.0, (int)(int8_t)fz_u8(&in) * 4);
            for (int i = 0; i < 9; ++i) a[i] *= sc;
            if (mode == 2) fz_perturb(&in, a, 3, 3);
        } else {
            fz_fill(&in, mode, a, 9);
        }
        int r = cpose_mat3_nearest_rotation(a, b);
        static const int ok[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_NONFINITE, CPOSE_ERR_DEGENERATE, CPOSE_ERR_NO_CONVERGENCE, 0};
        fz_check_ret(r, 0, 0, ok);
        if (!fz_finite(a, 9)) { fz_nonfinite_ret(r); break; }
        if (r < 0) break;
        fz_ok_count[sel]++;
        fz_check_rotation(b);
        if (mode == 3) {
            double e = 0;
            for (int i = 0; i < 9; ++i) if (fabs(b[i] - R0[i]) > e) e = fabs(b[i] - R0[i]);
            FZ_REQUIRE(e <= 1e-10, "polar factor off by %.3e", e);
        }
        break;
    }
    case 14: do_kabsch(&in, mode, &seed); break;
    case 15: do_sym3(&in, mode, &seed); break;
    case 16: do_svd(&in, mode, &seed, 0); break;
    case 17: do_svd(&in, mode, &seed, 1); break;
    case 18: do_lu(&in, mode, &seed, 0); break;
    case 19: do_lu(&in, mode, &seed, 1); break;
    case 20: do_eig(&in, mode, &seed, 0); break;
    case 21: do_eig(&in, mode, &seed, 1); break;
    default: {
        int code = (int)(int32_t)(uint32_t)fz_u64(&in);
        const char *s = cpose_status_str(code);
        FZ_REQUIRE(s != NULL && strlen(s) > 0, "status string NULL/empty for %d", code);
        if (code >= 0) FZ_REQUIRE(strcmp(s, "ok") == 0, "non-negative %d not ok", code);
        FZ_REQUIRE(strcmp(cpose_version(), CPOSE_VERSION_STRING) == 0, "version");
        FZ_REQUIRE(cpose_version_number() == CPOSE_VERSION_MAJOR * 10000 + CPOSE_VERSION_MINOR * 100 + CPOSE_VERSION_PATCH,
                   "version number");
        fz_ok_count[sel]++;
        break;
    }
    }
    return 0;
}
