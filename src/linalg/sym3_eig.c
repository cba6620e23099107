/* Symmetric 3x3 eigen-decomposition: closed form from the characteristic cubic, then a Jacobi polish.
 *
 * 1. Scale by max|a_ij|, shift by q = tr/3 and normalise: C = (A - qI)/p with p^2 = tr(B^2)/6, so that
 *    the eigenvalues of C are 2 cos(phi + 2 pi k/3) with cos(3 phi) = det(C)/2 (trigonometric solution).
 * 2. The eigenvector of the most isolated eigenvalue is the longest cross product of two rows of
 *    C - mu I; the other two come from an exact 2x2 symmetric problem on its orthogonal complement,
 *    so V is orthonormal by construction.
 * 3. acos() loses digits when two eigenvalues (nearly) coincide, and the cross product loses digits
 *    when the gap is small relative to |A|; a few cyclic Jacobi sweeps on V^T A V (already nearly
 *    diagonal, quadratic convergence) restore full accuracy: ||A V - V diag(w)|| ~ eps ||A||,
 *    ||V^T V - I|| ~ eps, V right-handed. Eigenvalues are the diagonal of the polished V^T A V. */
#include <float.h>
#include <math.h>

#include "linalg_internal.h"

static void sym3_apply(const double S[6], const double x[3], double y[3])
{
    /* S packed as s00 s01 s02 s11 s12 s22 */
    y[0] = S[0] * x[0] + S[1] * x[1] + S[2] * x[2];
    y[1] = S[1] * x[0] + S[3] * x[1] + S[4] * x[2];
    y[2] = S[2] * x[0] + S[4] * x[1] + S[5] * x[2];
}

/* Stage 1 and 2 (see the top of the file): the closed-form basis Q for a packed symmetric S. */
void cpose__sym3_eig_closed_form(const double S[6], double Q[9])
{
    for (int i = 0; i < 9; ++i) Q[i] = (i % 4 == 0) ? 1.0 : 0.0;
    double q = (S[0] + S[3] + S[5]) / 3.0;
    double b00 = S[0] - q, b11 = S[3] - q, b22 = S[5] - q;
    double p2 = (b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * (S[1] * S[1] + S[2] * S[2] + S[4] * S[4])) / 6.0;
    double p = sqrt(p2);
    if (p > 0.0) {
        /* C = B / p, det(C) / 2 = cos(3 phi) */
        double c00 = b00 / p, c11 = b11 / p, c22 = b22 / p;
        double c01 = S[1] / p, c02 = S[2] / p, c12 = S[4] / p;
        double r = 0.5 * (c00 * (c11 * c22 - c12 * c12) - c01 * (c01 * c22 - c12 * c02)
                          + c02 * (c01 * c12 - c11 * c02));
        if (r > 1.0) r = 1.0;
        if (r < -1.0) r = -1.0;
        double phi = acos(r) / 3.0;
        /* eigenvalues of C: 2 cos(phi + 2 pi k / 3), phi in [0, pi/3]; the most isolated one is the
         * top one (k = 0) when phi <= pi/6, i.e. r >= 0, else the bottom one (k = 1): one cos only */
        double mu = r >= 0.0 ? 2.0 * cos(phi) : 2.0 * cos(phi + 2.0943951023931954923);
        double r0[3] = { c00 - mu, c01, c02 }, r1[3] = { c01, c11 - mu, c12 }, r2[3] = { c02, c12, c22 - mu };
        double x[3][3];
        cpose__vec3_cross(r0, r1, x[0]);
        cpose__vec3_cross(r0, r2, x[1]);
        cpose__vec3_cross(r1, r2, x[2]);
        int best = 0;
        double nb = cpose__vec3_dot(x[0], x[0]);
        for (int k = 1; k < 3; ++k) {
            double nk = cpose__vec3_dot(x[k], x[k]);
            if (nk > nb) { nb = nk; best = k; }
        }
        if (nb > 0.0) {
            double v[3], u[3], t[3];
            double nv = sqrt(nb);
            for (int k = 0; k < 3; ++k) v[k] = x[best][k] / nv;
            /* u: unit vector orthogonal to v (cross v with the axis of its smallest component) */
            int ax = 0;
            if (fabs(v[1]) < fabs(v[ax])) ax = 1;
            if (fabs(v[2]) < fabs(v[ax])) ax = 2;
            double e[3] = { 0, 0, 0 };
            e[ax] = 1.0;
            cpose__vec3_cross(v, e, u);
            double nu = cpose_vec3_norm(u);
            for (int k = 0; k < 3; ++k) u[k] /= nu;
            cpose__vec3_cross(v, u, t);
            /* Q = [v u t], right-handed by construction */
            for (int k = 0; k < 3; ++k) {
                Q[3 * k + 0] = v[k];
                Q[3 * k + 1] = u[k];
                Q[3 * k + 2] = t[k];
            }
        }
    }
}

int cpose_sym3_eig(const double A[9], double w[3], double V[9])
{
    if (!A || !w) return CPOSE_ERR_INVALID_ARG;
    if (!cpose__all_finite(A, 9)) return CPOSE_ERR_NONFINITE;
    /* Symmetric part as given (lower triangle is used for consistency with cpose_sym_eig). */
    double m = cpose__max_abs(A, 9);
    double Q[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 }; /* eigenvector columns */
    double D[9]; /* V^T A V, scaled */
    if (m == 0.0) {
        w[0] = w[1] = w[2] = 0.0;
        if (V)
            for (int i = 0; i < 9; ++i) V[i] = Q[i];
        return CPOSE_OK;
    }
    double S[6] = { A[0] / m, A[3] / m, A[6] / m, A[4] / m, A[7] / m, A[8] / m };
    cpose__sym3_eig_closed_form(S, Q);
    /* D = Q^T S Q */
    {
        double SQ[9];
        for (int j = 0; j < 3; ++j) {
            double col[3] = { Q[j], Q[3 + j], Q[6 + j] }, y[3];
            sym3_apply(S, col, y);
            for (int i = 0; i < 3; ++i) SQ[3 * i + j] = y[i];
        }
        cpose_mat3_mul_tn(Q, SQ, D);
        D[3] = D[1] = 0.5 * (D[1] + D[3]);
        D[6] = D[2] = 0.5 * (D[2] + D[6]);
        D[7] = D[5] = 0.5 * (D[5] + D[7]);
    }
    /* Cyclic Jacobi polish (also solves the 2x2 complement block exactly in its first rotation). */
    int converged = 0;
    for (int sweep = 0; sweep < 20 && !converged; ++sweep) {
        converged = 1;
        static const int PQ[3][2] = { { 1, 2 }, { 0, 1 }, { 0, 2 } };
        for (int k = 0; k < 3; ++k) {
            int pp = PQ[k][0], qq = PQ[k][1];
            double apq = D[3 * pp + qq];
            double app = D[4 * pp], aqq = D[4 * qq];
            if (apq == 0.0) continue;
            /* negligible: |A| is scaled to ~1, so this perturbs no eigenvalue or residual */
            if (fabs(apq) <= 1e-2 * DBL_EPSILON) {
                D[3 * pp + qq] = D[3 * qq + pp] = 0.0;
                continue;
            }
            converged = 0;
            double c, s, t;
            cpose__jacobi_rot(app, aqq, apq, &c, &s, &t);
            D[4 * pp] = app - t * apq;
            D[4 * qq] = aqq + t * apq;
            D[3 * pp + qq] = D[3 * qq + pp] = 0.0;
            int rr = 3 - pp - qq;
            double arp = D[3 * rr + pp], arq = D[3 * rr + qq];
            D[3 * rr + pp] = D[3 * pp + rr] = c * arp - s * arq;
            D[3 * rr + qq] = D[3 * qq + rr] = s * arp + c * arq;
            for (int i = 0; i < 3; ++i) {
                double vp = Q[3 * i + pp], vq = Q[3 * i + qq];
                Q[3 * i + pp] = c * vp - s * vq;
                Q[3 * i + qq] = s * vp + c * vq;
            }
        }
    }
    if (!converged) return CPOSE_ERR_NO_CONVERGENCE;
    /* sort ascending */
    double d[3] = { D[0], D[4], D[8] };
    int idx[3] = { 0, 1, 2 };
    for (int i = 0; i < 2; ++i)
        for (int j = i + 1; j < 3; ++j)
            if (d[idx[j]] < d[idx[i]]) { int tmp = idx[i]; idx[i] = idx[j]; idx[j] = tmp; }
    for (int k = 0; k < 3; ++k) w[k] = d[idx[k]] * m;
    /* |lambda| <= 3 max|a_ij| can exceed DBL_MAX for entries near it: not representable */
    if (!cpose__all_finite(w, 3)) return CPOSE_ERR_NONFINITE;
    if (V) {
        for (int i = 0; i < 3; ++i)
            for (int k = 0; k < 3; ++k) V[3 * i + k] = Q[3 * i + idx[k]];
        /* Jacobi rotations have det +1 but the sort may be an odd permutation. */
        if (cpose_mat3_det(V) < 0.0)
            for (int i = 0; i < 3; ++i) V[3 * i + 2] = -V[3 * i + 2];
    }
    return CPOSE_OK;
}
