/* LAPACKE backend of the symmetric eigenproblem (dsyev, QL/QR on the tridiagonal form). */
#include <lapacke.h>
#include <math.h>

#include <cpose/linalg_lapacke.h>

int cpose_sym_eig_lapacke(const double *A, int n, double *w, double *V)
{
    if (!A || !w || n < 1 || n > CPOSE_SYMEIG_MAX_N) return CPOSE_ERR_INVALID_ARG;
    double a[CPOSE_SYMEIG_MAX_N * CPOSE_SYMEIG_MAX_N];
    for (int i = 0; i < n; ++i)
        for (int j = 0; j <= i; ++j) {
            double v = A[i * n + j];
            if (!isfinite(v)) return CPOSE_ERR_NONFINITE;
            a[i * n + j] = v;
            a[j * n + i] = v; /* dsyev reads only 'L', but keep the copy fully defined */
        }
    lapack_int info = LAPACKE_dsyev(LAPACK_ROW_MAJOR, V ? 'V' : 'N', 'L', n, a, n, w);
    if (info < 0) return CPOSE_ERR_INVALID_ARG;
    if (info > 0) return CPOSE_ERR_NO_CONVERGENCE;
    if (V)
        for (int i = 0; i < n * n; ++i) V[i] = a[i];
    return CPOSE_OK;
}
