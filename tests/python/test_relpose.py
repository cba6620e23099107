"""cpose relative pose (issue 5) against a numpy oracle: SVD 8-point and direct eta."""
import numpy as np
import pytest

import cpose
from geometry import axis_rotation, skew


def scene(rng, n, noise=0.0):
    R = axis_rotation(rng, rng.uniform(0.05, 0.8))
    t = rng.normal(size=3)
    t /= np.linalg.norm(t)
    X = []
    while len(X) < n:
        P = np.array([rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(4, 8)])
        if (R @ P + t)[2] > 0.5:
            X.append(P)
    X = np.array(X)
    Y = X @ R.T + t
    x1 = X[:, :2] / X[:, 2:] + noise * rng.normal(size=(n, 2))
    x2 = Y[:, :2] / Y[:, 2:] + noise * rng.normal(size=(n, 2))
    return R, t, x1, x2


def h(x):
    return np.hstack([x, np.ones((len(x), 1))])


def oracle_8pt(x1, x2):
    """numpy: smallest right singular vector of the stacked rows x2 (x) x1, then (1, 1, 0) projection."""
    A = np.einsum("ni,nj->nij", h(x2), h(x1)).reshape(len(x1), 9)
    _, s, Vt = np.linalg.svd(A)
    s = np.concatenate([s, np.zeros(9 - len(s))])
    M = Vt[-1].reshape(3, 3)
    U, _, Wt = np.linalg.svd(M)
    return U @ np.diag([1.0, 1.0, 0.0]) @ Wt, s


def oracle_eta(x1, x2, E):
    return float(np.sum(np.einsum("ni,ij,nj->n", h(x2), E, h(x1)) ** 2))


def sign_dist(A, B):
    return min(np.abs(A - B).max(), np.abs(A + B).max())


def rot_err(R1, R2):
    # |R1 - R2|_F / sqrt(2) equals the angle to first order, without arccos' sqrt(eps) floor
    return np.linalg.norm(R1 - R2) / np.sqrt(2)


def test_8pt_matches_numpy_oracle_noisy():
    rng = np.random.default_rng(1)
    worst = 0.0
    for k in range(200):
        n = 8 + k % 60
        _, _, x1, x2 = scene(rng, n, noise=2e-3)
        E = cpose.essential_8pt(x1, x2)
        Eo, s = oracle_8pt(x1, x2)
        d = sign_dist(E, Eo)
        # a singular vector is determined to ~eps s1 / (s8 - s9)
        assert d <= 1e-12 * s[0] / (s[7] - s[8])
        worst = max(worst, d)
        np.testing.assert_allclose(np.linalg.svd(E, compute_uv=False), [1, 1, 0], atol=1e-13)
    print("worst |E - E_numpy|:", worst)


def test_homogeneous_and_2d_inputs_agree():
    rng = np.random.default_rng(2)
    _, _, x1, x2 = scene(rng, 15, 1e-3)
    np.testing.assert_array_equal(cpose.essential_8pt(x1, x2), cpose.essential_8pt(h(x1), h(x2)))


def test_noise_free_recovery_lin_7pt_emmg():
    rng = np.random.default_rng(3)
    for k in range(60):
        n = [7, 8, 9, 12, 100][k % 5]
        R, t, x1, x2 = scene(rng, n)
        for method in ("lin", "emmg"):
            r = cpose.relative_pose(x1, x2, method=method)
            assert rot_err(r.R, R) < 1e-10
            assert np.linalg.norm(r.t - t) < 1e-10
            np.testing.assert_allclose(r.E, skew(r.t) @ r.R, atol=1e-15)
            assert r.cost < 1e-20 * n
        if n == 7:
            Es = cpose.essential_7pt(x1, x2)
            assert 1 <= len(Es) <= 3
            assert sign_dist(Es[0] / np.linalg.norm(Es[0]), skew(t) @ R / np.sqrt(2)) < 1e-9


def test_emmg_cost_is_numpy_eta_and_below_lin():
    rng = np.random.default_rng(4)
    checked = 0
    for k in range(100):
        n = 8 + k % 40
        _, _, x1, x2 = scene(rng, n, noise=3e-3)
        try:
            lin = cpose.relative_pose(x1, x2, method="lin")
            em = cpose.relative_pose(x1, x2, method="emmg")
        except cpose.Error as e:  # very noisy minimum without a majority in front
            assert e.status == cpose.lib.CPOSE_ERR_NO_SOLUTION
            continue
        eta_lin = oracle_eta(x1, x2, skew(lin.t) @ lin.R)
        eta_em = oracle_eta(x1, x2, skew(em.t) @ em.R)
        assert abs(lin.cost - eta_lin) <= 1e-10 * eta_lin
        assert abs(em.cost - eta_em) <= 1e-10 * eta_em
        assert eta_em <= eta_lin * (1 + 1e-12)
        assert abs(cpose.algebraic_error(x1, x2, em.E) - eta_em) <= 1e-12 * eta_em
        assert em.iterations >= 1
        checked += 1
        # numerical gradient of eta on the manifold vanishes (central differences)
        f0 = eta_em
        for j in range(3):
            w = np.zeros(3)
            w[j] = 1e-5
            Rp, Rm = em.R @ expm_so3(w), em.R @ expm_so3(-w)
            gp = oracle_eta(x1, x2, skew(em.t) @ Rp) - f0
            gm = oracle_eta(x1, x2, skew(em.t) @ Rm) - f0
            assert abs(gp - gm) <= 1e-6 * (abs(gp) + abs(gm)) + 1e-3 * f0 * 1e-5
    assert checked >= 90


def expm_so3(w):
    th = np.linalg.norm(w)
    K = skew(w / th)
    return np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * K @ K


def test_emmg_from_given_start():
    rng = np.random.default_rng(5)
    R, t, x1, x2 = scene(rng, 30)
    R0 = axis_rotation(rng, 0.05) @ R
    r = cpose.relative_pose(x1, x2, method="emmg", init=(R0, t + 0.05))
    assert rot_err(r.R, R) < 1e-11
    r2 = cpose.relative_pose(x1, x2, method="emmg", init=cpose.Pose(R0, t + 0.05))
    np.testing.assert_array_equal(r.R, r2.R)


def test_pixels_with_K():
    rng = np.random.default_rng(6)
    R, t, x1, x2 = scene(rng, 20)
    K1 = np.array([[800, 20, 400], [0, 600, 300], [0, 0, 1.0]])
    K2 = np.array([[780, -5, 410], [0, 610, 290], [0, 0, 1.0]])
    p1 = h(x1) @ K1.T
    p2 = h(x2) @ K2.T
    r = cpose.relative_pose(p1[:, :2], p2[:, :2], K1=K1, K2=K2)
    assert rot_err(r.R, R) < 1e-9
    np.testing.assert_allclose(cpose.normalize_points(K1, p1[:, :2]), h(x1), atol=1e-13)
    r3 = cpose.relative_pose(p1, p2, K1=K1, K2=K2)  # homogeneous pixels
    np.testing.assert_allclose(r3.R, r.R, atol=1e-13)


def test_bad_input_statuses():
    rng = np.random.default_rng(7)
    R, t, x1, x2 = scene(rng, 20)
    with pytest.raises(cpose.Error) as e:
        cpose.essential_8pt(x1[:7], x2[:7])
    assert e.value.status == cpose.lib.CPOSE_ERR_TOO_FEW_POINTS
    bad = x1.copy()
    bad[3, 1] = np.nan
    with pytest.raises(cpose.Error) as e:
        cpose.relative_pose(bad, x2, method="emmg")
    assert e.value.status == cpose.lib.CPOSE_ERR_NONFINITE
    same1, same2 = np.repeat(x1[:1], 20, axis=0), np.repeat(x2[:1], 20, axis=0)
    with pytest.raises(cpose.Error) as e:
        cpose.relative_pose(same1, same2)
    assert e.value.status == cpose.lib.CPOSE_ERR_DEGENERATE
    y = h(x1) @ R.T  # pure rotation: zero parallax
    with pytest.raises(cpose.Error) as e:
        cpose.relative_pose(x1, y[:, :2] / y[:, 2:], method="emmg")
    assert e.value.status == cpose.lib.CPOSE_ERR_DEGENERATE
    with pytest.raises(ValueError):
        cpose.relative_pose(x1, x2[:5])
    with pytest.raises(ValueError):
        cpose.relative_pose(x1, x2, method="nope")


def test_shipped_vgg_pairs_against_ground_truth():
    """Real data shipped in data/vgg (no ../shared needed): EMMG within 1 deg of the VGG ground truth
    on the well-conditioned pairs, and its eta is below that of the ground-truth pose."""
    import os
    import sys
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    sys.path.insert(0, os.path.join(root, "tools", "bench"))
    import vgg_data
    pairs = list(vgg_data.shipped_pairs(os.path.join(root, "data", "vgg")))
    assert len(pairs) == 14
    for name, i, j, d in pairs:
        if len(d["p1"]) < 50:
            continue
        r = cpose.relative_pose(d["p1"], d["p2"], method="emmg", K1=d["K1"], K2=d["K2"])
        assert np.rad2deg(rot_err(r.R, d["R"])) < 1.0, (name, i, j)
        assert np.rad2deg(np.arccos(np.clip(r.t @ d["t"], -1, 1))) < 1.0, (name, i, j)
        x1, x2 = cpose.normalize_points(d["K1"], d["p1"]), cpose.normalize_points(d["K2"], d["p2"])
        assert r.cost <= oracle_eta(x1[:, :2], x2[:, :2], skew(d["t"]) @ d["R"])
