/* Central P3P: pose from three world points and three bearings through the camera centre.
 *
 * In the central case of Miraldo & Araujo (Section II-C: m = 0, F4 = 0) the three quadrics lose
 * their linear terms and the solutions come in +- pairs; only the half with the points in front is
 * wanted. This solver works directly on that homogeneous structure, with the depths of the points
 * along their unit bearings, p_i^C = l_i f_i, as unknowns:
 *   l_i^2 + l_j^2 - 2 c_ij l_i l_j = s_ij,   c_ij = f_i . f_j,  s_ij = |X_i - X_j|^2,     (eq. 27)
 * i.e. Lambda^T M_ij Lambda = s_ij. Two combinations with zero right-hand side,
 *   D1 = s23 M12 - s12 M23,   D2 = s23 M13 - s13 M23,   Lambda^T D1 Lambda = Lambda^T D2 Lambda = 0,
 * are two conics in the projective plane of Lambda; the pencil D1 + g D2 has three degenerate members
 * (a cubic in g). A real degenerate member that is indefinite splits into two real lines through its
 * singular point; each line meets the conic D1 (or D2) in two points, so there are at most 4
 * solutions, and every real one lies on the lines of every indefinite degenerate member. Among
 * the real roots of the cubic the best-conditioned member (largest |s1 s2| / |D|_F^2 of its nonzero
 * eigenvalues, read from its principal minors) is used, the lines are split without an eigensolver
 * (restricted 2x2 form in a basis that contains the singular point n), each line is intersected with
 * the conic in the basis (n, p) of the line (p a sparse second point: a few products for both lines,
 * n^T E n shared), the scale comes from the distances, and Gauss-Newton on the three equations
 * refines the depths to machine precision (often the algebraic depths already are).
 * The pose follows from two orthonormal frames built on the world and camera triangles
 * (R = B_c^T B_w is a rotation to rounding by construction): on the normal routes at the vertex o
 * opposite the longest edge, first axis along the longest edge (the best-resolved direction: median
 * rotation error 3.4e-16 -> 3.0e-16 against edge 12), normal from the two edges at o (the two other
 * than the longest), t = P_o - R X_o; on the far-vertex route edge 12 first and t = P_k - R X_k at the
 * point of smallest |X_k| (a centroid, or a far anchor, would carry the rounding of a far point to the
 * near ones).
 * Numerics: everything that carries 1 - c_ij uses d_ij = |f_i - f_j|^2 / 2 (exact for unit
 * vectors), so narrow fields of view (c -> 1) lose nothing to cancellation; the cubic's
 * coefficients are closed forms (sympy-factored) in s, 1 - c^2 = d (2 - d) and
 * 1 - c12 c13 c23; its three-real-root case takes the largest root from a cubic Hermite fit of
 * cos(acos(x) / 3) in sqrt((1 + x) / 2) and Newton steps (no acos/cos). World edges are used as they
 * are when every squared edge is in [1e-12, 1e12], else in units of a power of two near their
 * largest component (exact; any finite scene; below 2^-961 the points coincide to the precision of
 * doubles: CPOSE_ERR_DEGENERATE).
 * Two routes, the same mathematics: p3p_fast handles the common case (no far vertex, squared edges in
 * [1e-12, 1e12], bearing norms^2 in (1e-280, 1e280), a proper triangle, |X| <= 1e300) in one pass
 * with the points relabelled so that edge 23 is the longest (then o is point 1 and every index is a
 * constant), Gauss-Newton inlined with its constants formed once, the scale of each intersection from
 * the longest edge's equation alone, and the 3x3 product of the pose on pairs of doubles (GCC/Clang
 * vector extensions, baseline SSE2; a struct fallback gives bitwise-identical results); it declines
 * everything else, every error status included, to p3p_core (scaling, the far-vertex relabelling and
 * route, rescaled bearings).
 * Sensitivity: with nearly collinear world points (triangle height h << size L) every distance
 * formulation, this one included, loses eps (L / h)^2 in the rotation about the near-line.
 * One point far from the other two (issue 7: fuzz inputs with a point 1e16 and 2e80 away returned
 * poses off their bearings by 1e-2 and 0.98 rad): the correspondences are relabelled so the far
 * point is point 3 (the pencil above is nearly singular when s23 is the short edge); the
 * refinement replaces equation 13 by 13 - 23, whose O(l_3^2) terms cancel analytically
 * (s13 - s23 = -e12 . (e13 + e23) from the world edges), since in doubles the long residuals carry
 * O(eps l_3^2) rounding that swamps the near depths (O(eps l_3 / l_1) relative); and beyond a
 * distance ratio of 1e4 the conic route is replaced by the limit of that difference equation,
 * (P_1 - P_2) . f_3 = (X_1 - X_2) . u (u the world direction to the far point), with the 12
 * distance (a quadratic, at most 2 solutions in front, all of them near this limit), refined by
 * Gauss-Newton. 3000 scenes with a point at 1e3..1e18: all ground truths found (test_far_vertex).
 * Deterministic, no heap, no state, one level of recursion (the relabelling). Every returned pose
 * has all depths > 0, reproduces the three distances to 1e-10 relative, and passes a final
 * validation (|R^T R - I| <= 1e-9, every point on its bearing and in front, see below); candidates
 * that fail are dropped, so the count can be 0 with no error status. The validation is proved
 * rather than evaluated where the depths reproduce the distances to rounding and the triangle is
 * well conditioned relative to the depths (an error bound with a measured margin of ~100, ~98 %
 * of the poses of the benchmark protocols); elsewhere the frames and the two points other than the
 * anchor are tested directly (finite, nonzero R X + t required: coordinates near DBL_MAX can
 * overflow it). Instructions per call (callgrind, tools/bench/callgrind_minimal.sh): 1,453 on the
 * cube protocol, 1,762 perspective (1,440 / 1,749 before both routes shared pencil_members;
 * session 3: 1,473 / 1,867; session 2: 1,969 / 2,521; PoseLib's Ding P3P: 1,525);
 * tools/bench/results/octic_p3p.md, "P3P, session 3" and "3b".
 */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cpose/gp3p.h>

#include "gp3p_internal.h"

/* A vertex far from the other two (shortest edge q much shorter than the others): edges a < b join
 * it (v) to the near vertices i (edge a) and j (edge b); ds = s_a - s_b computed from the world
 * edges, scale a bound on |ds| (|e_q| (|e_a| + |e_b|)). */
typedef struct {
    int v, i, j, a, b;
    double ds, scale;
} far_vertex;

/* Gauss-Newton on the three distance equations, written as
 *   (l_i - l_j)^2 + 2 d_ij l_i l_j = s_ij,   d_ij = 1 - c_ij = |f_i - f_j|^2 / 2,
 * which has no cancellation for narrow fields of view (c_ij -> 1, where l_i^2 + l_j^2 - 2 c l_i l_j
 * loses log10(1 / d) digits). Returns 2 if the relative residual reached 4e-16, 1 if it is <= 1e-10,
 * 0 otherwise. */
static int refine_depths(double l[3], const double d[3], const double s[3])
{
    /* d = (d12, d13, d23), s = (s12, s13, s23); locals, so nothing is reloaded through the pointers */
    const double d0 = d[0], d1 = d[1], d2 = d[2], s0 = s[0], s1 = s[1], s2 = s[2];
    const double t0 = 3e-16 * s0, t1 = 3e-16 * s1, t2 = 3e-16 * s2;
    double l0 = l[0], l1 = l[1], l2 = l[2], r0, r1, r2;
    int conv = 0;
    for (int it = 0;; ++it) {
        const double u01 = l0 - l1, u02 = l0 - l2, u12 = l1 - l2;
        r0 = u01 * u01 + 2.0 * d0 * l0 * l1 - s0;
        r1 = u02 * u02 + 2.0 * d1 * l0 * l2 - s1;
        r2 = u12 * u12 + 2.0 * d2 * l1 * l2 - s2;
        /* until the residual is at rounding (the algebraic depths often are already; else one step
         * normally suffices): 2e-16 relative, or 4e-16 after two steps (the evaluation's own rounding
         * can exceed 2e-16; 2e-16 rather than 4e-16 costs ~1 % more steps and lowers the median
         * rotation error from 3.46e-16 to 3.36e-16 on the test_p3p instances) */
        if (fabs(r0) <= t0 && fabs(r1) <= t1 && fabs(r2) <= t2) {
            conv = 2;
            break;
        }
        if (it >= 2 && fabs(r0) <= 4e-16 * s0 && fabs(r1) <= 4e-16 * s1 && fabs(r2) <= 4e-16 * s2) {
            conv = 2;
            break;
        }
        if (it == 5)
            break;
        /* J / 2 = [[a, b, 0], [cc, 0, e], [0, f, g]], l_i - c l_j = (l_i - l_j) + d l_j */
        const double a = u01 + d0 * l1, b = -u01 + d0 * l0;
        const double cc = u02 + d1 * l2, e = -u02 + d1 * l0;
        const double f = u12 + d2 * l2, g = -u12 + d2 * l1;
        const double det = -(a * e * f + b * cc * g);
        if (!(fabs(det) > 0.0))
            break;
        const double k = 0.5 / det;
        /* J^-1 r by cofactors */
        const double x0 = (-e * f * r0 - b * g * r1 + b * e * r2) * k;
        const double x1 = (-cc * g * r0 + a * g * r1 - a * e * r2) * k;
        const double x2 = (cc * f * r0 - a * f * r1 - b * cc * r2) * k;
        l0 -= x0, l1 -= x1, l2 -= x2;
    }
    l[0] = l0, l[1] = l1, l[2] = l2;
    if (!conv)
        conv = fabs(r0) <= 1e-10 * s0 && fabs(r1) <= 1e-10 * s1 && fabs(r2) <= 1e-10 * s2;
    return conv;
}

/* The same with a far vertex (fv): equation a replaced by the difference of the two long ones. */
static int refine_depths_far(double l[3], const double d[3], const double s[3], const far_vertex *fv)
{
    /* d = (d12, d13, d23), s = (s12, s13, s23) */
    double r0, r1, r2, q0 = 0.0, q1 = 0.0, tol[3] = {s[0], s[1], s[2]};
    if (fv)
        tol[fv->a] = fv->scale;
    for (int it = 0;; ++it) {
        const double u01 = l[0] - l[1], u02 = l[0] - l[2], u12 = l[1] - l[2];
        r0 = u01 * u01 + 2.0 * d[0] * l[0] * l[1] - s[0];
        r1 = u02 * u02 + 2.0 * d[1] * l[0] * l[2] - s[1];
        r2 = u12 * u12 + 2.0 * d[2] * l[1] * l[2] - s[2];
        double rd = 0.0;
        if (fv) {
            /* far vertex v (edges a, b to the near vertices i, j): r_a - r_b without the cancellation
             * of the O(l_v^2) terms, (l_i - l_j)(l_i + l_j - 2 l_v) + 2 l_v (d_a l_i - d_b l_j) - (s_a - s_b)
             * with s_a - s_b from the world edges. Equation a is replaced by it (row a of J by row a -
             * row b, formed analytically), so the rounding of the long residuals only moves l_v (else
             * it is O(eps l_v / l_i) relative on the near depths). */
            const double li = l[fv->i], lj = l[fv->j], lv = l[fv->v];
            rd = (li - lj) * (li + lj - 2.0 * lv) + 2.0 * lv * (d[fv->a] * li - d[fv->b] * lj) - fv->ds;
        }
        /* the test residuals: rd in place of r_a (rd has its own scale, tol[a]) */
        q0 = fv && fv->a == 0 ? rd : r0, q1 = fv && fv->a == 1 ? rd : r1;
        /* until the residual is at rounding (normally after one step from the algebraic depths) */
        if (fabs(q0) <= 4e-16 * tol[0] && fabs(q1) <= 4e-16 * tol[1] && fabs(r2) <= 4e-16 * tol[2])
            return 2;
        if (it == (fv ? 40 : 5)) /* far point: the algebraic depths of the near points are rough */
            break;
        /* J / 2 = [[a, b, 0], [cc, 0, e], [0, f, g]], l_i - c l_j = (l_i - l_j) + d l_j */
        const double a = u01 + d[0] * l[1], b = -u01 + d[0] * l[0];
        const double cc = u02 + d[1] * l[2], e = -u02 + d[1] * l[0];
        const double f = u12 + d[2] * l[2], g = -u12 + d[2] * l[1];
        if (fv) {
            /* general 3x3 solve with row a = d(rd)/dl / 2, right-hand side rd in place of r_a */
            double M[3][3] = {{a, b, 0.0}, {cc, 0.0, e}, {0.0, f, g}}, rr[3] = {r0, r1, r2};
            const double li = l[fv->i], lj = l[fv->j], lv = l[fv->v];
            M[fv->a][fv->i] = li - lv + d[fv->a] * lv;
            M[fv->a][fv->j] = -(lj - lv + d[fv->b] * lv);
            M[fv->a][fv->v] = -(li - lj) + d[fv->a] * li - d[fv->b] * lj;
            rr[fv->a] = rd;
            const double m0 = M[1][1] * M[2][2] - M[1][2] * M[2][1], m1 = M[1][2] * M[2][0] - M[1][0] * M[2][2],
                         m2 = M[1][0] * M[2][1] - M[1][1] * M[2][0];
            const double dm = M[0][0] * m0 + M[0][1] * m1 + M[0][2] * m2;
            if (!(fabs(dm) > 0.0))
                break;
            const double km = 0.5 / dm;
            const double x0 = (m0 * rr[0] + (M[0][2] * M[2][1] - M[0][1] * M[2][2]) * rr[1] +
                               (M[0][1] * M[1][2] - M[0][2] * M[1][1]) * rr[2]) * km;
            const double x1 = (m1 * rr[0] + (M[0][0] * M[2][2] - M[0][2] * M[2][0]) * rr[1] +
                               (M[0][2] * M[1][0] - M[0][0] * M[1][2]) * rr[2]) * km;
            const double x2 = (m2 * rr[0] + (M[0][1] * M[2][0] - M[0][0] * M[2][1]) * rr[1] +
                               (M[0][0] * M[1][1] - M[0][1] * M[1][0]) * rr[2]) * km;
            l[0] -= x0, l[1] -= x1, l[2] -= x2;
            continue;
        }
        const double det = -(a * e * f + b * cc * g);
        if (!(fabs(det) > 0.0))
            break;
        const double k = 0.5 / det;
        /* J^-1 r by cofactors */
        const double d0 = (-e * f * r0 - b * g * r1 + b * e * r2) * k;
        const double d1 = (-cc * g * r0 + a * g * r1 - a * e * r2) * k;
        const double d2 = (cc * f * r0 - a * f * r1 - b * cc * r2) * k;
        l[0] -= d0, l[1] -= d1, l[2] -= d2;
    }
    return fabs(q0) <= 1e-10 * tol[0] && fabs(q1) <= 1e-10 * tol[1] && fabs(r2) <= 1e-10 * tol[2];
}

#define MAXD(x, y) ((x) > (y) ? (x) : (y))
#define MIND(x, y) ((x) < (y) ? (x) : (y))

static int all_finite(const double *v, int n)
{
    for (int i = 0; i < n; ++i)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

/* Cube root by bit-level initial guess (exponent / 3) and Halley steps: a few multiplies instead of
 * a libm call. */
static double fast_cbrt(double v)
{
    if (v == 0.0)
        return 0.0;
    const double a = fabs(v);
    uint64_t bits;
    memcpy(&bits, &a, sizeof bits);
    bits = bits / 3u + 0x2a9f7893782da1ceULL;
    double y;
    memcpy(&y, &bits, sizeof y);
    const double a2 = a + a;
    for (int i = 0; i < 2; ++i) { /* Halley, cubic convergence: 5 % -> 1e-4 -> 1e-12; the caller's Newton step finishes */
        const double y3 = y * y * y;
        y = y * ((y3 + a2) / (y3 + y3 + a)); /* (ratio first: no underflow for tiny v) */
    }
    return copysign(y, v);
}

/* Point x on the unit bearing f under (R, t), in front: |(R x + t) x f|^2 <= 1e-18 |R x + t|^2 +
 * (64 eps scale)^2, scale = |x|_max + |t|_max (the rounding of R x + t itself). Evaluated on
 * (R x + t) / |R x + t|_max, and false unless R x + t is finite and nonzero: with coordinates near
 * DBL_MAX the sum can overflow, and inf <= inf must not pass (fuzz: points at -DBL_MAX). */
static inline int on_bearing(const double R[9], const double t[3], const double x[3], const double f[3], double scale)
{
    const double p0 = R[0] * x[0] + R[1] * x[1] + R[2] * x[2] + t[0];
    const double p1 = R[3] * x[0] + R[4] * x[1] + R[5] * x[2] + t[1];
    const double p2 = R[6] * x[0] + R[7] * x[1] + R[8] * x[2] + t[2];
    const double m = MAXD(fabs(p0), MAXD(fabs(p1), fabs(p2)));
    if (!(m > 0.0 && m < INFINITY))
        return 0;
    const double q0 = p0 / m, q1 = p1 / m, q2 = p2 / m;
    const double cx = q1 * f[2] - q2 * f[1], cy = q2 * f[0] - q0 * f[2], cz = q0 * f[1] - q1 * f[0];
    const double rt = 64.0 * DBL_EPSILON * (scale / m);
    return q0 * f[0] + q1 * f[1] + q2 * f[2] > 0.0 &&
           cx * cx + cy * cy + cz * cz <= 1e-18 * (q0 * q0 + q1 * q1 + q2 * q2) + rt * rt;
}

/* The form of the symmetric E (11 12 13 22 23 33) on the plane spanned by g1 = e_pi + a1 e_mm,
 * g2 = e_pj + a2 e_mm: qa x^2 + 2 qb x y + qc y^2. */
static inline void restrict_form(const double E[6], int pi, int pj, int mm, double a1, double a2, double *qa, double *qb,
                          double *qc)
{
    static const int sidx[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
    const double Epp = E[sidx[pi][pi]], Epq = E[sidx[pi][pj]], Eqq = E[sidx[pj][pj]];
    const double Epm = E[sidx[pi][mm]], Eqm = E[sidx[pj][mm]], Emm = E[sidx[mm][mm]];
    *qa = Epp + a1 * (2.0 * Epm + a1 * Emm);
    *qb = Epq + a1 * Eqm + a2 * Epm + a1 * a2 * Emm;
    *qc = Eqq + a2 * (2.0 * Eqm + a2 * Emm);
}

static inline double frob2(const double T[6])
{
    return T[0] * T[0] + T[3] * T[3] + T[5] * T[5] + 2.0 * (T[1] * T[1] + T[2] * T[2] + T[4] * T[4]);
}

/* Real roots of x^3 + a x^2 + b x + c (1 or 3), each polished by Newton. */
static inline int cubic_roots(double a, double b, double c, double x[3])
{
    const double a3 = a / 3.0;
    const double p = b - a * a3, q = (2.0 * a3 * a3 - b) * a3 + c; /* t^3 + p t + q, x = t - a/3 */
    const double half_q = 0.5 * q, p3 = p / 3.0;
    const double disc = half_q * half_q + p3 * p3 * p3;
    int n;
    if (disc >= 0.0) {
        /* one real root (Cardano without cancellation) */
        const double u = fast_cbrt(-half_q - copysign(sqrt(disc), half_q));
        x[0] = (u != 0.0 ? u - p3 / u : 0.0) - a3;
        n = 1;
    } else {
        /* three real roots: the largest from the trigonometric form, the others by deflation */
        const double r = sqrt(-p3);
        double cphi = -half_q / (r * r * r);
        cphi = cphi > 1.0 ? 1.0 : (cphi < -1.0 ? -1.0 : cphi);
        /* the largest, 2 r cos(acos(cphi) / 3): with u = sqrt((1 + cphi) / 2) = cos(acos(cphi) / 2),
         * cos(acos(cphi) / 3) = h(u) = cos(2/3 acos(u)), smooth on [0, 1]; its cubic Hermite interpolant
         * (h(0) = 1/2, h'(0) = 1/sqrt(3), h(1) = 1, h'(1) = 4/9) is within 8e-4 relative, and two Newton
         * steps on t^3 + p t + q (plus the polish below) take it to rounding: a few flops instead of
         * acos and cos */
        const double u = sqrt(0.5 + 0.5 * cphi);
        double t = 2.0 * r * (0.5 + u * (0.5773502691896258 + u * (-0.099144982823696 + u * 0.0217947136340702)));
        for (int k = 0; k < 2; ++k) {
            const double dt = 3.0 * t * t + p; /* 3 (t^2 - r^2) >= 0 here (t >= r) */
            if (dt > 0.0)
                t -= ((t * t + p) * t + q) / dt;
        }
        x[0] = t - a3;
        n = 1;
    }
    { /* one Newton step: quadratic convergence, 4e-11 -> rounding */
        const double f = ((x[0] + a) * x[0] + b) * x[0] + c;
        const double df = (3.0 * x[0] + 2.0 * a) * x[0] + b;
        if (df != 0.0)
            x[0] -= f / df;
    }
    if (n == 1 && disc < 0.0) {
        /* deflate: x^2 + (a + x0) x + (b + (a + x0) x0) */
        const double B = a + x[0], C = b + B * x[0];
        const double d2 = B * B - 4.0 * C;
        if (d2 >= 0.0) {
            const double qq = -0.5 * (B + copysign(sqrt(d2), B));
            x[1] = qq;
            x[2] = qq != 0.0 ? C / qq : 0.0;
            n = 3;
        }
    }
    return n;
}

/* The pose from the depths: the camera frame B_c on P_i = l_i f_i, built like B_w (rows: unit edge 12,
 * in-plane normal, plane normal from the two edges other than the longest, lg; the normal is
 * normalised by its own norm, the area of a thin triangle being less accurate than its edges),
 * R = B_c^T B_w (a rotation to the accuracy of the two frames), t = sc P_k - R X_k at the anchor k.
 * i1 = 1 / |P_2 - P_1| when the distances are reproduced to rounding (the world edge's), else 0
 * (computed here). b02 receives b0 and b2 (for frame_ok). */
/* The real degenerate members D0 = w1 D1 + w2 D2 of the pencil, (w1, w2) into W: roots of the
 * cubic k0 + k1 g + k2 g^2 + k3 g^3 in g = w2 / w1 when |k3| >= |k0| (monic, |constant| <= 1), else
 * in 1 / g (reversed). When both end coefficients vanish (D1 and D2 already degenerate, e.g.
 * symmetric configurations), D1, D2 and the root of the remaining linear factor are the members.
 * Returns their number, 0 when D1 + g D2 is singular for every g (a degenerate pencil). */
static inline int pencil_members(double k0, double k1, double k2, double k3, double W[3][2])
{
    const double kmax = MAXD(MAXD(fabs(k0), fabs(k1)), MAXD(fabs(k2), fabs(k3)));
    const double tiny = 1e-13 * kmax;
    if (!(kmax > 0.0))
        return 0;
    if (fabs(k0) <= tiny && fabs(k3) <= tiny) {
        W[0][0] = 1.0, W[0][1] = 0.0;
        W[1][0] = 0.0, W[1][1] = 1.0;
        if (fabs(k2) >= fabs(k1))
            W[2][0] = 1.0, W[2][1] = -k1 / k2;
        else
            W[2][0] = -k2 / k1, W[2][1] = 1.0;
        return 3;
    }
    const int rev = fabs(k3) < fabs(k0);
    double g[3];
    const int nr = !rev ? cubic_roots(k2 / k3, k1 / k3, k0 / k3, g) : cubic_roots(k1 / k0, k2 / k0, k3 / k0, g);
    for (int r = 0; r < nr; ++r)
        W[r][0] = rev ? g[r] : 1.0, W[r][1] = rev ? 1.0 : g[r];
    return nr;
}

static void frame_pose(const double lam[3], double f[3][3], double bw[3][3], int lg, double i1, double sc,
                       const double Xk[3], int ka, double R[9], double t[3], double b02[6])
{
    const double p0x = lam[0] * f[0][0], p0y = lam[0] * f[0][1], p0z = lam[0] * f[0][2];
    const double p1x = lam[1] * f[1][0], p1y = lam[1] * f[1][1], p1z = lam[1] * f[1][2];
    const double p2x = lam[2] * f[2][0], p2y = lam[2] * f[2][1], p2z = lam[2] * f[2][2];
    const double c12x = p1x - p0x, c12y = p1y - p0y, c12z = p1z - p0z;
    double ax = c12x, ay = c12y, az = c12z, bx = p2x - p0x, by = p2y - p0y, bz = p2z - p0z; /* lg == 2: c12 x c13 */
    if (lg != 2) { /* c23 as the second edge; lg == 0: c13 x c23 */
        if (lg == 0)
            ax = bx, ay = by, az = bz;
        bx = p2x - p1x, by = p2y - p1y, bz = p2z - p1z;
    }
    const double ncx = ay * bz - az * by, ncy = az * bx - ax * bz, ncz = ax * by - ay * bx;
    if (!(i1 > 0.0))
        i1 = 1.0 / sqrt(c12x * c12x + c12y * c12y + c12z * c12z);
    const double i3 = 1.0 / sqrt(ncx * ncx + ncy * ncy + ncz * ncz);
    const double b0x = c12x * i1, b0y = c12y * i1, b0z = c12z * i1;
    const double b2x = ncx * i3, b2y = ncy * i3, b2z = ncz * i3;
    const double b1x = b2y * b0z - b2z * b0y, b1y = b2z * b0x - b2x * b0z, b1z = b2x * b0y - b2y * b0x;
    /* R = B_c^T B_w and t in locals, then stored: R and t may alias nothing that is read here */
    double Rl[9];
    for (int q = 0; q < 3; ++q) {
        const double w0 = bw[0][q], w1 = bw[1][q], w2 = bw[2][q];
        Rl[q] = b0x * w0 + b1x * w1 + b2x * w2;
        Rl[3 + q] = b0y * w0 + b1y * w1 + b2y * w2;
        Rl[6 + q] = b0z * w0 + b1z * w1 + b2z * w2;
    }
    const double lk = sc * lam[ka], xk0 = Xk[0], xk1 = Xk[1], xk2 = Xk[2];
    const double *fk = f[ka];
    const double t0 = lk * fk[0] - (Rl[0] * xk0 + Rl[1] * xk1 + Rl[2] * xk2);
    const double t1 = lk * fk[1] - (Rl[3] * xk0 + Rl[4] * xk1 + Rl[5] * xk2);
    const double t2 = lk * fk[2] - (Rl[6] * xk0 + Rl[7] * xk1 + Rl[8] * xk2);
    memcpy(R, Rl, sizeof Rl);
    t[0] = t0, t[1] = t1, t[2] = t2;
    b02[0] = b0x, b02[1] = b0y, b02[2] = b0z, b02[3] = b2x, b02[4] = b2y, b02[5] = b2z;
}

/* |b0|^2 = |b2|^2 = 1 and b0 . b2 = 0 to 1e-10 (b1 = b2 x b0): the camera frame is orthonormal. */
static int frame_ok(const double b[6])
{
    const double n0 = b[0] * b[0] + b[1] * b[1] + b[2] * b[2], n2 = b[3] * b[3] + b[4] * b[4] + b[5] * b[5];
    const double o02 = b[0] * b[3] + b[1] * b[4] + b[2] * b[5];
    return fabs(n0 - 1.0) <= 1e-10 && fabs(n2 - 1.0) <= 1e-10 && fabs(o02) <= 1e-10;
}

/* The evaluated validation of a candidate pose that the a-priori bound did not settle: the camera
 * frame (rows 0 and 2 in b02) orthonormal and points Xa, Xb on their bearings fa, fb (the third, the
 * anchor, is on its bearing by construction); the callers test the world frame (once per call) and
 * drop a t that overflowed first. (Off the hot path; shared by the three candidate loops at a cost
 * of 2-4 instructions per call in their register allocation.) */
static int pose_tested(const double R[9], const double t[3], const double *Xa, const double *fa, const double *Xb,
                       const double *fb, const double b02[6])
{
    const double tn = MAXD(fabs(t[0]), MAXD(fabs(t[1]), fabs(t[2])));
    const double xa = MAXD(fabs(Xa[0]), MAXD(fabs(Xa[1]), fabs(Xa[2])));
    const double xb = MAXD(fabs(Xb[0]), MAXD(fabs(Xb[1]), fabs(Xb[2])));
    return frame_ok(b02) && on_bearing(R, t, Xa, fa, xa + tn) && on_bearing(R, t, Xb, fb, xb + tn);
}

static int p3p_core(const double points_world[9], const double bearings[9], cpose_pose poses[4], int relabel)
{
    const double *X = points_world;

    /* unit bearings; zero bearings are degenerate */
    double f[3][3];
    for (int i = 0; i < 3; ++i) {
        const double b0 = bearings[3 * i], b1 = bearings[3 * i + 1], b2 = bearings[3 * i + 2];
        const double n2 = b0 * b0 + b1 * b1 + b2 * b2;
        if (n2 > 1e-280 && n2 < 1e280) {
            const double inv = 1.0 / sqrt(n2);
            f[i][0] = b0 * inv, f[i][1] = b1 * inv, f[i][2] = b2 * inv;
            continue;
        }
        /* NaN/Inf land here (so no separate pass over the inputs); finite but huge or tiny
         * bearings are rescaled first */
        if (!all_finite(bearings + 3 * i, 3))
            return CPOSE_ERR_NONFINITE;
        double m = MAXD(fabs(b0), MAXD(fabs(b1), fabs(b2)));
        if (!(m > 0.0))
            return CPOSE_ERR_DEGENERATE;
        m = 1.0 / m;
        const double inv = m / sqrt((b0 * m) * (b0 * m) + (b1 * m) * (b1 * m) + (b2 * m) * (b2 * m));
        f[i][0] = b0 * inv, f[i][1] = b1 * inv, f[i][2] = b2 * inv;
    }
    /* d_ij = 1 - c_ij = |f_i - f_j|^2 / 2 (exact for unit vectors, no cancellation for narrow fields
     * of view); c_ij = 1 - d_ij; w = 1 - c^2 = |f_i x f_j|^2; index order 12, 13, 23 */
    double dd[3], c[3], w[3];
    {
        const double x0 = f[0][0] - f[1][0], y0 = f[0][1] - f[1][1], z0 = f[0][2] - f[1][2];
        const double x1 = f[0][0] - f[2][0], y1 = f[0][1] - f[2][1], z1 = f[0][2] - f[2][2];
        const double x2 = f[1][0] - f[2][0], y2 = f[1][1] - f[2][1], z2 = f[1][2] - f[2][2];
        dd[0] = 0.5 * (x0 * x0 + y0 * y0 + z0 * z0);
        dd[1] = 0.5 * (x1 * x1 + y1 * y1 + z1 * z1);
        dd[2] = 0.5 * (x2 * x2 + y2 * y2 + z2 * z2);
        for (int q = 0; q < 3; ++q)
            c[q] = 1.0 - dd[q], w[q] = dd[q] * (2.0 - dd[q]);
    }
    /* below 1e-20 the rays are parallel (or opposite) to rounding */
    if (w[0] <= 1e-20 || w[1] <= 1e-20 || w[2] <= 1e-20)
        return CPOSE_ERR_DEGENERATE;

    /* World edges. In the common range (every squared edge in [1e-12, 1e12]) they are used as they
     * are; otherwise (and for NaN/Inf, which fail the range test) in units of a power of two near
     * their largest component (exact; no overflow/underflow for any finite scene: the conic's
     * quantities grow like s^6). */
    double e12[3], e13[3], e23[3], s[3], sc = 1.0;
    for (int k = 0; k < 3; ++k) {
        e12[k] = X[3 + k] - X[k], e13[k] = X[6 + k] - X[k];
        e23[k] = e13[k] - e12[k]; /* exact when points 2 and 3 are near (Sterbenz) */
    }
    s[0] = e12[0] * e12[0] + e12[1] * e12[1] + e12[2] * e12[2];
    s[1] = e13[0] * e13[0] + e13[1] * e13[1] + e13[2] * e13[2];
    s[2] = e23[0] * e23[0] + e23[1] * e23[1] + e23[2] * e23[2];
    if (!(s[0] + s[1] + s[2] <= 1e12 && MIND(s[0], MIND(s[1], s[2])) >= 1e-12)) {
        double m = 0.0;
        for (int k = 0; k < 3; ++k) {
            m = MAXD(m, fabs(e12[k]));
            m = MAXD(m, fabs(e13[k]));
        }
        if (!(m > 0.0 && m < INFINITY) || !all_finite(X, 9)) /* NaN/Inf inputs, coincident points */
            return !all_finite(X, 9) || m > 0.0 ? CPOSE_ERR_NONFINITE : CPOSE_ERR_DEGENERATE;
        int ex;
        (void)frexp(m, &ex); /* m = f 2^ex, f in [0.5, 1): the edges become <= 1 in magnitude */
        if (ex < -960)
            /* Every edge below 2^-961 ~ 1e-289: the points coincide to the precision of doubles (a pose
             * of such a scene has t, R X + t near the subnormal range, where rounding is absolute and
             * the validation tolerance cannot be met; fuzz finding, world points ~1e-321). */
            return CPOSE_ERR_DEGENERATE;
        ex = ex > 1023 ? 1023 : ex; /* (2^1024 overflows: then <= 2) */
        sc = ldexp(1.0, ex);
        for (int k = 0; k < 3; ++k) {
            e12[k] = ldexp(e12[k], -ex), e13[k] = ldexp(e13[k], -ex);
            e23[k] = e13[k] - e12[k];
        }
        s[0] = e12[0] * e12[0] + e12[1] * e12[1] + e12[2] * e12[2];
        s[1] = e13[0] * e13[0] + e13[1] * e13[1] + e13[2] * e13[2];
        s[2] = e23[0] * e23[0] + e23[1] * e23[1] + e23[2] * e23[2];
    }

    /* the longest (lg) and shortest (sh) edges (index order 12, 13, 23) */
    const int lg = s[0] >= s[1] ? (s[0] >= s[2] ? 0 : 2) : (s[1] >= s[2] ? 1 : 2);
    const int sh = s[0] < s[1] ? (s[0] < s[2] ? 0 : 2) : (s[1] < s[2] ? 1 : 2);
    if (relabel && sh != 0 && s[sh] < 1e-4 * s[lg]) {
        /* One point far from the other two (edge sh much shorter than the longest). The pencil
         * D1 = s23 M12 - s12 M23, D2 = s23 M13 - s13 M23 is nearly singular (D1 ~ D2 ~ M23) when s23
         * is the short edge, and the far point is handled as point 3 below (the depth refinement's
         * difference equation, the far-point start): the correspondences are relabelled so that the
         * short edge is 12 (edge 13: order (0, 2, 1); edge 23: (1, 2, 0), which also avoids e23 =
         * e13 - e12 carrying the rounding of two long edges). The solution set does not depend on
         * the order. */
        static const int perm[3][3] = {{0, 1, 2}, {0, 2, 1}, {1, 2, 0}};
        double Xp[9], Bp[9];
        for (int i = 0; i < 3; ++i)
            for (int k = 0; k < 3; ++k)
                Xp[3 * i + k] = X[3 * perm[sh][i] + k], Bp[3 * i + k] = bearings[3 * perm[sh][i] + k];
        return p3p_core(Xp, Bp, poses, 0);
    }
    /* plane normal e12 x e13 = e12 x e23 = e13 x e23, from the two edges other than the longest: with
     * a far vertex the two long edges are nearly parallel and their cross product would cancel */
    const double *ea = lg == 0 ? e13 : e12, *eb = lg == 2 ? e13 : e23;
    const double nw[3] = {ea[1] * eb[2] - ea[2] * eb[1], ea[2] * eb[0] - ea[0] * eb[2], ea[0] * eb[1] - ea[1] * eb[0]};
    const double area2 = nw[0] * nw[0] + nw[1] * nw[1] + nw[2] * nw[2];
    /* coincident points give s = 0; collinear ones a cross product that is zero to rounding */
    if (!(s[0] > 0.0) || !(s[1] > 0.0) || !(s[2] > 0.0) || !(area2 > 1e-20 * s[0] * s[1] * s[2] / s[lg]))
        return all_finite(X, 9) ? CPOSE_ERR_DEGENERATE : CPOSE_ERR_NONFINITE;
    /* a vertex far from the other two (s_short < 1e-4 s_long): the depth refinement uses the difference
     * of its two long equations, s_a - s_b = (e_a - e_b) . (e_a + e_b) with e_a - e_b = +-e_short */
    far_vertex fvx, *fv = NULL;
    double kfar = 0.0;
    if (s[sh] < 1e-4 * s[lg]) {
        static const int opp[3] = {2, 1, 0};         /* vertex opposite edge q */
        static const int ends[3][2] = {{0, 1}, {0, 2}, {1, 2}}; /* vertices of edge q */
        static const int other[3][2] = {{1, 2}, {0, 2}, {0, 1}};
        fvx.v = opp[sh], fvx.a = other[sh][0], fvx.b = other[sh][1];
        /* the near vertex of edge a / b: the end that is not v */
        fvx.i = ends[fvx.a][0] == fvx.v ? ends[fvx.a][1] : ends[fvx.a][0];
        fvx.j = ends[fvx.b][0] == fvx.v ? ends[fvx.b][1] : ends[fvx.b][0];
        /* edges as vectors from their first to their second vertex; both a and b contain v, and the
         * difference of the far-vertex edges, oriented from v, is X_i - X_j */
        const double *E[3] = {e12, e13, e23};
        const double sa = fvx.v == ends[fvx.a][0] ? 1.0 : -1.0, sb = fvx.v == ends[fvx.b][0] ? 1.0 : -1.0;
        double ds = 0.0, nd = 0.0, ns = 0.0;
        for (int k = 0; k < 3; ++k) {
            /* u = X_i - X_v, w = X_j - X_v (scaled): s_a - s_b = (u - w) . (u + w), u - w = X_i - X_j */
            const double u = sa * E[fvx.a][k], wv = sb * E[fvx.b][k];
            const double dq = (fvx.i < fvx.j ? -1.0 : 1.0) * E[sh][k]; /* X_i - X_j */
            ds += dq * (u + wv);
            nd += dq * dq, ns += (u + wv) * (u + wv);
        }
        fvx.ds = ds;
        fvx.scale = sqrt(nd * ns);
        fv = &fvx;
        kfar = -ds / sqrt(ns);
    }

    /* World frame B_w (rows: unit first edge, in-plane normal, plane normal) and the validation
     * constants. The normal route builds both frames on the vertex o opposite the longest edge: first
     * edge X_a - X_o, normal (X_a - X_o) x (X_b - X_o) (the two edges other than the longest, see
     * above), t anchored at o (the camera point P_o is formed for the frame anyway). The far-vertex
     * route keeps edge 12 and anchors t at the point of smallest |X_k| (a far point's rounding, O(eps
     * |X_far|), would otherwise reach the near ones). */
    static const int opp_v[3] = {2, 1, 0}; /* vertex opposite edge 12, 13, 23 */
    const int vo = opp_v[lg], va = vo == 0 ? 1 : 0, vb = vo == 2 ? 1 : 2;
    const double area = sqrt(area2), invA = 1.0 / area;
    double bw[3][3], inv12;
    /* B_w orthonormal to 1e-10 (|b0|^2, |b2|^2, b0 . b2): tested only where the cheap validation does
     * not prove it (kappa < 126 there: b0 . b2 is rounding times kappa) */
    int wok = -1;
    double xn[3] = {0.0, 0.0, 0.0};
    int ka = vo, ko[2] = {va, vb};
    /* Constants of the cheap validation (see the candidates loop): the residual of a point under a pose
     * built from depths that reproduce the three distances to rounding is below 100 eps (sc (L + l_max)
     * kappa^2 + |X|_max + |t|_max), L the longest edge and kappa = L^2 / (2 area) >= 1 (the frame
     * coordinates of the third vertex follow from the edges with a gain <= kappa^2, the frames from
     * the edges with a gain <= kappa; the second term is the rounding of R X + t). Measured over
     * random, thin, narrow, near-camera, offset, near-far and tiny-scale scenes the largest residual
     * was 1.1 eps (sc (L + l_max) kappa + |X|_max + |t|_max), so the bound holds with a margin of ~90;
     * 0.35e-9 of the smallest depth is what the contract needs (val_shape, val_round in units of sc;
     * never proved for the far-vertex route, which is always tested directly). Here
     * val_c = val_shape L + val_round |X|_max, with |X|_max <= |X_o|_max + sc L (L = |e_lg|, in units
     * of sc: every |X_i - X_o| component is at most an edge length). */
    double val_shape = INFINITY, val_round = INFINITY, val_c = INFINITY;
    if (!fv) {
        /* first edge: the longest, X_b - X_a = e_lg (its direction is the best resolved); the normal
         * (X_a - X_o) x (X_b - X_o) is nw, negated for o = 1 (X_a - X_o = -e12, X_b - X_o = e23) */
        const double *wl = lg == 0 ? e12 : (lg == 1 ? e13 : e23);
        const double sgn = vo == 1 ? -invA : invA;
        inv12 = 1.0 / sqrt(s[lg]); /* 1 / |X_b - X_a| */
        for (int m = 0; m < 3; ++m)
            bw[0][m] = wl[m] * inv12, bw[2][m] = nw[m] * sgn;
        const double kap = s[lg] * invA;
        const double xo = MAXD(fabs(X[3 * vo]), MAXD(fabs(X[3 * vo + 1]), fabs(X[3 * vo + 2])));
        val_shape = (100.0 * DBL_EPSILON / 0.35e-9) * kap * kap;
        val_round = (100.0 * DBL_EPSILON / 0.35e-9) / sc;
        val_c = val_shape * sqrt(s[lg]) + val_round * (xo + sc * sqrt(s[lg]));
        if (!(xo + sc * sqrt(s[lg]) <= 1e300))
            /* coordinates near DBL_MAX: R X_i + t may overflow in doubles, so the pose is tested (and
             * dropped if it does), not proved (fuzz: points at -DBL_MAX, the harness's R X + t was NaN) */
            val_c = INFINITY;
    } else {
        inv12 = 1.0 / sqrt(s[0]);
        for (int m = 0; m < 3; ++m)
            bw[0][m] = e12[m] * inv12, bw[2][m] = nw[m] * invA;
        /* |X_i| (max-abs), for the anchor of t and the validation */
        for (int i = 0; i < 3; ++i)
            xn[i] = MAXD(fabs(X[3 * i]), MAXD(fabs(X[3 * i + 1]), fabs(X[3 * i + 2])));
        ka = xn[0] <= xn[1] ? (xn[0] <= xn[2] ? 0 : 2) : (xn[1] <= xn[2] ? 1 : 2);
        ko[0] = ka == 0 ? 1 : 0, ko[1] = ka == 2 ? 1 : 2; /* the other two */
    }
    bw[1][0] = bw[2][1] * bw[0][2] - bw[2][2] * bw[0][1];
    bw[1][1] = bw[2][2] * bw[0][0] - bw[2][0] * bw[0][2];
    bw[1][2] = bw[2][0] * bw[0][1] - bw[2][1] * bw[0][0];
    const double ssum = s[0] + s[1] + s[2];

    double init[4][3];
    int ninit = 0, count = 0;
    double found[4][3];
    if (fv && s[sh] < 1e-8 * s[lg]) {
        /* Far point v (|X_v - X_i| >= 1e4 |X_i - X_j|): the conic pencil is too unbalanced to give
         * usable depths, so the limit of the difference equation starts Gauss-Newton instead:
         * (P_i - P_j) . (P_i + P_j - 2 P_v) = (X_i - X_j) . (X_i + X_j - 2 X_v) tends to
         *   l_i c_a - l_j c_b = k = -ds / |X_i + X_j - 2 X_v|   (error O(|X_i - X_j| / |X_v - X_i|)),
         * which with l_i^2 + l_j^2 - 2 c_q l_i l_j = s_q gives (l_i, l_j) by a quadratic and l_v from
         * edge b. Every solution has near depths O(|X_i - X_j| / sin angle(f_i, f_j)), so all of them
         * are near this limit (at most 2 in front). */
        const double ca = c[fvx.a], cb = c[fvx.b], cq = c[sh];
        const int sw = fabs(cb) > fabs(ca); /* solve for the variable with the larger coefficient */
        const double cx = sw ? cb : ca, cy = sw ? ca : cb;
        /* l_x = al + be l_y (x = i, y = j, or swapped, with the sign of k) */
        const double al = (sw ? -kfar : kfar) / cx, be = cy / cx;
        const double qA = (be - cq) * (be - cq) + w[sh], qB = 2.0 * al * (be - cq), qC = al * al - s[sh];
        const double qD = qB * qB - 4.0 * qA * qC;
        if (qD >= 0.0 && qA > 0.0) {
            const double qq = -0.5 * (qB + copysign(sqrt(qD), qB));
            const double ys[2] = {qq / qA, qq != 0.0 ? qC / qq : 0.0};
            for (int r = 0; r < 2; ++r) {
                const double ly = ys[r], lx = al + be * ly;
                const double li = sw ? ly : lx, lj = sw ? lx : ly;
                const double disc_v = s[fvx.b] - lj * lj * w[fvx.b];
                if (!(li > 0.0 && lj > 0.0 && disc_v > 0.0))
                    continue;
                init[ninit][fvx.i] = li, init[ninit][fvx.j] = lj;
                init[ninit][fvx.v] = cb * lj + sqrt(disc_v);
                ninit++;
            }
        }
        goto candidates;
    }

    /* s23 - s13 = (e23 - e13) . (e23 + e13) = -e12 . (e13 + e23) without cancellation (point 3 far:
     * the relabelling in cpose_p3p puts a far point there), and w13 - w23 likewise from
     * d13 - d23 = f3 . (f2 - f1) */
    double s21 = s[2] - s[1], k3;
    if (fv) { /* only then can s13 ~ s23 cancel (the relabelling puts the far point at 3) */
        s21 = -(e12[0] * (e13[0] + e23[0]) + e12[1] * (e13[1] + e23[1]) + e12[2] * (e13[2] + e23[2]));
        const double d12x = f[2][0] * (f[1][0] - f[0][0]) + f[2][1] * (f[1][1] - f[0][1]) + f[2][2] * (f[1][2] - f[0][2]);
        k3 = s[1] * (s[2] * (d12x * (2.0 - dd[1] - dd[2])) + w[2] * s21); /* s1 (s2 w1 - s1 w2) */
    } else {
        k3 = s[1] * (s[2] * w[1] - s[1] * w[2]);
    }
    /* the two conics (symmetric, stored as 11 12 13 22 23 33) */
    const double D1[6] = {s[2], -s[2] * c[0], 0.0, s[2] - s[0], s[0] * c[2], -s[0]};
    const double D2[6] = {s[2], 0.0, -s[2] * c[1], -s[1], s[1] * c[2], s21};
    /* det(D1 + g D2) = -s23 (k0 + k1 g + k2 g^2 + k3 g^3), expanded and factored by sympy, written
     * with 1 - c^2 = w and 1 - c12 c13 c23 from the d_ij (accurate for narrow fields of view) */
    const double e3 = dd[0] + dd[1] + dd[2] - dd[0] * dd[1] - dd[0] * dd[2] - dd[1] * dd[2] + dd[0] * dd[1] * dd[2];
    const double k0 = s[0] * (s[2] * w[0] - s[0] * w[2]);
    const double k1 = 2.0 * s[0] * s[2] * e3 - w[0] * s[2] * s21 - w[2] * s[0] * (s[0] + 2.0 * s[1]);
    const double k2 = 2.0 * s[1] * s[2] * e3 - w[1] * s[2] * (s[2] - s[0]) - w[2] * s[1] * (s[1] + 2.0 * s[0]);

    /* the real degenerate members D0 = w1 D1 + w2 D2 */
    double W[3][2];
    const int ng = pencil_members(k0, k1, k2, k3, W);
    if (ng == 0)
        return 0; /* D1 + g D2 singular for every g: the pencil is degenerate */
    /* the best-conditioned indefinite member: largest -s1 s2 / |D0|_F^2 */
    double D[6] = {0}, best_q = 0.0, best_w1 = 1.0, best_w2 = 0.0;
    if (ng == 1) {
        /* no choice: whether the member is indefinite is decided by the sign of disc below (the
         * determinant of its restriction to a complement of n has the sign of s1 s2) */
        best_q = 1.0, best_w1 = W[0][0], best_w2 = W[0][1];
        D[0] = best_w1 * D1[0] + best_w2 * D2[0], D[1] = best_w1 * D1[1], D[2] = best_w2 * D2[2];
        D[3] = best_w1 * D1[3] + best_w2 * D2[3], D[4] = best_w1 * D1[4] + best_w2 * D2[4];
        D[5] = best_w1 * D1[5] + best_w2 * D2[5];
    }
    for (int r = 0; r < ng && ng > 1; ++r) {
        const double w1 = W[r][0], w2 = W[r][1];
        const double T[6] = {w1 * D1[0] + w2 * D2[0], w1 * D1[1], w2 * D2[2], w1 * D1[3] + w2 * D2[3],
                             w1 * D1[4] + w2 * D2[4], w1 * D1[5] + w2 * D2[5]};
        /* sum of principal 2x2 minors = s1 s2 (product of the nonzero eigenvalues) */
        const double ms = T[0] * T[3] - T[1] * T[1] + T[0] * T[5] - T[2] * T[2] + T[3] * T[5] - T[4] * T[4];
        /* compared scale-free */
        const double f2 = T[0] * T[0] + T[3] * T[3] + T[5] * T[5] + 2.0 * (T[1] * T[1] + T[2] * T[2] + T[4] * T[4]);
        const double q = -ms / f2;
        if (q > best_q) {
            best_q = q, best_w1 = w1, best_w2 = w2;
            for (int i = 0; i < 6; ++i)
                D[i] = T[i];
        }
    }
    if (!(best_q > 0.0))
        return 0; /* no real line pair: no real solution */

    /* singular point n of D0: adj(D0) = s1 s2 n n^T, its column with the largest |diagonal| */
    const double ad0 = D[3] * D[5] - D[4] * D[4], ad3 = D[0] * D[5] - D[2] * D[2], ad5 = D[0] * D[3] - D[1] * D[1];
    double n[3];
    int kk;
    if (fabs(ad0) >= fabs(ad3) && fabs(ad0) >= fabs(ad5))
        kk = 0, n[0] = ad0, n[1] = D[2] * D[4] - D[1] * D[5], n[2] = D[1] * D[4] - D[2] * D[3];
    else if (fabs(ad3) >= fabs(ad5))
        kk = 1, n[0] = D[2] * D[4] - D[1] * D[5], n[1] = ad3, n[2] = D[1] * D[2] - D[0] * D[4];
    else
        kk = 2, n[0] = D[1] * D[4] - D[2] * D[3], n[1] = D[1] * D[2] - D[0] * D[4], n[2] = ad5;
    /* basis (e_i, e_j, n): the form on (alpha, beta) is D0's (i, j) block; alpha = u . Lambda,
     * beta = v . Lambda with u = e_i - (n_i / n_k) e_k, v = e_j - (n_j / n_k) e_k */
    static const int oth[3][2] = {{1, 2}, {0, 2}, {0, 1}};
    static const int sidx[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
    const int ii = oth[kk][0], jj = oth[kk][1];
    const double A = D[sidx[ii][ii]], B = D[sidx[ii][jj]], C = D[sidx[jj][jj]];
    const double disc = B * B - A * C;
    if (!(disc > 0.0))
        return 0;
    /* the two lines (A u + g v) . Lambda = 0 and (g u + C v) . Lambda = 0, g = B + sign(B) sqrt(disc):
     * A a^2 + 2 B a b + C b^2 = (A a + g b)(g a + C b) / g, no cancellation */
    const double gg = B + copysign(sqrt(disc), B);

    /* conic to intersect the lines with: on the line pair w1 D1 = -w2 D2, so the restricted forms
     * agree up to a factor; the one with the smaller weight |w_i| loses least to cancellation (the
     * other one is the near-degenerate part of D0). */
    const double *E = fabs(best_w1) < fabs(best_w2) ? D1 : D2; /* |D1| ~ |D2| ~ s^2 */

    if (!fv) {
        /* Both lines pass through n; a second point of each, with a zero k-th coordinate, is
         * p = gg e_i - A e_j (line A alpha + gg beta = 0) and p = C e_i - gg e_j (gg alpha + C beta = 0).
         * n and p are far from parallel (n_k is the largest component of n, p_k = 0). On
         * Lambda = x n + y p the conic E is qa x^2 + 2 qb x y + qc y^2 with qa = n^T E n (shared by the
         * two lines), qb = (E n) . p, qc = p^T E p: a few products for both lines together. */
        const double En[3] = {E[0] * n[0] + E[1] * n[1] + E[2] * n[2], E[1] * n[0] + E[3] * n[1] + E[4] * n[2],
                              E[2] * n[0] + E[4] * n[1] + E[5] * n[2]};
        const double qa = n[0] * En[0] + n[1] * En[1] + n[2] * En[2];
        const double Eii = E[sidx[ii][ii]], Eij = E[sidx[ii][jj]], Ejj = E[sidx[jj][jj]], Eni = En[ii], Enj = En[jj];
        const double n0 = n[0], n1 = n[1], n2 = n[2];
        const double pp[2][2] = {{gg, -A}, {C, -gg}};
        for (int li = 0; li < 2; ++li) {
            const double pi_ = pp[li][0], pj_ = pp[li][1];
            double pv[3];
            pv[kk] = 0.0, pv[ii] = pi_, pv[jj] = pj_;
            const double pv0 = pv[0], pv1 = pv[1], pv2 = pv[2];
            const double qb = pi_ * Eni + pj_ * Enj;
            const double qc = pi_ * (pi_ * Eii + 2.0 * pj_ * Eij) + pj_ * pj_ * Ejj;
            double qd = qb * qb - qa * qc;
            if (qd < 0.0) {
                /* complex points, unless tangent to rounding (the double point starts Gauss-Newton) */
                if (qd < -1e-6 * (qb * qb + fabs(qa * qc)))
                    continue;
                qd = 0.0;
            }
            const double qg = qb + copysign(sqrt(qd), qb);
            /* (qa x + qg y)(qg x + qc y) = qg * form: roots (x, y) = (qg, -qa) and (qc, -qg) */
            const double xy[2][2] = {{qg, -qa}, {qc, -qg}};
            for (int sI = 0; sI < 2; ++sI) {
                const double x = xy[sI][0], y = xy[sI][1];
                /* Lambda = x n + y p (p_k = 0: one product is zero, none is indexed) */
                const double L0 = x * n0 + y * pv0, L1 = x * n1 + y * pv1, L2 = x * n2 + y * pv2;
                /* the +- pair: only the sign that puts all three points in front can be kept */
                if (!(L0 * L1 > 0.0 && L0 * L2 > 0.0))
                    continue;
                /* scale from the distances: sum_ij L^T M_ij L = (s12 + s13 + s23) / kappa^2, the forms
                 * written with d_ij (no cancellation for narrow fields of view) */
                const double u01 = L0 - L1, u02 = L0 - L2, u12 = L1 - L2;
                const double mq = u01 * u01 + u02 * u02 + u12 * u12 + 2.0 * (dd[0] * L0 * L1 + dd[1] * L0 * L2 + dd[2] * L1 * L2);
                if (!(mq > 0.0))
                    continue;
                const double kap = copysign(sqrt(ssum / mq), L0);
                init[ninit][0] = kap * L0, init[ninit][1] = kap * L1, init[ninit][2] = kap * L2;
                ninit++;
            }
        }
        goto candidates;
    }

    const double ui = -n[ii] / n[kk], vj = -n[jj] / n[kk];
    double lines[2][3];
    lines[0][ii] = A, lines[0][jj] = gg, lines[0][kk] = A * ui + gg * vj;
    lines[1][ii] = gg, lines[1][jj] = C, lines[1][kk] = gg * ui + C * vj;
    for (int li = 0; li < 2; ++li) {
        const double *l = lines[li];
        /* the plane l . Lambda = 0 by the two coordinates other than its largest, mm:
         * g1 = e_pi + a1 e_mm, g2 = e_pj + a2 e_mm */
        int mm = 0;
        if (fabs(l[1]) > fabs(l[0]))
            mm = 1;
        if (fabs(l[2]) > fabs(l[mm]))
            mm = 2;
        if (!(fabs(l[mm]) > 0.0))
            continue;
        const int pi = oth[mm][0], pj = oth[mm][1];
        const double a1 = -l[pi] / l[mm], a2 = -l[pj] / l[mm];
        /* restricted form of E: qa x^2 + 2 qb x y + qc y^2 (sparse g1, g2) */
        double qa, qb, qc;
        restrict_form(E, pi, pj, mm, a1, a2, &qa, &qb, &qc);
        if (fv) {
            /* with a far point one of D1, D2 nearly contains the line (its restricted form is
             * rounding): use the one whose restricted form is larger relative to the conic */
            const double *E2 = E == D1 ? D2 : D1;
            double ra, rb, rc;
            restrict_form(E2, pi, pj, mm, a1, a2, &ra, &rb, &rc);
            const double m1 = (qa * qa + 2.0 * qb * qb + qc * qc) * frob2(E2);
            const double m2 = (ra * ra + 2.0 * rb * rb + rc * rc) * frob2(E);
            if (m2 > m1)
                qa = ra, qb = rb, qc = rc;
        }
        double qd = qb * qb - qa * qc;
        if (qd < 0.0) {
            /* the line meets the conic in complex points, unless it is tangent to rounding: then the
             * double point starts Gauss-Newton (narrow fields of view make this common) */
            if (qd < -1e-6 * (qb * qb + fabs(qa * qc)))
                continue;
            qd = 0.0;
        }
        const double qg = qb + copysign(sqrt(qd), qb);
        /* (qa x + qg y)(qg x + qc y) = qg * form: roots (x, y) = (qg, -qa) and (qc, -qg) */
        const double xy[2][2] = {{qg, -qa}, {qc, -qg}};
        for (int sI = 0; sI < 2; ++sI) {
            double L[3];
            L[pi] = xy[sI][0], L[pj] = xy[sI][1], L[mm] = a1 * xy[sI][0] + a2 * xy[sI][1];
            /* the +- pair: only the sign that puts all three points in front can be kept */
            if (!((L[0] > 0.0 && L[1] > 0.0 && L[2] > 0.0) || (L[0] < 0.0 && L[1] < 0.0 && L[2] < 0.0)))
                continue;
            /* scale from the distances: sum_ij L^T M_ij L = (s12 + s13 + s23) / kappa^2 */
            const double mq = 2.0 * (L[0] * L[0] + L[1] * L[1] + L[2] * L[2] -
                                     (c[0] * L[0] * L[1] + c[1] * L[0] * L[2] + c[2] * L[1] * L[2]));
            if (!(mq > 0.0))
                continue;
            double kap = sqrt(ssum / mq);
            if (L[0] < 0.0)
                kap = -kap;
            const double lam[3] = {kap * L[0], kap * L[1], kap * L[2]};
            if (!(lam[0] > 0.0 && lam[1] > 0.0 && lam[2] > 0.0))
                continue;
            init[ninit][0] = lam[0], init[ninit][1] = lam[1], init[ninit][2] = lam[2];
            ninit++;
        }
    }
candidates:
    if (!fv) {
        /* the normal route: frames on vertex o (see the world frame above), written straight into
         * poses[count] (a slot past the count is scratch until the pose passes) */
        const double *Xo = X + 3 * vo;
        const double xo0 = Xo[0], xo1 = Xo[1], xo2 = Xo[2];
        const double w00 = bw[0][0], w01 = bw[0][1], w02 = bw[0][2], w10 = bw[1][0], w11 = bw[1][1], w12 = bw[1][2];
        const double w20 = bw[2][0], w21 = bw[2][1], w22 = bw[2][2];
        const double *fo = f[vo], *fa = f[va], *fb = f[vb];
        for (int ci = 0; ci < ninit; ++ci) {
            double lam[3] = {init[ci][0], init[ci][1], init[ci][2]};
            const int conv = refine_depths(lam, dd, s);
            if (!conv || !(lam[0] > 0.0 && lam[1] > 0.0 && lam[2] > 0.0))
                continue;
            int dup = 0;
            for (int o = 0; o < count && !dup; ++o)
                dup = fabs(found[o][0] - lam[0]) <= 1e-12 * lam[0] && fabs(found[o][1] - lam[1]) <= 1e-12 * lam[1] &&
                      fabs(found[o][2] - lam[2]) <= 1e-12 * lam[2];
            if (dup)
                continue;
            found[count][0] = lam[0], found[count][1] = lam[1], found[count][2] = lam[2];
            /* camera frame B_c on P_i = l_i f_i: b0 = (P_b - P_a) / |X_b - X_a| when the distances are
             * reproduced to rounding (else its own norm), b2 = (P_a - P_o) x (P_b - P_o) normalised by
             * its own norm (the area of a thin triangle is less accurate than its edges), b1 = b2 x b0;
             * R = B_c^T B_w, t = sc P_o - R X_o */
            const double lo = lam[vo], la = lam[va], lb = lam[vb];
            const double pox = lo * fo[0], poy = lo * fo[1], poz = lo * fo[2];
            const double pax = la * fa[0], pay = la * fa[1], paz = la * fa[2];
            const double pbx = lb * fb[0], pby = lb * fb[1], pbz = lb * fb[2];
            const double ax = pax - pox, ay = pay - poy, az = paz - poz;
            const double bx = pbx - pox, by = pby - poy, bz = pbz - poz;
            const double cx = pbx - pax, cy = pby - pay, cz = pbz - paz;
            const double ncx = ay * bz - az * by, ncy = az * bx - ax * bz, ncz = ax * by - ay * bx;
            const double i1 = conv == 2 ? inv12 : 1.0 / sqrt(cx * cx + cy * cy + cz * cz);
            const double i3 = 1.0 / sqrt(ncx * ncx + ncy * ncy + ncz * ncz);
            const double b0x = cx * i1, b0y = cy * i1, b0z = cz * i1;
            const double b2x = ncx * i3, b2y = ncy * i3, b2z = ncz * i3;
            const double b1x = b2y * b0z - b2z * b0y, b1y = b2z * b0x - b2x * b0z, b1z = b2x * b0y - b2y * b0x;
            double *R = poses[count].R, *t = poses[count].t;
            const double R0 = b0x * w00 + b1x * w10 + b2x * w20, R1 = b0x * w01 + b1x * w11 + b2x * w21;
            const double R2 = b0x * w02 + b1x * w12 + b2x * w22, R3 = b0y * w00 + b1y * w10 + b2y * w20;
            const double R4 = b0y * w01 + b1y * w11 + b2y * w21, R5 = b0y * w02 + b1y * w12 + b2y * w22;
            const double R6 = b0z * w00 + b1z * w10 + b2z * w20, R7 = b0z * w01 + b1z * w11 + b2z * w21;
            const double R8 = b0z * w02 + b1z * w12 + b2z * w22;
            const double t0 = sc * pox - (R0 * xo0 + R1 * xo1 + R2 * xo2);
            const double t1 = sc * poy - (R3 * xo0 + R4 * xo1 + R5 * xo2);
            const double t2 = sc * poz - (R6 * xo0 + R7 * xo1 + R8 * xo2);
            R[0] = R0, R[1] = R1, R[2] = R2, R[3] = R3, R[4] = R4, R[5] = R5, R[6] = R6, R[7] = R7, R[8] = R8;
            t[0] = t0, t[1] = t1, t[2] = t2;
            /* Validation (issue 7, the contract; see the far-vertex loop below for the evaluated form):
             * proved when conv == 2 and 100 eps (sc (L + l_max) kappa^2 + |X|_max + |t|_max) <= 0.35e-9
             * sc l_min and l_max / |X_b - X_a| <= 1e4 (the bound of the world-frame comment; |t|_1 >= |t|_max,
             * and NaN or Inf fails it, so a t that overflowed is dropped) */
            const double t1n = fabs(t0) + fabs(t1) + fabs(t2);
            const double lmin = MIND(lam[0], MIND(lam[1], lam[2])), lmax = MAXD(lam[0], MAXD(lam[1], lam[2]));
            if (!(conv == 2 && val_c + val_shape * lmax + val_round * t1n <= lmin && lmax * inv12 <= 1e4)) {
                if (!(t1n < INFINITY))
                    continue;
                if (wok < 0) {
                    const double bw02[6] = {w00, w01, w02, w20, w21, w22};
                    wok = frame_ok(bw02);
                }
                const double b02[6] = {b0x, b0y, b0z, b2x, b2y, b2z};
                if (!(wok && pose_tested(R, t, X + 3 * va, fa, X + 3 * vb, fb, b02)))
                    continue;
            }
            count++;
        }
        return count;
    }
    for (int ci = 0; ci < ninit; ++ci) {
        {
            double lam[3] = {init[ci][0], init[ci][1], init[ci][2]};
            const int conv = fv ? refine_depths_far(lam, dd, s, fv) : refine_depths(lam, dd, s);
            if (!conv || !(lam[0] > 0.0 && lam[1] > 0.0 && lam[2] > 0.0))
                continue;
            int dup = 0;
            for (int o = 0; o < count && !dup; ++o)
                dup = fabs(found[o][0] - lam[0]) <= 1e-12 * lam[0] && fabs(found[o][1] - lam[1]) <= 1e-12 * lam[1] &&
                      fabs(found[o][2] - lam[2]) <= 1e-12 * lam[2];
            if (dup || count >= 4)
                continue;
            found[count][0] = lam[0], found[count][1] = lam[1], found[count][2] = lam[2];

            double Rz[9], tz[3];
            double b02[6];
            frame_pose(lam, f, bw, lg, 0.0, sc, X + 3 * ka, ka, Rz, tz, b02);
            /* Validation (issue 7, the contract): R orthonormal to 1e-9 and every point on its bearing
             * and in front, |(R X_i + t) x f_i|^2 <= 1e-18 |R X_i + t|^2 + (64 eps (|X_i| + |t|))^2 (the
             * second term the rounding of R X_i + t itself, which no pose in doubles avoids). A candidate
             * that fails (extreme scenes where the depths are not resolved) is dropped. R = B_c B_w^T
             * is orthonormal to the accuracy of the two frames, whose third rows are cross products
             * of the other two: so |b0|^2 = |b2|^2 = 1 and b0 . b2 = 0 to 1e-10 for both frames
             * (B_w checked once, wok, where needed) bound |R^T R - I| by 1e-9. */
            {
                /* |t|_1 >= |t|_max, and NaN or Inf if t is not finite: t overflows when a point is near
                 * DBL_MAX (fuzz: |X| = 1.8e308 returned t = inf) */
                const double t1n = fabs(tz[0]) + fabs(tz[1]) + fabs(tz[2]);
                if (!(t1n < INFINITY)) /* (a NaN in R reaches t) */
                    continue;
                /* (The normal route's loop above proves it cheaply when it is provable (see val_shape above): with the three distances reproduced
                 * to rounding, |R X_i + t - sc P_i| <= B = 100 eps (sc (L + l_max) kappa^2 + |X|_max +
                 * |t|_max), and B <= 0.35e-9 sc l_min implies the contract for every point (|(R X_i + t)
                 * x f_i| <= |R X_i + t - sc l_i f_i| <= 1e-9 |R X_i + t|, and (R X_i + t) . f_i > 0). It
                 * also implies the frame test: |b2| = 1 to rounding by its normalisation; b0 . b2 is
                 * rounding, <= 4 eps (kappa + l_max / |e12|) < 1e-11 (kappa < 126 here); |b0|^2 - 1
                 * = r12 / s12 plus 16 eps l_max / |e12| (the bearings are unit only to rounding), < 4e-11
                 * for l_max / |e12| <= 1e4. Otherwise the frame is tested and the two points other than
                 * the anchor (on its bearing by construction, P_k = l_k f_k) are tested directly. */
                {
                    if (wok < 0) {
                        const double bw02[6] = {bw[0][0], bw[0][1], bw[0][2], bw[2][0], bw[2][1], bw[2][2]};
                        wok = frame_ok(bw02);
                    }
                    if (!(wok && pose_tested(Rz, tz, X + 3 * ko[0], f[ko[0]], X + 3 * ko[1], f[ko[1]], b02)))
                        continue;
                }
            }
            memcpy(poses[count].R, Rz, sizeof Rz);
            memcpy(poses[count].t, tz, sizeof tz);
            count++;
        }
    }
    return count;
}

/* Pairs of doubles for the fast route's pose: the two-lane type of gp3p_internal.h (GCC/Clang vector
 * extension, baseline SSE2, or a struct with the same element-wise IEEE operations under
 * -DCPOSE__GP3P_NO_VEC): results are bitwise identical either way. */
CPOSE__GP3P_INLINE cpose__v2 v_splat(double a) { return cpose__v2_set(a, a); }

/* refine_depths for the fast route, inlined with the data in registers (2 d_ij and the tolerances
 * formed once per call by the caller): the same iteration, stopped at 4e-16 relative from the first
 * evaluation (refine_depths: 3e-16, 4e-16 after two steps). The fast route's frames on the longest
 * edge and vertex 1 resolve the rotation better than the edge-12 frames did (test_p3p median
 * 3.41e-16 -> 3.02e-16 at 3e-16), so the looser stop (3.05e-16; bench_p3p.py, 1e5 trials: cube
 * 3.04e-16, perspective 6.87e-16, against 3.34e-16 / 7.06e-16 before) keeps the median accuracy above
 * the previous level for ~50 / ~80 instructions less per call (the p99 moves by +4 / +5 %).
 * After a step the iteration also stops without evaluating the residual again when the step x itself
 * is small: the residuals are quadratic in l, so r(l - x) = r(l) - J x + Q(x) exactly, with
 * Q_ij(x) = (x_i - x_j)^2 + 2 d_ij x_i x_j, |Q_ij| <= 8 max|x|^2 <= 8 |x|^2 (d <= 2); with J x = r up
 * to the rounding of the solve, |x|^2 <= tq = 1.25e-17 s_min leaves 1e-16 s_min plus the rounding of
 * the new depths (which a re-evaluation would only re-sample: the old second steps, 25 % of the
 * stepped candidates, were mostly that). Measured on the benchmark instances: true (long double)
 * relative residual after such a stop <= 4.7e-15 (perspective; 1.6e-15 cube), worst proved-pose
 * residual 3.6e-3 of the validation bound (margin > 270). Saves one evaluation per stepped candidate
 * (~60 % of the candidates on the perspective protocol). A zero or NaN determinant needs no test:
 * it makes x and then every residual non-finite, and the candidate is dropped (conv = 0). */
typedef struct {
    double d0, d1, d2, e0, e1, e2, s0, s1, s2, t0, t1, t2, tq;
} gn_consts;

static inline int refine_fast(double *pl0, double *pl1, double *pl2, const gn_consts *gc)
{
    const double d0 = gc->d0, d1 = gc->d1, d2 = gc->d2, e0 = gc->e0, e1 = gc->e1, e2 = gc->e2;
    const double s0 = gc->s0, s1 = gc->s1, s2 = gc->s2, t0 = gc->t0, t1 = gc->t1, t2 = gc->t2;
    double l0 = *pl0, l1 = *pl1, l2 = *pl2, r0, r1, r2;
    int conv = 0;
    for (int it = 0;; ++it) {
        const double u01 = l0 - l1, u02 = l0 - l2, u12 = l1 - l2;
        r0 = u01 * u01 + e0 * l0 * l1 - s0;
        r1 = u02 * u02 + e1 * l0 * l2 - s1;
        r2 = u12 * u12 + e2 * l1 * l2 - s2;
        if (fabs(r0) <= t0 && fabs(r1) <= t1 && fabs(r2) <= t2) {
            conv = 2;
            break;
        }
        if (it == 5)
            break;
        const double a = u01 + d0 * l1, b = -u01 + d0 * l0;
        const double cc = u02 + d1 * l2, e = -u02 + d1 * l0;
        const double f = u12 + d2 * l2, g = -u12 + d2 * l1;
        /* J^-1 r by cofactors, the products shared with the determinant */
        const double ef = e * f, ccg = cc * g;
        const double k = -0.5 / (a * ef + b * ccg);
        const double x0 = (-ef * r0 - b * g * r1 + b * e * r2) * k;
        const double x1 = (-ccg * r0 + a * g * r1 - a * e * r2) * k;
        const double x2 = (cc * f * r0 - a * f * r1 - b * cc * r2) * k;
        l0 -= x0, l1 -= x1, l2 -= x2;
        /* a small step leaves a residual at rounding (see above): no re-evaluation */
        if (x0 * x0 + x1 * x1 + x2 * x2 <= gc->tq) {
            conv = 2;
            break;
        }
    }
    *pl0 = l0, *pl1 = l1, *pl2 = l2;
    if (!conv)
        conv = fabs(r0) <= 1e-10 * s0 && fabs(r1) <= 1e-10 * s1 && fabs(r2) <= 1e-10 * s2;
    return conv;
}

/* The two lines of the degenerate member D (singular point n, n_kk its largest component) met with
 * the conic E, as in p3p_core's normal route: the points with all three depths of one sign, scaled
 * by the longest edge's equation (edge 23, s23; (L_2 - L_3)^2 + 2 d23 L_2 L_3 = s23 / kappa^2: the
 * direction is exact to rounding, so one equation fixes the scale as well as their sum). Returns
 * the number of starting depths written (0..4), or 0 when the member has no real line pair. */
static inline int line_points(const double D[6], const double E[6], const double n[3], int kk, const double dd[3],
                              double s23, double init[4][3])
{
#define SIDX(i, j) ((i) == (j) ? ((i) == 0 ? 0 : ((i) == 1 ? 3 : 5)) : ((i) + (j) == 1 ? 1 : ((i) + (j) == 2 ? 2 : 4)))
    const int ii = kk == 0 ? 1 : 0, jj = kk == 2 ? 1 : 2;
    const double A = D[SIDX(ii, ii)], B = D[SIDX(ii, jj)], C = D[SIDX(jj, jj)];
    const double disc = B * B - A * C;
    if (!(disc > 0.0))
        return 0;
    const double gg = B + copysign(sqrt(disc), B);
    const double n0 = n[0], n1 = n[1], n2 = n[2];
    const double En0 = E[0] * n0 + E[1] * n1 + E[2] * n2, En1 = E[1] * n0 + E[3] * n1 + E[4] * n2;
    const double En2 = E[2] * n0 + E[4] * n1 + E[5] * n2;
    const double qa = n0 * En0 + n1 * En1 + n2 * En2;
    const double Eii = E[SIDX(ii, ii)], Eij = E[SIDX(ii, jj)], Ejj = E[SIDX(jj, jj)];
    const double Eni = ii == 0 ? En0 : En1, Enj = jj == 1 ? En1 : En2;
#undef SIDX
    const double d23 = dd[2];
    int ninit = 0;
    for (int li = 0; li < 2; ++li) {
        const double pi_ = li == 0 ? gg : C, pj_ = li == 0 ? -A : -gg;
        const double pv0 = kk == 0 ? 0.0 : pi_, pv1 = kk == 0 ? pi_ : (kk == 1 ? 0.0 : pj_), pv2 = kk == 2 ? 0.0 : pj_;
        const double qb = pi_ * Eni + pj_ * Enj;
        const double qc = pi_ * (pi_ * Eii + 2.0 * pj_ * Eij) + pj_ * pj_ * Ejj;
        double qd = qb * qb - qa * qc;
        if (qd < 0.0) {
            if (qd < -1e-6 * (qb * qb + fabs(qa * qc)))
                continue;
            qd = 0.0;
        }
        const double qg = qb + copysign(sqrt(qd), qb);
        for (int sI = 0; sI < 2; ++sI) {
            const double x = sI == 0 ? qg : qc, y = sI == 0 ? -qa : -qg;
            const double L0 = x * n0 + y * pv0, L1 = x * n1 + y * pv1, L2 = x * n2 + y * pv2;
            if (!(L0 * L1 > 0.0 && L0 * L2 > 0.0))
                continue;
            const double t12 = L1 - L2;
            const double mq = t12 * t12 + 2.0 * d23 * L1 * L2;
            if (!(mq > 0.0))
                continue;
            const double kp = copysign(sqrt(s23 / mq), L0);
            init[ninit][0] = kp * L0, init[ninit][1] = kp * L1, init[ninit][2] = kp * L2;
            ninit++;
        }
    }
    return ninit;
}

/* f = b / |b| for |b|^2 in (1e-280, 1e280) (else, and for NaN/Inf, 0: p3p_core rescales or reports) */
static inline int unit_bearing(const double *b, double f[3])
{
    const double x = b[0], y = b[1], z = b[2];
    const double n2 = x * x + y * y + z * z;
    if (!(n2 > 1e-280 && n2 < 1e280))
        return 0;
    const double inv = 1.0 / sqrt(n2);
    f[0] = x * inv, f[1] = y * inv, f[2] = z * inv;
    return 1;
}

/* The common case, in one pass with fixed labels: no far vertex (every squared edge >= 1e-4 of the
 * longest), squared edges in [1e-12, 1e12] (no scaling needed: the conic's quantities grow like s^6),
 * bearings of moderate norm, a proper triangle, |X| <= 1e300. The points are relabelled so that edge 23 is the
 * longest (the pencil D1, D2 is then far from singular, and the frames are built on vertex 1, opposite
 * it: first edge 23, normal from edges 12 and 13; t anchored at point 1); with the labels fixed every
 * index is a constant. Same mathematics as p3p_core's normal route (see there); anything else
 * (including every error status) is left to p3p_core: returns P3P_DECLINE. */
enum { P3P_DECLINE = -1000 };

static int p3p_fast(const double X[9], const double bearings[9], cpose_pose poses[4])
{
    /* world edges under the given labels: u = X2 - X1, v = X3 - X1, q = X3 - X2 */
    const double u0 = X[3] - X[0], u1 = X[4] - X[1], u2 = X[5] - X[2];
    const double v0 = X[6] - X[0], v1 = X[7] - X[1], v2 = X[8] - X[2];
    const double q0 = X[6] - X[3], q1 = X[7] - X[4], q2 = X[8] - X[5];
    const double su = u0 * u0 + u1 * u1 + u2 * u2, sv = v0 * v0 + v1 * v1 + v2 * v2, sq = q0 * q0 + q1 * q1 + q2 * q2;
    const double smax = MAXD(su, MAXD(sv, sq)), smin = MIND(su, MIND(sv, sq));
    /* (NaN/Inf fail the sum test) */
    if (!(su + sv + sq <= 1e12 && smin >= 1e-12 && smin >= 1e-4 * smax))
        return P3P_DECLINE;
    /* relabel: new point i is old point p_i, edge 23 the longest; E12, E13, E23 the new edges */
    double a0, a1, a2, b0, b1, b2, S0, S1, S2;
    double c0x, c0y, c0z;
    int p0, p1, p2;
    if (su >= sv && su >= sq) { /* old 12 longest: p = (3, 1, 2) */
        p0 = 2, p1 = 0, p2 = 1;
        a0 = -v0, a1 = -v1, a2 = -v2, b0 = -q0, b1 = -q1, b2 = -q2, c0x = u0, c0y = u1, c0z = u2;
        S0 = sv, S1 = sq, S2 = su;
    } else if (sv >= sq) { /* old 13 longest: p = (2, 1, 3) */
        p0 = 1, p1 = 0, p2 = 2;
        a0 = -u0, a1 = -u1, a2 = -u2, b0 = q0, b1 = q1, b2 = q2, c0x = v0, c0y = v1, c0z = v2;
        S0 = su, S1 = sq, S2 = sv;
    } else {
        p0 = 0, p1 = 1, p2 = 2;
        a0 = u0, a1 = u1, a2 = u2, b0 = v0, b1 = v1, b2 = v2, c0x = q0, c0y = q1, c0z = q2;
        S0 = su, S1 = sv, S2 = sq;
    }
    /* unit bearings (relabelled) */
    double f[3][3];
    if (!unit_bearing(bearings + 3 * p0, f[0]) || !unit_bearing(bearings + 3 * p1, f[1]) ||
        !unit_bearing(bearings + 3 * p2, f[2]))
        return P3P_DECLINE;
    /* d_ij = 1 - c_ij = |f_i - f_j|^2 / 2, c = 1 - d, w = 1 - c^2 = d (2 - d) (order 12, 13, 23) */
    double dd[3];
    {
        const double x0 = f[0][0] - f[1][0], y0 = f[0][1] - f[1][1], z0 = f[0][2] - f[1][2];
        const double x1 = f[0][0] - f[2][0], y1 = f[0][1] - f[2][1], z1 = f[0][2] - f[2][2];
        const double x2 = f[1][0] - f[2][0], y2 = f[1][1] - f[2][1], z2 = f[1][2] - f[2][2];
        dd[0] = 0.5 * (x0 * x0 + y0 * y0 + z0 * z0);
        dd[1] = 0.5 * (x1 * x1 + y1 * y1 + z1 * z1);
        dd[2] = 0.5 * (x2 * x2 + y2 * y2 + z2 * z2);
    }
    const double cc0 = 1.0 - dd[0], cc1 = 1.0 - dd[1], cc2 = 1.0 - dd[2];
    const double w0 = dd[0] * (2.0 - dd[0]), w1 = dd[1] * (2.0 - dd[1]), w2 = dd[2] * (2.0 - dd[2]);
    if (!(w0 > 1e-20 && w1 > 1e-20 && w2 > 1e-20))
        return P3P_DECLINE;
    /* world normal E12 x E13 (the two edges other than the longest) and the proper-triangle test */
    const double nx = a1 * b2 - a2 * b1, ny = a2 * b0 - a0 * b2, nz = a0 * b1 - a1 * b0;
    const double area2 = nx * nx + ny * ny + nz * nz;
    if (!(area2 > 1e-20 * S0 * S1))
        return P3P_DECLINE;
    /* world frame B_w: unit E23, in-plane normal, unit plane normal */
    const double Lr = sqrt(S2), inv23 = 1.0 / Lr, invA = 1.0 / sqrt(area2);
    const double w00 = c0x * inv23, w01 = c0y * inv23, w02 = c0z * inv23;
    const double w20 = nx * invA, w21 = ny * invA, w22 = nz * invA;
    const double w10 = w21 * w02 - w22 * w01, w11 = w22 * w00 - w20 * w02, w12 = w20 * w01 - w21 * w00;
    /* the cheap validation's constants (p3p_core: val_shape, val_round, val_c; sc = 1, |X_i|_max <=
     * |X_1|_max + L) */
    const double *Xo = X + 3 * p0;
    const double xo0 = Xo[0], xo1 = Xo[1], xo2 = Xo[2];
    const double kap = S2 * invA, xom = MAXD(fabs(xo0), MAXD(fabs(xo1), fabs(xo2)));
    if (!(xom <= 1e300)) /* (t could overflow: p3p_core tests it) */
        return P3P_DECLINE;
    /* |t|_max <= |t|_1 <= sqrt(3) |t|_2 <= sqrt(3) (l_1 + |X_1|_2) <= 1.75 l_max + 3 |X_1|_max: the
     * bound's |t| term is folded into the per-call constant and the l_max coefficient */
    const double val_round = 100.0 * DBL_EPSILON / 0.35e-9, val_shape = val_round * (kap * kap + 1.75);
    const double val_c = val_round * kap * kap * Lr + val_round * (4.0 * xom + Lr);
    const double lcap = 1e4 * Lr; /* l_max / |E23| <= 1e4 */

    /* the pencil (p3p_core) */
    const double s21 = S2 - S1;
    const double k3 = S1 * (S2 * w1 - S1 * w2);
    const double D1[6] = {S2, -S2 * cc0, 0.0, S2 - S0, S0 * cc2, -S0};
    const double D2[6] = {S2, 0.0, -S2 * cc1, -S1, S1 * cc2, s21};
    /* 1 - c12 c13 c23 = d12 + c12 (d13 + c13 d23) */
    const double e3 = dd[0] + cc0 * (dd[1] + cc1 * dd[2]);
    const double k0 = S0 * (S2 * w0 - S0 * w2);
    const double k1 = 2.0 * S0 * S2 * e3 - w0 * S2 * s21 - w2 * S0 * (S0 + 2.0 * S1);
    const double k2 = 2.0 * S1 * S2 * e3 - w1 * S2 * (S2 - S0) - w2 * S1 * (S1 + 2.0 * S0);
    double W[3][2];
    const int ng = pencil_members(k0, k1, k2, k3, W);
    if (ng == 0)
        return 0;
    double bw1 = 1.0, bw2 = 0.0;
    if (ng == 1)
        bw1 = W[0][0], bw2 = W[0][1];
    /* the best-conditioned indefinite member (p3p_core), then D0 = w1 D1 + w2 D2 once */
    if (ng > 1) {
        double best_q = 0.0;
        for (int r = 0; r < ng; ++r) {
            const double g1 = W[r][0], g2 = W[r][1];
            const double T[6] = {g1 * D1[0] + g2 * D2[0], g1 * D1[1], g2 * D2[2], g1 * D1[3] + g2 * D2[3],
                                 g1 * D1[4] + g2 * D2[4], g1 * D1[5] + g2 * D2[5]};
            const double ms = T[0] * T[3] - T[1] * T[1] + T[0] * T[5] - T[2] * T[2] + T[3] * T[5] - T[4] * T[4];
            const double f2 = T[0] * T[0] + T[3] * T[3] + T[5] * T[5] + 2.0 * (T[1] * T[1] + T[2] * T[2] + T[4] * T[4]);
            const double qq = -ms / f2;
            if (qq > best_q)
                best_q = qq, bw1 = g1, bw2 = g2;
        }
        if (!(best_q > 0.0))
            return 0;
    }
    const double D[6] = {bw1 * D1[0] + bw2 * D2[0], bw1 * D1[1], bw2 * D2[2], bw1 * D1[3] + bw2 * D2[3],
                         bw1 * D1[4] + bw2 * D2[4], bw1 * D1[5] + bw2 * D2[5]};
    const double ad0 = D[3] * D[5] - D[4] * D[4], ad3 = D[0] * D[5] - D[2] * D[2], ad5 = D[0] * D[3] - D[1] * D[1];
    double n[3];
    int kk;
    if (fabs(ad0) >= fabs(ad3) && fabs(ad0) >= fabs(ad5))
        kk = 0, n[0] = ad0, n[1] = D[2] * D[4] - D[1] * D[5], n[2] = D[1] * D[4] - D[2] * D[3];
    else if (fabs(ad3) >= fabs(ad5))
        kk = 1, n[0] = D[2] * D[4] - D[1] * D[5], n[1] = ad3, n[2] = D[1] * D[2] - D[0] * D[4];
    else
        kk = 2, n[0] = D[1] * D[4] - D[2] * D[3], n[1] = D[1] * D[2] - D[0] * D[4], n[2] = ad5;
    /* the conic of the smaller weight (p3p_core) */
    const int use1 = fabs(bw1) < fabs(bw2);
    const double E[6] = {S2, use1 ? D1[1] : 0.0, use1 ? 0.0 : D2[2], use1 ? D1[3] : D2[3], use1 ? D1[4] : D2[4],
                         use1 ? D1[5] : D2[5]};
    double init[4][3];
    int ninit, count = 0;
    /* (kk a constant in each call: no indexing) */
    switch (kk) {
    case 0: ninit = line_points(D, E, n, 0, dd, S2, init); break;
    case 1: ninit = line_points(D, E, n, 1, dd, S2, init); break;
    default: ninit = line_points(D, E, n, 2, dd, S2, init); break;
    }

    /* candidates: Gauss-Newton, then the pose on the frames of vertex 1 (p3p_core's normal loop) */
    double found[4][3];
    int wok = -1;
    const cpose__v2 sw00 = v_splat(w00), sw01 = v_splat(w01), sw02 = v_splat(w02), sw10 = v_splat(w10), sw11 = v_splat(w11);
    const cpose__v2 sw12 = v_splat(w12), sw20 = v_splat(w20), sw21 = v_splat(w21), sw22 = v_splat(w22);
    const cpose__v2 sxo0 = v_splat(xo0), sxo1 = v_splat(xo1), sxo2 = v_splat(xo2);
    /* refine_fast's constants: 2 d_ij, the tolerance 4e-16 s and the step bound tq (see refine_fast) */
    const gn_consts gc = {dd[0], dd[1], dd[2], 2.0 * dd[0], 2.0 * dd[1], 2.0 * dd[2], S0, S1, S2,
                          4e-16 * S0, 4e-16 * S1, 4e-16 * S2, 1.25e-17 * MIND(S0, MIND(S1, S2))};
    for (int ci = 0; ci < ninit; ++ci) {
        double lo = init[ci][0], la = init[ci][1], lb = init[ci][2];
        const int conv = refine_fast(&lo, &la, &lb, &gc);
        /* (conv != 0: the depths are finite) */
        const double lmin = MIND(lo, MIND(la, lb)), lmax = MAXD(lo, MAXD(la, lb));
        if (!conv || !(lmin > 0.0))
            continue;
        int dup = 0;
        for (int o = 0; o < count && !dup; ++o)
            dup = fabs(found[o][0] - lo) <= 1e-12 * lo && fabs(found[o][1] - la) <= 1e-12 * la &&
                  fabs(found[o][2] - lb) <= 1e-12 * lb;
        if (dup)
            continue;
        found[count][0] = lo, found[count][1] = la, found[count][2] = lb;
        const double pox = lo * f[0][0], poy = lo * f[0][1], poz = lo * f[0][2];
        const double pax = la * f[1][0], pay = la * f[1][1], paz = la * f[1][2];
        const double pbx = lb * f[2][0], pby = lb * f[2][1], pbz = lb * f[2][2];
        const double ax = pax - pox, ay = pay - poy, az = paz - poz;
        const double bx = pbx - pox, by = pby - poy, bz = pbz - poz;
        const double cx = pbx - pax, cy = pby - pay, cz = pbz - paz;
        const double ncx = ay * bz - az * by, ncy = az * bx - ax * bz, ncz = ax * by - ay * bx;
        const double i1 = conv == 2 ? inv23 : 1.0 / sqrt(cx * cx + cy * cy + cz * cz);
        const double ncn2 = ncx * ncx + ncy * ncy + ncz * ncz, i3 = 1.0 / sqrt(ncn2);
        const double b0x = cx * i1, b0y = cy * i1, b0z = cz * i1;
        const double b2x = ncx * i3, b2y = ncy * i3, b2z = ncz * i3;
        const double b1x = b2y * b0z - b2z * b0y, b1y = b2z * b0x - b2x * b0z, b1z = b2x * b0y - b2y * b0x;
        const cpose__v2 b0 = cpose__v2_set(b0x, b0y), b1 = cpose__v2_set(b1x, b1y), b2 = cpose__v2_set(b2x, b2y), po = cpose__v2_set(pox, poy);
        /* R = B_c^T B_w by columns: rows 1-2 of column q as a pair, row 3 scalar; t = P_1 - R X_1 */
        const cpose__v2 r0 = cpose__v2_add(cpose__v2_add(cpose__v2_mul(b0, sw00), cpose__v2_mul(b1, sw10)), cpose__v2_mul(b2, sw20));
        const cpose__v2 r1 = cpose__v2_add(cpose__v2_add(cpose__v2_mul(b0, sw01), cpose__v2_mul(b1, sw11)), cpose__v2_mul(b2, sw21));
        const cpose__v2 r2 = cpose__v2_add(cpose__v2_add(cpose__v2_mul(b0, sw02), cpose__v2_mul(b1, sw12)), cpose__v2_mul(b2, sw22));
        const double R6 = b0z * w00 + b1z * w10 + b2z * w20, R7 = b0z * w01 + b1z * w11 + b2z * w21;
        const double R8 = b0z * w02 + b1z * w12 + b2z * w22;
        const cpose__v2 txy = cpose__v2_sub(po, cpose__v2_add(cpose__v2_add(cpose__v2_mul(r0, sxo0), cpose__v2_mul(r1, sxo1)), cpose__v2_mul(r2, sxo2)));
        const double t0 = cpose__v2_lo(txy), t1 = cpose__v2_hi(txy), t2 = poz - (R6 * xo0 + R7 * xo1 + R8 * xo2);
        double *R = poses[count].R, *t = poses[count].t;
        R[0] = cpose__v2_lo(r0), R[1] = cpose__v2_lo(r1), R[2] = cpose__v2_lo(r2), R[3] = cpose__v2_hi(r0), R[4] = cpose__v2_hi(r1), R[5] = cpose__v2_hi(r2);
        R[6] = R6, R[7] = R7, R[8] = R8;
        t[0] = t0, t[1] = t1, t[2] = t2;
        /* Validation: proved by p3p_core's bound (with |t| bounded as above, l_max / |E23| <= 1e4) when
         * |n_c| > 0 (then B_c, R and t are finite: the depths are, conv == 2, and |X_1|_max <= 1e300),
         * else evaluated */
        if (!(conv == 2 && val_c + val_shape * lmax <= lmin && lmax <= lcap && ncn2 > 0.0)) {
            const double t1n = fabs(t0) + fabs(t1) + fabs(t2);
            if (!(t1n < INFINITY))
                continue;
            if (wok < 0) {
                const double bw02[6] = {w00, w01, w02, w20, w21, w22};
                wok = frame_ok(bw02);
            }
            const double b02[6] = {b0x, b0y, b0z, b2x, b2y, b2z};
            if (!(wok && pose_tested(R, t, X + 3 * p1, f[1], X + 3 * p2, f[2], b02)))
                continue;
        }
        count++;
    }
    return count;
}

int cpose_p3p(const double points_world[9], const double bearings[9], cpose_pose poses[4])
{
    if (!points_world || !bearings || !poses)
        return CPOSE_ERR_INVALID_ARG;
    int n = p3p_fast(points_world, bearings, poses);
    if (n == P3P_DECLINE) n = p3p_core(points_world, bearings, poses, 1);
    /* The routes test finiteness where the data are used (no pass of their own): a NaN can meet a
     * degeneracy test first (a zero or parallel bearing before a NaN point). Any failure with a
     * non-finite input is reported as such, off the success path. */
    if (n < 0 && n != CPOSE_ERR_NONFINITE && (!all_finite(points_world, 9) || !all_finite(bearings, 9)))
        n = CPOSE_ERR_NONFINITE;
    return n;
}
