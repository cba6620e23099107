#!/usr/bin/env python3
"""cpose demo through the Python binding (cffi, numpy in / numpy out): the counterpart of cpose_demo.c.

    .venv/bin/python tools/demo/cpose_demo.py [--data DIR] [--gp3p FILE.csv] [--relpose FILE.csv]
                                              [--homography DIR]

Without file options it runs every bundled problem of data/ (formats in data/README.md): a 3-camera
rig posed by gP3P inside a small deterministic RANSAC (VGG Model House, Merton College I), the
relative pose of real view pairs by LIN, EMMG and the SDP relaxation, and the chessboard homography
decomposition; per problem it prints the estimate, the error against ground truth and the time.
The sampling is the C demo's (same xorshift generator and seed), so both print the same poses and
errors; the times here include the binding's overhead (numpy conversion, result objects).
With --gp3p / --relpose / --homography it solves the user's own files instead.
"""
import argparse
import math
import os
import re
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
_DEV = os.path.join(ROOT, "bindings", "python")
if "cpose" not in sys.modules and any(f.startswith("_cpose") for f in os.listdir(os.path.join(_DEV, "cpose"))):
    sys.path.insert(0, _DEV)  # the in-place development build if there is one, else the installed package
import cpose  # noqa: E402

RULE = "-" * 93
DEG = 180.0 / math.pi
_MASK = (1 << 64) - 1
_SPLIT = re.compile(r"[,\s]+")


# ---- input: the CSV format of data/README.md (same rules as tools/demo/csvio_impl.h) ---------------
def read_table(path, cols):
    """-> (rows (n, cols) array, directives {name: array}). '#' lines are comments; a line starting
    with a letter is a directive 'name,v1,v2,...' (the first one of a name counts) or, without
    numbers, a column header; every other line is a row of at least `cols` numbers."""
    rows, dirs = [], {}
    with open(path) as f:
        for ln, line in enumerate(f, 1):
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            tok = [x for x in _SPLIT.split(s) if x]
            if s[0].isalpha() or s[0] == "_":
                vals = []
                for x in tok[1:17]:
                    try:
                        vals.append(float(x))
                    except ValueError:
                        break
                if vals and tok[0] not in dirs:
                    dirs[tok[0]] = np.array(vals)
                continue
            try:
                vals = [float(x) for x in tok[:cols]]
            except ValueError:
                vals = []
            if len(vals) < cols:
                raise ValueError(f"{path}: line {ln} has fewer than {cols} numbers")
            rows.append(vals)
    return np.array(rows, dtype=np.float64).reshape(-1, cols), dirs


def _directive(dirs, name, count):
    v = dirs.get(name)
    return v if v is not None and len(v) == count else None


# ---- small helpers --------------------------------------------------------------------------------
def rot_err_deg(Ra, Rb):
    """Geodesic angle between two rotations (atan2 form, accurate for small angles), degrees."""
    M = Ra.T @ Rb
    w = np.array([M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]])
    return float(np.arctan2(0.5 * np.linalg.norm(w), 0.5 * (np.trace(M) - 1))) * DEG


def angle_deg(a, b):
    return float(np.arctan2(np.linalg.norm(np.cross(a, b)), np.dot(a, b))) * DEG


class XorShift:
    """The C demo's generator (xorshift64, seed 0x9e3779b97f4a7c15): the same samples in both demos."""

    def __init__(self, seed=0x9E3779B97F4A7C15):
        self.s = seed

    def __call__(self):
        s = self.s
        s ^= (s << 13) & _MASK
        s ^= s >> 7
        s ^= (s << 17) & _MASK
        self.s = s
        return s


def _us(t0):
    return (time.perf_counter() - t0) * 1e6


def _status_text(ex):
    """The C status text of a cpose.Error, as the C demo prints it."""
    return cpose.ffi.string(cpose.lib.cpose_status_str(ex.status)).decode()


def _fmt_R(R):
    return "; ".join(" ".join(f"{v:.5f}" for v in row) for row in R)


# ---- gP3P on a camera rig -------------------------------------------------------------------------
def run_gp3p(path, label, hyps=500, thresh_deg=0.1, out=print):
    """RANSAC over minimal samples (one ray per camera 0, 1, 2), inliers by the ray angle. -> dict."""
    tab, dirs = read_table(path, 10)
    n = len(tab)
    if n < 3:
        raise ValueError(f"{path}: needs at least 3 rays")
    gR, gt = _directive(dirs, "R", 9), _directive(dirs, "t", 3)
    X, O, D, cam = tab[:, 0:3], tab[:, 3:6], tab[:, 6:9], tab[:, 9].astype(int)
    with np.errstate(invalid="ignore", divide="ignore"):  # a zero direction never counts as an inlier
        Dn = D / np.linalg.norm(D, axis=1, keepdims=True)
    cos_thr = math.cos(thresh_deg / DEG)
    rand = XorShift()
    times, total_sol, best_inl, best = [], 0, 0, None
    for _ in range(hyps):
        idx = [0, 0, 0]
        for k in range(3):  # the C demo's sampling loop, draw for draw
            tries = 0
            while True:
                idx[k] = rand() % n
                tries += 1
                if not (tries < 1000 and (cam[idx[k]] != k or (k > 0 and idx[k] == idx[k - 1]))):
                    break
        t0 = time.perf_counter()
        try:
            sols = cpose.gp3p_rays(X[idx], O[idx], D[idx], front_only=True)
        except cpose.Error:
            sols = []
        times.append(_us(t0))
        total_sol += len(sols)
        for P in sols:
            v = X @ P.R.T + P.t - O
            c = np.einsum("ij,ij->i", v, Dn) / np.maximum(np.linalg.norm(v, axis=1), 1e-300)
            inl = int(np.count_nonzero(c > cos_thr))
            if inl > best_inl:
                best_inl, best = inl, P
    med = float(np.median(times))
    res = dict(label=label, n=n, hyps=hyps, sols_per_hyp=total_sol / hyps, inlier_fraction=best_inl / n,
               solve_us_median=med, R=None if best is None else best.R, t=None if best is None else best.t,
               rot_err_deg=None, t_err=None, t_gt_norm=None)
    out(f"{label:<28} n={n:<5d} hyps={hyps}  sols/hyp {total_sol / hyps:.2f}  inliers {100 * best_inl / n:5.1f}%  "
        f"solve {med:6.2f} us (median)")
    if best is None:
        out(f"{'':<28} no pose found")
        return res
    if gR is not None and gt is not None:
        res.update(rot_err_deg=rot_err_deg(best.R, gR.reshape(3, 3)), t_err=float(np.linalg.norm(best.t - gt)),
                   t_gt_norm=float(np.linalg.norm(gt)))
        out(f"{'':<28} rotation error {res['rot_err_deg']:.4f} deg   translation error {res['t_err']:.4g} "
            f"(|t_gt| = {res['t_gt_norm']:.4g})")
    out(f"{'':<28} R = [{_fmt_R(best.R)}]  t = [{' '.join(f'{v:.5f}' for v in best.t)}]")
    return res


# ---- relative pose of a view pair -----------------------------------------------------------------
def _relpose_row(label, method, r, err, gR, gt, n, us, extra="", out=print):
    if err is not None:
        out(f"{label:<18} {method:<5} failed: {err}")
        return dict(method=method, error=err)
    er = rot_err_deg(r.R, gR) if gR is not None else float("nan")
    et = angle_deg(r.t, gt) if gt is not None else float("nan")
    zeta = math.sqrt(r.cost / n)
    out(f"{label:<18} {method:<5} rot {er:7.3f} deg  transl {et:7.3f} deg  zeta {zeta:.3e}  {us:9.1f} us {extra}")
    return dict(method=method, rot_err_deg=er, t_err_deg=et, zeta=zeta, cost=r.cost, us=us, R=r.R, t=r.t)


def run_relpose(path, label, out=print):
    """LIN (8-point, 7-point for N = 7), EMMG from LIN, SDP with its certificate. -> dict."""
    tab, dirs = read_table(path, 4)
    K1, K2 = _directive(dirs, "K1", 9), _directive(dirs, "K2", 9)
    if K1 is None or K2 is None:
        raise ValueError(f"{path}: needs K1 and K2 lines")
    gR, gt = _directive(dirs, "R", 9), _directive(dirs, "t", 3)
    gR = None if gR is None else gR.reshape(3, 3)
    n = len(tab)
    x1 = cpose.normalize_points(K1.reshape(3, 3), tab[:, 0:2])
    x2 = cpose.normalize_points(K2.reshape(3, 3), tab[:, 2:4])
    res = dict(label=label, n=n)

    def solve(fn):
        t0 = time.perf_counter()
        try:
            r, e = fn(), None
        except cpose.Error as ex:
            r, e = None, _status_text(ex)
        return r, e, _us(t0)

    lin, e, us = solve(lambda: cpose.relative_pose(x1, x2, method="lin"))
    res["lin"] = _relpose_row(label[:40], "LIN", lin, e, gR, gt, n, us, out=out)
    init = (lin.R, lin.t) if lin is not None else None
    em, e, us = solve(lambda: cpose.relative_pose(x1, x2, method="emmg", init=init))
    res["emmg"] = _relpose_row(f"  N={n}", "EMMG", em, e, gR, gt, n, us,
                               f"({em.iterations} it)" if em is not None else "", out=out)
    sd, e, us = solve(lambda: cpose.relpose_sdp(x1, x2))
    extra = f"gap {sd.gap:.1e} {'certified' if sd.certified else 'NOT certified'}" if sd is not None else ""
    res["sdp"] = _relpose_row("", "SDP", sd, e, gR, gt, n, us, extra, out=out)
    if sd is not None:
        res["sdp"].update(gap=sd.gap, certified=sd.certified, lower_bound=sd.lower_bound)
    return res


def run_relpose_dir(d, out=print):
    return [run_relpose(os.path.join(d, f), f[:-4][:56], out=out)
            for f in sorted(os.listdir(d)) if f.endswith(".csv")]


# ---- chessboard homographies ----------------------------------------------------------------------
def read_boards(d, max_boards=16, max_corners=54):
    """corners.csv (image,corner,board_x,board_y,pixel_u,pixel_v,norm_x,norm_y) and optional poses.csv
    (image,R(9),t(3)) -> list of dict(image, src (n,3) board points (bx, by, 1), dst (n,3), R, t)."""
    boards = []
    with open(os.path.join(d, "corners.csv")) as f:
        for line in f:
            if line.startswith("#"):
                continue
            tok = line.strip().split(",")
            try:
                v = [float(x) for x in tok[1:8]]
            except ValueError:
                continue
            if len(v) != 7:
                continue
            if not boards or boards[-1]["image"] != tok[0]:
                if len(boards) == max_boards:
                    break
                boards.append(dict(image=tok[0][:63], src=[], dst=[], R=None, t=None))
            b = boards[-1]
            if len(b["src"]) < max_corners:
                b["src"].append((v[1], v[2], 1.0))
                b["dst"].append((v[5], v[6], 1.0))
    for b in boards:
        b["src"], b["dst"] = np.array(b["src"]), np.array(b["dst"])
    pp = os.path.join(d, "poses.csv")
    if os.path.exists(pp):
        with open(pp) as f:
            for line in f:
                if line.startswith("#"):
                    continue
                tok = line.strip().split(",")
                try:
                    v = np.array([float(x) for x in tok[1:14]])
                except ValueError:
                    continue
                if len(v) != 12:
                    continue
                for b in boards:
                    if b["image"] == tok[0]:
                        b["R"], b["t"] = v[:9].reshape(3, 3), v[9:]
    return boards


def board_pose(b):
    """Board pose from the board->image homography. The board plane Z = 0 passes through the board
    origin, so decompose with the points (bx, by, 1) on the plane Z' = 1 and shift back: t = t' + R e3.
    Both signs of the DLT homography are tried; the pose with every corner in front is kept."""
    H = cpose.homography_dlt(b["src"], b["dst"])
    for sign in (1.0, -1.0):
        try:
            P = cpose.homography_decompose_known_plane(sign * H, [0.0, 0.0, 1.0, 1.0])
        except cpose.Error:
            continue
        if np.all((b["src"] @ P.R.T + P.t)[:, 2] > 0):
            return cpose.Pose(P.R, P.t + P.R[:, 2])
    raise cpose.Error(cpose.lib.CPOSE_ERR_NO_SOLUTION, "board_pose")


def run_homography(d, out=print):
    boards = read_boards(d)
    if not boards:
        raise ValueError(f"{d}: no corners")
    out("known board plane: H by DLT (Hartley), pose by cpose.homography_decompose_known_plane")
    res = dict(single=[], two_view=None, failed=0)
    for b in boards:
        t0 = time.perf_counter()
        try:
            P, err = board_pose(b), None
        except cpose.Error as ex:
            P, err = None, _status_text(ex)
        us = _us(t0)
        if P is None:
            out(f"  {b['image']:<12} failed: {err}")
            res["single"].append(dict(image=b["image"], error=err))
            res["failed"] += 1
            continue
        has = b["R"] is not None
        er = rot_err_deg(P.R, b["R"]) if has else float("nan")
        et = 1e3 * float(np.linalg.norm(P.t - b["t"])) if has else float("nan")
        tn = 1e3 * float(np.linalg.norm(b["t"])) if has else float("nan")
        out(f"  {b['image']:<12} n={len(b['src'])}  rot {er:.3f} deg  transl {et:.2f} mm (|t| = {tn:.0f} mm)  "
            f"{us:.1f} us")
        res["single"].append(dict(image=b["image"], rot_err_deg=er, t_err_mm=et, us=us, R=P.R, t=P.t))
    # two views between the first two boards: the motion camera A -> camera B
    if len(boards) >= 2 and boards[0]["R"] is not None and boards[1]["R"] is not None \
            and len(boards[0]["src"]) == len(boards[1]["src"]):
        A, B = boards[1], boards[0]
        try:
            H = cpose.homography_dlt(A["dst"], B["dst"])
            ms = cpose.homography_decompose(H, A["dst"], B["dst"])
        except cpose.Error as ex:
            ms, H = [], str(ex)
        R12 = B["R"] @ A["R"].T
        t12 = B["t"] - R12 @ A["t"]
        n1 = A["R"][:, 2]
        td = t12 / float(n1 @ A["t"])
        amb = len(ms) == 2 and bool(getattr(ms[0], "ambiguous", False))
        out(f"two views {A['image']} -> {B['image']}: cpose.homography_decompose with points: {len(ms)} solution(s)"
            + (", flagged ambiguous" if amb else ""))
        sols = []
        for s, m in enumerate(ms):
            c = min(1.0, abs(float(m.normal @ n1)) / np.linalg.norm(n1))
            e = dict(rot_err_deg=rot_err_deg(m.R, R12), t_over_d_err=float(np.linalg.norm(m.t_over_d - td)),
                     normal_err_deg=math.degrees(math.acos(c)))
            sols.append(e)
            out(f"  #{s} rot {e['rot_err_deg']:.3f} deg  |t/d - gt| {e['t_over_d_err']:.4f} "
                f"(|t/d| = {np.linalg.norm(td):.3f})  normal {e['normal_err_deg']:.3f} deg")
        res["two_view"] = dict(pair=f"{A['image']}->{B['image']}", solutions=sols, ambiguous=amb, selected=None)
        if amb:
            # The two-fold ambiguity: all corners lie on the board plane, so both motions explain the two
            # views equally well. Extra knowledge resolves it: here the board normal of view A from its
            # own single-view pose (known board plane), oriented away from camera A (as the C demo).
            try:
                PA = board_pose(A)
            except cpose.Error:
                PA = None
            if PA is not None:
                nA = PA.R[:, 2] * (-1.0 if float(PA.R[:, 2] @ PA.t) < 0 else 1.0)
                j = 1 if float(ms[1].normal @ nA) > float(ms[0].normal @ nA) else 0
                res["two_view"]["selected"] = j
                out(f"  ambiguous: planar points cannot separate #0 and #1; the board normal of {A['image']} from its")
                out(f"  single-view pose selects #{j} (rot {sols[j]['rot_err_deg']:.3f} deg)")
    return res


# ---- main -----------------------------------------------------------------------------------------
def demo(argv=None, out=print):
    """Run the demo; -> (exit code, results dict)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", default=os.path.join(ROOT, "data"), help="bundled data directory (default: data/)")
    ap.add_argument("--gp3p", metavar="FILE", help="rig CSV: X,Y,Z,ox,oy,oz,dx,dy,dz,cam rows, optional R,... t,...")
    ap.add_argument("--relpose", metavar="FILE", help="two-view CSV: K1,... K2,... (optional R, t), x1,y1,x2,y2 rows")
    ap.add_argument("--homography", metavar="DIR", help="directory with corners.csv (and poses.csv)")
    a = ap.parse_args(argv)
    results, rc = {}, 0

    def guarded(key, fn):
        nonlocal rc
        try:
            r = fn()
            results.setdefault(key, []).append(r)
            rc |= int(bool(r.get("failed")))  # as the C demo: a board without a pose fails the run
        except (OSError, ValueError) as ex:  # unreadable or malformed input (cpose.Error is a ValueError)
            print(f"error: {ex}", file=sys.stderr)
            rc = 1

    out(f"cpose {cpose.__version__} demo (Python, cffi binding)")
    if a.gp3p or a.relpose or a.homography:
        if a.gp3p:
            guarded("gp3p", lambda: run_gp3p(a.gp3p, a.gp3p, out=out))
        if a.relpose:
            guarded("relpose", lambda: run_relpose(a.relpose, "user pair", out=out))
        if a.homography:
            guarded("homography", lambda: run_homography(a.homography, out=out))
        return rc, results
    out(RULE)
    out("gP3P (Miraldo & Araujo): 3-camera rig, RANSAC over minimal samples, one ray per camera")
    out(RULE)
    guarded("gp3p", lambda: run_gp3p(os.path.join(a.data, "gp3p", "house_rig.csv"), "VGG Model House (0,4,8)", out=out))
    guarded("gp3p", lambda: run_gp3p(os.path.join(a.data, "gp3p", "college_rig.csv"), "VGG Merton College I (0,1,2)",
                                     out=out))
    out(RULE)
    out("Relative pose (Chesi): LIN 8-point, EMMG (Riemannian Gauss-Newton), SDP relaxation + certificate")
    out("errors against ground truth; zeta = sqrt(eta / N) (Chesi eq. 38), normalised coordinates")
    out(RULE)
    try:
        results["relpose"] = run_relpose_dir(os.path.join(a.data, "vgg"), out=out)
    except (OSError, ValueError) as ex:
        print(f"error: {ex}", file=sys.stderr)
        rc = 1
    out(RULE)
    out("Planar homography: OpenCV sample chessboard (left*.jpg), 9x6 corners")
    out(RULE)
    guarded("homography", lambda: run_homography(os.path.join(a.data, "chessboard"), out=out))
    return rc, results


def main(argv=None):
    return demo(argv)[0]


if __name__ == "__main__":
    sys.exit(main())
