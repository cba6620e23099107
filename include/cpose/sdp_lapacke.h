/* cpose/sdp_lapacke.h - cpose_relpose_sdp with the LAPACKE eigen backend.
 *
 * Only in the separate library cpose_lapacke, built with -DCPOSE_WITH_LAPACKE=ON (links LAPACKE and
 * OpenBLAS); the core cpose library never depends on LAPACK and the umbrella header cpose.h does not
 * include this file.
 */
#ifndef CPOSE_SDP_LAPACKE_H
#define CPOSE_SDP_LAPACKE_H

#include "sdp.h"

#ifdef __cplusplus
extern "C" {
#endif

/* As cpose_relpose_sdp (same arguments, statuses, report and guarantees). With opt->use_lapacke
 * nonzero, the symmetric eigen-decompositions of the certificate (the eigenpairs below the margin in
 * the first-order search, the smallest eigenvalue of the 30 x 30 certificate, the start of the
 * interior-point stage) and of the moment ADMM go through LAPACKE_dsyevr (RANGE = 'V' for the
 * partial ones); otherwise the core kernels are used, bit-identical to cpose_relpose_sdp. No heap: the
 * column-major *_work interface with fixed-size workspaces. */
int cpose_relpose_sdp_lapacke(const double *x1, const double *x2, size_t n, const cpose_sdp_options *opt,
                              cpose_relpose_result *res, cpose_sdp_report *rep);

#ifdef __cplusplus
}
#endif
#endif /* CPOSE_SDP_LAPACKE_H */
