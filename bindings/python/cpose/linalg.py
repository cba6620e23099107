"""numpy wrappers of the small dense linear-algebra kernels (include/cpose/linalg.h)."""
import numpy as np

from ._common import Pose, as_array, check, dptr, ffi, lib

__all__ = ["eig", "sym_eig", "sym3_eig", "nullspace", "svd", "lu_solve", "kabsch", "nearest_rotation"]


def _square(A, nmax, name):
    A = as_array(A, (None, None), name)
    n = A.shape[0]
    if A.shape[1] != n or not 1 <= n <= nmax:
        raise ValueError(f"{name}: expected a square matrix of size 1..{nmax}, got {A.shape}")
    return A, n


def eig(A):
    """Eigenvalues w (complex, (n,)) and unit eigenvectors V (n,n) of a real square matrix, n <= 16.

    Column j of V is the eigenvector of w[j] when w[j] is real, zero for complex eigenvalues.
    Complex pairs are adjacent, positive imaginary part first.
    """
    A, n = _square(A, lib.CPOSE_EIG_MAX_N, "A")
    wr, wi, V = np.empty(n), np.empty(n), np.empty((n, n))
    check(lib.cpose_eig(dptr(A), n, dptr(wr), dptr(wi), dptr(V)), "cpose_eig")
    return wr + 1j * wi, V


def sym_eig(A):
    """Eigenvalues (ascending) and orthonormal eigenvectors (columns) of a symmetric matrix, n <= 32.

    Only the lower triangle of A is read."""
    A, n = _square(A, lib.CPOSE_SYMEIG_MAX_N, "A")
    w, V = np.empty(n), np.empty((n, n))
    check(lib.cpose_sym_eig(dptr(A), n, dptr(w), dptr(V)), "cpose_sym_eig")
    return w, V


def sym3_eig(A):
    """Closed-form eigen-decomposition of a symmetric 3x3 matrix: w ascending, V right-handed."""
    A = as_array(A, (3, 3), "A")
    w, V = np.empty(3), np.empty((3, 3))
    check(lib.cpose_sym3_eig(dptr(A), dptr(w), dptr(V)), "cpose_sym3_eig")
    return w, V


def svd(A):
    """One-sided Jacobi SVD of an m x n matrix (m <= 32, n <= 16): s (n,) descending, V (n,n).

    A = U diag(s) V^T; when m < n the trailing n - m singular values are 0."""
    A = as_array(A, (None, None), "A")
    m, n = A.shape
    if not (1 <= m <= lib.CPOSE_SVD_MAX_M and 1 <= n <= lib.CPOSE_SVD_MAX_N):
        raise ValueError(f"A: expected m <= {lib.CPOSE_SVD_MAX_M}, n <= {lib.CPOSE_SVD_MAX_N}, got {A.shape}")
    s, V = np.empty(n), np.empty((n, n))
    check(lib.cpose_svd_jacobi(dptr(A), m, n, dptr(s), dptr(V)), "cpose_svd_jacobi")
    return s, V


def nullspace(A, k):
    """Orthonormal basis (n,k) of the k-dimensional numerical null space of A, and all n singular values."""
    A = as_array(A, (None, None), "A")
    m, n = A.shape
    if not (1 <= m <= lib.CPOSE_SVD_MAX_M and 1 <= n <= lib.CPOSE_SVD_MAX_N):
        raise ValueError(f"A: expected m <= {lib.CPOSE_SVD_MAX_M}, n <= {lib.CPOSE_SVD_MAX_N}, got {A.shape}")
    k = int(k)
    basis, sv = np.empty((n, max(k, 1))), np.empty(n)
    check(lib.cpose_nullspace(dptr(A), m, n, k, dptr(basis), dptr(sv)), "cpose_nullspace")
    return basis, sv


def lu_solve(A, b):
    """Solve A x = b (A n x n, n <= 16; b (n,) or (n, nrhs)) by LU with partial pivoting.

    Returns (x, rcond) with rcond the estimated reciprocal 1-norm condition number. Raises
    cpose.Error (CPOSE_ERR_SINGULAR) when A is singular to working precision (rcond < eps)."""
    A, n = _square(A, lib.CPOSE_LU_MAX_N, "A")
    LU = A.copy()
    B = np.array(b, dtype=np.float64, order="C", copy=True)
    if B.shape[0] != n or B.ndim not in (1, 2):
        raise ValueError(f"b: expected shape ({n},) or ({n}, nrhs), got {B.shape}")
    nrhs = 1 if B.ndim == 1 else B.shape[1]
    piv = ffi.new("int[]", n)
    rcond = ffi.new("double *")
    check(lib.cpose_lu_factor(dptr(LU), n, piv, rcond), "cpose_lu_factor")
    check(lib.cpose_lu_solve(dptr(LU), n, piv, dptr(B), nrhs), "cpose_lu_solve")
    return B, float(rcond[0])


def nearest_rotation(A):
    """Nearest rotation (polar factor with det +1) of a 3x3 matrix."""
    A = as_array(A, (3, 3), "A")
    R = np.empty((3, 3))
    check(lib.cpose_mat3_nearest_rotation(dptr(A), dptr(R)), "cpose_mat3_nearest_rotation")
    return R


def kabsch(P, Q):
    """Rigid alignment Q ~ R P + t of (n,3) point sets (n >= 3, not collinear): returns a Pose."""
    P = as_array(P, (None, 3), "P")
    Q = as_array(Q, (P.shape[0], 3), "Q")
    R, t = np.empty((3, 3)), np.empty(3)
    check(lib.cpose_kabsch(dptr(P), dptr(Q), P.shape[0], dptr(R), dptr(t)), "cpose_kabsch")
    return Pose(R, t)

