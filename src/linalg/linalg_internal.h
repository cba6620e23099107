/* Internal helpers shared by the src/linalg kernels (not part of the public API). */
#ifndef CPOSE_LINALG_INTERNAL_H
#define CPOSE_LINALG_INTERNAL_H

#include <cpose/linalg.h>

/* 1 if all n entries are finite (no NaN/Inf), else 0. */
int cpose__all_finite(const double *a, int n);

/* Max |a_i| over n entries (0 for n <= 0). */
double cpose__max_abs(const double *a, int n);

/* Symmetric Jacobi rotation annihilating the (p,q) entry of a symmetric matrix with diagonal
 * app, aqq and off-diagonal apq != 0 (Rutishauser's stable formulas): returns c, s, t with
 * app' = app - t apq, aqq' = aqq + t apq. */
void cpose__jacobi_rot(double app, double aqq, double apq, double *c, double *s, double *t);

#endif
