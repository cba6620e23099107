/* The SMR model of Chesi's relaxation (Section III-B/C): the basis y = q(r) (x) t, P, the affine Gram
 * space and the moment-consistent subspace, and small dense helpers on 30 x 30 matrices. */
#include <math.h>

#include <cpose/linalg.h>

#include "sdp/sdp_internal.h"

void cpose__sdp_y(const double r[4], const double t[3], double y[30])
{
    for (int k = 0; k < 10; ++k) {
        double q = r[cpose__sdp_qpair[k][0]] * r[cpose__sdp_qpair[k][1]];
        for (int j = 0; j < 3; ++j) y[3 * k + j] = q * t[j];
    }
}

void cpose__sdp_omega(const double r[4], double R[9])
{
    double w = r[0], x = r[1], y = r[2], z = r[3];
    R[0] = w * w + x * x - y * y - z * z;
    R[1] = 2.0 * (x * y - w * z);
    R[2] = 2.0 * (x * z + w * y);
    R[3] = 2.0 * (x * y + w * z);
    R[4] = w * w - x * x + y * y - z * z;
    R[5] = 2.0 * (y * z - w * x);
    R[6] = 2.0 * (x * z - w * y);
    R[7] = 2.0 * (y * z + w * x);
    R[8] = w * w - x * x - y * y + z * z;
}

void cpose__sdp_quat_from_rot(const double R[9], double r[4])
{
    /* Shepperd: pivot on the largest of the four squared components (no cancellation). */
    double tr = R[0] + R[4] + R[8];
    double c[4] = {1.0 + tr, 1.0 + R[0] - R[4] - R[8], 1.0 - R[0] + R[4] - R[8], 1.0 - R[0] - R[4] + R[8]};
    int k = 0;
    for (int i = 1; i < 4; ++i)
        if (c[i] > c[k]) k = i;
    double s = 0.5 / sqrt(c[k]);
    switch (k) {
    case 0:
        r[0] = 0.25 / s; r[1] = (R[7] - R[5]) * s; r[2] = (R[2] - R[6]) * s; r[3] = (R[3] - R[1]) * s;
        break;
    case 1:
        r[1] = 0.25 / s; r[0] = (R[7] - R[5]) * s; r[2] = (R[1] + R[3]) * s; r[3] = (R[2] + R[6]) * s;
        break;
    case 2:
        r[2] = 0.25 / s; r[0] = (R[2] - R[6]) * s; r[1] = (R[1] + R[3]) * s; r[3] = (R[5] + R[7]) * s;
        break;
    default:
        r[3] = 0.25 / s; r[0] = (R[3] - R[1]) * s; r[1] = (R[2] + R[6]) * s; r[2] = (R[5] + R[7]) * s;
        break;
    }
    double n = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
    double sg = r[0] < 0.0 ? -1.0 : 1.0;
    for (int i = 0; i < 4; ++i) r[i] *= sg / n;
}

void cpose__sdp_build_P(const double Rd[81], double P[900], double B[270])
{
    /* B = Rd L from the sparse columns of L; P = B^T B is PSD by construction and its accuracy is that
     * of the square root (better than forming L^T C L). */
    double Bl[270];
    double *b = B ? B : Bl;
    for (int i = 0; i < 9; ++i)
        for (int c = 0; c < 30; ++c) {
            double s = 0.0;
            for (int k = cpose__sdp_Lcol_start[c]; k < cpose__sdp_Lcol_start[c + 1]; ++k)
                s += Rd[9 * i + cpose__sdp_Lcol_row[k]] * cpose__sdp_Lcol_val[k];
            b[30 * i + c] = s;
        }
    for (int i = 0; i < 30; ++i)
        for (int j = i; j < 30; ++j) {
            double s = 0.0;
            for (int k = 0; k < 9; ++k) s += b[30 * k + i] * b[30 * k + j];
            P[30 * i + j] = s;
            P[30 * j + i] = s;
        }
}

double cpose__sdp_quad(const double A[900], const double x[30])
{
    double s = 0.0;
    for (int i = 0; i < 30; ++i) {
        double r = 0.0;
        for (int j = 0; j < 30; ++j) r += A[30 * i + j] * x[j];
        s += x[i] * r;
    }
    return s;
}

/* Sum over the ordered entries of class c of M. */
static double class_sum(const double M[900], int c)
{
    double s = 0.0;
    for (int k = cpose__sdp_class_start[c]; k < cpose__sdp_class_start[c + 1]; ++k) {
        int p = cpose__sdp_class_pair[k], i = p / 30, j = p % 30;
        s += (i == j) ? M[p] : 2.0 * M[p];
    }
    return s;
}

static void class_add(double M[900], int c, double mu)
{
    for (int k = cpose__sdp_class_start[c]; k < cpose__sdp_class_start[c + 1]; ++k) {
        int p = cpose__sdp_class_pair[k], i = p / 30, j = p % 30;
        M[30 * i + j] += mu;
        if (i != j) M[30 * j + i] += mu;
    }
}

void cpose__sdp_class_rhs(const double P[900], double a, double b[210])
{
    for (int c = 0; c < 210; ++c) b[c] = a * class_sum(P, c);
    /* S is diagonal: entry (i, i) lies in class_of[i][i]. */
    for (int i = 0; i < 30; ++i) b[cpose__sdp_class_of[i][i]] -= cpose__sdp_S_diag[i];
}

void cpose__sdp_project_gram(double G[900], const double b[210])
{
    for (int c = 0; c < 210; ++c) class_add(G, c, (b[c] - class_sum(G, c)) / cpose__sdp_class_size[c]);
}

void cpose__sdp_project_moment(double X[900])
{
    for (int c = 0; c < 210; ++c) {
        double z = class_sum(X, c) / cpose__sdp_class_size[c];
        for (int k = cpose__sdp_class_start[c]; k < cpose__sdp_class_start[c + 1]; ++k) {
            int p = cpose__sdp_class_pair[k], i = p / 30, j = p % 30;
            X[30 * i + j] = z;
            X[30 * j + i] = z;
        }
    }
}

double cpose__sdp_gram_residual(const double G[900], const double b[210])
{
    double m = 0.0;
    for (int c = 0; c < 210; ++c) {
        double d = fabs(class_sum(G, c) - b[c]);
        if (d > m) m = d;
    }
    return m;
}

int cpose__sdp_chol_ok(const double A[900], double shift)
{
    double Lc[900];
    for (int i = 0; i < 30; ++i) {
        for (int j = 0; j <= i; ++j) {
            double s = A[30 * i + j] + (i == j ? shift : 0.0);
            for (int k = 0; k < j; ++k) s -= Lc[30 * i + k] * Lc[30 * j + k];
            if (i == j) {
                if (!(s > 0.0)) return 0;
                Lc[30 * i + i] = sqrt(s);
            } else {
                Lc[30 * i + j] = s / Lc[30 * j + j];
            }
        }
    }
    return 1;
}

double cpose__sdp_zero_residual(const double Q[900])
{
    double s = 0.0;
    for (int c = 0; c < 210; ++c) s += fabs(class_sum(Q, c));
    return s;
}
