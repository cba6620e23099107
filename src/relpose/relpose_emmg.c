/* EMMG: minimisation of the algebraic error eta (paper eq. 9, problem 11) over the essential manifold
 * SO(3) x S^2, started from LIN (paper Section IV-A, item 3).
 *
 * The paper uses plain gradient descent; here it is a Riemannian Levenberg-Marquardt that converges
 * quadratically. Because eta(E) = |Rd e|^2 with the 9 x 9 square-root data matrix Rd
 * (relpose_internal.h), the problem is a 9-residual least-squares problem whatever n is: each
 * iteration costs O(1). With the retraction R exp([w]x), exp_t(b1 b_1 + b2 b_2) the pullback of eta is
 * smooth in theta = (w, b) in R^5 and its exact Hessian is
 *   H = J^T J + sum_m (Rd^T r)_m d^2 e_m,   J = Rd De,  r = Rd e,
 * where the second-order term (non-zero for noisy data) restores quadratic convergence that plain
 * Gauss-Newton (linear for non-zero residual) lacks. Steps solve (H + mu D) d = -J^T r (D = diag J^T J,
 * Cholesky; J^T J replaces H where H is indefinite) with Nielsen's update of mu, starting mildly
 * damped (mu = 1e-2) and with steps capped at 0.1 rad so that the iteration descends into the basin
 * of its start (a local refinement of LIN, like the paper's gradient EMMG) before turning into
 * Newton's method; a rejected step is halved up to three times before mu grows. Only decreasing
 * steps are taken, so eta never increases. */
#include <float.h>
#include <math.h>

#include <cpose/linalg.h>

#include "relpose_internal.h"

enum { NP = 5, NPAIR = 15 };

static const double kMaxStep = 0.1;

static int pair_index(int a, int b) { return a * NP - a * (a - 1) / 2 + (b - a); }

void cpose__sphere_basis(const double t[3], double b1[3], double b2[3])
{
    int k = 0;
    if (fabs(t[1]) < fabs(t[k])) k = 1;
    if (fabs(t[2]) < fabs(t[k])) k = 2;
    double ek[3] = { 0, 0, 0 };
    ek[k] = 1.0;
    cpose_vec3_cross(ek, t, b1);
    double n = cpose_vec3_norm(b1);
    for (int i = 0; i < 3; ++i) b1[i] /= n;
    cpose_vec3_cross(t, b1, b2);
    n = cpose_vec3_norm(b2);
    for (int i = 0; i < 3; ++i) b2[i] /= n;
}

/* M [e_a]x : column c of the result is M (e_a x e_c). */
static void mul_skew_axis(const double M[9], int a, double out[9])
{
    double S[9] = { 0, 0, 0, 0, 0, 0, 0, 0, 0 }, e[3] = { 0, 0, 0 };
    e[a] = 1.0;
    cpose_mat3_skew(e, S);
    cpose_mat3_mul(M, S, out);
}

void cpose__relpose_jacobian(const double R[9], const double t[3], double De[45], double D2e[135])
{
    double E[9], b[2][3], BR[2][9];
    cpose__essential_from_pose(R, t, E);
    cpose__sphere_basis(t, b[0], b[1]);
    for (int j = 0; j < 2; ++j) cpose__essential_from_pose(R, b[j], BR[j]); /* [b_j]x R */
    double d[NP][9];
    for (int a = 0; a < 3; ++a) mul_skew_axis(E, a, d[a]);     /* [t]x R [e_a]x */
    for (int j = 0; j < 2; ++j)
        for (int m = 0; m < 9; ++m) d[3 + j][m] = BR[j][m]; /* [b_j]x R */
    for (int m = 0; m < 9; ++m)
        for (int a = 0; a < NP; ++a) De[NP * m + a] = d[a][m];
    if (!D2e) return;
    for (int i = 0; i < NPAIR * 9; ++i) D2e[i] = 0.0;
    /* w-w: E (1/2)([e_a]x[e_b]x + [e_b]x[e_a]x) = E ((e_a e_b^T + e_b e_a^T)/2 - delta_ab I) */
    for (int a = 0; a < 3; ++a)
        for (int bb = a; bb < 3; ++bb) {
            double S[9];
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j)
                    S[3 * i + j] = 0.5 * ((i == a && j == bb) + (i == bb && j == a)) - (a == bb && i == j);
            double out[9];
            cpose_mat3_mul(E, S, out);
            for (int m = 0; m < 9; ++m) D2e[9 * pair_index(a, bb) + m] = out[m];
        }
    /* w-b: [b_j]x R [e_a]x */
    for (int a = 0; a < 3; ++a)
        for (int j = 0; j < 2; ++j) {
            double out[9];
            mul_skew_axis(BR[j], a, out);
            for (int m = 0; m < 9; ++m) D2e[9 * pair_index(a, 3 + j) + m] = out[m];
        }
    /* b-b: exp_t(v) = t + v - |v|^2 t / 2 + ..., so d^2 E = -delta_ij [t]x R */
    for (int j = 0; j < 2; ++j)
        for (int m = 0; m < 9; ++m) D2e[9 * pair_index(3 + j, 3 + j) + m] = -E[m];
}

void cpose__relpose_retract(const double R[9], const double t[3], const double theta[5], double Rn[9],
                            double tn[3])
{
    /* Rodrigues: exp([w]x) = I + a [w]x + b [w]x^2, a = sin|w|/|w|, b = (1 - cos|w|)/|w|^2 */
    const double *w = theta;
    double th2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2], th = sqrt(th2), a, b;
    if (th < 1e-4) {
        a = 1.0 - th2 / 6.0 + th2 * th2 / 120.0;
        b = 0.5 - th2 / 24.0 + th2 * th2 / 720.0;
    } else {
        a = sin(th) / th;
        b = (1.0 - cos(th)) / th2;
    }
    double W[9], W2[9], X[9];
    cpose_mat3_skew(w, W);
    cpose_mat3_mul(W, W, W2);
    for (int i = 0; i < 9; ++i) X[i] = (i % 4 == 0 ? 1.0 : 0.0) + a * W[i] + b * W2[i];
    cpose_mat3_mul(R, X, Rn);
    double b1[3], b2[3], v[3];
    cpose__sphere_basis(t, b1, b2);
    for (int i = 0; i < 3; ++i) v[i] = theta[3] * b1[i] + theta[4] * b2[i];
    double phi = cpose_vec3_norm(v), c = cos(phi), s = phi < 1e-8 ? 1.0 - phi * phi / 6.0 : sin(phi) / phi;
    for (int i = 0; i < 3; ++i) tn[i] = c * t[i] + s * v[i];
    double n = cpose_vec3_norm(tn);
    for (int i = 0; i < 3; ++i) tn[i] /= n;
}

static void upper_mul(const double Rd[81], const double x[9], double y[9])
{
    for (int r = 0; r < 9; ++r) {
        double s = 0.0;
        for (int c = r; c < 9; ++c) s += Rd[9 * r + c] * x[c];
        y[r] = s;
    }
}

/* J = Rd De (9 x 5) and r = Rd e */
static void residual_jacobian(const double Rd[81], const double E[9], const double De[45], double r[9],
                              double J[45])
{
    upper_mul(Rd, E, r);
    for (int r0 = 0; r0 < 9; ++r0)
        for (int a = 0; a < NP; ++a) {
            double s = 0.0;
            for (int c = r0; c < 9; ++c) s += Rd[9 * r0 + c] * De[NP * c + a];
            J[NP * r0 + a] = s;
        }
}

double cpose__relpose_gradient(const double Rd[81], const double R[9], const double t[3], double grad[5])
{
    double E[9], De[45], r[9], J[45];
    cpose__essential_from_pose(R, t, E);
    cpose__relpose_jacobian(R, t, De, NULL);
    residual_jacobian(Rd, E, De, r, J);
    double eta = 0.0;
    for (int m = 0; m < 9; ++m) eta += r[m] * r[m];
    for (int a = 0; a < NP; ++a) {
        double s = 0.0;
        for (int m = 0; m < 9; ++m) s += J[NP * m + a] * r[m];
        grad[a] = 2.0 * s;
    }
    return eta;
}

/* Solve A x = b for SPD A (5 x 5) by Cholesky; 0 if not positive definite. */
static int chol_solve5(const double A[25], const double b[5], double x[5])
{
    double L[25] = { 0 };
    for (int j = 0; j < NP; ++j) {
        double d = A[NP * j + j];
        for (int k = 0; k < j; ++k) d -= L[NP * j + k] * L[NP * j + k];
        if (!(d > 0.0)) return 0;
        L[NP * j + j] = sqrt(d);
        for (int i = j + 1; i < NP; ++i) {
            double s = A[NP * i + j];
            for (int k = 0; k < j; ++k) s -= L[NP * i + k] * L[NP * j + k];
            L[NP * i + j] = s / L[NP * j + j];
        }
    }
    double y[5];
    for (int i = 0; i < NP; ++i) {
        double s = b[i];
        for (int k = 0; k < i; ++k) s -= L[NP * i + k] * y[k];
        y[i] = s / L[NP * i + i];
    }
    for (int i = NP - 1; i >= 0; --i) {
        double s = y[i];
        for (int k = i + 1; k < NP; ++k) s -= L[NP * k + i] * x[k];
        x[i] = s / L[NP * i + i];
    }
    return 1;
}

/* Rounding level of eta at E: |r_k| cannot be resolved below ~eps sum_c |Rd_kc e_c|. */
static double eta_floor(const double Rd[81], const double E[9])
{
    double f = 0.0;
    for (int r = 0; r < 9; ++r) {
        double s = 0.0;
        for (int c = r; c < 9; ++c) s += fabs(Rd[9 * r + c] * E[c]);
        s *= 16.0 * DBL_EPSILON;
        f += s * s;
    }
    return f;
}

int cpose__relpose_emmg_sqrt(const double Rd[81], const double R0[9], const double t0[3],
                             const cpose_relpose_options *opt, cpose_relpose_result *res)
{
    int maxit = (opt && opt->max_iterations > 0) ? opt->max_iterations : 100;
    double rel_tol = (opt && opt->rel_tol > 0.0) ? opt->rel_tol : 1e-15;
    double R[9], t[3], E[9];
    double tn = cpose_vec3_norm(t0);
    for (int i = 0; i < 9; ++i) R[i] = R0[i];
    for (int i = 0; i < 3; ++i) t[i] = t0[i] / tn;
    cpose__essential_from_pose(R, t, E);
    double eta = cpose__relpose_cost_sqrt(Rd, E);
    double mu = 1e-2, nu = 2.0; /* start mildly damped (gradient-like), Newton near the minimum */
    int it = 0, converged = 0;
    while (!converged && it < maxit) {
        if (eta <= eta_floor(Rd, E)) {
            converged = 1;
            break;
        }
        double De[45], D2e[135], r[9], J[45], g[5], H[25], D[5], q[9];
        cpose__relpose_jacobian(R, t, De, D2e);
        residual_jacobian(Rd, E, De, r, J);
        for (int c = 0; c < 9; ++c) { /* q = Rd^T r = C e */
            double s = 0.0;
            for (int k = 0; k <= c; ++k) s += Rd[9 * k + c] * r[k];
            q[c] = s;
        }
        double dmax = 0.0, HG[25]; /* HG: the Gauss-Newton part J^T J */
        for (int a = 0; a < NP; ++a) {
            double s = 0.0;
            for (int m = 0; m < 9; ++m) s += J[NP * m + a] * r[m];
            g[a] = s;
            for (int b = a; b < NP; ++b) {
                double h = 0.0, h2 = 0.0;
                for (int m = 0; m < 9; ++m) {
                    h += J[NP * m + a] * J[NP * m + b];
                    h2 += q[m] * D2e[9 * pair_index(a, b) + m];
                }
                if (b == a) D[a] = h;
                H[NP * a + b] = H[NP * b + a] = h + h2;
                HG[NP * a + b] = HG[NP * b + a] = h;
            }
            if (D[a] > dmax) dmax = D[a];
        }
        if (!(dmax > 0.0)) {
            converged = 1; /* J = 0: nothing can change eta to first order */
            break;
        }
        for (int a = 0; a < NP; ++a) D[a] = fmax(D[a], 1e-12 * dmax);
        /* One damped step with the exact Hessian; where it is indefinite (far from a minimum) the
         * Gauss-Newton matrix J^T J (positive semi-definite) is used for this step instead of inflating
         * mu, and mu is raised only if even that system is singular. */
        double d[5], A[25], ng[5];
        for (int a = 0; a < NP; ++a) ng[a] = -g[a];
        for (;;) {
            for (int i = 0; i < 25; ++i) A[i] = H[i];
            for (int a = 0; a < NP; ++a) A[NP * a + a] += mu * D[a];
            if (chol_solve5(A, ng, d)) break;
            for (int i = 0; i < 25; ++i) A[i] = H[i] = HG[i];
            for (int a = 0; a < NP; ++a) A[NP * a + a] += mu * D[a];
            if (chol_solve5(A, ng, d)) break;
            mu = fmax(mu * 10.0, 1e-8);
            if (!(mu < 1e30)) break;
        }
        ++it;
        if (!(mu < 1e30)) {
            converged = 1;
            break;
        }
        /* Steps longer than kMaxStep (radians on SO(3) x S^2) are shortened: the iteration stays in the
         * basin of its start (EMMG is a local refinement of LIN) instead of jumping across minima. */
        {
            double dd = 0.0;
            for (int a = 0; a < NP; ++a) dd += d[a] * d[a];
            dd = sqrt(dd);
            if (dd > kMaxStep)
                for (int a = 0; a < NP; ++a) d[a] *= kMaxStep / dd;
        }
        /* model: eta(d) ~ eta + 2 g.d + d^T H d */
        double gd = 0.0, dHd = 0.0, dn = 0.0;
        for (int a = 0; a < NP; ++a) {
            gd += g[a] * d[a];
            dn += d[a] * d[a];
            for (int b = 0; b < NP; ++b) dHd += d[a] * H[NP * a + b] * d[b];
        }
        double pred = -(2.0 * gd + dHd);
        if (!(pred > 1e-3 * DBL_EPSILON * eta) || sqrt(dn) < 1e-15) {
            /* no decrease left to resolve in floating point: a stationary point to machine precision */
            converged = 1;
            break;
        }
        double Rn[9], tnew[3], En[9];
        cpose__relpose_retract(R, t, d, Rn, tnew);
        cpose__essential_from_pose(Rn, tnew, En);
        double etan = cpose__relpose_cost_sqrt(Rd, En);
        double act = eta - etan;
        int shortened = 0;
        /* A rejected step is first retried along the same direction, halved up to three times:
         * evaluating eta is O(1) and much cheaper than a new iteration with a larger mu. */
        for (int h = 0; h < 3 && !(act > 0.0) && pred > 1e6 * DBL_EPSILON * eta; ++h) {
            double dh[5];
            for (int a = 0; a < NP; ++a) d[a] *= 0.5;
            for (int a = 0; a < NP; ++a) dh[a] = d[a];
            cpose__relpose_retract(R, t, dh, Rn, tnew);
            cpose__essential_from_pose(Rn, tnew, En);
            double e2 = cpose__relpose_cost_sqrt(Rd, En);
            gd *= 0.5;
            dHd *= 0.25;
            dn *= 0.25;
            pred = -(2.0 * gd + dHd);
            etan = e2;
            act = eta - etan;
            shortened = 1;
        }
        /* At the rounding floor of eta a decrease can no longer be seen in eta itself (its error is
         * ~2 sqrt(eta) eps |Rd||e|); there the step is judged by the gradient, computed to higher
         * relative accuracy: accept it if it halves |grad|, else stop (converged). */
        int accept = act > 0.0 && isfinite(etan), at_floor = 0;
        double noise = 2.0 * sqrt(eta * eta_floor(Rd, E));
        if (!accept && isfinite(etan) && pred <= 4.0 * noise && act >= -4.0 * noise) {
            double gn[5], g2 = 0.0, gn2 = 0.0;
            cpose__relpose_gradient(Rd, Rn, tnew, gn);
            for (int a = 0; a < NP; ++a) {
                g2 += 4.0 * g[a] * g[a];
                gn2 += gn[a] * gn[a];
            }
            if (gn2 < 0.25 * g2) accept = at_floor = 1;
            else {
                converged = 1;
                break;
            }
        }
        if (accept) {
            double rho = act / pred;
            double f = 1.0 - pow(2.0 * rho - 1.0, 3);
            if (shortened) mu = fmax(mu * 4.0, 1e-6); /* the full step was too long: damp more next time */
            else mu *= fmax(1.0 / 3.0, f);
            nu = 2.0;
            for (int i = 0; i < 9; ++i) {
                R[i] = Rn[i];
                E[i] = En[i];
            }
            for (int i = 0; i < 3; ++i) t[i] = tnew[i];
            double old = eta;
            eta = etan;
            if (!at_floor && !shortened && act <= rel_tol * old) converged = 1;
        } else {
            mu = fmax(mu * nu, 1e-4);
            nu *= 2.0;
        }
    }
    /* keep R exactly orthonormal after the product of retractions */
    double Rc[9];
    if (cpose_mat3_nearest_rotation(R, Rc) == CPOSE_OK)
        for (int i = 0; i < 9; ++i) R[i] = Rc[i];
    cpose_pose p;
    for (int i = 0; i < 9; ++i) p.R[i] = R[i];
    for (int i = 0; i < 3; ++i) p.t[i] = t[i];
    int st = cpose__relpose_finish(Rd, &p, it, res);
    if (st < 0) return st;
    if (!converged) res->status = CPOSE_ERR_NO_CONVERGENCE;
    return res->status;
}

int cpose_relpose_emmg(const double *x1, const double *x2, size_t n, const cpose_pose *init,
                       const cpose_relpose_options *opt, cpose_relpose_result *res)
{
    if (!res) return CPOSE_ERR_INVALID_ARG;
    res->status = CPOSE_ERR_INVALID_ARG;
    if (opt && opt->flags != 0) return CPOSE_ERR_INVALID_ARG;
    int st = cpose__relpose_check_input(x1, x2, n, init ? 5 : 7);
    if (st < 0) return res->status = st;
    double R0[9], t0[3], Rd[81];
    cpose__relpose_data_sqrt(x1, x2, n, Rd);
    for (int i = 0; i < 81; ++i) /* finite input whose products overflow */
        if (!isfinite(Rd[i])) return res->status = CPOSE_ERR_NONFINITE;
    if (init) {
        for (int i = 0; i < 9; ++i)
            if (!isfinite(init->R[i])) return res->status = CPOSE_ERR_NONFINITE;
        for (int i = 0; i < 3; ++i)
            if (!isfinite(init->t[i])) return res->status = CPOSE_ERR_NONFINITE;
        if (!cpose_mat3_is_rotation(init->R, 1e-6) || !(cpose_vec3_norm(init->t) > 0.0))
            return res->status = CPOSE_ERR_INVALID_ARG;
        st = cpose_mat3_nearest_rotation(init->R, R0);
        if (st < 0) return res->status = st;
        for (int i = 0; i < 3; ++i) t0[i] = init->t[i];
    } else {
        cpose_relpose_result lin = { { 0 }, { 0 }, { 0 }, 0.0, 0, 0 };
        st = cpose__relpose_lin_sqrt(Rd, x1, x2, n, &lin);
        /* LIN without a majority in front still gives a pose to refine; EMMG validates at the end */
        if (st < 0 && st != CPOSE_ERR_NO_SOLUTION) return res->status = st;
        if (!cpose_mat3_is_rotation(lin.R, 1e-9) || !isfinite(lin.cost)) /* no usable LIN pose */
            return res->status = isfinite(lin.cost) ? CPOSE_ERR_DEGENERATE : CPOSE_ERR_NONFINITE;
        for (int i = 0; i < 9; ++i) R0[i] = lin.R[i];
        for (int i = 0; i < 3; ++i) t0[i] = lin.t[i];
    }
    /* the cheirality branch is chosen on the start (eta is the same on all four; LIN's pose is already
     * the best branch) and checked at the end */
    cpose_pose start, best;
    int cnt;
    if (init) {
        cnt = cpose__relpose_cheirality(R0, t0, x1, x2, n, &start);
        if (cnt < 0) return res->status = cnt;
    } else {
        for (int i = 0; i < 9; ++i) start.R[i] = R0[i];
        for (int i = 0; i < 3; ++i) start.t[i] = t0[i];
    }
    st = cpose__relpose_emmg_sqrt(Rd, start.R, start.t, opt, res);
    if (st < 0 && st != CPOSE_ERR_NO_CONVERGENCE) /* the result failed its finite / manifold check */
        return res->status = isfinite(res->cost) ? CPOSE_ERR_DEGENERATE : CPOSE_ERR_NONFINITE;
    cnt = cpose__relpose_cheirality(res->R, res->t, x1, x2, n, &best);
    if (cnt < 0) return res->status = cnt;
    double d = 0.0;
    for (int i = 0; i < 9; ++i) d = fmax(d, fabs(best.R[i] - res->R[i]));
    for (int i = 0; i < 3; ++i) d = fmax(d, fabs(best.t[i] - res->t[i]));
    if (d > 0.0) { /* another branch of the same E keeps more points in front */
        int its = res->iterations, conv = res->status;
        st = cpose__relpose_finish(Rd, &best, its, res);
        if (st < 0) return res->status = isfinite(res->cost) ? CPOSE_ERR_DEGENERATE : CPOSE_ERR_NONFINITE;
        res->status = conv;
    }
    /* no majority in front (very noisy data): res keeps the local minimum, flagged as not validated */
    if (2 * (size_t)cnt <= n) res->status = CPOSE_ERR_NO_SOLUTION;
    return res->status;
}
