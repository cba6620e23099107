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
 *     isolate them by bisection on |h| <= 2, and Newton safeguarded by the bracket converges. Only
 *     when the Sturm counts at +-1.8 and +-infinity show roots beyond is the reversed polynomial
 *     u^8 p(1/u), u = 1/h, searched on |u| <= 0.56, so roots near infinity (and a dropped degree,
 *     p8 = 0 <=> u = 0) are found on a bounded interval with full relative accuracy. Leading
 *     coefficients whose contribution on the search interval is below 1e-9 are dropped from that
 *     search's chain (a division by them would spoil it; those roots belong to the other search).
 *     (A derivative cascade, the roots of p' bracketing those of p, was tried as well: more robust
 *     for clusters but 3x the instructions; clusters are handled by step 5 instead. The three-term
 *     recurrence for evaluating the Sturm chain is cheaper but lost roots on 1e-3 of random
 *     systems, so every member is evaluated by Horner.)
 *  4. (x, y) from the kernel of M(h) (the best-conditioned cross product of two of its rows); where
 *     M(h) has rank 1 (two solutions sharing h: an exact or numerically merged double root), both
 *     from the pencil orthogonal to its row, intersected with the conics at that h. Then Newton
 *     polish of (a, b, c) on the three original quadrics while the relative residual is above
 *     1e-13 (gp3p.c polishes every root again), accept at relative residual 1e-9, merge repeats.
 *  5. Clusters. Two solutions with nearly equal h make the octic's roots ill-conditioned (errors
 *     ~ eps / product of the gaps): a root may then be lost or land between two solutions. This is
 *     detected (bisection needing intervals below 1e-3 of the search to separate two roots, Newton
 *     moving h by > 1e-7, two roots polishing to one solution, or a real root without an accepted
 *     solution) and the system is solved again with the next hidden variable, in which the
 *     cluster is separated; the union is returned (repeats, closer than 1e-7 relative, merged).
 *     The second pass runs on ~2.3 % of the gP3P calls and ~3.3 % of random planted systems.
 * More accepted candidates than max_sol (only on near-degenerate systems: at most 8 isolated
 * solutions exist) keep the max_sol with the smallest residual; CPOSE_ERR_BUFFER_TOO_SMALL is never
 * returned.
 * Limits: solutions with |h|, |x| or |y| >= 1e8 are treated as at infinity (callers pass
 * well-scaled systems, gp3p.c's solutions are O(1)).
 * Deterministic: no random pre-rotation; every branch depends only on the input.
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

static double horner(const double *c, int n, double x)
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
static double normalise_poly(double *c, int *n)
{
    double m = 0.0;
    for (int i = 0; i <= *n; ++i)
        m = MAXD(m, fabs(c[i]));
    if (m == 0.0 || !isfinite(m))
        return m;
    for (int i = 0; i <= *n; ++i)
        c[i] /= m;
    while (*n > 0 && c[*n] == 0.0)
        --*n;
    return m;
}

/* The root of c (degree n) in the bracket [lo, hi] with c(lo) c(hi) < 0: Newton from the regula falsi
 * point, safeguarded by bisection. Stops when |c(x)| is below the rounding bound of its evaluation,
 * or after a Newton step below 1e-10 relative (quadratic convergence: the new iterate is at
 * rounding level without a further evaluation). */
static double bracketed_root(const double *c, int n, double lo, double hi, double flo, double fhi)
{
    double x = lo - flo * (hi - lo) / (fhi - flo);
    if (!(x > lo && x < hi))
        x = 0.5 * (lo + hi);
    double bnd = fabs(c[n]);
    for (int i = n - 1; i >= 0; --i)
        bnd = bnd * fabs(x) + fabs(c[i]);
    bnd *= 4.0 * DBL_EPSILON;
    /* derivative coefficients, so both values are unrolled Horner passes */
    double dc[OCT_DEG];
    for (int i = 1; i <= n; ++i)
        dc[i - 1] = i * c[i];
    for (int it = 0; it < 50; ++it) {
        const double f = horner(c, n, x), df = horner(dc, n - 1, x);
        if (fabs(f) <= bnd)
            return x;
        if ((f < 0.0) == (flo < 0.0))
            lo = x;
        else
            hi = x;
        double xn = x - f / df;
        const int newton = xn > lo && xn < hi;
        if (!newton)
            xn = 0.5 * (lo + hi); /* Newton left the bracket (or df = 0): bisect */
        const double step = fabs(xn - x);
        x = xn;
        /* a Newton step below 1e-10 relative leaves an error ~ its square (simple root): done */
        if ((newton && step <= 1e-10 * fabs(x)) || step < 1e-300)
            break;
    }
    return x;
}

/* Sturm sequence s_0 = p, s_1 = p', s_{k+1} = -rem(s_{k-1}, s_k), each scaled by a positive factor
 * to max |coef| = 1. A remainder that is zero to rounding ends the sequence: the last member is then
 * gcd(p, p') and the counts are of distinct roots (a double root counts once). */
typedef struct {
    double c[OCT_DEG + 1][OCT_DEG + 1];
    int deg[OCT_DEG + 1];
    int len;
} sturm_seq;

static void sturm_build(const double *p, int n, sturm_seq *s)
{
    for (int i = 0; i <= n; ++i)
        s->c[0][i] = p[i];
    s->deg[0] = n;
    for (int i = 1; i <= n; ++i)
        s->c[1][i - 1] = i * p[i];
    s->deg[1] = n - 1;
    normalise_poly(s->c[1], &s->deg[1]);
    s->len = 2;
    while (s->deg[s->len - 1] > 0 && s->len <= OCT_DEG) {
        const int k = s->len;
        const double *a = s->c[k - 2], *b = s->c[k - 1];
        const int da = s->deg[k - 2], db = s->deg[k - 1];
        double r[OCT_DEG + 1], mag = 1.0;
        for (int i = 0; i <= da; ++i)
            r[i] = a[i];
        for (int i = da; i >= db; --i) {
            const double q = r[i] / b[db];
            for (int j = 0; j <= db; ++j)
                r[i - db + j] -= q * b[j];
            mag = MAXD(mag, fabs(q));
        }
        int dr = db - 1;
        double m = 0.0;
        for (int i = 0; i <= dr; ++i)
            m = MAXD(m, fabs(r[i]));
        if (m <= 64.0 * DBL_EPSILON * mag)
            break; /* s_k divides s_{k-1} to rounding: gcd reached */
        double *out = s->c[k];
        for (int i = 0; i <= dr; ++i)
            out[i] = -r[i] / m;
        while (dr > 0 && fabs(out[dr]) <= 64.0 * DBL_EPSILON)
            --dr; /* leading terms at cancellation level */
        s->deg[k] = dr;
        s->len++;
    }
}

/* Sign changes of the sequence at x. Signs are taken from the sign bit, so an exact zero counts as
 * positive instead of being skipped: that differs from the textbook count only when x is exactly a
 * root of a member, which bisection midpoints and the fixed endpoints are not (to probability 0). */
static int sturm_count(const sturm_seq *s, double x)
{
    /* Horner on each member: the three-term recurrence s_k = (q s_{k-1} - s_{k-2}) / m is cheaper
     * but loses the sign where q s_{k-1} and s_{k-2} nearly cancel (it lost roots on 1e-3 of
     * random systems) */
    int prev = signbit(horner(s->c[0], s->deg[0], x)) != 0, changes = 0;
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

/* Real roots of p (degree n <= 8) in (lo, hi]: Sturm counts isolate them by bisection, bracketed
 * Newton converges (a double root, counted once after the gcd, by Newton on p'). *close is set when
 * two roots had to be separated below 1e-3 of the interval (a cluster: see solve_hidden). */
static int real_roots(const sturm_seq *s, double lo, double hi, double *roots, int *close)
{
    const double *p = s->c[0];
    const int n = s->deg[0];
    if (n <= 0)
        return 0;
    double stl[2 * OCT_DEG + 2], sth[2 * OCT_DEG + 2];
    int svl[2 * OCT_DEG + 2], svh[2 * OCT_DEG + 2], top = 1, nr = 0, evals = 0;
    stl[0] = lo, sth[0] = hi, svl[0] = sturm_count(s, lo), svh[0] = sturm_count(s, hi);
    const double tiny_w = 1e-3 * (hi - lo);
    while (top > 0 && nr < n) {
        --top;
        const double a = stl[top], b = sth[top];
        const int va = svl[top], vb = svh[top], cnt = va - vb;
        if (cnt <= 0)
            continue;
        if (cnt == 1 || b - a <= 4.0 * DBL_EPSILON * MAXD(fabs(a), fabs(b)) || evals >= 200 ||
            top + 2 > 2 * OCT_DEG + 2) {
            const double fa = horner(p, n, a), fb = horner(p, n, b);
            if (cnt > 1)
                *close = 1;
            if (fb == 0.0)
                roots[nr++] = b;
            else if (fa != 0.0 && (fa < 0.0) != (fb < 0.0))
                roots[nr++] = bracketed_root(p, n, a, b, fa, fb);
            else {
                /* no sign change: a double root (counted once) or one lost to rounding; its
                 * location is a root of p' */
                double dp[OCT_DEG];
                for (int i = 1; i <= n; ++i)
                    dp[i - 1] = i * p[i];
                const double da = horner(dp, n - 1, a), db = horner(dp, n - 1, b);
                roots[nr++] = (da != 0.0 && (da < 0.0) != (db < 0.0)) ? bracketed_root(dp, n - 1, a, b, da, db)
                                                                      : 0.5 * (a + b);
            }
            continue;
        }
        if (b - a < tiny_w)
            *close = 1;
        const double mid = 0.5 * (a + b);
        const int vm = sturm_count(s, mid);
        evals++;
        /* right half first: roots come out ascending */
        stl[top] = mid, sth[top] = b, svl[top] = vm, svh[top] = vb, top++;
        stl[top] = a, sth[top] = mid, svl[top] = va, svh[top] = vm, top++;
    }
    return nr;
}

/* Values, gradients and relative residual (|f_j| / sum_i |k_ji m_i|, worst j) of the quadrics at z. */
static double quadrics_eval(const double k[3][10], const double z[3], double f[3], double J[3][3])
{
    const double a = z[0], b = z[1], c = z[2];
    const double m[10] = {a * a, b * b, c * c, a * b, a * c, b * c, a, b, c, 1.0};
    double r = 0.0;
    for (int j = 0; j < 3; ++j) {
        const double *kj = k[j];
        double fj = 0.0, sj = 0.0;
        for (int i = 0; i < 10; ++i) {
            const double t = kj[i] * m[i];
            fj += t, sj += fabs(t);
        }
        f[j] = fj;
        r = MAXD(r, fabs(fj) / (sj > 0.0 ? sj : 1.0));
        J[j][0] = 2.0 * kj[0] * a + kj[3] * b + kj[4] * c + kj[6];
        J[j][1] = 2.0 * kj[1] * b + kj[3] * a + kj[5] * c + kj[7];
        J[j][2] = 2.0 * kj[2] * c + kj[4] * a + kj[5] * b + kj[8];
    }
    return r;
}

static double residual(const double k[3][10], const double z[3])
{
    double f[3], J[3][3];
    return quadrics_eval(k, z, f, J);
}

/* Newton on the three quadrics while the relative residual is above 1e-13; each step is kept only if
 * the residual drops. One evaluation per iterate (values, Jacobian and residual together). */
static double polish(const double k[3][10], double z[3])
{
    double f[3], J[3][3];
    double r = quadrics_eval(k, z, f, J);
    /* below 1e-13 the root is left to the caller's own polish (gp3p.c polishes every root) */
    for (int it = 0; it < 8 && r > 1e-13; ++it) {
        const double c0[3] = {J[1][1] * J[2][2] - J[1][2] * J[2][1], J[1][2] * J[2][0] - J[1][0] * J[2][2],
                              J[1][0] * J[2][1] - J[1][1] * J[2][0]};
        const double det = J[0][0] * c0[0] + J[0][1] * c0[1] + J[0][2] * c0[2];
        if (!(fabs(det) > 0.0) || !isfinite(det))
            break;
        /* z -= J^-1 f by Cramer's rule (adjugate columns) */
        const double adj[3][3] = {
            {c0[0], J[0][2] * J[2][1] - J[0][1] * J[2][2], J[0][1] * J[1][2] - J[0][2] * J[1][1]},
            {c0[1], J[0][0] * J[2][2] - J[0][2] * J[2][0], J[0][2] * J[1][0] - J[0][0] * J[1][2]},
            {c0[2], J[0][1] * J[2][0] - J[0][0] * J[2][1], J[0][0] * J[1][1] - J[0][1] * J[1][0]}};
        const double id = 1.0 / det;
        double zn[3], fn[3], Jn[3][3];
        for (int i = 0; i < 3; ++i)
            zn[i] = z[i] - (adj[i][0] * f[0] + adj[i][1] * f[1] + adj[i][2] * f[2]) * id;
        const double rn = quadrics_eval(k, zn, fn, Jn);
        if (!(rn < r))
            break;
        for (int i = 0; i < 3; ++i) {
            z[i] = zn[i], f[i] = fn[i];
            for (int jj = 0; jj < 3; ++jj)
                J[i][jj] = Jn[i][jj];
        }
        r = rn;
    }
    return r;
}

/* Steps 2-4 for hidden variable hv with quadratic block Q; appends to sol[count..] (merging repeats
 * of solutions already there) and returns the new count or a negative status. *suspicious is set
 * when the result may be incomplete (clustered roots in h). */
static int solve_hidden(const double k[3][10], int hv, double Q[3][3], double sol[][3], int count, int max_sol,
                        int *suspicious)
{
    const int xv = hv == 0 ? 1 : 0, yv = hv == 2 ? 1 : 2;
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
    const int src[7] = {6 + xv, cross_idx(hv, xv), 6 + yv, cross_idx(hv, yv), 9, 6 + hv, hv};
    double e[3][7];
    for (int i = 0; i < 3; ++i)
        for (int m = 0; m < 7; ++m)
            e[i][m] = Qi[i][0] * k[0][src[m]] + Qi[i][1] * k[1][src[m]] + Qi[i][2] * k[2][src[m]];

    /* 3. the octic and its real roots */
    double rows[3][3][5], p[OCT_DEG + 1], prev[OCT_DEG + 1];
    cpose__octic_rows((const double (*)[7])e, rows);
    cpose__octic_det((const double (*)[3][5])rows, p);
    int np = OCT_DEG;
    if (normalise_poly(p, &np) == 0.0 || !isfinite(p[0]))
        return CPOSE_ERR_DEGENERATE; /* det M identically zero: the system is not zero-dimensional */
    const int o_start = count;
    int nq = OCT_DEG;
    for (int i = 0; i <= OCT_DEG; ++i)
        prev[i] = p[OCT_DEG - i];
    /* normalise_poly already trimmed p's tiny leading terms, but the reversal keeps all of them */
    {
        double m = 0.0;
        for (int i = 0; i <= OCT_DEG; ++i)
            m = MAXD(m, fabs(prev[i]));
        for (int i = 0; i <= OCT_DEG; ++i)
            prev[i] /= m;
        while (nq > 0 && prev[nq] == 0.0)
            --nq;
    }
    /* Roots with |h| <= 2 on p; the Sturm counts at +-1.8 and +-infinity tell whether any lie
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
    while (nps > 0 && fabs(p[nps]) * ldexp(1.0, nps) <= 1e-9)
        --nps;
    sturm_build(p, nps, &sq);
    int nh = real_roots(&sq, -2.0, 2.0, hr, &close);
    const int outside = nps < np ? 1
                                 : (sturm_count_inf(&sq, -1) - sturm_count(&sq, -1.8)) +
                                       (sturm_count(&sq, 1.8) - sturm_count_inf(&sq, 1));
    if (outside > 0 && nq > 0) {
        double ur[OCT_DEG];
        sturm_seq sr;
        int nqs = nq;
        while (nqs > 0 && fabs(prev[nqs]) * pow(0.56, nqs) <= 1e-9)
            --nqs;
        sturm_build(prev, nqs, &sr);
        const int nu = real_roots(&sr, -0.56, 0.56, ur, &close);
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
    if (close)
        *suspicious = 1;

    /* 4. (x, y) from the kernel of M(h), then Newton on the original quadrics */
    for (int r = 0; r < nh; ++r) {
        const double h = hr[r];
        const int big = fabs(h) > 1.0;
        const double t = big ? 1.0 / h : h;
        double M[3][3];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                /* |h| > 1: every entry times u^4 (a common row factor) in the variable u = 1/h */
                const double *c = rows[i][j];
                if (big)
                    M[i][j] = (((c[0] * t + c[1]) * t + c[2]) * t + c[3]) * t + c[4];
                else
                    M[i][j] = (((c[4] * t + c[3]) * t + c[2]) * t + c[1]) * t + c[0];
            }
        /* kernel: the largest cross product of two rows; sine = its norm / product of the norms */
        double best_n = -1.0, best_s = 0.0, v[3] = {0, 0, 0}, rn[3]; /* squared row norms, sine */
        for (int i = 0; i < 3; ++i)
            rn[i] = M[i][0] * M[i][0] + M[i][1] * M[i][1] + M[i][2] * M[i][2];
        for (int pr = 0; pr < 3; ++pr) {
            const int ia = pr == 2 ? 1 : 0, ib = pr == 0 ? 1 : 2;
            const double *r0 = M[ia], *r1 = M[ib];
            double cr[3] = {r0[1] * r1[2] - r0[2] * r1[1], r0[2] * r1[0] - r0[0] * r1[2],
                            r0[0] * r1[1] - r0[1] * r1[0]};
            double nn = cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2];
            if (nn > best_n) {
                best_n = nn, v[0] = cr[0], v[1] = cr[1], v[2] = cr[2];
                best_s = rn[ia] * rn[ib] > 0.0 ? nn / (rn[ia] * rn[ib]) : 0.0; /* sine^2 */
            }
        }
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
            const double wn = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
            if (!(wn > 0.0) || fabs(w[0]) <= 1e-8 * wn)
                continue; /* (x, y) at infinity (|x| or |y| >= 1e8): not a finite solution */
            double z[3];
            z[hv] = h, z[xv] = w[1] / w[0], z[yv] = w[2] / w[0];
            const double res = polish(k, z);
            if (!(res <= 1e-9) || !isfinite(z[0] + z[1] + z[2]))
                continue;
            accepted++;
            /* the same point reached twice (rank-1 pairs, the |h| = 1 seam, or a near-double
             * solution whose Newton converged to sqrt(eps) from two roots): merge closer than 1e-7
             * relative, keeping the smaller residual */
            int dup = -1;
            const double zs = MAXD(1.0, MAXD(fabs(z[0]), MAXD(fabs(z[1]), fabs(z[2]))));
            for (int o = 0; o < count && dup < 0; ++o)
                if (fabs(sol[o][0] - z[0]) <= 1e-7 * zs && fabs(sol[o][1] - z[1]) <= 1e-7 * zs &&
                    fabs(sol[o][2] - z[2]) <= 1e-7 * zs)
                    dup = o;
            if (dup >= 0) {
                if (o_start <= dup)
                    *suspicious = 1;
                if (res < residual(k, sol[dup]))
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
                    const double ro = residual(k, sol[o]);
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
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 10; ++i)
            if (!isfinite(k[j][i]))
                return CPOSE_ERR_NONFINITE;

    /* 1. hidden variables ranked by the conditioning of their quadratic block */
    double ratio[3], Qs[3][3][3];
    int order[3] = {0, 1, 2};
    for (int hv = 0; hv < 3; ++hv) {
        const int xv = hv == 0 ? 1 : 0, yv = hv == 2 ? 1 : 2;
        double (*Q)[3] = Qs[hv], prod = 1.0;
        for (int j = 0; j < 3; ++j) {
            Q[j][0] = k[j][xv], Q[j][1] = k[j][cross_idx(xv, yv)], Q[j][2] = k[j][yv];
            prod *= Q[j][0] * Q[j][0] + Q[j][1] * Q[j][1] + Q[j][2] * Q[j][2];
        }
        const double det = Q[0][0] * (Q[1][1] * Q[2][2] - Q[1][2] * Q[2][1]) -
                           Q[0][1] * (Q[1][0] * Q[2][2] - Q[1][2] * Q[2][0]) +
                           Q[0][2] * (Q[1][0] * Q[2][1] - Q[1][1] * Q[2][0]);
        ratio[hv] = prod > 0.0 ? det * det / prod : 0.0; /* squared Hadamard ratio */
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
        const int st = solve_hidden(k, hv, Qs[hv], sol, count, max_sol, &suspicious);
        if (st < 0)
            return pass == 0 ? st : count;
        count = st;
        if (!suspicious)
            break;
    }
    return count;
}
