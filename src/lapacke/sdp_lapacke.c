/* cpose_relpose_sdp_lapacke: the SDP pipeline (src/sdp/relpose_sdp.c) with its symmetric
 * eigen-decompositions through LAPACKE_dsyevr (MRRR). Column-major *_work calls with workspaces on the
 * stack (no allocation; the row-major LAPACKE wrappers would transpose through malloc): A is
 * symmetric, so its row-major storage is its column-major storage; Z comes back column-major. */
#include <float.h>
#include <lapacke.h>
#include <math.h>

#include <cpose/linalg.h>
#include <cpose/sdp_lapacke.h>

#include "sdp/sdp_internal.h"

enum { NMAX = CPOSE_SYMEIG_MAX_N };

/* Eigenpairs with eigenvalue in (vl, vu] (range 'V') or all (range 'A'); m receives their number. */
static int dsyevr_call(const double *A, int n, char range, double vl, double vu, double *w, double *V, int *m)
{
    double a[NMAX * NMAX], z[NMAX * NMAX], work[26 * NMAX];
    lapack_int iwork[10 * NMAX], isuppz[2 * NMAX], mm = 0;
    if (!A || !w || n < 1 || n > NMAX) return CPOSE_ERR_INVALID_ARG;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j <= i; ++j) {
            double v = A[n * i + j];
            if (!isfinite(v)) return CPOSE_ERR_NONFINITE;
            a[n * j + i] = v; /* column-major lower triangle = row-major lower triangle transposed */
            a[n * i + j] = v;
        }
    lapack_int info = LAPACKE_dsyevr_work(LAPACK_COL_MAJOR, V ? 'V' : 'N', range, 'L', n, a, n, vl, vu, 1, n,
                                          0.0, &mm, w, z, n, isuppz, work, 26 * NMAX, iwork, 10 * NMAX);
    if (info < 0) return CPOSE_ERR_INVALID_ARG;
    if (info > 0) return CPOSE_ERR_NO_CONVERGENCE;
    if (V)
        for (int j = 0; j < mm; ++j)
            for (int i = 0; i < n; ++i) V[n * i + j] = z[n * j + i];
    *m = (int)mm;
    return CPOSE_OK;
}

static int sym_eig_dsyevr(const double *A, int n, double *w, double *V)
{
    int m = 0;
    int st = dsyevr_call(A, n, 'A', 0.0, 0.0, w, V, &m);
    if (st < 0) return st;
    return m == n ? CPOSE_OK : CPOSE_ERR_NO_CONVERGENCE;
}

static int eig_below_dsyevr(const double *A, int n, double thresh, double *w, double *V, int *k)
{
    *k = 0;
    if (!A || n < 1 || n > NMAX) return CPOSE_ERR_INVALID_ARG;
    double amax = 0.0;
    for (int i = 0; i < n * n; ++i) {
        double v = fabs(A[i]);
        if (!(v <= DBL_MAX)) return CPOSE_ERR_NONFINITE;
        amax = v > amax ? v : amax;
    }
    /* (vl, thresh] with vl below every eigenvalue (|lambda| <= n max |a_ij|) */
    double vl = -(n * amax + 1.0) * 2.0;
    if (!(vl < thresh)) return CPOSE_OK;
    return dsyevr_call(A, n, 'V', vl, thresh, w, V, k);
}

int cpose_relpose_sdp_lapacke(const double *x1, const double *x2, size_t n, const cpose_sdp_options *opt,
                              cpose_relpose_result *res, cpose_sdp_report *rep)
{
    const cpose__sdp_backend core = {cpose_sym_eig, cpose__sdp_eig_below, 1};
    const cpose__sdp_backend lap = {sym_eig_dsyevr, eig_below_dsyevr, 1};
    return cpose__relpose_sdp_run(x1, x2, n, opt, res, rep, (opt && opt->use_lapacke) ? &lap : &core);
}
