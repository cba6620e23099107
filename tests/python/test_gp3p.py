"""gP3P through the Python binding, against an independent numpy oracle.

The oracle does not share the homography method: it parametrises the points along their lines,
p_i = x_i + l_i d_i, solves the distance constraints |p_i - p_j| = |P_i - P_j| by 1-D root bracketing
in l_1 (l_2, l_3 in closed form on each of the four branches), and gets each pose by Kabsch.
"""
import numpy as np
import poselib
import pytest
from scipy.optimize import brentq

import cpose
from geometry import quat_rotation as rotation


# ---- instances (the paper's protocol) ------------------------------------------------------------
def instance(rng, central=False):
    pc = rng.uniform(-250, 250, (3, 3))
    if central:
        d = pc / np.linalg.norm(pc, axis=1, keepdims=True)
        x = np.zeros((3, 3))
    else:
        d = rng.standard_normal((3, 3))
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        x = pc - rng.uniform(0, 100, (3, 1)) * d
    m = np.cross(x, d)
    R = rotation(rng)
    t = rng.uniform(-250, 250, 3)
    pw = (pc - t) @ R
    return pw, d, m, x, R, t


def lines_and_motion(rng, pc, d):
    """Lines through camera points pc along unit d (reference points behind by U[0, 100]) and a
    random motion: world points, moments, R, t."""
    x = pc - rng.uniform(0, 100, (3, 1)) * d
    R, t = rotation(rng), rng.uniform(-250, 250, 3)
    return (pc - t) @ R, np.cross(x, d), R, t


# ---- oracle --------------------------------------------------------------------------------------
def incidence(pose_R, pose_t, pw, d, m):
    """Relative distance of each transformed point from its line (d x p + m = 0)."""
    pc = pw @ pose_R.T + pose_t
    r = np.cross(d, pc) + m
    return np.linalg.norm(r, axis=1) / (np.linalg.norm(d, axis=1) * (500.0 + np.linalg.norm(pc, axis=1)))


def kabsch(P, Q):
    cp, cq = P.mean(0), Q.mean(0)
    U, _, Vt = np.linalg.svd((Q - cq).T @ (P - cp))
    S = np.diag([1, 1, np.sign(np.linalg.det(U @ Vt))])
    R = U @ S @ Vt
    return R, cq - R @ cp


def oracle_poses(pw, d, m, samples=6000):
    d = d / np.linalg.norm(d, axis=1, keepdims=True)
    x = np.cross(d, m)                     # foot points (m = x × d)
    D2 = {(i, j): np.sum((pw[i] - pw[j]) ** 2) for i, j in [(0, 1), (0, 2), (1, 2)]}

    def branch(l1, j):  # works on scalars and arrays of l1
        u = x[0] + np.multiply.outer(l1, d[0]) - x[j]
        beta = u @ d[j]
        disc = beta * beta - np.sum(u * u, axis=-1) + D2[(0, j)]
        return beta, disc

    def g(l1, s2, s3):
        b2, q2 = branch(l1, 1)
        b3, q3 = branch(l1, 2)
        l2 = b2 + s2 * np.sqrt(np.maximum(q2, 0.0))
        l3 = b3 + s3 * np.sqrt(np.maximum(q3, 0.0))
        r = x[1] + np.multiply.outer(l2, d[1]) - x[2] - np.multiply.outer(l3, d[2])
        return np.sum(r * r, axis=-1) - D2[(1, 2)]

    # l1 interval where both discriminants are >= 0: disc_j(l1) is a concave quadratic in l1
    lo, hi = -np.inf, np.inf
    for j in (1, 2):
        dd = d[0] - (d[j] @ d[0]) * d[j]          # disc = -|dd|^2 l1^2 + ... (projection off d_j)
        w0 = x[0] - x[j] - (d[j] @ (x[0] - x[j])) * d[j]
        A, B, C = -(dd @ dd), -2 * (dd @ w0), D2[(0, j)] - w0 @ w0
        disc = B * B - 4 * A * C
        if disc < 0 or A == 0:
            return []
        r = np.sort(np.roots([A, B, C]).real)
        lo, hi = max(lo, r[0]), min(hi, r[1])
    if not lo < hi:
        return []
    grid = np.linspace(lo, hi, samples)
    poses = []
    for s2 in (-1, 1):
        for s3 in (-1, 1):
            vals = g(grid, s2, s3)
            for k in np.nonzero(np.sign(vals[:-1]) * np.sign(vals[1:]) < 0)[0]:
                l1 = brentq(lambda l: float(g(l, s2, s3)), grid[k], grid[k + 1], xtol=1e-14, rtol=1e-15, maxiter=200)
                b2, q2 = branch(l1, 1)
                b3, q3 = branch(l1, 2)
                lam = [l1, b2 + s2 * np.sqrt(max(float(q2), 0)), b3 + s3 * np.sqrt(max(float(q3), 0))]
                Q = x + np.array(lam)[:, None] * d
                poses.append(kabsch(pw, Q))
    return poses


def matches(R1, t1, R2, t2, tol=1e-6):
    return np.max(np.abs(R1 - R2)) < tol and np.max(np.abs(t1 - t2)) < tol * 500


# ---- tests ---------------------------------------------------------------------------------------
def test_random_against_oracle(rng):
    n_trials, missing, extra_total, oracle_total = 100, 0, 0, 0
    for _ in range(n_trials):
        pw, d, m, x, R, t = instance(rng)
        poses = cpose.gp3p(pw, d, m)
        assert 1 <= len(poses) <= 8
        for p in poses:
            assert isinstance(p, cpose.Pose)
            assert np.allclose(p.R @ p.R.T, np.eye(3), atol=1e-12) and np.linalg.det(p.R) > 0
            assert np.all(incidence(p.R, p.t, pw, d, m) < 1e-9)
        assert any(matches(p.R, p.t, R, t) for p in poses), "ground truth not among the poses"
        ref = oracle_poses(pw, d, m)
        oracle_total += len(ref)
        for Ro, to in ref:  # every root the oracle brackets is found
            if not any(matches(p.R, p.t, Ro, to, 1e-5) for p in poses):
                missing += 1
        extra_total += len(poses) - len(ref)
    assert missing == 0
    # the oracle can only miss (near-)tangent roots, rarely
    assert 0 <= extra_total <= 0.02 * oracle_total


def test_central_against_oracle(rng):
    for _ in range(60):
        pw, d, m, x, R, t = instance(rng, central=True)
        poses = cpose.gp3p(pw, d, m)
        assert len(poses) % 2 == 0                       # H and -H
        assert any(matches(p.R, p.t, R, t) for p in poses)
        for p in poses:
            assert np.all(incidence(p.R, p.t, pw, d, m) < 1e-9)
        front = cpose.gp3p_rays(pw, np.zeros((3, 3)), d, front_only=True)
        # of each pair (H, -H) at most one has every depth positive
        assert 1 <= len(front) <= len(poses) // 2 <= 4
        for p in front:
            assert np.all(np.sum((pw @ p.R.T + p.t) * d, axis=1) > 0)
        ref = oracle_poses(pw, d, m)
        assert all(any(matches(p.R, p.t, Ro, to, 1e-5) for p in poses) for Ro, to in ref)


def test_methods_against_oracle_and_each_other(rng):
    """Default (None) is the octic route bitwise; the paper's route (pep14: eigenproblem + Ma
    decomposition) returns the same solution set, and both match the oracle and the ground truth."""
    for k in range(60):
        pw, d, m, x, R, t = instance(rng, central=(k % 4 == 0))
        sets = {meth: cpose.gp3p_rays(pw, x, d, method=meth) for meth in (None, "octic", "pep14")}
        assert len(sets[None]) == len(sets["octic"]) == len(sets["pep14"]) >= 1
        for p, q in zip(sets[None], sets["octic"]):
            assert np.array_equal(p.R, q.R) and np.array_equal(p.t, q.t)
        for p in sets["pep14"]:
            assert any(matches(p.R, p.t, q.R, q.t, 1e-9) for q in sets["octic"])
        ref = oracle_poses(pw, d, m)
        for meth in ("octic", "pep14"):
            poses = sets[meth]
            assert any(matches(p.R, p.t, R, t, 1e-9) for p in poses), meth
            for p in poses:
                assert np.all(incidence(p.R, p.t, pw, d, m) < 1e-9)
            for Ro, to in ref:
                assert any(matches(p.R, p.t, Ro, to, 1e-5) for p in poses), meth


def test_polish_keeps_the_set_and_tightens_incidences(rng):
    worst_plain, worst_polish = 0.0, 0.0
    for k in range(80):
        pw, d, m, x, R, t = instance(rng, central=(k % 4 == 0))
        plain = cpose.gp3p_rays(pw, x, d)
        polished = cpose.gp3p_rays(pw, x, d, polish=True)
        assert len(plain) == len(polished)
        for p, q in zip(plain, polished):
            assert matches(p.R, p.t, q.R, q.t, 1e-9)
            worst_plain = max(worst_plain, incidence(p.R, p.t, pw, d, m).max())
            worst_polish = max(worst_polish, incidence(q.R, q.t, pw, d, m).max())
    assert worst_polish <= 1e-14 and worst_polish <= worst_plain


def test_rays_methods_and_front_only(rng):
    for _ in range(40):
        pw, d, m, x, R, t = instance(rng)
        dirs = 2.5 * d
        allp = cpose.gp3p_rays(pw, x, dirs)
        for method in (None, "pep14", "octic"):
            front = cpose.gp3p_rays(pw, x, dirs, front_only=True, method=method)
            assert any(matches(p.R, p.t, R, t) for p in front)
            for p in front:
                assert np.all(np.sum((pw @ p.R.T + p.t - x) * d, axis=1) > 0)
                assert any(matches(p.R, p.t, q.R, q.t, 1e-8) for q in allp)
    with pytest.raises(ValueError):
        cpose.gp3p_rays(pw, x, d, method="nope")


def test_agrees_with_poselib(rng):
    """Same solution sets as PoseLib's gp3p (an independent implementation) on most instances."""
    agree, n = 0, 100
    for _ in range(n):
        pw, d, m, x, R, t = instance(rng)
        ours = cpose.gp3p(pw, d, m)
        theirs = poselib.gp3p(x, d, pw)
        same = len(ours) == len(theirs) and all(
            any(matches(p.R, p.t, q.R, q.t, 1e-5) for q in theirs) for p in ours)
        agree += same
    assert agree >= 0.95 * n


def test_batch_matches_single(rng):
    n = 64
    data = [instance(rng, central=(i % 5 == 0)) for i in range(n)]
    P = np.stack([a[0] for a in data])
    D = np.stack([a[1] for a in data])
    M = np.stack([a[2] for a in data])
    D[7, 1, 2] = np.nan
    R, t, count = cpose.gp3p_batch(P, D, M)
    assert R.shape == (n, 8, 3, 3) and t.shape == (n, 8, 3) and count.shape == (n,)
    for i in range(n):
        if i == 7:
            assert count[i] == cpose.lib.CPOSE_ERR_NONFINITE
            assert np.all(np.isnan(R[i]))
            continue
        single = cpose.gp3p(P[i], D[i], M[i])
        assert count[i] == len(single)
        for k, p in enumerate(single):
            assert np.array_equal(p.R, R[i, k]) and np.array_equal(p.t, t[i, k])
        assert np.all(np.isnan(R[i, count[i]:]))
    R0, t0, c0 = cpose.gp3p_batch(np.zeros((0, 3, 3)), np.zeros((0, 3, 3)), np.zeros((0, 3, 3)))
    assert R0.shape == (0, 8, 3, 3) and c0.shape == (0,)


def test_plane_through_origin(rng):
    for _ in range(50):
        pw, d, m, x, R, t = instance(rng)
        c = pw.mean(0)
        pw0, t0 = pw - c, t + R @ c          # world origin on the plane of the points
        assert abs(np.linalg.det(pw0)) < 1e-6 * np.abs(pw0).max() ** 3
        poses = cpose.gp3p(pw0, d, m)
        assert any(matches(p.R, p.t, R, t0) for p in poses)


def test_degenerate_inputs(rng):
    pw, d, m, x, R, t = instance(rng)
    status = cpose.lib

    def err(args, fn=cpose.gp3p):
        with pytest.raises(cpose.Error) as e:
            fn(*args)
        return e.value.status

    bad = pw.copy(); bad[1] = bad[0]
    assert err((bad, d, m)) == status.CPOSE_ERR_DEGENERATE              # coincident
    bad = pw.copy(); bad[2] = bad[0] + 3.0 * (bad[1] - bad[0])
    assert err((bad, d, m)) == status.CPOSE_ERR_DEGENERATE              # collinear
    bad = d.copy(); bad[0] = 0.0
    assert err((pw, bad, m)) == status.CPOSE_ERR_DEGENERATE             # zero direction
    assert err((pw, d, m + 5.0 * d)) == status.CPOSE_ERR_DEGENERATE     # d . m != 0
    bad = pw.copy(); bad[0, 0] = np.nan
    assert err((bad, d, m)) == status.CPOSE_ERR_NONFINITE
    bad = m.copy(); bad[2, 1] = np.inf
    assert err((pw, d, bad)) == status.CPOSE_ERR_NONFINITE
    par = np.repeat(d[:1], 3, axis=0)
    assert err((pw, x, par), cpose.gp3p_rays) == status.CPOSE_ERR_DEGENERATE  # all rays parallel
    with pytest.raises(ValueError):
        cpose.gp3p(pw[:2], d, m)                                         # shape


def test_deterministic(rng):
    pw, d, m, x, R, t = instance(rng)
    a = cpose.gp3p(pw, d, m)
    b = cpose.gp3p(pw.copy(), d.copy(), m.copy())
    assert len(a) == len(b)
    assert all(np.array_equal(p.R, q.R) and np.array_equal(p.t, q.t) for p, q in zip(a, b))


def test_two_parallel_lines(rng):
    """Two parallel lines move roots to a = infinity in the paper's parametrisation (the generator
    shows it); the solver still finds every root the oracle brackets, and the ground truth."""
    for _ in range(40):
        pc = rng.uniform(-250, 250, (3, 3))
        d = rng.standard_normal((3, 3))
        d[2] = d[1]
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        pw, m, R, t = lines_and_motion(rng, pc, d)
        poses = cpose.gp3p(pw, d, m)
        assert any(matches(p.R, p.t, R, t) for p in poses)
        for Ro, to in oracle_poses(pw, d, m):
            assert any(matches(p.R, p.t, Ro, to, 1e-5) for p in poses)


def test_nearly_collinear_points(rng):
    """Points 1e-4 of their spread off a common line: the quadrics are nearly dependent and the
    algebraic pose loses digits; the final pose Gauss-Newton step restores the incidences."""
    found = 0
    for _ in range(50):
        a, b = rng.uniform(-250, 250, 3), rng.uniform(-250, 250, 3)
        pc = np.stack([a, b, a + 0.37 * (b - a) + 0.05 * rng.standard_normal(3)])
        d = rng.standard_normal((3, 3))
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        pw, m, R, t = lines_and_motion(rng, pc, d)
        poses = cpose.gp3p(pw, d, m)
        for p in poses:
            assert np.all(incidence(p.R, p.t, pw, d, m) < 1e-9)
        found += any(matches(p.R, p.t, R, t) for p in poses)
    assert found >= 49
