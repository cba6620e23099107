/* LIN for n = 7 (paper Section IV-A, item 2): the two-dimensional null space of the 7 x 9 constraint
 * matrix is a pencil F1 + lambda F2; the rank constraint det = 0 is a cubic in lambda with up to three
 * real roots. Each root is projected to the closest essential matrix.
 *
 * Selection: the paper keeps "the one that better approximates the singular values property of the
 * essential matrix" ([13], [25]): the rank-2 pencil member whose two nonzero singular values are
 * closest to equal, i.e. the largest s2/s1. CPOSE_RELPOSE_7PT_MIN_COST instead keeps the projected E
 * of lowest eta among the cheirality-valid poses. */
#include <float.h>
#include <math.h>

#include <cpose/linalg.h>

#include "relpose_internal.h"

static const double kRankTol = 1e-10;

static double det3(const double A[9]) { return cpose_mat3_det(A); }

/* sum_ij cof(A)_ij B_ij = d/dlambda det(A + lambda B) at 0 */
static double cof_dot(const double A[9], const double B[9])
{
    double c[9];
    c[0] = A[4] * A[8] - A[5] * A[7];
    c[1] = A[5] * A[6] - A[3] * A[8];
    c[2] = A[3] * A[7] - A[4] * A[6];
    c[3] = A[2] * A[7] - A[1] * A[8];
    c[4] = A[0] * A[8] - A[2] * A[6];
    c[5] = A[1] * A[6] - A[0] * A[7];
    c[6] = A[1] * A[5] - A[2] * A[4];
    c[7] = A[2] * A[3] - A[0] * A[5];
    c[8] = A[0] * A[4] - A[1] * A[3];
    double s = 0.0;
    for (int i = 0; i < 9; ++i) s += c[i] * B[i];
    return s;
}

/* Real roots of c3 x^3 + c2 x^2 + c1 x + c0 (c3 != 0), polished by Newton. */
static int cubic_roots(double c3, double c2, double c1, double c0, double x[3])
{
    double a = c2 / c3, b = c1 / c3, c = c0 / c3;
    double p = b - a * a / 3.0, q = 2.0 * a * a * a / 27.0 - a * b / 3.0 + c;
    double D = 0.25 * q * q + p * p * p / 27.0;
    int k = 0;
    if (D > 0.0) {
        double u = cbrt(-0.5 * q - copysign(sqrt(D), q));
        x[k++] = (u != 0.0 ? u - p / (3.0 * u) : 0.0) - a / 3.0;
    } else {
        double m = sqrt(fmax(-p / 3.0, 0.0));
        double arg = (m > 0.0) ? -0.5 * q / (m * m * m) : 0.0;
        if (arg > 1.0) arg = 1.0;
        if (arg < -1.0) arg = -1.0;
        double phi = acos(arg) / 3.0;
        for (int j = 0; j < 3; ++j) x[k++] = 2.0 * m * cos(phi - 2.0943951023931954923 * j) - a / 3.0;
    }
    for (int j = 0; j < k; ++j)
        for (int it = 0; it < 3; ++it) {
            double y = x[j];
            double f = ((y + a) * y + b) * y + c, df = (3.0 * y + 2.0 * a) * y + b;
            if (df == 0.0) break;
            double yn = y - f / df;
            if (!isfinite(yn)) break;
            double fn = ((yn + a) * yn + b) * yn + c;
            if (fabs(fn) >= fabs(f)) break;
            x[j] = yn;
        }
    return k;
}

int cpose_essential_7pt(const double *x1, const double *x2, double E[3][9])
{
    if (!E) return CPOSE_ERR_INVALID_ARG;
    int st = cpose__relpose_check_input(x1, x2, 7, 7);
    if (st < 0) return st;
    double Rd[81], F1[9], F2[9], s7, fro = 0.0;
    cpose__relpose_data_sqrt(x1, x2, 7, Rd);
    st = cpose__relpose_nullspace2_sqrt(Rd, F1, F2, &s7);
    if (st < 0) return st;
    for (int i = 0; i < 81; ++i) fro += Rd[i] * Rd[i];
    if (!(s7 > kRankTol * sqrt(fro))) return CPOSE_ERR_DEGENERATE;
    /* det(F1 + l F2) = c0 + c1 l + c2 l^2 + c3 l^3; solve in whichever of l or 1/l keeps the leading
     * coefficient the larger one, so that a root at l = infinity (det F2 = 0) is not lost. */
    double c0 = det3(F1), c1 = cof_dot(F1, F2), c2 = cof_dot(F2, F1), c3 = det3(F2);
    int swap = fabs(c3) < fabs(c0);
    double roots[3];
    int nr;
    if (!swap) nr = cubic_roots(c3, c2, c1, c0, roots);
    else if (c0 != 0.0) nr = cubic_roots(c0, c1, c2, c3, roots); /* det(mu F1 + F2) */
    else return CPOSE_ERR_DEGENERATE;
    double cand[3][9], ratio[3];
    int m = 0;
    for (int j = 0; j < nr; ++j) {
        double M[9], s[3], Ep[9], nrm = 0.0;
        for (int i = 0; i < 9; ++i) {
            M[i] = swap ? roots[j] * F1[i] + F2[i] : F1[i] + roots[j] * F2[i];
            nrm += M[i] * M[i];
        }
        nrm = sqrt(nrm);
        if (!(nrm > 0.0) || !isfinite(nrm)) continue;
        for (int i = 0; i < 9; ++i) M[i] /= nrm;
        if (cpose__essential_project(M, NULL, NULL, s, Ep) < 0) continue;
        for (int i = 0; i < 9; ++i) cand[m][i] = Ep[i];
        ratio[m] = s[1] / s[0];
        ++m;
    }
    if (m == 0) return CPOSE_ERR_DEGENERATE;
    /* sort by s2/s1 descending (insertion sort of at most 3) */
    int order[3] = { 0, 1, 2 };
    for (int i = 1; i < m; ++i)
        for (int j = i; j > 0 && ratio[order[j]] > ratio[order[j - 1]]; --j) {
            int tmp = order[j];
            order[j] = order[j - 1];
            order[j - 1] = tmp;
        }
    for (int j = 0; j < m; ++j)
        for (int i = 0; i < 9; ++i) E[j][i] = cand[order[j]][i];
    return m;
}

int cpose_relpose_7pt(const double *x1, const double *x2, int rule, cpose_relpose_result *res)
{
    if (!res) return CPOSE_ERR_INVALID_ARG;
    res->status = CPOSE_ERR_INVALID_ARG;
    if (rule != CPOSE_RELPOSE_7PT_SINGULAR_VALUES && rule != CPOSE_RELPOSE_7PT_MIN_COST)
        return CPOSE_ERR_INVALID_ARG;
    double E[3][9];
    int m = cpose_essential_7pt(x1, x2, E);
    if (m < 0) return res->status = m;
    double Rd[81];
    cpose__relpose_data_sqrt(x1, x2, 7, Rd);
    int best = -1, last_err = CPOSE_ERR_NO_SOLUTION, fallback = -1, fallback_cnt = 0;
    double best_cost = HUGE_VAL;
    cpose_pose best_pose, fallback_pose;
    for (int j = 0; j < m; ++j) {
        cpose_pose p;
        int cnt = cpose__relpose_pose_from_essential(E[j], x1, x2, 7, &p);
        if (cnt < 0) {
            last_err = cnt;
            continue;
        }
        if (fallback < 0 || cnt > fallback_cnt) { /* most points in front, first in rule order on ties */
            fallback = j;
            fallback_cnt = cnt;
            fallback_pose = p;
        }
        if (2 * cnt <= 7) continue; /* cheirality: a majority in front */
        double cost = cpose__relpose_cost_sqrt(Rd, E[j]);
        if (best < 0 || (rule == CPOSE_RELPOSE_7PT_MIN_COST && cost < best_cost)) {
            best = j;
            best_cost = cost;
            best_pose = p;
        }
        if (rule == CPOSE_RELPOSE_7PT_SINGULAR_VALUES) break; /* candidates are sorted by the rule */
    }
    if (best >= 0) return cpose__relpose_finish(Rd, &best_pose, 0, res);
    if (fallback < 0) return res->status = last_err;
    /* no candidate with a majority in front: res keeps the best one, flagged as not validated */
    int st = cpose__relpose_finish(Rd, &fallback_pose, 0, res);
    if (st < 0) return st;
    return res->status = CPOSE_ERR_NO_SOLUTION;
}
