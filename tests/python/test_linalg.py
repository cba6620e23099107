"""The linalg kernels through the cffi binding, against numpy/scipy."""
import numpy as np
import pytest
import scipy.linalg

import cpose
from cpose import linalg

EPS = np.finfo(float).eps


def _rand_orth(rng, n):
    q, r = np.linalg.qr(rng.standard_normal((n, n)))
    return q * np.sign(np.diag(r))


def test_sym3_eig_vs_numpy(rng):
    worst_w = worst_res = 0.0
    for t in range(2000):
        Q = _rand_orth(rng, 3)
        d = rng.standard_normal(3)
        if t % 3 == 1:
            d = np.array([1.0, 1.0, 1.0 + 1e-12])  # nearly repeated
        if t % 3 == 2:
            d[1] = d[0]  # repeated
        A = (Q * d) @ Q.T
        A = 0.5 * (A + A.T)
        w, V = cpose.sym3_eig(A)
        wn = np.linalg.eigvalsh(A)
        nA = np.linalg.norm(A)
        worst_w = max(worst_w, np.max(np.abs(w - wn)) / nA)
        worst_res = max(worst_res, np.linalg.norm(A @ V - V * w) / nA)
        assert np.allclose(V.T @ V, np.eye(3), atol=4e-15, rtol=0)
        assert np.linalg.det(V) > 0
    assert worst_w < 4e-15
    assert worst_res < 4e-15


def test_sym_eig_vs_numpy(rng):
    for n in range(1, 33):
        A = rng.standard_normal((n, n))
        A = A + A.T
        w, V = linalg.sym_eig(A)
        wn = np.linalg.eigvalsh(A)
        nA = np.linalg.norm(A)
        assert np.max(np.abs(w - wn)) < 1e-14 * nA
        assert np.linalg.norm(A @ V - V * w) < 1e-14 * nA
        assert np.allclose(V.T @ V, np.eye(n), atol=1e-14, rtol=0)
    # only the lower triangle is read
    A = np.tril(rng.standard_normal((5, 5)))
    w, _ = cpose.sym_eig(A)
    full = A + np.tril(A, -1).T
    assert np.allclose(w, np.linalg.eigvalsh(full), atol=1e-14, rtol=0)


def _match(a, b):
    """max distance after greedy matching of two eigenvalue sets"""
    b = list(b)
    worst = 0.0
    for x in a:
        j = int(np.argmin([abs(x - y) for y in b]))
        worst = max(worst, abs(x - b[j]))
        b.pop(j)
    return worst


def test_eig_vs_numpy(rng):
    for t in range(400):
        n = 1 + t % 16
        A = rng.standard_normal((n, n))
        if t % 4 == 1:  # graded entries
            A *= 10.0 ** rng.uniform(-4, 4, (n, n))
        w, V = cpose.eig(A)
        wn = np.linalg.eigvals(A)
        nA = np.linalg.norm(A)
        # eigenvalue condition numbers from numpy's left/right eigenvectors bound the difference
        wl, vl, vr = scipy.linalg.eig(A, left=True, right=True)
        s = np.abs(np.sum(vl.conj() * vr, axis=0)) / (np.linalg.norm(vl, axis=0) * np.linalg.norm(vr, axis=0))
        assert _match(w, wn) < 1e3 * n * EPS * nA / max(np.min(s), 1e-12)
        real = np.abs(w.imag) == 0
        Vr = V[:, real]
        assert np.allclose(np.linalg.norm(Vr, axis=0), 1.0, atol=1e-14)
        assert np.all(V[:, ~real] == 0)
        res = np.linalg.norm(A @ Vr - Vr * w[real].real, axis=0)
        assert np.all(res < 1e3 * n * EPS * nA)


def test_eig_complex_pairs_and_defective():
    w, V = cpose.eig([[0.0, -2.0], [2.0, 0.0]])
    assert np.allclose(w, [2j, -2j], atol=1e-15)
    assert np.all(V == 0)
    J = np.diag(np.full(5, 3.0)) + np.diag(np.ones(4), 1)  # Jordan block
    w, _ = cpose.eig(J)
    assert np.max(np.abs(w - 3.0)) < 4 * (EPS * 4) ** 0.2


def test_nullspace_9x10_vs_scipy(rng):
    for rank in (6, 7, 8, 9):
        A = rng.standard_normal((9, rank)) @ rng.standard_normal((rank, 10))
        k = 10 - rank
        N, sv = cpose.nullspace(A, k)
        assert N.shape == (10, k)
        assert np.allclose(N.T @ N, np.eye(k), atol=1e-14, rtol=0)
        assert np.linalg.norm(A @ N) < 1e-14 * np.linalg.norm(A)
        Ns = scipy.linalg.null_space(A)
        assert Ns.shape[1] == k
        # subspace angle
        assert np.max(scipy.linalg.subspace_angles(N, Ns)) < 1e-12
        assert np.allclose(sv[:9], np.linalg.svd(A, compute_uv=False), atol=1e-14 * sv[0], rtol=0)


def test_svd_and_lu_solve(rng):
    A = rng.standard_normal((20, 7))
    s, V = cpose.svd(A)
    assert np.allclose(s, np.linalg.svd(A, compute_uv=False), atol=1e-14 * s[0], rtol=0)
    assert np.allclose(np.linalg.norm(A @ V, axis=0), s, atol=1e-14 * s[0], rtol=0)
    M = rng.standard_normal((16, 16))
    b = rng.standard_normal((16, 3))
    x, rcond = cpose.lu_solve(M, b)
    assert np.allclose(x, np.linalg.solve(M, b), rtol=0, atol=1e-12 * np.max(np.abs(x)))
    true = 1.0 / (np.linalg.norm(M, 1) * np.linalg.norm(np.linalg.inv(M), 1))
    assert true * (1 - 1e-10) <= rcond <= 10 * true


def test_kabsch_and_rotation(rng):
    R = _rand_orth(rng, 3)
    if np.linalg.det(R) < 0:
        R[:, 0] = -R[:, 0]
    P = rng.standard_normal((6, 3))
    t = rng.standard_normal(3)
    pose = cpose.kabsch(P, P @ R.T + t)
    assert np.allclose(pose.R, R, atol=1e-14) and np.allclose(pose.t, t, atol=1e-14)
    assert np.allclose(cpose.nearest_rotation(R @ np.diag([3.0, 2.0, 1.0])), R, atol=1e-14)


def test_errors():
    with pytest.raises(cpose.Error) as e:
        cpose.eig([[1.0, np.nan], [0.0, 1.0]])
    assert e.value.status == cpose.lib.CPOSE_ERR_NONFINITE
    with pytest.raises(cpose.Error):
        cpose.sym3_eig(np.full((3, 3), np.inf))
    with pytest.raises(cpose.Error) as e:
        cpose.lu_solve([[1.0, 2.0], [2.0, 4.0]], [1.0, 1.0])
    assert e.value.status == cpose.lib.CPOSE_ERR_SINGULAR
    with pytest.raises(cpose.Error) as e:
        cpose.nullspace(np.ones((3, 4)), 0)
    assert e.value.status == cpose.lib.CPOSE_ERR_INVALID_ARG
    with pytest.raises(ValueError):
        cpose.eig(np.zeros((17, 17)))
    with pytest.raises(cpose.Error) as e:
        cpose.kabsch(np.zeros((3, 3)), np.zeros((3, 3)))
    assert e.value.status == cpose.lib.CPOSE_ERR_DEGENERATE
