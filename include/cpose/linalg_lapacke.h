/* cpose/linalg_lapacke.h - optional LAPACKE backend of selected linalg kernels.
 *
 * Only in the separate library cpose_lapacke, built with -DCPOSE_WITH_LAPACKE=ON (links LAPACKE and
 * OpenBLAS); the core cpose library never depends on LAPACK and the umbrella header cpose.h does not
 * include this file. Same conventions and statuses as the core kernels in linalg.h.
 */
#ifndef CPOSE_LINALG_LAPACKE_H
#define CPOSE_LINALG_LAPACKE_H

#include "linalg.h"

#ifdef __cplusplus
extern "C" {
#endif

/* As cpose_sym_eig (n <= CPOSE_SYMEIG_MAX_N, lower triangle read, eigenvalues ascending, V columns,
 * V may be NULL) through LAPACKE_dsyev. CPOSE_ERR_NO_CONVERGENCE if dsyev reports info > 0. */
int cpose_sym_eig_lapacke(const double *A, int n, double *w, double *V);

#ifdef __cplusplus
}
#endif
#endif /* CPOSE_LINALG_LAPACKE_H */
