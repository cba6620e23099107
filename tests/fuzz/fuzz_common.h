/* Shared pieces of the cpose libFuzzer harnesses: decoding fuzz bytes into doubles, building
 * valid instances and perturbing them, and the contract checks (abort() on a violation).
 *
 * Every harness is one translation unit that includes this header; nothing here is part of the
 * library. Harness-side globals (per-entry-point execution counters) are fine: the library itself
 * has none, which the symbol check proves.
 *
 * Input layout read by every harness:
 *   [selector byte, unless FZ_ONLY=<k> is set in the environment] [mode byte] [payload...]
 * mode % 4: 0 raw doubles (any bit pattern), 1 "special" doubles (NaN, Inf, huge, tiny, denormal,
 * signed zero mixed with ordinary values), 2 valid instance + 1..4 perturbations, 3 exact valid
 * instance (strong checks: the solver's equations must hold on the true data too).
 * When the payload runs out, values come from a PRNG seeded by the input, so short inputs still
 * produce complete instances.
 */
#ifndef CPOSE_FUZZ_COMMON_H
#define CPOSE_FUZZ_COMMON_H

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cpose/cpose.h>

/* ---- input reader ------------------------------------------------------------------------- */
typedef struct {
    const uint8_t *p;
    size_t n;
    uint64_t rng; /* splitmix64 state for values beyond the payload */
} fz_in;

static inline uint64_t fz_splitmix(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static inline void fz_init(fz_in *in, const uint8_t *data, size_t size)
{
    uint64_t h = 0x243f6a8885a308d3ULL ^ (uint64_t)size;
    for (size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 0x100000001b3ULL;
    in->p = data;
    in->n = size;
    in->rng = h;
}

static inline uint8_t fz_u8(fz_in *in)
{
    if (in->n == 0) return (uint8_t)(fz_splitmix(&in->rng) >> 56);
    uint8_t v = *in->p;
    in->p++;
    in->n--;
    return v;
}

static inline uint64_t fz_u64(fz_in *in)
{
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v = (v << 8) | fz_u8(in);
    return v;
}

/* PRNG helpers for instance generation (driven by a seed read from the input). */
static inline double fz_unif(uint64_t *s) { return (double)(fz_splitmix(s) >> 11) * 0x1.0p-53; }
static inline double fz_normal(uint64_t *s)
{
    double u1 = fz_unif(s), u2 = fz_unif(s);
    if (u1 < 1e-300) u1 = 1e-300;
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

static const double fz_specials[] = {
    0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 3.0, -7.0, 1e-300, -1e-300, 1e300, -1e300, DBL_MAX, -DBL_MAX,
    DBL_MIN, -DBL_MIN, 4.9406564584124654e-324, -4.9406564584124654e-324, 1e-8, 1e8, 1e-16, 1e16,
    1.0 + DBL_EPSILON, 1.0 - DBL_EPSILON / 2, 3.141592653589793, 1e-154, 1e154, 1e-200, 1e200,
    INFINITY, -INFINITY, NAN, -NAN};
enum { FZ_NSPECIAL = (int)(sizeof fz_specials / sizeof fz_specials[0]) };

/* One double from the payload in one of several encodings (tag byte first). */
static inline double fz_double(fz_in *in)
{
    uint8_t tag = fz_u8(in);
    uint64_t bits;
    double d;
    switch (tag & 7) {
    case 0:
    case 1: /* any bit pattern: NaN payloads, Inf, denormals, huge, tiny */
        bits = fz_u64(in);
        memcpy(&d, &bits, sizeof d);
        return d;
    case 2:
        return fz_specials[fz_u8(in) % FZ_NSPECIAL];
    case 3:
        return (double)(int8_t)fz_u8(in);
    case 4: /* small mantissa, wide exponent */
        return ldexp((double)(int8_t)fz_u8(in) / 16.0, (int)(int8_t)fz_u8(in) * 8);
    case 5:
        return ((double)fz_u8(in) * 256.0 + fz_u8(in)) / 32768.0 - 1.0;
    case 6: /* denormal with random mantissa */
        bits = fz_u64(in) & 0x800fffffffffffffULL;
        memcpy(&d, &bits, sizeof d);
        return d;
    default:
        return fz_normal(&in->rng);
    }
}

/* A "special" value: mostly ordinary, sometimes pathological. */
static inline double fz_special_mix(fz_in *in)
{
    uint8_t b = fz_u8(in);
    if (b < 96) return fz_specials[b % FZ_NSPECIAL];
    if (b < 160) return (double)(int8_t)fz_u8(in) / 8.0;
    return fz_normal(&in->rng);
}

static inline void fz_fill(fz_in *in, int mode, double *a, int n)
{
    for (int i = 0; i < n; ++i) a[i] = (mode & 3) == 0 ? fz_double(in) : fz_special_mix(in);
}

/* ---- perturbations of a valid instance ----------------------------------------------------- */
/* The instance is a flat array of `rows` rows of width w (3 for points/directions). Operations
 * produce the bad classes of the contract: special values, tiny/huge relative changes, coincident
 * rows, collinear triples, zero rows, parallel rows, global scaling and far translation. */
static inline void fz_perturb(fz_in *in, double *a, int rows, int w)
{
    int np = 1 + fz_u8(in) % 4;
    for (int k = 0; k < np; ++k) {
        uint8_t op = fz_u8(in);
        int i = fz_u8(in) % rows, j = fz_u8(in) % rows, l = fz_u8(in) % rows, c = fz_u8(in) % w;
        double lam = fz_double(in);
        int e = (int)(int8_t)fz_u8(in);
        switch (op % 12) {
        case 0: a[i * w + c] = fz_specials[(unsigned)e % FZ_NSPECIAL]; break;
        case 1: a[i * w + c] += a[i * w + c] * ldexp(1.0, -(abs(e) % 60)); break; /* relative nudge */
        case 2: a[i * w + c] *= ldexp(1.0, e % 64); break;
        case 3: memcpy(a + i * w, a + j * w, sizeof(double) * (size_t)w); break; /* coincident */
        case 4: /* collinear: row i on the line through rows j, l (+ tiny offset) */
            for (int q = 0; q < w; ++q)
                a[i * w + q] = a[j * w + q] + (isfinite(lam) ? fmod(lam, 4.0) : 0.5) * (a[l * w + q] - a[j * w + q]);
            if (e & 1) a[i * w + c] += ldexp(1.0, -20 - abs(e) % 40);
            break;
        case 5: for (int q = 0; q < w; ++q) a[i * w + q] = 0.0; break; /* zero row */
        case 6: for (int q = 0; q < w; ++q) a[i * w + q] = a[j * w + q] * (isfinite(lam) && lam != 0 ? lam : -2.0); break;
        case 7: for (int q = 0; q < rows * w; ++q) a[q] *= ldexp(1.0, e % 64); break; /* scale all */
        case 8: for (int q = 0; q < rows * w; q += w) a[q + c] += ldexp(1.0, abs(e) % 40); break; /* translate */
        case 9: a[i * w + c] = lam; break;
        case 10: a[i * w + c] = -a[i * w + c]; break;
        default: /* all rows equal: e.g. every ray from one origin */
            for (int r = 0; r < rows; ++r) memcpy(a + r * w, a + i * w, sizeof(double) * (size_t)w);
            break;
        }
    }
}

/* ---- contract checks ------------------------------------------------------------------------ */
static const char *fz_where = "?";
static int fz_cur_sel;
/* Up to 8 tracked input arrays, dumped on a violation when FZ_DUMP is set. */
static struct { const char *name; const double *a; int rows, cols; } fz_tracked[8];
static int fz_ntracked;
static void fz_dump_tracked(void);

#define FZ_REQUIRE(cond, ...)                                                                   \
    do {                                                                                        \
        if (!(cond)) {                                                                          \
            fprintf(stderr, "CONTRACT VIOLATION in %s (%s:%d): %s\n  ", fz_where, __FILE__,     \
                    __LINE__, #cond);                                                           \
            fprintf(stderr, __VA_ARGS__);                                                       \
            fprintf(stderr, "\n");                                                              \
            fz_dump_tracked();                                                                  \
            abort();                                                                            \
        }                                                                                       \
    } while (0)

/* Print a labelled matrix to stderr (used by harnesses before a violation, FZ_DUMP=1). */
static inline void fz_dump(const char *label, const double *a, int rows, int cols)
{
    if (!getenv("FZ_DUMP")) return;
    fprintf(stderr, "%s (%dx%d):\n", label, rows, cols);
    for (int i = 0; i < rows; ++i) {
        for (int j = 0; j < cols; ++j) fprintf(stderr, " %.17g", a[i * cols + j]);
        fprintf(stderr, "\n");
    }
}

static void fz_dump_tracked(void)
{
    for (int i = 0; i < fz_ntracked; ++i) fz_dump(fz_tracked[i].name, fz_tracked[i].a, fz_tracked[i].rows, fz_tracked[i].cols);
}

static inline void fz_track(const char *name, const double *a, int rows, int cols)
{
    if (fz_ntracked < 8) {
        fz_tracked[fz_ntracked].name = name;
        fz_tracked[fz_ntracked].a = a;
        fz_tracked[fz_ntracked].rows = rows;
        fz_tracked[fz_ntracked].cols = cols;
        fz_ntracked++;
    }
}

/* Inputs with a magnitude beyond 1e150 (or below 1e-150): squares overflow or underflow and results
 * may not be representable. The contract still holds for them (success => finite output); with
 * FZ_SKIP_EXTREME=1 the harness skips the output checks on such inputs so that a long campaign
 * can go past an already-recorded overflow finding. */
static inline int fz_extreme(const double *a, int n)
{
    double m = 0;
    for (int i = 0; i < n; ++i)
        if (fabs(a[i]) > m) m = fabs(a[i]);
    return m > 1e150 || (m > 0 && m < 1e-150);
}

static int fz_skip_extreme_flag = -1;
static inline int fz_skip_extreme(const double *a, int n)
{
    if (fz_skip_extreme_flag < 0) {
        const char *e = getenv("FZ_SKIP_EXTREME");
        fz_skip_extreme_flag = e && *e == '1';
    }
    return fz_skip_extreme_flag && fz_extreme(a, n);
}

static inline int fz_finite(const double *a, int n)
{
    for (int i = 0; i < n; ++i)
        if (!isfinite(a[i])) return 0;
    return 1;
}

static inline double fz_maxabs(const double *a, int n)
{
    double m = 0;
    for (int i = 0; i < n; ++i)
        if (fabs(a[i]) > m) m = fabs(a[i]);
    return m;
}

/* Is the status one of the defined negative cpose_status values? */
static inline int fz_is_status(int r)
{
    return r <= CPOSE_ERR_INVALID_ARG && r >= CPOSE_ERR_NOT_SUPPORTED;
}

/* Return value is a count in [lo, hi] or one of the listed negative statuses (0-terminated list). */
static inline void fz_check_ret(int r, int lo, int hi, const int *allowed)
{
    if (r >= 0) {
        FZ_REQUIRE(r >= lo && r <= hi, "count %d outside [%d, %d]", r, lo, hi);
        return;
    }
    FZ_REQUIRE(fz_is_status(r), "undefined status %d", r);
    for (const int *a = allowed; *a; ++a)
        if (*a == r) return;
    /* FZ_ALLOW_STATUS="-8,-4": statuses already recorded as findings, to fuzz past them */
    const char *e = getenv("FZ_ALLOW_STATUS");
    for (; e && *e; ++e) {
        if (atoi(e) == r) return;
        while (*e && *e != ',') ++e;
        if (!*e) break;
    }
    FZ_REQUIRE(0, "status %d (%s) is not documented for this entry point", r, cpose_status_str(r));
}

/* Non-finite input: the call must fail. The documented status is CPOSE_ERR_NONFINITE; another error
 * (e.g. DEGENERATE found by a streaming check before the NaN was reached) is counted as a status
 * precedence deviation ("nonfinite-other", also used for bad flags + bad data) and reported at exit,
 * or is a violation with FZ_STRICT_NONFINITE=1. */
static unsigned long long fz_nonfinite_other[32];
static inline void fz_nonfinite_ret(int r)
{
    FZ_REQUIRE(r < 0, "non-finite input gave success (%d)", r);
    if (r != CPOSE_ERR_NONFINITE) {
        const char *e = getenv("FZ_STRICT_NONFINITE");
        FZ_REQUIRE(!(e && *e == '1'), "non-finite input gave %d (%s), not CPOSE_ERR_NONFINITE", r, cpose_status_str(r));
        fz_nonfinite_other[fz_cur_sel]++;
    }
}

/* Scale-aware overflow-safe Euclidean norm of a 3-vector. */
static inline double fz_norm3(const double v[3])
{
    double m = fz_maxabs(v, 3);
    if (m == 0 || !isfinite(m)) return m;
    double x = v[0] / m, y = v[1] / m, z = v[2] / m;
    return m * sqrt(x * x + y * y + z * z);
}

/* Max entry of |R^T R - I| and det(R). */
static inline double fz_orth_err(const double R[9], double *det)
{
    double e = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double s = 0;
            for (int k = 0; k < 3; ++k) s += R[3 * k + i] * R[3 * k + j];
            double d = fabs(s - (i == j ? 1.0 : 0.0));
            if (d > e || d != d) e = d;
        }
    *det = R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
           R[2] * (R[3] * R[7] - R[4] * R[6]);
    return e;
}

/* Hard limit of the contract check; the worst value seen per entry point is reported at exit. */
#define FZ_ROT_TOL 1e-6
static double fz_worst_orth[32], fz_worst_res[32];

static inline void fz_note_res(double rel)
{
    if (rel > fz_worst_res[fz_cur_sel] || rel != rel) fz_worst_res[fz_cur_sel] = rel;
}

static inline void fz_check_rotation(const double R[9])
{
    double det;
    FZ_REQUIRE(fz_finite(R, 9), "non-finite rotation");
    double e = fz_orth_err(R, &det);
    if (e > fz_worst_orth[fz_cur_sel]) fz_worst_orth[fz_cur_sel] = e;
    if (fabs(det - 1.0) > fz_worst_orth[fz_cur_sel]) fz_worst_orth[fz_cur_sel] = fabs(det - 1.0);
    FZ_REQUIRE(e <= FZ_ROT_TOL && fabs(det - 1.0) <= FZ_ROT_TOL, "not a rotation: |R^T R - I| = %.3e, det = %.17g", e, det);
}

/* Random rotation from a normalised Gaussian quaternion. */
static inline void fz_rotation(uint64_t *s, double R[9])
{
    double q[4], n = 0;
    for (int i = 0; i < 4; ++i) { q[i] = fz_normal(s); n += q[i] * q[i]; }
    n = sqrt(n);
    if (n < 1e-12) { q[0] = 1; q[1] = q[2] = q[3] = 0; n = 1; }
    for (int i = 0; i < 4; ++i) q[i] /= n;
    double w = q[0], x = q[1], y = q[2], z = q[3];
    R[0] = 1 - 2 * (y * y + z * z); R[1] = 2 * (x * y - w * z);     R[2] = 2 * (x * z + w * y);
    R[3] = 2 * (x * y + w * z);     R[4] = 1 - 2 * (x * x + z * z); R[5] = 2 * (y * z - w * x);
    R[6] = 2 * (x * z - w * y);     R[7] = 2 * (y * z + w * x);     R[8] = 1 - 2 * (x * x + y * y);
}

static inline void fz_rot_apply(const double R[9], const double t[3], const double p[3], double out[3])
{
    for (int i = 0; i < 3; ++i) out[i] = R[3 * i] * p[0] + R[3 * i + 1] * p[1] + R[3 * i + 2] * p[2] + t[i];
}

static inline void fz_cross(const double a[3], const double b[3], double c[3])
{
    double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
    c[0] = x; c[1] = y; c[2] = z;
}

static inline double fz_dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* ---- per-entry-point execution counters (printed at exit) ----------------------------------- */
#ifndef FZ_MAX_ENTRIES
#define FZ_MAX_ENTRIES 32
#endif
static unsigned long long fz_count[FZ_MAX_ENTRIES];
static unsigned long long fz_ok_count[FZ_MAX_ENTRIES];
static int fz_only = -1;
static const char *const *fz_names;
static int fz_nentries;

static inline void fz_report(void)
{
    fprintf(stderr, "FZ-COUNTS");
    for (int i = 0; i < fz_nentries; ++i)
        if (fz_count[i])
            fprintf(stderr, " %s=%llu/%llu[orth %.1e res %.1e nonfinite-other %llu]", fz_names[i], fz_count[i],
                    fz_ok_count[i], fz_worst_orth[i], fz_worst_res[i], fz_nonfinite_other[i]);
    fprintf(stderr, "   (executions/successful returns[worst |R^T R - I| or |det-1|, worst relative residual])\n");
}

static inline void fz_setup(const char *const *names, int n)
{
    fz_names = names;
    fz_nentries = n;
    const char *e = getenv("FZ_ONLY");
    if (e && *e) {
        for (int i = 0; i < n; ++i)
            if (strcmp(e, names[i]) == 0) fz_only = i;
        if (fz_only < 0) fz_only = atoi(e) % n;
    }
    atexit(fz_report);
}

/* Selector: fixed by FZ_ONLY, else the first byte. */
static inline int fz_select(fz_in *in)
{
    int s = fz_only;
    if (s < 0) {
        s = fz_u8(in) % fz_nentries;
        /* re-seed from the payload alone: an input with the selector byte prepended decodes exactly as
         * the payload does under FZ_ONLY=<entry> (the regression files rely on this) */
        fz_init(in, in->p, in->n);
    }
    fz_count[s]++;
    fz_ntracked = 0;
    fz_where = fz_names[s];
    fz_cur_sel = s;
    return s;
}

/* The libFuzzer hooks every harness defines: their prototypes, and an initialiser that registers the
 * harness's entry-point table (names[0..n), selected by FZ_ONLY or by the first input byte). */
int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
#define FZ_HARNESS_INIT(names, n)                                                                      \
    int LLVMFuzzerInitialize(int *argc, char ***argv)                                                  \
    {                                                                                                  \
        (void)argc;                                                                                    \
        (void)argv;                                                                                    \
        fz_setup(names, n);                                                                            \
        return 0;                                                                                      \
    }

#endif
