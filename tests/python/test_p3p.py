"""cpose.p3p (central P3P, src/gp3p/p3p.c) against an independent numpy oracle.

The oracle is Grunert's elimination written here from scratch: depths l2 = u l1, l3 = v l1, the two
distance ratios give two quadratics in u whose resultant is a quartic in v (numpy polynomial
arithmetic, np.roots), u follows linearly, l1 from one distance, and the pose from the camera
points by an SVD (Kabsch). Seeded random instances; degenerate inputs and statuses.
"""
import numpy as np
import pytest

import cpose
from cpose._common import lib
from geometry import quat_rotation as rotation

P = np.polynomial.Polynomial


def angle(R1, R2):
    M = R1.T @ R2
    s = np.linalg.norm([M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]]) / 2
    return np.arctan2(s, (np.trace(M) - 1) / 2)


def kabsch(X, Y):
    """R, t minimising |Y - (R X + t)| (rows are points)."""
    cx, cy = X.mean(0), Y.mean(0)
    U, _, Vt = np.linalg.svd((Y - cy).T @ (X - cx))
    D = np.diag([1, 1, np.sign(np.linalg.det(U @ Vt))])
    R = U @ D @ Vt
    return R, cy - R @ cx


def oracle_p3p(X, F):
    """All poses with the three points in front, by Grunert's quartic."""
    f = F / np.linalg.norm(F, axis=1)[:, None]
    ca, cb, cg = f[1] @ f[2], f[0] @ f[2], f[0] @ f[1]
    s23, s13, s12 = (np.sum((X[1] - X[2]) ** 2), np.sum((X[0] - X[2]) ** 2), np.sum((X[0] - X[1]) ** 2))
    v = P([0, 1])
    # E1: s13 (1 + u^2 - 2 u cg) - s12 (1 + v^2 - 2 v cb) = 0 ;  E2: s13 (u^2 + v^2 - 2 u v ca) - s23 (1 + v^2 - 2 v cb) = 0
    A1, B1, C1 = P([s13]), P([-2 * s13 * cg]), s13 - s12 * (1 + v * v - 2 * cb * v)
    A2, B2, C2 = P([s13]), -2 * s13 * ca * v, s13 * v * v - s23 * (1 + v * v - 2 * cb * v)
    res = (A1 * C2 - A2 * C1) ** 2 - (A1 * B2 - A2 * B1) * (B1 * C2 - B2 * C1)
    out = []
    for r in np.roots(res.coef[::-1]):
        if abs(r.imag) > 1e-7 * max(1, abs(r.real)) or r.real <= 0:
            continue
        vv = r.real
        den = (A2 * B1 - A1 * B2)(vv)
        if den == 0:
            continue
        uu = (A1 * C2 - A2 * C1)(vv) / den
        q = 1 + uu * uu - 2 * uu * cg
        if uu <= 0 or q <= 0:
            continue
        l1 = np.sqrt(s12 / q)
        lam = l1 * np.array([1, uu, vv])
        R, t = kabsch(X, lam[:, None] * f)
        # keep only true solutions (the quartic's roots are only ~1e-10 accurate)
        Y = X @ R.T + t
        if np.max(np.linalg.norm(np.cross(Y, f), axis=1) / np.linalg.norm(Y, axis=1)) < 1e-6:
            out.append((R, t))
    return out


def instance(rng, half=250.0):
    R, t = rotation(rng), rng.uniform(-half, half, 3)
    Pc = rng.uniform(-half, half, (3, 3))
    X = (Pc - t) @ R  # R^T (P - t) row-wise
    return X, Pc, R, t


def pose_distance(a, b, scale):
    return angle(a[0], b[0]) + np.linalg.norm(a[1] - b[1]) / scale


def test_random_against_oracle(rng):
    same = 0
    n = 400
    for _ in range(n):
        X, F, R, t = instance(rng)
        got = [(p.R, p.t) for p in cpose.p3p(X, F)]
        ref = oracle_p3p(X, F)
        # ground truth always among the returned poses, to near machine precision
        assert min(pose_distance(g, (R, t), 250.0) for g in got) < 1e-9
        if len(got) == len(ref) and all(min(pose_distance(g, r, 250.0) for r in ref) < 1e-6 for g in got):
            same += 1
    assert same >= n - 2, f"solution sets differ from the oracle on {n - same} of {n}"


def test_returned_poses_valid(rng):
    for _ in range(300):
        X, F, _, _ = instance(rng)
        F = F * rng.uniform(0.01, 100.0, (3, 1))  # bearings need not be unit
        for p in cpose.p3p(X, F):
            assert np.abs(p.R.T @ p.R - np.eye(3)).max() < 1e-14
            assert np.linalg.det(p.R) > 0
            Y = X @ p.R.T + p.t
            cosang = np.sum(Y * F, axis=1) / (np.linalg.norm(Y, axis=1) * np.linalg.norm(F, axis=1))
            assert np.all(cosang > 1 - 1e-18 - 1e-15)  # in front and aligned
            sinang = np.linalg.norm(np.cross(Y, F), axis=1) / (np.linalg.norm(Y, axis=1) * np.linalg.norm(F, axis=1))
            assert sinang.max() < 1e-10


def test_at_most_four_and_deterministic(rng):
    for _ in range(100):
        X, F, _, _ = instance(rng)
        a, b = cpose.p3p(X, F), cpose.p3p(X.tolist(), F.tolist())
        assert len(a) <= 4 and len(a) == len(b)
        for p, q in zip(a, b):
            assert np.array_equal(p.R, q.R) and np.array_equal(p.t, q.t)


def test_statuses():
    X = np.array([[1.0, 2, 3], [-1, 0, 4], [2, -2, 5]])
    F = X + [0, 0, 3]
    assert len(cpose.p3p(X, F)) >= 1
    for bad in (np.nan, np.inf, -np.inf):
        Xb = X.copy()
        Xb[1, 2] = bad
        with pytest.raises(cpose.Error) as e:
            cpose.p3p(Xb, F)
        assert e.value.status == lib.CPOSE_ERR_NONFINITE
        Fb = F.copy()
        Fb[2, 0] = bad
        with pytest.raises(cpose.Error) as e:
            cpose.p3p(X, Fb)
        assert e.value.status == lib.CPOSE_ERR_NONFINITE
    degenerate = [
        (X, np.vstack([F[0], np.zeros(3), F[2]])),                  # zero bearing
        (X, np.vstack([F[0], F[1], 3.0 * F[0]])),                   # parallel bearings
        (np.vstack([X[0], X[0], X[2]]), F),                          # coincident points
        (np.vstack([X[0], X[1], 0.3 * X[0] + 0.7 * X[1]]), F),       # collinear points
    ]
    for Xd, Fd in degenerate:
        with pytest.raises(cpose.Error) as e:
            cpose.p3p(Xd, Fd)
        assert e.value.status == lib.CPOSE_ERR_DEGENERATE
    with pytest.raises(ValueError):
        cpose.p3p(X[:2], F)
    with pytest.raises(ValueError):
        cpose.p3p(X, F.ravel())


def test_narrow_field_of_view(rng):
    # a small triangle far away (bearings ~1e-3 rad apart): the d = 1 - cos form keeps it accurate
    for _ in range(100):
        R = rotation(rng)
        Pc = np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), 1000.0]) + rng.uniform(-0.5, 0.5, (3, 3))
        t = rng.uniform(-5, 5, 3)
        X = (Pc - t) @ R
        got = cpose.p3p(X, Pc)
        assert min(angle(p.R, R) for p in got) < 1e-9
