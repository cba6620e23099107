/* Real intersections of three quadrics in (a, b, c) through a hidden-variable octic (issue 9).
 *
 * The paper's Sections III-IV note that the quadric intersection can be reduced to an eighth-degree
 * polynomial; this is that route, as a deterministic alternative to the 14x14 eigenproblem:
 *  1. Pick the hidden variable h in {a, b, c} whose remaining pure quadratic block Q (coefficients of
 *     x^2, xy, y^2 in the three quadrics) is best conditioned (largest Hadamard ratio
 *     |det Q| / prod |row|, invariant to the scaling of each equation; 1e-13 at least).
 *  2. Normalise by Q^-1: E1 = x^2 + .., E2 = xy + .., E3 = y^2 + .. (linear in x, y with coefficients
 *     polynomial in h). The syzygies x E2 - y E1, y E2 - x E3 and y (x E2 - y E1), reduced modulo
 *     E1..E3, give M(h) (1, x, y)^T = 0 with det M(h) the degree-8 eliminant (derived and proved in
 *     tools/codegen/octic_codegen.py, emitted in quadrics_octic_generated.c).
 *  3. Real roots of det M: Sturm sequences (with gcd termination: a double root counts once)
 *     isolate them by bisection on |h| <= 2 (a split point that is itself a root to rounding is
 *     moved, its count being ambiguous), and Halley's iteration safeguarded by the bracket converges
 *     (cubic: 3-5 evaluations of p, p', p''/2; 3.5 per root on the gP3P protocol). Only when the Sturm counts at
 *     +-2 (from the bisection) and +-infinity show roots beyond, or p(+-2) is zero to rounding, is
 *     the reversed polynomial u^8 p(1/u), u = 1/h, searched on |u| <= 0.56, so roots near infinity
 *     (and a dropped degree, p8 = 0 <=> u = 0) are found on a bounded interval with full relative
 *     accuracy. Leading coefficients whose contribution on the search interval is below 1e-9 are
 *     dropped from that search's chain (a division by them would spoil it; those roots belong to the
 *     other search). The generic chain (degrees 8, 7, ..., 0) is built and evaluated with constant
 *     degrees (unrolled), two members per two-lane operation (gp3p_internal.h), sign changes from the
 *     sign bits of neighbour XORs. (A derivative cascade, the roots of p' bracketing those of p, was tried as
 *     well: more robust for clusters but 3x the instructions; clusters are handled by step 5
 *     instead. The three-term recurrence for evaluating the Sturm chain is cheaper but lost roots on
 *     1e-3 of random systems, so every member is evaluated by Horner.)
 *  4. (x, y) from the kernel of M(h) (the best-conditioned cross product of two of its rows); where
 *     M(h) has rank 1 (two solutions sharing h: an exact or numerically merged double root), both
 *     from the pencil orthogonal to its row, intersected with the conics at that h. Then Newton
 *     polish of (a, b, c) on the three original quadrics down to rounding level (one step, taken
 *     blindly when it is below 1e-11 relative, 94 % of the roots; else safeguarded down to relative
 *     residual 4 eps; the callers need no polish of their own), accept at relative residual 1e-9,
 *     merge repeats.
 *  5. Clusters. Two solutions with nearly equal h make the octic's roots ill-conditioned (errors
 *     ~ eps / product of the gaps): a root may then be lost or land between two solutions. This is
 *     detected (bisection needing intervals below 1e-3 of the search to separate two roots, a Sturm
 *     remainder below 1e-8 of its quotient, i.e. p and p' nearly sharing a factor, Newton moving h
 *     by > 1e-7, two roots polishing to one solution, or a real root without an accepted solution)
 *     and the system is solved again with the next hidden variable, in which the cluster is
 *     separated; the union is returned (repeats, closer than 1e-7 relative, merged). The second pass
 *     runs on ~2 % of the gP3P calls and ~3.3 % of random planted systems.
 * More accepted candidates than max_sol (only on near-degenerate systems: at most 8 isolated
 * solutions exist) keep the max_sol with the smallest residual; CPOSE_ERR_BUFFER_TOO_SMALL is never
 * returned.
 * Limits: solutions with |h|, |x| or |y| >= 1e8 are treated as at infinity (callers pass
 * well-scaled systems, gp3p.c's solutions are O(1)).
 * Deterministic: no random pre-rotation; every branch depends only on the input. Cost on the gP3P
 * protocol (tools/bench/callgrind_minimal.sh, octic_only): 6.7k instructions per call (7.7k before
 * the session-3 cuts: vector kernels, blind Newton step, lazy kernel row; results/gp3p.md).
 */
#include <float.h>
#include <math.h>
#include <stddef.h>

#include "gp3p_internal.h"

/* max without libm's NaN handling (a call): every use has ordered operands or treats NaN as "fail" */
#define MAXD(x, y) ((x) > (y) ? (x) : (y))

enum { OCT_DEG = 8 };

/* Coefficient positions in k[j][.] (gp3p_internal.h): a^2 b^2 c^2 ab ac bc a b c 1. */
static int cross_idx(int u, int v)
{
    int s = u + v; /* u != v: (0,1) -> ab, (0,2) -> ac, (1,2) -> bc */
    return s == 1 ? 3 : (s == 2 ? 4 : 5);
}

/* always inlined: a call costs more than the arithmetic of these small loops */
#define OCT_INLINE CPOSE__GP3P_INLINE

OCT_INLINE double horner(const double *c, int n, double x)
{
    double v = c[n];
    switch (n) { /* unrolled: the degree is at most 8, and the loop overhead doubled the cost */
    case 8: v = v * x + c[7]; /* fall through */
    case 7: v = v * x + c[6]; /* fall through */
    case 6: v = v * x + c[5]; /* fall through */
    case 5: v = v * x + c[4]; /* fall through */
    case 4: v = v * x + c[3]; /* fall through */
    case 3: v = v * x + c[2]; /* fall through */
    case 2: v = v * x + c[1]; /* fall through */
    case 1: v = v * x + c[0]; /* fall through */
    default: break;
    }
    return v;
}

/* Scale c[0..n] to max |c_i| = 1 (a positive factor: roots and signs unchanged); trims leading
 * coefficients that are exactly zero. Returns the factor (0 for the zero polynomial). */
OCT_INLINE double normalise_poly_n(double *c, int *n, int nc)
{
    double m = 0.0;
    for (int i = 0; i <= nc; ++i)
        m = MAXD(m, fabs(c[i]));
    if (m == 0.0 || !isfinite(m))
        return m;
    for (int i = 0; i <= nc; ++i)
        c[i] /= m;
    while (*n > 0 && c[*n] == 0.0)
        --*n;
    return m;
}

static double normalise_poly(double *c, int *n)
{
    /* constant degrees of the generic chain: the loops unroll */
    if (*n == 8)
        return normalise_poly_n(c, n, 8);
    if (*n == 7)
        return normalise_poly_n(c, n, 7);
    return normalise_poly_n(c, n, *n);
}

/* Sturm sequence s_0 = p, s_1 = p', s_{k+1} = -rem(s_{k-1}, s_k), each scaled by a positive factor
 * to max |coef| = 1. A remainder that is zero to rounding ends the sequence: the last member is then
 * gcd(p, p') and the counts are of distinct roots (a double root counts once). Stored coefficient-
 * major, cT[i][k] = coefficient i of member k, so that members 2P and 2P + 1 sit side by side: the
 * generic chain (degrees 8, 7, ..., 0) is evaluated two members per vector operation. */
typedef struct {
    double c[OCT_DEG + 1][OCT_DEG + 1];  /* member k: c[k][0..deg[k]] */
    CPOSE__GP3P_ALIGN16 double cT[OCT_DEG + 1][OCT_DEG + 2]; /* the same, cT[i][k] = c[k][i] */
    double d2[OCT_DEG];  /* s_1' / 2 (Halley's p'' / 2 = m1 s_1' / 2) */
    double m1;           /* p' = m1 s_1 */
    int deg[OCT_DEG + 1];
    int len;
    int regular8;  /* degree 8 and deg[k] = 8 - k for all nine members (the generic case) */
    double minrel; /* smallest remainder norm relative to its quotient's size (1: none) */
} sturm_seq;

/* One remainder step: s_k = -rem(s_{k-2}, s_{k-1}) scaled to max |coef| = 1 (da, db: the degrees of
 * s_{k-2}, s_{k-1}). Returns 0 when the remainder vanishes to rounding (the gcd is reached: the chain
 * ends), 1 after appending s_k. Inlined with constant degrees for the generic chain, so its loops
 * unroll. */
OCT_INLINE int sturm_step(sturm_seq *s, int k, int da, int db)
{
    const double *a = s->c[k - 2], *b = s->c[k - 1];
    double r[OCT_DEG + 1], mag = 1.0;
    const double rb = 1.0 / b[db];
    if (da == db + 1) {
        /* the generic case, a linear quotient q1 h + q0: r = a - (q1 h + q0) b without a copy */
        const double q1 = a[da] * rb, q0 = (a[da - 1] - q1 * b[db - 1]) * rb;
        mag = MAXD(mag, MAXD(fabs(q1), fabs(q0)));
        r[0] = a[0] - q0 * b[0];
        for (int i = 1; i < db; ++i)
            r[i] = (a[i] - q1 * b[i - 1]) - q0 * b[i]; /* the rounding order of the long division */
    } else {
        for (int i = 0; i <= da; ++i)
            r[i] = a[i];
        for (int i = da; i >= db; --i) {
            const double q = r[i] * rb;
            for (int j = 0; j < db; ++j)
                r[i - db + j] -= q * b[j];
            mag = MAXD(mag, fabs(q));
        }
    }
    int dr = db - 1;
    double m = 0.0;
    for (int i = 0; i <= dr; ++i)
        m = MAXD(m, fabs(r[i]));
    if (m <= 64.0 * DBL_EPSILON * mag)
        return 0; /* s_k divides s_{k-1} to rounding: gcd reached */
    if (m < s->minrel * mag)
        s->minrel = m / mag;
    double *out = s->c[k];
    const double rm = -1.0 / m;
    for (int i = 0; i <= dr; ++i)
        s->cT[i][k] = out[i] = r[i] * rm;
    while (dr > 0 && fabs(out[dr]) <= 64.0 * DBL_EPSILON)
        --dr; /* leading terms at cancellation level */
    s->deg[k] = dr;
    s->len = k + 1;
    return 1;
}

static void sturm_build(const double *p, int n, sturm_seq *s)
{
    /* (i + 1) / 2: s_1' / 2 = sum_i (i + 1) / 2 s_1[i + 1] h^i */
    static const double half_k[OCT_DEG] = {0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0};
    for (int i = 0; i <= n; ++i)
        s->cT[i][0] = s->c[0][i] = p[i];
    s->deg[0] = n;
    for (int i = 1; i <= n; ++i)
        s->c[1][i - 1] = i * p[i];
    s->deg[1] = n - 1;
    s->m1 = normalise_poly(s->c[1], &s->deg[1]);
    for (int i = 0; i < n; ++i)
        s->cT[i][1] = s->c[1][i];
    for (int i = 0; i + 1 < n; ++i)
        s->d2[i] = half_k[i] * s->c[1][i + 1];
    /* the pads of the paired evaluation: member 2P + 1 has degree <= 7 - 2P */
    s->cT[8][1] = s->cT[6][3] = s->cT[4][5] = s->cT[2][7] = 0.0;
    s->len = n > 0 ? 2 : 1; /* a constant p (degree trimmed to 0) has no member s_1 (fuzz: the leading-term
                             * count read s_1[-1]) */
    s->minrel = 1.0;
    /* the generic chain (degrees 8, 7, ..., 0) with constant degrees; any degree drop or early gcd
     * continues in the general loop below */
#define OCT_STEP(k)                                                                                           \
    if (s->len == (k) && s->deg[(k) - 1] == 9 - (k) && s->deg[(k) - 2] == 10 - (k))                          \
        sturm_step(s, (k), 10 - (k), 9 - (k));
    if (n == 8) {
        OCT_STEP(2) OCT_STEP(3) OCT_STEP(4) OCT_STEP(5) OCT_STEP(6) OCT_STEP(7) OCT_STEP(8)
    }
#undef OCT_STEP
    while (s->deg[s->len - 1] > 0 && s->len <= OCT_DEG && s->len >= 2) {
        const int k = s->len;
        if (!sturm_step(s, k, s->deg[k - 2], s->deg[k - 1]))
            break;
    }
    int reg = n == 8 && s->len == 9;
    for (int k = 0; k < 9; ++k) /* constant trip count: unrolled, branch-free */
        reg &= s->deg[k] == 8 - k;
    s->regular8 = reg;
}

/* Sign changes of the sequence at x. Signs are taken from the sign bit, so an exact zero counts as
 * positive instead of being skipped: that differs from the textbook count only when x is exactly a
 * root of a member, which bisection midpoints and the fixed endpoints are not (to probability 0). */
OCT_INLINE int sturm_count(const sturm_seq *s, double x, double *px)
{
    /* Horner on each member: the three-term recurrence s_k = (q s_{k-1} - s_{k-2}) / m is cheaper
     * but loses the sign where q s_{k-1} and s_{k-2} nearly cancel (it lost roots on 1e-3 of
     * random systems) */
    if (s->regular8) {
        /* members (2P, 2P + 1) in the lanes of one Horner pass of degree 8 - 2P (the leading
         * coefficient of the odd member is a zero pad: the same operations as its own Horner) */
        const cpose__v2 X = cpose__v2_set(x, x);
        cpose__v2 v01 = cpose__v2_ld(&s->cT[8][0]), v23 = cpose__v2_ld(&s->cT[6][2]), v45 = cpose__v2_ld(&s->cT[4][4]),
               v67 = cpose__v2_ld(&s->cT[2][6]);
        v01 = cpose__v2_madd(cpose__v2_ld(&s->cT[7][0]), v01, X);
        v01 = cpose__v2_madd(cpose__v2_ld(&s->cT[6][0]), v01, X);
        v01 = cpose__v2_madd(cpose__v2_ld(&s->cT[5][0]), v01, X), v23 = cpose__v2_madd(cpose__v2_ld(&s->cT[5][2]), v23, X);
        v01 = cpose__v2_madd(cpose__v2_ld(&s->cT[4][0]), v01, X), v23 = cpose__v2_madd(cpose__v2_ld(&s->cT[4][2]), v23, X);
        v01 = cpose__v2_madd(cpose__v2_ld(&s->cT[3][0]), v01, X), v23 = cpose__v2_madd(cpose__v2_ld(&s->cT[3][2]), v23, X);
        v45 = cpose__v2_madd(cpose__v2_ld(&s->cT[3][4]), v45, X);
        v01 = cpose__v2_madd(cpose__v2_ld(&s->cT[2][0]), v01, X), v23 = cpose__v2_madd(cpose__v2_ld(&s->cT[2][2]), v23, X);
        v45 = cpose__v2_madd(cpose__v2_ld(&s->cT[2][4]), v45, X);
        v01 = cpose__v2_madd(cpose__v2_ld(&s->cT[1][0]), v01, X), v23 = cpose__v2_madd(cpose__v2_ld(&s->cT[1][2]), v23, X);
        v45 = cpose__v2_madd(cpose__v2_ld(&s->cT[1][4]), v45, X), v67 = cpose__v2_madd(cpose__v2_ld(&s->cT[1][6]), v67, X);
        v01 = cpose__v2_madd(cpose__v2_ld(&s->cT[0][0]), v01, X), v23 = cpose__v2_madd(cpose__v2_ld(&s->cT[0][2]), v23, X);
        v45 = cpose__v2_madd(cpose__v2_ld(&s->cT[0][4]), v45, X), v67 = cpose__v2_madd(cpose__v2_ld(&s->cT[0][6]), v67, X);
        *px = cpose__v2_lo(v01);
        /* the eight neighbour pairs (v_k, v_k+1) as lanes of (v01, v23, v45, v67) against
         * (v12, v34, v56, v78): sign bits of the XORs */
        const double v8 = s->cT[0][8];
        const cpose__v2 w0 = cpose__v2_set(cpose__v2_hi(v01), cpose__v2_lo(v23)),
                        w1 = cpose__v2_set(cpose__v2_hi(v23), cpose__v2_lo(v45)),
                        w2 = cpose__v2_set(cpose__v2_hi(v45), cpose__v2_lo(v67)),
                        w3 = cpose__v2_set(cpose__v2_hi(v67), v8);
#if defined(CPOSE__GP3P_VEC)
        typedef unsigned long long v2u __attribute__((vector_size(16)));
        const v2u c = (((v2u)v01 ^ (v2u)w0) >> 63) + (((v2u)v23 ^ (v2u)w1) >> 63) +
                      (((v2u)v45 ^ (v2u)w2) >> 63) + (((v2u)v67 ^ (v2u)w3) >> 63);
        return (int)(c[0] + c[1]);
#else
        const cpose__v2 a[4] = {v01, v23, v45, v67}, b[4] = {w0, w1, w2, w3};
        int changes = 0;
        for (int k = 0; k < 4; ++k)
            changes += (signbit(cpose__v2_lo(a[k])) != 0) != (signbit(cpose__v2_lo(b[k])) != 0);
        for (int k = 0; k < 4; ++k)
            changes += (signbit(cpose__v2_hi(a[k])) != 0) != (signbit(cpose__v2_hi(b[k])) != 0);
        return changes;
#endif
    }
    const double p0 = horner(s->c[0], s->deg[0], x);
    *px = p0;
    int prev = signbit(p0) != 0, changes = 0;
    for (int k = 1; k < s->len; ++k) {
        const int cur = signbit(horner(s->c[k], s->deg[k], x)) != 0;
        changes += prev ^ cur;
        prev = cur;
    }
    return changes;
}

/* Sign changes at +infinity (dir = 1) or -infinity (dir = -1): signs of the leading terms. */
static int sturm_count_inf(const sturm_seq *s, int dir)
{
    if (s->regular8) { /* nonzero leading terms (trimmed in sturm_build), degrees 8 - k */
        int changes = 0;
        for (int k = 1; k < 9; ++k) /* a change at +infinity */
            changes += (s->c[k - 1][9 - k] < 0.0) != (s->c[k][8 - k] < 0.0);
        /* adjacent degrees differ by one: at -infinity the (-1)^deg factors flip every pair, so the
         * eight pairs that change there are the ones that do not at +infinity */
        return dir < 0 ? 8 - changes : changes;
    }
    int changes = 0, prev = 0;
    for (int k = 0; k < s->len; ++k) {
        const double lead = s->c[k][s->deg[k]];
        int sg = (lead > 0.0) - (lead < 0.0);
        if (dir < 0 && (s->deg[k] & 1))
            sg = -sg;
        if (sg != 0) {
            changes += prev != 0 && sg != prev;
            prev = sg;
        }
    }
    return changes;
}

/* The root of c (degree n) in the bracket [lo, hi] with c(lo) c(hi) < 0: Halley from the regula falsi
 * point, safeguarded by bisection. Stops when |c(x)| is below the rounding bound of its evaluation,
 * or after a Halley step below 1e-5 relative (cubic convergence: the new iterate is at rounding
 * level without a further evaluation). With s (c = s_0 of degree 8): p and s_1 = p' / m1 in the two
 * lanes of one Horner pass, and s_1' / 2 (the same values of p, rounding-level different p', p''). */
static double bracketed_root(const double *c, int n, const sturm_seq *s, double lo, double hi, double flo,
                             double fhi)
{
    /* start: the regula falsi point pulled a quarter of the way to the midpoint (the secant through
     * the ends of an isolating interval of the octic overshoots often: Halley from it left the
     * bracket on 29 % of the roots; the root of the cubic Hermite interpolant from p' at the ends,
     * which come with the Sturm counts, saved 0.2 evaluations per root and cost as much) */
    double x = lo - flo * (hi - lo) / (fhi - flo);
    if (!(x > lo && x < hi))
        x = 0.5 * (lo + hi);
    x = 0.75 * x + 0.125 * (lo + hi);
    /* rounding bound of the evaluation, 4 eps sum |c_i| |x0|^i at the start point, computed only
     * once |f| could be below it: the octic (n = 8) is scaled to max |c_i| = 1 and |x0| <= 2, so
     * the bound is at most 4 eps (2^9 - 1) */
    const double ax = fabs(x);
    const double bcap = n == 8 && ax <= 2.0 ? 4.0 * DBL_EPSILON * 511.0 : HUGE_VAL;
    double bnd = -1.0;
    const int neg_lo = flo < 0.0;
    for (int it = 0; it < 50; ++it) {
        /* value, derivative and half the second derivative in one Horner pass (unrolled for the
         * generic degree 8) */
        double f = c[n], df = 0.0, hf = 0.0;
        if (s) {
            const cpose__v2 X = cpose__v2_set(x, x);
            cpose__v2 v = cpose__v2_ld(&s->cT[8][0]);
            for (int i = 7; i >= 0; --i)
                v = cpose__v2_madd(cpose__v2_ld(&s->cT[i][0]), v, X);
            double pv[2];
            cpose__v2_st(pv, v);
            const double *d2 = s->d2;
            double h2 = d2[6];
            h2 = h2 * x + d2[5], h2 = h2 * x + d2[4], h2 = h2 * x + d2[3], h2 = h2 * x + d2[2];
            h2 = h2 * x + d2[1], h2 = h2 * x + d2[0];
            f = pv[0], df = s->m1 * pv[1], hf = s->m1 * h2;
        } else if (n == 8) {
            df = f, f = f * x + c[7];
            hf = df, df = df * x + f, f = f * x + c[6];
            hf = hf * x + df, df = df * x + f, f = f * x + c[5];
            hf = hf * x + df, df = df * x + f, f = f * x + c[4];
            hf = hf * x + df, df = df * x + f, f = f * x + c[3];
            hf = hf * x + df, df = df * x + f, f = f * x + c[2];
            hf = hf * x + df, df = df * x + f, f = f * x + c[1];
            hf = hf * x + df, df = df * x + f, f = f * x + c[0];
        } else {
            for (int i = n - 1; i >= 0; --i) {
                hf = hf * x + df;
                df = df * x + f;
                f = f * x + c[i];
            }
        }
        if (fabs(f) <= bcap) {
            if (bnd < 0.0) {
                bnd = fabs(c[n]);
                if (n == 8) /* unrolled for the generic degree */
                    bnd = ((((((((bnd * ax + fabs(c[7])) * ax + fabs(c[6])) * ax + fabs(c[5])) * ax + fabs(c[4])) *
                                  ax + fabs(c[3])) * ax + fabs(c[2])) * ax + fabs(c[1])) * ax + fabs(c[0]));
                else
                    for (int i = n - 1; i >= 0; --i)
                        bnd = bnd * ax + fabs(c[i]);
                bnd *= 4.0 * DBL_EPSILON;
            }
            if (fabs(f) <= bnd)
                return x;
        }
        if ((f < 0.0) == neg_lo)
            lo = x;
        else
            hi = x;
        /* Halley's step (cubic convergence): dx = f / (f' - f f'' / (2 f')) */
        const double xn = x - f / (df - f * hf / df);
        if (xn > lo && xn < hi) {
            const double step = fabs(xn - x);
            x = xn;
            /* a Halley step below 1e-5 relative leaves an error ~ its cube (~1e-15 for a simple
             * root apart from the others; the Newton polish of step 4 takes the solution to
             * rounding, and a cluster, where the cube is too optimistic, is caught there): done */
            if (step <= 1e-5 * fabs(x))
                break;
        } else {
            const double xm = 0.5 * (lo + hi); /* the step left the bracket (or f' = 0): bisect */
            const double step = fabs(xm - x);
            x = xm;
            if (step < 1e-300)
                break;
        }
    }
    return x;
}

/* Roots beyond the search interval by the counts at its ends (c_lo, c_hi) and at +-infinity: one
 * pass over the leading terms for both infinities in the generic chain. */
static int sturm_count_inf_both(const sturm_seq *s, int c_lo, int c_hi)
{
    if (s->regular8) {
        const int pinf = sturm_count_inf(s, 1);
        return (8 - pinf - c_lo) + (c_hi - pinf);
    }
    return (sturm_count_inf(s, -1) - c_lo) + (c_hi - sturm_count_inf(s, 1));
}

/* Real roots of p (degree n <= 8) in (lo, hi]: Sturm counts isolate them by bisection, bracketed
 * Newton converges (a double root, counted once after the gcd, by Newton on p'). *close is set when
 * two roots had to be separated below 1e-3 of the interval (a cluster: see solve_hidden). */
static int real_roots(const sturm_seq *s, double lo, double hi, double *roots, int *close, int *cnt_lo,
                      int *cnt_hi, double *p_lo, double *p_hi)
{
    const double *p = s->c[0];
    const int n = s->deg[0];
    /* the interval at hand (a, b] with p and the count at both ends; right halves wait on a stack */
    double stl[2 * OCT_DEG + 2], sth[2 * OCT_DEG + 2], spl[2 * OCT_DEG + 2], sph[2 * OCT_DEG + 2];
    int svl[2 * OCT_DEG + 2], svh[2 * OCT_DEG + 2], top = 0, nr = 0, evals = 0;
    double a = lo, b = hi, fa, fb;
    /* the value of p at each end rides along with its count (member 0 of the chain) */
    int va = sturm_count(s, lo, &fa), vb = sturm_count(s, hi, &fb);
    *cnt_lo = va, *cnt_hi = vb, *p_lo = fa, *p_hi = fb;
    if (n <= 0)
        return 0;
    const double tiny_w = 1e-3 * (hi - lo);
    int have = 1;
    while (nr < n) {
        if (!have) {
            if (top == 0)
                break;
            --top;
            a = stl[top], b = sth[top], fa = spl[top], fb = sph[top], va = svl[top], vb = svh[top];
        }
        have = 0;
        const int cnt = va - vb;
        if (cnt <= 0)
            continue;
        if (cnt == 1 || b - a <= 4.0 * DBL_EPSILON * MAXD(fabs(a), fabs(b)) || evals >= 200 ||
            top + 1 > 2 * OCT_DEG + 2) {
            if (cnt > 1)
                *close = 1;
            if (fb == 0.0)
                roots[nr++] = b;
            else if (fa != 0.0 && (fa < 0.0) != (fb < 0.0))
                roots[nr++] = bracketed_root(p, n, n == 8 ? s : NULL, a, b, fa, fb);
            else {
                /* no sign change: a double root (counted once) or one lost to rounding; its
                 * location is a root of p' */
                double dp[OCT_DEG];
                for (int i = 1; i <= n; ++i)
                    dp[i - 1] = i * p[i];
                const double da = horner(dp, n - 1, a), db = horner(dp, n - 1, b);
                roots[nr++] = (da != 0.0 && (da < 0.0) != (db < 0.0)) ? bracketed_root(dp, n - 1, NULL, a, b, da, db)
                                                                      : 0.5 * (a + b);
            }
            continue;
        }
        if (b - a < tiny_w)
            *close = 1;
        double mid = 0.5 * (a + b), fm;
        int vm;
        for (int retry = 0;; ++retry) {
            vm = sturm_count(s, mid, &fm);
            /* a split point that is itself a root (to rounding; p is scaled to max |p_i| = 1) has
             * an ambiguous count, and a bracket ending on it can converge to it instead of the root
             * inside (exact rational roots land on dyadic midpoints): split elsewhere */
            if (fabs(fm) > 1e-11 || retry)
                break;
            mid = a + 0.5 * (b - a) * (1.0 + 0x1p-5);
        }
        evals++;
        /* the right half waits, the left one is next: roots come out ascending; halves without a
         * root are dropped */
        if (vm > vb)
            stl[top] = mid, sth[top] = b, spl[top] = fm, sph[top] = fb, svl[top] = vm, svh[top] = vb, top++;
        if (va > vm)
            b = mid, fb = fm, vb = vm, have = 1;
    }
    return nr;
}

/* The three quadrics transposed, kt[i][j] = k[j][i] (lane 3 zero): the evaluations below
 * then run over j in the inner loop, which vectorises (the same sums in the same order as per j). */
typedef struct {
    CPOSE__GP3P_ALIGN16 double kt[10][4];
} oct_quads;

/* Term scales of the quadrics at z: S_j = sum_i |k_ji m_i(z)| (the denominator of the relative
 * residual). */
OCT_INLINE void quadrics_scale(const oct_quads *q, const double z[3], double S[4])
{
    const double a = fabs(z[0]), b = fabs(z[1]), c = fabs(z[2]);
    const double am[9] = {a * a, b * b, c * c, a * b, a * c, b * c, a, b, c};
    cpose__v2 lo = cpose__v2_abs(cpose__v2_ld(q->kt[9])), hi = cpose__v2_abs(cpose__v2_ld(q->kt[9] + 2));
    for (int i = 0; i < 9; ++i) {
        const cpose__v2 mm = cpose__v2_set(am[i], am[i]);
        lo = cpose__v2_madd(lo, cpose__v2_abs(cpose__v2_ld(q->kt[i])), mm);
        hi = cpose__v2_madd(hi, cpose__v2_abs(cpose__v2_ld(q->kt[i] + 2)), mm);
    }
    double sj[4];
    cpose__v2_st(sj, lo), cpose__v2_st(sj + 2, hi);
    for (int j = 0; j < 4; ++j) /* sj = 0 only where every term vanishes, i.e. at z = 0 with no
                                  * constant term (a max, which vectorises) */
        S[j] = MAXD(sj[j], DBL_MIN);
}

/* Values of the quadrics at z (lane 3 is zero). */
OCT_INLINE void quadrics_f(const oct_quads *q, const double z[3], double f[4])
{
    const double a = z[0], b = z[1], c = z[2];
    const double m[9] = {a * a, b * b, c * c, a * b, a * c, b * c, a, b, c};
    cpose__v2 lo = cpose__v2_ld(q->kt[9]), hi = cpose__v2_ld(q->kt[9] + 2);
    for (int i = 0; i < 9; ++i) {
        const cpose__v2 mm = cpose__v2_set(m[i], m[i]);
        lo = cpose__v2_madd(lo, cpose__v2_ld(q->kt[i]), mm);
        hi = cpose__v2_madd(hi, cpose__v2_ld(q->kt[i] + 2), mm);
    }
    cpose__v2_st(f, lo), cpose__v2_st(f + 2, hi);
}

/* Values of the quadrics at z; returns the relative residual max_j |f_j| / S_j. */
OCT_INLINE double quadrics_value(const oct_quads *q, const double z[3], const double S[4], double f[4])
{
    quadrics_f(q, z, f);
    const double r0 = fabs(f[0]) / S[0], r1 = fabs(f[1]) / S[1], r2 = fabs(f[2]) / S[2];
    return MAXD(r0, MAXD(r1, r2));
}

#if defined(__GNUC__)
__attribute__((noinline))
#endif
static double residual(const oct_quads *q, const double z[3])
{
    double f[4], S[4];
    quadrics_scale(q, z, S);
    return quadrics_value(q, z, S, f);
}

/* The Newton step d = -J(z)^-1 f at z (J from the transposed coefficients); 0 if J is singular. */
OCT_INLINE int newton_step(const oct_quads *q, const double z[3], const double f[4], double d[3])
{
    /* Jt[c][j] = d f_j / d z_c over the lanes j, (2 z_c) k = 2 (z_c k) exactly */
    static const unsigned char tm[3][4] = {{0, 3, 4, 6}, {1, 3, 5, 7}, {2, 4, 5, 8}}; /* z_c^2, two cross, z_c */
    static const unsigned char ov[3][2] = {{1, 2}, {0, 2}, {0, 1}};                   /* the other two */
    double Jt[3][4];
    for (int c = 0; c < 3; ++c) {
        const cpose__v2 zc2 = cpose__v2_set(2.0 * z[c], 2.0 * z[c]), za = cpose__v2_set(z[ov[c][0]], z[ov[c][0]]),
                     zb = cpose__v2_set(z[ov[c][1]], z[ov[c][1]]);
        const double *k0 = q->kt[tm[c][0]], *k1 = q->kt[tm[c][1]], *k2 = q->kt[tm[c][2]], *k3 = q->kt[tm[c][3]];
        const cpose__v2 lo = cpose__v2_add(cpose__v2_madd(cpose__v2_madd(cpose__v2_mul(zc2, cpose__v2_ld(k0)), cpose__v2_ld(k1), za), cpose__v2_ld(k2), zb), cpose__v2_ld(k3));
        const cpose__v2 hi =
            cpose__v2_add(cpose__v2_madd(cpose__v2_madd(cpose__v2_mul(zc2, cpose__v2_ld(k0 + 2)), cpose__v2_ld(k1 + 2), za), cpose__v2_ld(k2 + 2), zb), cpose__v2_ld(k3 + 2));
        cpose__v2_st(Jt[c], lo), cpose__v2_st(Jt[c] + 2, hi);
    }
    const double J[3][3] = {{Jt[0][0], Jt[1][0], Jt[2][0]}, {Jt[0][1], Jt[1][1], Jt[2][1]},
                            {Jt[0][2], Jt[1][2], Jt[2][2]}}; /* J[j][c] = d f_j / d z_c */
    const double c0[3] = {J[1][1] * J[2][2] - J[1][2] * J[2][1], J[1][2] * J[2][0] - J[1][0] * J[2][2],
                          J[1][0] * J[2][1] - J[1][1] * J[2][0]};
    const double det = J[0][0] * c0[0] + J[0][1] * c0[1] + J[0][2] * c0[2];
    if (!(fabs(det) > 0.0) || !isfinite(det))
        return 0;
    /* -J^-1 f by Cramer's rule (adjugate columns) */
    const double adj[3][3] = {
        {c0[0], J[0][2] * J[2][1] - J[0][1] * J[2][2], J[0][1] * J[1][2] - J[0][2] * J[1][1]},
        {c0[1], J[0][0] * J[2][2] - J[0][2] * J[2][0], J[0][2] * J[1][0] - J[0][0] * J[1][2]},
        {c0[2], J[0][1] * J[2][0] - J[0][0] * J[2][1], J[0][0] * J[1][1] - J[0][1] * J[1][0]}};
    const double id = -1.0 / det;
    for (int i = 0; i < 3; ++i)
        d[i] = (adj[i][0] * f[0] + adj[i][1] * f[1] + adj[i][2] * f[2]) * id;
    return 1;
}

/* Newton on the three quadrics down to rounding level (the callers need no polish of their own).
 * The common case costs one evaluation and one step: a first Newton step below 1e-11 of the size
 * of z means z was within ~1e-11 of a simple solution, and the step itself takes it to rounding
 * level (quadratic convergence: the error after it is ~ |J^-1| |A| 1e-22); it is taken blindly and
 * 0 returned. Otherwise the iteration is safeguarded on the relative residual max_j |f_j| / S_j
 * (S_j = sum_i |k_ji m_i(z)| at the starting point: the iterates move by far less than their size,
 * a fixed weighting makes the "residual dropped" comparisons consistent): a step is kept only if
 * the residual drops, down to 4 eps, and a last step from a point at 1e-12 is taken blindly.
 * Returns the final relative residual (0 after the blind first step). */
/* The safeguarded iteration of polish (below), from z with values f and Newton step d (have_step). */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static double polish_iterate(const oct_quads *q, double z[3], double f[4], double d[3], int have_step)
{
    double S[4];
    quadrics_scale(q, z, S);
    double r = MAXD(fabs(f[0]) / S[0], MAXD(fabs(f[1]) / S[1], fabs(f[2]) / S[2]));
    for (int it = 0; it < 8 && r > 4.0 * DBL_EPSILON; ++it) {
        if (it > 0)
            have_step = newton_step(q, z, f, d);
        if (!have_step)
            break;
        double zn[3], fn[4];
        double dz = 0.0;
        for (int i = 0; i < 3; ++i) {
            zn[i] = z[i] + d[i];
            dz = MAXD(dz, fabs(d[i]));
        }
        if (r <= 1e-12 && dz <= 1e-10 * MAXD(1.0, MAXD(fabs(z[0]), MAXD(fabs(z[1]), fabs(z[2]))))) {
            /* the last step from a point at rounding level: taken without a new evaluation */
            for (int i = 0; i < 3; ++i)
                z[i] = zn[i];
            break;
        }
        const double rn = quadrics_value(q, zn, S, fn);
        if (!(rn < r))
            break;
        for (int i = 0; i < 3; ++i)
            z[i] = zn[i], f[i] = fn[i];
        r = rn;
    }
    return r;
}

/* Newton on the three quadrics down to rounding level (the callers need no polish of their own).
 * The common case costs one evaluation and one step: a first Newton step below 1e-11 of the size
 * of z means z was within ~1e-11 of a simple solution, and the step itself takes it to rounding
 * level (quadratic convergence: the error after it is ~ |J^-1| |A| 1e-22); it is taken blindly and
 * 0 returned (94 % of the roots on the gP3P protocol). Otherwise the iteration is safeguarded on the
 * relative residual max_j |f_j| / S_j (S_j = sum_i |k_ji m_i(z)| at the starting point: the
 * iterates move by far less than their size, a fixed weighting makes the "residual dropped"
 * comparisons consistent): a step is kept only if the residual drops, down to 4 eps, and a last
 * step from a point at 1e-12 is taken blindly. Returns the final relative residual (0 after the
 * blind first step). */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static double polish(const oct_quads *q, double z[3])
{
    double f[4], d[3] = {0.0, 0.0, 0.0};
    quadrics_f(q, z, f);
    const int have_step = newton_step(q, z, f, d);
    /* |d|_inf <= 1e-11 max(1, |z|_inf), compared as squares (no fabs) */
    const double z0 = z[0] * z[0], z1 = z[1] * z[1], z2 = z[2] * z[2];
    const double d0 = d[0] * d[0], d1 = d[1] * d[1], d2 = d[2] * d[2];
    const double zmax2 = MAXD(1.0, MAXD(z0, MAXD(z1, z2))), dmax2 = MAXD(d0, MAXD(d1, d2));
    if (have_step && dmax2 <= 1e-22 * zmax2) {
        for (int i = 0; i < 3; ++i)
            z[i] += d[i];
        return 0.0;
    }
    return polish_iterate(q, z, f, d, have_step);
}

/* e[i][m] = sum_j Qi[i][j] k[j][src[m]] (E = Q^-1 f), from the transposed coefficients; rows 0, 1 in
 * the two lanes (Qc[j] = (Qi[0][j], Qi[1][j])) */
OCT_INLINE void fill_e(const double Qi[3][3], const oct_quads *oq, const int src[7], double e[3][7])
{
    const cpose__v2 q0 = cpose__v2_set(Qi[0][0], Qi[1][0]), q1 = cpose__v2_set(Qi[0][1], Qi[1][1]),
                    q2 = cpose__v2_set(Qi[0][2], Qi[1][2]);
    for (int m = 0; m < 7; ++m) {
        const double *kc = oq->kt[src[m]];
        const cpose__v2 v = cpose__v2_madd(
            cpose__v2_madd(cpose__v2_mul(q0, cpose__v2_set(kc[0], kc[0])), q1, cpose__v2_set(kc[1], kc[1])), q2,
            cpose__v2_set(kc[2], kc[2]));
        e[0][m] = cpose__v2_lo(v), e[1][m] = cpose__v2_hi(v);
        e[2][m] = Qi[2][0] * kc[0] + Qi[2][1] * kc[1] + Qi[2][2] * kc[2];
    }
}

/* Steps 2-4 for hidden variable hv with quadratic block Q; appends to sol[count..] (merging repeats
 * of solutions already there) and returns the new count or a negative status. *suspicious is set
 * when the result may be incomplete (clustered roots in h). */
static int solve_hidden(const oct_quads *oq, int hv, double sol[][3], int count, int max_sol, int *suspicious)
{
    const int xv = hv == 0 ? 1 : 0, yv = hv == 2 ? 1 : 2, cv = cross_idx(xv, yv);
    double Q[3][3]; /* the quadratic block in (x, y): row j = quadric j's coefficients of x^2, xy, y^2 */
    for (int j = 0; j < 3; ++j)
        Q[j][0] = oq->kt[xv][j], Q[j][1] = oq->kt[cv][j], Q[j][2] = oq->kt[yv][j];
    /* 2. E = Q^-1 f: the remaining coefficients of each quadric, as e[.] of gp3p_internal.h */
    double Qi[3][3];
    {
        double c00 = Q[1][1] * Q[2][2] - Q[1][2] * Q[2][1], c01 = Q[1][2] * Q[2][0] - Q[1][0] * Q[2][2],
               c02 = Q[1][0] * Q[2][1] - Q[1][1] * Q[2][0];
        double det = Q[0][0] * c00 + Q[0][1] * c01 + Q[0][2] * c02;
        Qi[0][0] = c00 / det, Qi[1][0] = c01 / det, Qi[2][0] = c02 / det;
        Qi[0][1] = (Q[0][2] * Q[2][1] - Q[0][1] * Q[2][2]) / det;
        Qi[1][1] = (Q[0][0] * Q[2][2] - Q[0][2] * Q[2][0]) / det;
        Qi[2][1] = (Q[0][1] * Q[2][0] - Q[0][0] * Q[2][1]) / det;
        Qi[0][2] = (Q[0][1] * Q[1][2] - Q[0][2] * Q[1][1]) / det;
        Qi[1][2] = (Q[0][2] * Q[1][0] - Q[0][0] * Q[1][2]) / det;
        Qi[2][2] = (Q[0][0] * Q[1][1] - Q[0][1] * Q[1][0]) / det;
    }
    /* source coefficients per hidden variable: x, hx, y, hy, 1, h, h^2 (constant tables: unrolled) */
    static const int srcs[3][7] = {{7, 3, 8, 4, 9, 6, 0}, {6, 3, 8, 5, 9, 7, 1}, {6, 4, 7, 5, 9, 8, 2}};
    double e[3][7];
    if (hv == 0)
        fill_e((const double(*)[3])Qi, oq, srcs[0], e);
    else if (hv == 1)
        fill_e((const double(*)[3])Qi, oq, srcs[1], e);
    else
        fill_e((const double(*)[3])Qi, oq, srcs[2], e);

    /* 3. the octic and its real roots */
    double rows[3][3][5], p[OCT_DEG + 1], prev[OCT_DEG + 1];
    cpose__octic_rows((const double (*)[7])e, rows);
    cpose__octic_det((const double (*)[3][5])rows, p);
    int np = OCT_DEG;
    if (normalise_poly(p, &np) == 0.0 || !isfinite(p[0]))
        return CPOSE_ERR_DEGENERATE; /* det M identically zero: the system is not zero-dimensional */
    const int o_start = count;
    /* Roots with |h| <= 2 on p; the Sturm counts at +-2 and +-infinity tell whether any lie
     * beyond, and only then is the reversal searched (|h| >= 1/0.56; the overlap is merged). */
    double hr[2 * OCT_DEG];
    int close = 0;
    sturm_seq sq;
    /* A tiny leading coefficient means a root far outside the interval (near infinity: a degree
     * drop). It is found on the reversal, and dropped here, where it would spoil the Sturm chain
     * (a division by it loses as many digits as it is small) while changing p on |h| <= 2 by
     * less than 1e-9 relative, which the Newton polish of step 4 absorbs. Same for the reversal,
     * whose dropped terms are roots near h = 0, found on p. */
    int nps = np;
    while (nps > 0 && fabs(p[nps]) * (double)(1 << nps) <= 1e-9)
        --nps;
    sturm_build(p, nps, &sq);
    int c_lo, c_hi, c_dummy;
    double p_lo, p_hi, p_dummy;
    int nh = real_roots(&sq, -2.0, 2.0, hr, &close, &c_lo, &c_hi, &p_lo, &p_hi);
    /* Roots beyond |h| = 2 by the counts at the ends, which the bisection computed anyway. A root at
     * an end itself (|p(+-2)| <= 1e-10, p scaled to max |p_i| = 1) is outside the half-open search
     * (-2, 2] or lost to the sign test there: it sends the search to the reversal as well, where
     * it is interior (|u| = 0.5 < 0.56). */
    const int outside = nps < np || !(fabs(p_lo) > 1e-10 && fabs(p_hi) > 1e-10)
                            ? 1
                            : sturm_count_inf_both(&sq, c_lo, c_hi);
    int nq = OCT_DEG;
    if (outside > 0) { /* the reversal, only where it is searched */
        for (int i = 0; i <= OCT_DEG; ++i)
            prev[i] = p[OCT_DEG - i];
        /* normalise_poly already trimmed p's tiny leading terms, but the reversal keeps all of them */
        double m = 0.0;
        for (int i = 0; i <= OCT_DEG; ++i)
            m = MAXD(m, fabs(prev[i]));
        for (int i = 0; i <= OCT_DEG; ++i)
            prev[i] /= m;
        while (nq > 0 && prev[nq] == 0.0)
            --nq;
    }
    if (outside > 0 && nq > 0) {
        double ur[OCT_DEG];
        sturm_seq sr;
        int nqs = nq;
        while (nqs > 0 && fabs(prev[nqs]) * pow(0.56, nqs) <= 1e-9)
            --nqs;
        sturm_build(prev, nqs, &sr);
        const int nu = real_roots(&sr, -0.56, 0.56, ur, &close, &c_dummy, &c_dummy, &p_dummy, &p_dummy);
        for (int i = 0; i < nu; ++i) {
            const double u = ur[i];
            if (fabs(u) <= 1e-8)
                continue; /* |h| >= 1e8: a solution at (numerical) infinity, degree drop; callers
                           * hand in well-scaled systems (gp3p.c: solutions O(1)) */
            const double h = 1.0 / u;
            int dup = 0;
            for (int j = 0; j < nh && !dup; ++j)
                dup = fabs(hr[j] - h) <= 1e-10 * fabs(h);
            if (!dup && nh < 2 * OCT_DEG)
                hr[nh++] = h;
        }
    }
    /* A remainder that nearly vanishes (below 1e-8 of its quotient) means p and p' nearly share a
     * factor: two roots within ~1e-4 (a near-double root), whose count the chain may get wrong in
     * the last bit (a pair 6e-6 apart was lost when the quadric coefficients changed by rounding
     * only). Treated as a cluster: the next hidden variable separates it. Fires on 0.4 % of the
     * gP3P calls (1e5-trial protocol). */
    if (close || sq.minrel < 1e-8)
        *suspicious = 1;

    /* 4. (x, y) from the kernel of M(h), then Newton on the original quadrics */
    for (int r = 0; r < nh; ++r) {
        const double h = hr[r];
        const int big = fabs(h) > 1.0;
        const double t = big ? 1.0 / h : h;
        double M[3][3];
        /* entry degrees of the generated rows (quadrics_octic_generated.c): [[3,2,2],[3,2,2],[4,3,3]];
         * |h| > 1: every entry times u^4 (a common factor) in the variable u = 1/h (one branch for all
         * eight entries) */
#define OCT_E2(c) (((c)[2] * t + (c)[1]) * t + (c)[0])
#define OCT_E3(c) ((((c)[3] * t + (c)[2]) * t + (c)[1]) * t + (c)[0])
#define OCT_E4(c) (((((c)[4] * t + (c)[3]) * t + (c)[2]) * t + (c)[1]) * t + (c)[0])
#define OCT_U2(c) ((((c)[0] * t + (c)[1]) * t + (c)[2]) * t * t)
#define OCT_U3(c) (((((c)[0] * t + (c)[1]) * t + (c)[2]) * t + (c)[3]) * t)
#define OCT_U4(c) (((((c)[0] * t + (c)[1]) * t + (c)[2]) * t + (c)[3]) * t + (c)[4])
        if (big) {
            M[0][0] = OCT_U3(rows[0][0]), M[0][1] = OCT_U2(rows[0][1]), M[0][2] = OCT_U2(rows[0][2]);
            M[1][0] = OCT_U3(rows[1][0]), M[1][1] = OCT_U2(rows[1][1]);
        } else {
            M[0][0] = OCT_E3(rows[0][0]), M[0][1] = OCT_E2(rows[0][1]), M[0][2] = OCT_E2(rows[0][2]);
            M[1][0] = OCT_E3(rows[1][0]), M[1][1] = OCT_E2(rows[1][1]);
        }
        M[1][2] = M[0][1]; /* the same entry */
        /* kernel: the largest cross product of two rows; sine = its norm / product of the norms. Rows
         * 0, 1 first; row 2 only when they are within 0.1 rad of each other (8 % of the roots). */
        double best_n, best_s, v[3], rn[3]; /* squared row norms, sine^2 */
        rn[0] = M[0][0] * M[0][0] + M[0][1] * M[0][1] + M[0][2] * M[0][2];
        rn[1] = M[1][0] * M[1][0] + M[1][1] * M[1][1] + M[1][2] * M[1][2];
        v[0] = M[0][1] * M[1][2] - M[0][2] * M[1][1], v[1] = M[0][2] * M[1][0] - M[0][0] * M[1][2];
        v[2] = M[0][0] * M[1][1] - M[0][1] * M[1][0];
        best_n = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        best_s = rn[0] * rn[1] > 0.0 ? best_n / (rn[0] * rn[1]) : 0.0;
        if (!(best_s >= 1e-2)) {
            if (big)
                M[2][0] = OCT_U4(rows[2][0]), M[2][1] = OCT_U3(rows[2][1]), M[2][2] = OCT_U3(rows[2][2]);
            else
                M[2][0] = OCT_E4(rows[2][0]), M[2][1] = OCT_E3(rows[2][1]), M[2][2] = OCT_E3(rows[2][2]);
            rn[2] = M[2][0] * M[2][0] + M[2][1] * M[2][1] + M[2][2] * M[2][2];
            if (!(best_n >= 0.0))
                best_n = -1.0; /* NaN: any finite pair wins */
            for (int pr = 1; pr < 3; ++pr) {
                const int ia = pr == 2 ? 1 : 0, ib = 2;
                const double *r0 = M[ia], *r1 = M[ib];
                double cr[3] = {r0[1] * r1[2] - r0[2] * r1[1], r0[2] * r1[0] - r0[0] * r1[2],
                                r0[0] * r1[1] - r0[1] * r1[0]};
                double nn = cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2];
                if (nn > best_n) {
                    best_n = nn, v[0] = cr[0], v[1] = cr[1], v[2] = cr[2];
                    best_s = rn[ia] * rn[ib] > 0.0 ? nn / (rn[ia] * rn[ib]) : 0.0;
                }
            }
        }
#undef OCT_E2
#undef OCT_E3
#undef OCT_E4
#undef OCT_U2
#undef OCT_U3
#undef OCT_U4
        double cand[3][3];
        int ncand = 1;
        cand[0][0] = v[0], cand[0][1] = v[1], cand[0][2] = v[2];
        if (best_s < 1e-12) { /* sine < 1e-6 */
            /* M(h) (nearly) of rank 1: two solutions may share this h (a double root of det M, or a
             * cluster the root finder merged). Their (1, x, y) span the plane orthogonal to the
             * dominant row: intersect that pencil with the conics E_i at this h, and try both
             * points besides the cross-product kernel (polish and the residual test decide). */
            const int id = rn[0] >= rn[1] && rn[0] >= rn[2] ? 0 : (rn[1] >= rn[2] ? 1 : 2);
            if (!(rn[id] > 0.0))
                continue;
            const double *rd = M[id];
            const int ax = fabs(rd[0]) <= fabs(rd[1]) && fabs(rd[0]) <= fabs(rd[2]) ? 0
                           : (fabs(rd[1]) <= fabs(rd[2]) ? 1 : 2);
            double q1[3], q2[3];
            q1[0] = ax == 0 ? 0.0 : (ax == 1 ? -rd[2] : rd[1]); /* rd × e_ax */
            q1[1] = ax == 1 ? 0.0 : (ax == 0 ? rd[2] : -rd[0]);
            q1[2] = ax == 2 ? 0.0 : (ax == 0 ? -rd[1] : rd[0]);
            q2[0] = rd[1] * q1[2] - rd[2] * q1[1];
            q2[1] = rd[2] * q1[0] - rd[0] * q1[2];
            q2[2] = rd[0] * q1[1] - rd[1] * q1[0];
            /* E_i as symmetric forms on (w, x, y) at this h (|h| > 1: times u^2, same roots) */
            double best_f = -1.0, qa = 0.0, qb = 0.0, qc = 0.0;
            for (int i = 0; i < 3; ++i) {
                const double A = big ? e[i][0] * t + e[i][1] : e[i][0] + e[i][1] * t;
                const double B = big ? e[i][2] * t + e[i][3] : e[i][2] + e[i][3] * t;
                const double G = big ? (e[i][4] * t + e[i][5]) * t + e[i][6] : (e[i][6] * t + e[i][5]) * t + e[i][4];
                const double lw = big ? t * t : 1.0; /* weight of the leading monomial */
                double S[3][3] = {{G, 0.5 * A, 0.5 * B}, {0.5 * A, 0.0, 0.0}, {0.5 * B, 0.0, 0.0}};
                if (i == 0)
                    S[1][1] = lw;
                else if (i == 1)
                    S[1][2] = S[2][1] = 0.5 * lw;
                else
                    S[2][2] = lw;
                double s1[3], s2[3];
                for (int r2 = 0; r2 < 3; ++r2) {
                    s1[r2] = S[r2][0] * q1[0] + S[r2][1] * q1[1] + S[r2][2] * q1[2];
                    s2[r2] = S[r2][0] * q2[0] + S[r2][1] * q2[1] + S[r2][2] * q2[2];
                }
                const double fa = q1[0] * s1[0] + q1[1] * s1[1] + q1[2] * s1[2];
                const double fb = q1[0] * s2[0] + q1[1] * s2[1] + q1[2] * s2[2];
                const double fc = q2[0] * s2[0] + q2[1] * s2[1] + q2[2] * s2[2];
                const double fn = fa * fa + 2.0 * fb * fb + fc * fc;
                if (fn > best_f)
                    best_f = fn, qa = fa, qb = fb, qc = fc;
            }
            const double qd = MAXD(0.0, qb * qb - qa * qc);
            const double qg = qb + copysign(sqrt(qd), qb);
            /* (qa x + qg y)(qg x + qc y) = qg * form: roots (qg, -qa) and (qc, -qg) */
            const double ab[2][2] = {{qg, -qa}, {qc, -qg}};
            for (int c2 = 0; c2 < 2; ++c2) {
                for (int m = 0; m < 3; ++m)
                    cand[ncand][m] = ab[c2][0] * q1[m] + ab[c2][1] * q2[m];
                ncand++;
            }
        }
        int accepted = 0;
        for (int ci = 0; ci < ncand; ++ci) {
            const double *w = cand[ci];
            const double wn2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
            if (!(wn2 > 0.0) || w[0] * w[0] <= 1e-16 * wn2)
                continue; /* (x, y) at infinity (|x| or |y| >= 1e8): not a finite solution */
            double z[3];
            z[hv] = h, z[xv] = w[1] / w[0], z[yv] = w[2] / w[0];
            const double res = polish(oq, z);
            if (!(res <= 1e-9) || !isfinite(z[0] + z[1] + z[2]))
                continue;
            accepted++;
            /* the same point reached twice (rank-1 pairs, the |h| = 1 seam, or a near-double
             * solution whose Newton converged to sqrt(eps) from two roots): merge closer than 1e-7
             * relative, keeping the smaller residual */
            int dup = -1;
            const double zs = count > 0 ? MAXD(1.0, MAXD(fabs(z[0]), MAXD(fabs(z[1]), fabs(z[2])))) : 1.0;
            for (int o = 0; o < count && dup < 0; ++o)
                if (fabs(sol[o][0] - z[0]) <= 1e-7 * zs && fabs(sol[o][1] - z[1]) <= 1e-7 * zs &&
                    fabs(sol[o][2] - z[2]) <= 1e-7 * zs)
                    dup = o;
            if (dup >= 0) {
                if (o_start <= dup)
                    *suspicious = 1;
                if (res < residual(oq, sol[dup]))
                    sol[dup][0] = z[0], sol[dup][1] = z[1], sol[dup][2] = z[2];
                continue;
            }
            if (count >= max_sol) {
                /* More accepted candidates than slots. Three quadrics meet in at most 8 isolated
                 * points (Bezout), so on a near-degenerate system (e.g. nearly collinear points far
                 * from the origin: a near-positive-dimensional intersection) some candidates are
                 * spurious. Keep the max_sol with the smallest residual on the three quadrics
                 * (rather than failing with a status the callers do not document). */
                int worst = -1;
                double wr = res;
                for (int o = 0; o < count; ++o) {
                    const double ro = residual(oq, sol[o]);
                    if (ro > wr)
                        wr = ro, worst = o;
                }
                if (worst >= 0)
                    sol[worst][0] = z[0], sol[worst][1] = z[1], sol[worst][2] = z[2];
                continue;
            }
            /* Newton had to move h well beyond the root's accuracy: the octic's roots are
             * clustered here and one may be lost; so may be one when two roots merge (above) */
            if (fabs(z[hv] - h) > 1e-7 * MAXD(1.0, fabs(h)))
                *suspicious = 1;
            sol[count][0] = z[0], sol[count][1] = z[1], sol[count][2] = z[2];
            count++;
        }
        if (!accepted)
            *suspicious = 1; /* a real root of det M without a solution: an ill-resolved cluster */
    }
    return count;
}

int cpose__quadrics_octic(const double k[3][10], double sol[][3], int max_sol)
{
    if (!k || (!sol && max_sol > 0) || max_sol < 0)
        return CPOSE_ERR_INVALID_ARG;
    /* transposed (two coefficients of all three quadrics per step), and finite: x - x is 0 for
     * every finite x and NaN for Inf and NaN */
    oct_quads oq;
    cpose__v2 fin = cpose__v2_set(0.0, 0.0);
    for (int i = 0; i < 10; i += 2) {
        const cpose__v2 a0 = cpose__v2_ld(k[0] + i), a1 = cpose__v2_ld(k[1] + i), a2 = cpose__v2_ld(k[2] + i);
        fin = cpose__v2_add(fin, cpose__v2_add(cpose__v2_add(cpose__v2_sub(a0, a0), cpose__v2_sub(a1, a1)),
                                               cpose__v2_sub(a2, a2)));
        cpose__v2_st(oq.kt[i], cpose__v2_set(cpose__v2_lo(a0), cpose__v2_lo(a1)));
        cpose__v2_st(oq.kt[i] + 2, cpose__v2_set(cpose__v2_lo(a2), 0.0));
        cpose__v2_st(oq.kt[i + 1], cpose__v2_set(cpose__v2_hi(a0), cpose__v2_hi(a1)));
        cpose__v2_st(oq.kt[i + 1] + 2, cpose__v2_set(cpose__v2_hi(a2), 0.0));
    }
    if (!(cpose__v2_lo(fin) + cpose__v2_hi(fin) == 0.0))
        return CPOSE_ERR_NONFINITE;

    /* 1. hidden variables ranked by the conditioning of their quadratic block Q (row j: quadric j's
     * coefficients of x^2, xy, y^2): squared Hadamard ratio det^2 / prod_j |row j|^2 */
    double sq[6][4], ratio[3];
    for (int i = 0; i < 6; ++i) { /* squares of the quadratic coefficients, the quadrics in the lanes */
        const cpose__v2 lo = cpose__v2_ld(oq.kt[i]), hi = cpose__v2_ld(oq.kt[i] + 2);
        cpose__v2_st(sq[i], cpose__v2_mul(lo, lo)), cpose__v2_st(sq[i] + 2, cpose__v2_mul(hi, hi));
    }
    int order[3] = {0, 1, 2};
    for (int hv = 0; hv < 3; ++hv) {
        const int xv = hv == 0 ? 1 : 0, yv = hv == 2 ? 1 : 2, cv = cross_idx(xv, yv);
        const double *X = oq.kt[xv], *C = oq.kt[cv], *Y = oq.kt[yv]; /* Q[j] = (X[j], C[j], Y[j]) */
        const double prod = ((sq[xv][0] + sq[cv][0]) + sq[yv][0]) * ((sq[xv][1] + sq[cv][1]) + sq[yv][1]) *
                            ((sq[xv][2] + sq[cv][2]) + sq[yv][2]);
        const double det = X[0] * (C[1] * Y[2] - Y[1] * C[2]) - C[0] * (X[1] * Y[2] - Y[1] * X[2]) +
                           Y[0] * (X[1] * C[2] - C[1] * X[2]);
        ratio[hv] = prod > 0.0 ? det * det / prod : 0.0;
    }
    for (int i = 0; i < 3; ++i) /* stable sort, descending ratio */
        for (int j = i + 1; j < 3; ++j)
            if (ratio[order[j]] > ratio[order[i]]) {
                int tmp = order[i];
                order[i] = order[j], order[j] = tmp;
            }
    if (!(ratio[order[0]] >= 1e-26))
        return CPOSE_ERR_DEGENERATE;

    /* The best hidden variable first. Clustered roots in it (two solutions with nearly equal h:
     * the octic's roots are then ill-conditioned, ~sqrt(eps)) are detected and the system solved
     * again with the next hidden variable, in which the cluster is almost surely separated; the
     * union (repeats merged) is returned. Deterministic: the choice depends only on the input. */
    int count = 0;
    for (int pass = 0; pass < 3; ++pass) {
        const int hv = order[pass];
        if (pass > 0 && !(ratio[hv] >= 1e-12))
            break;
        int suspicious = 0;
        const int st = solve_hidden(&oq, hv, sol, count, max_sol, &suspicious);
        if (st < 0)
            return pass == 0 ? st : count;
        count = st;
        if (!suspicious)
            break;
    }
    return count;
}
