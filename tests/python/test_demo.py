"""The Python demo (tools/demo/cpose_demo.py) on the bundled real data, and on user CSV files.

Tolerances on the real data are a few times the errors measured today (the data are fixed and the
demo deterministic), far below what a broken solver gives (degrees or no pose). The user-file tests
write exact synthetic problems, so the errors there must be at rounding level.
"""
import importlib.util
import os
import subprocess
import sys

import numpy as np
import pytest

import cpose
from geometry import axis_rotation

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.environ.get("CPOSE_SOURCE_DIR") or os.path.dirname(os.path.dirname(HERE))
DEMO = os.path.join(ROOT, "tools", "demo", "cpose_demo.py")

_spec = importlib.util.spec_from_file_location("cpose_demo", DEMO)
demo = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(demo)


def csv_row(v):
    return ",".join(repr(float(x)) for x in np.ravel(v))


@pytest.fixture(scope="module")
def bundled():
    lines = []
    rc, res = demo.demo(["--data", os.path.join(ROOT, "data")], out=lines.append)
    return rc, res, lines


def test_bundled_runs_and_prints_every_problem(bundled):
    rc, res, lines = bundled
    assert rc == 0
    text = "\n".join(lines)
    for name in ("VGG Model House (0,4,8)", "VGG Merton College I (0,1,2)", "college_0_1", "house_8_9",
                 "left01.jpg", "left14.jpg", "two views left02.jpg -> left01.jpg"):
        assert name in text
    assert len(res["gp3p"]) == 2 and len(res["relpose"]) == 14 and len(res["homography"][0]["single"]) == 13


def test_bundled_gp3p_rig_poses(bundled):
    """RANSAC over gP3P minimal samples recovers the VGG rig poses (today: 0.054 / 0.030 deg,
    0.1 % / 0.04 % of the scene radius) with nearly every ray an inlier at 0.1 deg."""
    _, res, _ = bundled
    for r, fname in zip(res["gp3p"], ("house_rig.csv", "college_rig.csv")):
        X, _ = demo.read_table(os.path.join(ROOT, "data", "gp3p", fname), 10)
        radius = np.sqrt(np.mean(np.sum((X[:, :3] - X[:, :3].mean(0)) ** 2, axis=1)))
        assert r["rot_err_deg"] < 0.2, r
        assert r["t_err"] < 5e-3 * radius, (r, radius)
        assert r["inlier_fraction"] > 0.95, r
        assert 1.0 <= r["sols_per_hyp"] <= 8.0
        assert np.allclose(r["R"] @ r["R"].T, np.eye(3), atol=1e-12)


def test_bundled_relative_pose(bundled):
    """EMMG and the SDP on the VGG pairs: within 0.5 deg (rotation) and 1 deg (translation direction)
    of the ground truth on every pair with >= 90 points (today <= 0.22 / 0.43 deg), LIN within 1 deg in
    rotation; the SDP is certified on every pair and its eta never exceeds EMMG's (global optimum)."""
    _, res, _ = bundled
    for r in res["relpose"]:
        lin, em, sdp = r["lin"], r["emmg"], r["sdp"]
        assert "error" not in sdp, r["label"]
        assert sdp["certified"] and 0 <= sdp["gap"] <= 1e-6, r["label"]
        assert sdp["lower_bound"] <= sdp["cost"] * (1 + 1e-12)
        if "error" not in em:
            assert sdp["cost"] <= em["cost"] * (1 + 1e-6), r["label"]
        if r["n"] >= 90:
            assert "error" not in lin and "error" not in em, r["label"]
            assert lin["rot_err_deg"] < 1.0, r["label"]
            for m in (em, sdp):
                assert m["rot_err_deg"] < 0.5 and m["t_err_deg"] < 1.0, (r["label"], m)
                assert abs(np.linalg.norm(m["t"]) - 1) < 1e-12


def test_bundled_chessboard(bundled):
    """Board poses by the known-plane decomposition against OpenCV's calibration (today: at most
    0.43 deg and 0.76 mm at 300-420 mm), and the true motion among the two-view solutions (1.4 deg)."""
    _, res, _ = bundled
    h = res["homography"][0]
    assert h["failed"] == 0
    for b in h["single"]:
        assert b["rot_err_deg"] < 0.6 and b["t_err_mm"] < 1.5, b
    sols = h["two_view"]["solutions"]
    assert 1 <= len(sols) <= 2
    best = min(sols, key=lambda s: s["rot_err_deg"])
    assert best["rot_err_deg"] < 2.5 and best["normal_err_deg"] < 1.0 and best["t_over_d_err"] < 0.06
    if h["two_view"].get("ambiguous"):  # the single-view board normal must pick the true motion
        assert sols[h["two_view"]["selected"]] is best


def write_rig(path, rng, n_in=40, n_out=6):
    """Exact rays of a 3-camera rig (plus gross outliers), in the documented CSV format."""
    R, t = axis_rotation(rng), rng.uniform(-2, 2, 3)
    origins = np.array([[0.0, 0, 0], [0.4, 0, 0], [-0.3, 0.2, 0.1]])
    X = rng.uniform(-3, 3, (n_in + n_out, 3))
    cam = np.arange(n_in + n_out) % 3
    pc = X @ R.T + t
    D = pc - origins[cam]
    D[n_in:] = rng.normal(size=(n_out, 3))           # outliers: random directions
    with open(path, "w") as f:
        f.write("# synthetic rig written by tests/python/test_demo.py\n")
        f.write("R," + csv_row(R) + "\nt," + csv_row(t) + "\n")
        f.write("X,Y,Z,ox,oy,oz,dx,dy,dz,cam\n")
        for i in range(n_in + n_out):
            f.write(csv_row(np.r_[X[i], origins[cam[i]], D[i]]) + f",{cam[i]}\n")
    return R, t, n_in / (n_in + n_out)


def test_user_gp3p_csv(tmp_path, rng):
    path = tmp_path / "my_rig.csv"
    R, t, frac = write_rig(path, rng)
    lines = []
    rc, res = demo.demo(["--gp3p", str(path)], out=lines.append)
    assert rc == 0
    r = res["gp3p"][0]
    assert r["rot_err_deg"] < 1e-8 and r["t_err"] < 1e-9 * (1 + np.linalg.norm(t)), r
    assert r["inlier_fraction"] == pytest.approx(frac)
    assert str(path) in lines[1]


def test_user_gp3p_csv_command_line(tmp_path, rng):
    """The script itself (as a user runs it): exit code 0 and the error line of the table."""
    path = tmp_path / "rig.csv"
    write_rig(path, rng, n_out=0)
    p = subprocess.run([sys.executable, DEMO, "--gp3p", str(path)], capture_output=True, text=True, timeout=60,
                       env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)))
    assert p.returncode == 0, p.stderr
    assert "inliers 100.0%" in p.stdout and "rotation error 0.0000 deg" in p.stdout, p.stdout


def test_user_relpose_csv(tmp_path, rng):
    """Exact pixel correspondences of a two-view scene with intrinsics: LIN, EMMG and the SDP recover
    the motion to rounding, the SDP certified."""
    K1 = np.array([[800.0, 2.0, 320], [0, 780, 240], [0, 0, 1]])
    K2 = np.array([[700.0, 0.0, 300], [0, 710, 250], [0, 0, 1]])
    R = axis_rotation(rng, max_angle=0.3)
    t = rng.normal(size=3)
    t /= np.linalg.norm(t)
    X1 = np.c_[rng.uniform(-1, 1, (30, 2)), rng.uniform(4, 8, 30)]
    X2 = X1 @ R.T + t
    p1 = X1 @ K1.T
    p2 = X2 @ K2.T
    p1, p2 = p1[:, :2] / p1[:, 2:], p2[:, :2] / p2[:, 2:]
    path = tmp_path / "pair.csv"
    with open(path, "w") as f:
        f.write("# synthetic pair\nK1," + csv_row(K1) + "\nK2," + csv_row(K2) + "\n")
        f.write("R," + csv_row(R) + "\nt," + csv_row(t) + "\nx1,y1,x2,y2\n")
        for a, b in zip(p1, p2):
            f.write(csv_row(np.r_[a, b]) + "\n")
    rc, res = demo.demo(["--relpose", str(path)], out=lambda s: None)
    assert rc == 0
    r = res["relpose"][0]
    assert r["n"] == 30
    for m in ("lin", "emmg", "sdp"):
        assert r[m]["rot_err_deg"] < 1e-6 and r[m]["t_err_deg"] < 1e-6, (m, r[m])
    assert r["sdp"]["certified"]


def test_user_homography_dir(tmp_path, rng):
    """A synthetic board seen by two cameras, in the corners.csv / poses.csv format of data/chessboard."""
    board = np.array([[0.03 * j, 0.03 * i] for i in range(5) for j in range(6)])
    with open(tmp_path / "corners.csv", "w") as fc, open(tmp_path / "poses.csv", "w") as fp:
        fc.write("image,corner,board_x,board_y,pixel_u,pixel_v,norm_x,norm_y\n")
        fp.write("image,r00,r01,r02,r10,r11,r12,r20,r21,r22,tx,ty,tz\n")
        for name in ("a.png", "b.png"):
            R = axis_rotation(rng, max_angle=0.5)
            t = np.array([-0.08, -0.06, 0.0]) + rng.uniform(-0.02, 0.02, 3) + [0, 0, 0.4]
            pc = np.c_[board, np.zeros(len(board))] @ R.T + t
            x = pc[:, :2] / pc[:, 2:]
            for i, (b, xi) in enumerate(zip(board, x)):
                fc.write(f"{name},{i},{csv_row(b)},0,0,{csv_row(xi)}\n")
            fp.write(name + "," + csv_row(R) + "," + csv_row(t) + "\n")
    rc, res = demo.demo(["--homography", str(tmp_path)], out=lambda s: None)
    assert rc == 0
    h = res["homography"][0]
    assert len(h["single"]) == 2
    for b in h["single"]:
        assert b["rot_err_deg"] < 1e-7 and b["t_err_mm"] < 1e-6, b
    assert min(s["rot_err_deg"] for s in h["two_view"]["solutions"]) < 1e-6


def test_user_csv_errors(tmp_path):
    """A missing file or a short row is reported (exit code 1), not solved."""
    bad = tmp_path / "bad.csv"
    bad.write_text("X,Y,Z,ox,oy,oz,dx,dy,dz,cam\n1,2,3,0,0,0,1,2\n")
    for args in (["--gp3p", str(tmp_path / "missing.csv")], ["--gp3p", str(bad)],
                 ["--relpose", str(bad)], ["--homography", str(tmp_path / "nodir")]):
        rc, _ = demo.demo(args, out=lambda s: None)
        assert rc == 1, args
    pair = tmp_path / "noK.csv"
    pair.write_text("x1,y1,x2,y2\n" + "1,2,3,4\n" * 8)
    assert demo.demo(["--relpose", str(pair)], out=lambda s: None)[0] == 1
