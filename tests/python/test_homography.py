"""Homography module through Python: property tests against numpy oracles and the chessboard data."""
import csv
import os

import numpy as np
import pytest

import cpose
from geometry import axis_rotation


def random_scene(rng, npts=8, lo=-4, hi=2):
    """Plane n^T X1 = d, motion X2 = R X1 + t, plane points as bearings (x1 = X1, x2 = X2)."""
    n = rng.normal(size=3)
    n /= np.linalg.norm(n)
    d = 10 ** rng.uniform(-1, 1)
    R = axis_rotation(rng)
    u = rng.normal(size=3)
    t = d * 10 ** rng.uniform(lo, hi) * u / np.linalg.norm(u)
    e1 = np.cross(n, [1.0, 0, 0] if abs(n[0]) < 0.6 else [0, 1.0, 0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)
    r = d * np.sqrt(rng.uniform(size=npts))
    ph = rng.uniform(0, 2 * np.pi, size=npts)
    X1 = d * n + (r * np.cos(ph))[:, None] * e1 + (r * np.sin(ph))[:, None] * e2
    X2 = X1 @ R.T + t
    return R, t, n, d, X1, X2


def motion_err(m, R, t, n, d):
    """Scale-aware error (what a rounding of H determines): rotation angle, |t/d - t0/d| / max(1, |t0/d|),
    normal angle * min(1, |t0/d|)."""
    td = t / d
    ntd = np.linalg.norm(td)
    c = np.clip((np.trace(m.R.T @ R) - 1) / 2, -1, 1)
    eR = np.arccos(c) if c < 1 - 1e-8 else np.linalg.norm(m.R - R) / np.sqrt(2)
    et = np.linalg.norm(m.t_over_d - td) / max(1.0, ntd)
    en = np.linalg.norm(np.cross(m.normal, n)) * min(1.0, ntd) if m.normal @ n > 0 else np.pi
    return max(eR, et, en)


def test_random_h_recomposes_exactly(rng):
    worst = 0.0
    for _ in range(2000):
        R, t, n, d, _, _ = random_scene(rng, 0, -6, 3)
        lam = 10 ** rng.uniform(-3, 3)
        H = lam * (R + np.outer(t, n) / d)
        sols = cpose.homography_decompose(H)
        assert len(sols) == 4
        s2 = np.linalg.svd(H, compute_uv=False)[1]
        for s in sols:
            # every solution is an exact decomposition of H / sigma2(H), with a rotation and a unit normal
            Hm = s.homography()
            assert np.abs(Hm - H / s2).max() <= 1e-12 * max(1.0, np.abs(H / s2).max())
            assert np.abs(s.R.T @ s.R - np.eye(3)).max() < 1e-14 and np.linalg.det(s.R) > 0
            assert abs(np.linalg.norm(s.normal) - 1) < 1e-14 and not s.pure_rotation
        e = min(motion_err(s, R, t, n, d) for s in sols)
        worst = max(worst, e)
    assert worst < 1e-9


def test_decompositions_of_h_and_minus_h_agree_with_points(rng):
    for _ in range(500):
        R, t, n, d, X1, X2 = random_scene(rng)
        H = R + np.outer(t, n) / d
        a = cpose.homography_decompose(H, X1, X2)
        b = cpose.homography_decompose(-3.7 * H, X1, X2)
        assert 1 <= len(a) <= 2 and len(a) == len(b)
        for sa, sb in zip(a, b):
            np.testing.assert_allclose(sa.R, sb.R, atol=1e-12)
            np.testing.assert_allclose(sa.t_over_d, sb.t_over_d, atol=1e-12 * max(1, np.linalg.norm(sa.t_over_d)))
            np.testing.assert_allclose(sa.normal, sb.normal, atol=1e-12)
        assert min(motion_err(s, R, t, n, d) for s in a) < 1e-9
        # every kept solution puts every point in front of camera 1 (depth d / n^T x1 > 0)
        for s in a:
            assert np.all(X1 @ s.normal > 0)


def test_minus_h_without_points_is_another_valid_homography(rng):
    """Without points the caller's sign is kept: -H decomposes into the four motions of -H."""
    for _ in range(300):
        R, t, n, d, _, _ = random_scene(rng, 0, -2, 1)
        H = R + np.outer(t, n) / d
        if np.ptp(np.linalg.svd(H, compute_uv=False)) < 1e-3:
            continue
        sols = cpose.homography_decompose(-H)
        s2 = np.linalg.svd(H, compute_uv=False)[1]
        for s in sols:
            assert np.abs(s.homography() + H / s2).max() < 1e-12 * max(1, np.abs(H / s2).max())
        assert min(motion_err(s, R, t, n, d) for s in sols) > 1e-6


def test_points_2d_and_homogeneous_agree(rng):
    for _ in range(50):
        # pinhole pair looking at a plane in front (z > 0 in both views)
        R = axis_rotation(rng, max_angle=0.3)
        t = rng.uniform(-0.3, 0.3, size=3)
        n = np.array([rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), 1.0])
        n /= np.linalg.norm(n)
        d = rng.uniform(2, 4)
        rays = np.c_[rng.uniform(-0.5, 0.5, size=(12, 2)), np.ones(12)]
        X1 = rays * (d / (rays @ n))[:, None]
        X2 = X1 @ R.T + t
        x1, x2 = X1[:, :2] / X1[:, 2:], X2[:, :2] / X2[:, 2:]
        H = cpose.homography_dlt(x1, x2)
        a = cpose.homography_decompose(H, x1, x2)
        b = cpose.homography_decompose(H, np.c_[x1, np.ones(12)], np.c_[x2, np.ones(12)])
        assert len(a) == len(b) and 1 <= len(a) <= 2
        for sa, sb in zip(a, b):
            np.testing.assert_array_equal(sa.R, sb.R)
            np.testing.assert_array_equal(sa.t_over_d, sb.t_over_d)
        assert min(motion_err(s, R, t, n, d) for s in a) < 1e-9


def numpy_dlt(x1, x2):
    """Oracle: normalised DLT with numpy's SVD of the full 2n x 9 matrix."""
    def T(x):
        c = x.mean(axis=0)
        s = np.sqrt(2) / np.mean(np.linalg.norm(x - c, axis=1))
        return np.array([[s, 0, -s * c[0]], [0, s, -s * c[1]], [0, 0, 1]])
    T1, T2 = T(x1), T(x2)
    p = np.c_[x1, np.ones(len(x1))] @ T1.T
    q = np.c_[x2, np.ones(len(x2))] @ T2.T
    Z = np.zeros_like(p)
    A = np.vstack([np.c_[Z, -p, q[:, 1:2] * p], np.c_[p, Z, -q[:, 0:1] * p]])
    _, _, Vt = np.linalg.svd(A, full_matrices=A.shape[0] < 9)  # n = 4: the null vector is row 9
    H = np.linalg.inv(T2) @ Vt[-1].reshape(3, 3) @ T1
    return H / np.linalg.norm(H)


@pytest.mark.parametrize("npts", [4, 5, 10, 100, 1000])
def test_dlt_matches_numpy_svd_oracle(rng, npts):
    for _ in range(20):
        Ht = np.eye(3) + 0.3 * rng.normal(size=(3, 3))
        x1 = rng.uniform(0, 640, size=(npts, 2))
        q = np.c_[x1, np.ones(npts)] @ Ht.T
        x2 = q[:, :2] / q[:, 2:] + 0.5 * rng.normal(size=(npts, 2))  # half-pixel noise
        H = cpose.homography_dlt(x1, x2)
        Ho = numpy_dlt(x1, x2)
        assert abs(np.linalg.norm(H) - 1) < 1e-15
        err = min(np.abs(H - Ho).max(), np.abs(H + Ho).max())
        # same least-squares problem: agreement to rounding times the conditioning of the data
        assert err < 1e-9, err
        # sign convention: x2 ~ +H x1 for most points
        assert np.mean(np.einsum("ij,ij->i", np.c_[x2, np.ones(npts)], np.c_[x1, np.ones(npts)] @ H.T) > 0) >= 0.5


def test_dlt_exact_with_four_points(rng):
    for _ in range(200):
        Ht = np.eye(3) + 0.3 * rng.normal(size=(3, 3))
        x1 = rng.uniform(-1, 1, size=(4, 2))
        q = np.c_[x1, np.ones(4)] @ Ht.T
        H = cpose.homography_dlt(x1, q)
        Htn = Ht / np.linalg.norm(Ht)
        assert min(np.abs(H - Htn).max(), np.abs(H + Htn).max()) < 1e-11


def test_known_plane_pose(rng):
    for _ in range(500):
        R, t, n, d, X1, _ = random_scene(rng, 3, -3, 2)
        s = rng.choice([-1, 1]) * 10 ** rng.uniform(-3, 3)
        plane = s * np.r_[n, d]
        H = 10 ** rng.uniform(-3, 3) * (R + np.outer(t, n) / d)
        pose = cpose.homography_decompose_known_plane(H, plane)
        assert isinstance(pose, cpose.Pose)
        np.testing.assert_allclose(pose.R, R, atol=1e-12)
        np.testing.assert_allclose(pose.t, t, atol=1e-12 * max(d, np.linalg.norm(t)))
        # -H: another pose, mapping the plane points to minus their images
        pn = cpose.homography_decompose_known_plane(-H, plane)
        np.testing.assert_allclose(pn.transform(X1), -pose.transform(X1), atol=1e-11 * max(d, np.linalg.norm(t)))


def test_pure_rotation_is_flagged(rng):
    R = axis_rotation(rng)
    sols = cpose.homography_decompose(2.5 * R)
    assert len(sols) == 1 and sols[0].pure_rotation
    np.testing.assert_allclose(sols[0].R, R, atol=1e-14)
    assert np.all(sols[0].t_over_d == 0) and np.all(sols[0].normal == 0)


def test_errors():
    H = np.eye(3) + 0.1
    with pytest.raises(cpose.Error) as e:
        cpose.homography_decompose(np.full((3, 3), np.nan))
    assert e.value.status == cpose.lib.CPOSE_ERR_NONFINITE
    with pytest.raises(cpose.Error) as e:
        cpose.homography_dlt(np.zeros((3, 2)), np.zeros((3, 2)))
    assert e.value.status == cpose.lib.CPOSE_ERR_TOO_FEW_POINTS
    with pytest.raises(cpose.Error) as e:  # three of four collinear
        cpose.homography_dlt([[0, 0], [1, 1], [2, 2], [0, 1]], [[0, 0], [2, 1], [4, 2], [0.3, 1.1]])
    assert e.value.status == cpose.lib.CPOSE_ERR_DEGENERATE
    with pytest.raises(cpose.Error) as e:
        cpose.homography_decompose_known_plane(H, [0, 0, 1, 0])  # plane through the origin
    assert e.value.status == cpose.lib.CPOSE_ERR_DEGENERATE
    with pytest.raises(ValueError):
        cpose.homography_decompose(H, np.zeros((4, 2)))
    with pytest.raises(ValueError):
        cpose.homography_dlt(np.zeros((4, 2)), np.zeros((5, 2)))
    with pytest.raises(ValueError):
        cpose.homography_decompose(np.eye(4))


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def test_chessboard_known_plane(data_dir):
    """Real data (OpenCV sample images): DLT from the board to the undistorted corners, known board
    plane (shifted to Z' = 1), compared with OpenCV's calibrated board poses."""
    corners = read_csv(os.path.join(data_dir, "chessboard", "corners.csv"))
    poses = {r["image"]: r for r in read_csv(os.path.join(data_dir, "chessboard", "poses.csv"))}
    images = sorted({r["image"] for r in corners})
    assert len(images) == 13
    rot, tr = [], []
    for im in images:
        rows = [r for r in corners if r["image"] == im]
        X = np.array([[float(r["board_x"]), float(r["board_y"])] for r in rows])
        x = np.array([[float(r["norm_x"]), float(r["norm_y"])] for r in rows])
        H = cpose.homography_dlt(X, x)
        p = cpose.homography_decompose_known_plane(H, [0, 0, 1, 1])
        R, t = p.R, p.t + p.R[:, 2]
        g = poses[im]
        Rg = np.array([float(g[f"r{i}{j}"]) for i in range(3) for j in range(3)]).reshape(3, 3)
        tg = np.array([float(g["tx"]), float(g["ty"]), float(g["tz"])])
        rot.append(np.degrees(np.arccos(np.clip((np.trace(R.T @ Rg) - 1) / 2, -1, 1))))
        tr.append(np.linalg.norm(t - tg))
    # an algebraic (DLT) estimate against the reprojection-optimal calibration: a fraction of a degree
    assert max(rot) < 1.0 and np.median(rot) < 0.3
    assert max(tr) < 2e-3 and np.median(tr) < 0.5e-3


def _board(corners, poses, im):
    rows = [r for r in corners if r["image"] == im]
    X = np.array([[float(r["board_x"]), float(r["board_y"])] for r in rows])
    x = np.array([[float(r["norm_x"]), float(r["norm_y"])] for r in rows])
    g = poses[im]
    Rg = np.array([float(g[f"r{i}{j}"]) for i in range(3) for j in range(3)]).reshape(3, 3)
    tg = np.array([float(g["tx"]), float(g["ty"]), float(g["tz"])])
    return X, x, Rg, tg


def test_chessboard_two_view_ambiguity_and_known_normal(data_dir):
    """left02 -> left01 (the demo's pair): both solutions keep all 54 corners in front and are flagged
    ambiguous (planar points: the two views cannot tell them apart); the board normal of view 1 from
    the single-view known-plane pose picks the true relative motion."""
    corners = read_csv(os.path.join(data_dir, "chessboard", "corners.csv"))
    poses = {r["image"]: r for r in read_csv(os.path.join(data_dir, "chessboard", "poses.csv"))}
    Xa, xa, Ra, ta = _board(corners, poses, "left02.jpg")
    _, xb, Rb, tb = _board(corners, poses, "left01.jpg")
    R12 = Rb @ Ra.T
    sols = cpose.homography_decompose(cpose.homography_dlt(xa, xb), xa, xb)
    assert len(sols) == 2 and all(s.ambiguous for s in sols)
    for s in sols:  # every corner in front of both cameras for both candidates
        z1 = 1.0 / (np.c_[xa, np.ones(len(xa))] @ s.normal)
        assert np.all(z1 > 0)
    rot = [np.degrees(np.arccos(np.clip((np.trace(s.R.T @ R12) - 1) / 2, -1, 1))) for s in sols]
    assert min(rot) < 2.0 and max(rot) > 10.0
    # resolve with the board normal of view 1 (single-view pose, board plane known)
    p = cpose.homography_decompose_known_plane(cpose.homography_dlt(Xa, xa), [0, 0, 1, 1])
    n1 = p.R[:, 2] * np.sign(p.R[:, 2] @ (p.t + p.R[:, 2]))  # board normal, oriented away from camera 1
    j = int(np.argmax([s.normal @ n1 for s in sols]))
    assert rot[j] == min(rot)


def test_two_fold_ambiguity_flag(rng):
    """Two pinhole views of a plane, both cameras on the same side: when two solutions come back both
    are flagged; a single one is not; without points nothing is flagged."""
    seen = {1: 0, 2: 0}
    for _ in range(300):
        R, t, n, d, X1, X2 = random_scene(rng, 12, -1, 0)
        front = (X1[:, 2] > 0.1) & (X2[:, 2] > 0.1)
        if front.sum() < 6:
            continue
        x1, x2 = X1[front] / X1[front, 2:], X2[front] / X2[front, 2:]
        H = R + np.outer(t, n) / d
        sols = cpose.homography_decompose(H, x1, x2)
        seen[len(sols)] += 1
        assert all(s.ambiguous == (len(sols) == 2) for s in sols)
        assert min(motion_err(s, R, t, n, d) for s in sols) < 1e-9
        assert not any(s.ambiguous for s in cpose.homography_decompose(H))
    assert seen[1] > 10 and seen[2] > 10
