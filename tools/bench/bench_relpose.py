"""Relative pose benchmark (issue 5): the paper's synthetic protocol (Chesi, Section IV-A, Table I),
peers (OpenCV findEssentialMat LMEDS / RANSAC, PoseLib relpose_8pt / estimate_relative_pose), and the
VGG real data (all view pairs, errors against ground truth and Table II's zeta, eq. 38).

    PYTHONPATH=bindings/python .venv/bin/python tools/bench/bench_relpose.py --trials 100

Camera placement (the paper says only "randomly"): view 1 (the paper's F*) at the origin looking down
+z; the object is a sphere of radius 150 mm centred at (0, 0, 400) mm; view 2 (the paper's F) is at
distance U[300, 500] mm from the sphere centre, in a direction at an angle U[10, 40] deg from the -z
axis of view 1 about a uniformly random azimuth, looking at the centre with a random roll U[-15, 15]
deg. Points are uniform in the sphere and kept only if they project inside the 800 x 600 screen of both
cameras (with the true intrinsics). Noise: each pixel coordinate + U[-1, 1]; calibration error: each of
fx, fy, s, ux, uy of each camera multiplied by U[0.9, 1.1] (the estimators see the perturbed K).
"""
import argparse
import json
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(HERE)), "bindings", "python"))

import cpose  # noqa: E402
import vgg_data  # noqa: E402
from progress import progress  # noqa: E402  (tools/bench/progress.py)

try:
    import cv2
except ImportError:  # pragma: no cover
    cv2 = None
try:
    import poselib
except ImportError:  # pragma: no cover
    poselib = None

PAPER = {7: dict(LIN=(.391, .353), EMMG=(.382, .285), SDP=(.235, .150)),
         8: dict(LIN=(.324, .282), EMMG=(.293, .253), SDP=(.152, .097)),
         9: dict(LIN=(.192, .153), EMMG=(.186, .137), SDP=(.114, .073)),
         12: dict(LIN=(.122, .083), EMMG=(.106, .067), SDP=(.085, .057))}


def skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def rot_axis(a, th):
    a = np.asarray(a, float) / np.linalg.norm(a)
    K = skew(a)
    return np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * K @ K


def errors(R, t, Rg, tg):
    """eq. 37: rotation angle of Rg^T R and angle between the unit translations."""
    er = np.arccos(np.clip((np.trace(Rg.T @ R) - 1) / 2, -1, 1))
    et = np.arccos(np.clip(np.dot(tg, t / np.linalg.norm(t)), -1, 1))
    return float(er), float(et)


def K_true():
    return np.array([[800.0, 20.0, 400.0], [0, 600.0, 300.0], [0, 0, 1]])


def perturb_K(rng, K):
    Kp = K.copy()
    for (i, j) in ((0, 0), (1, 1), (0, 1), (0, 2), (1, 2)):
        Kp[i, j] *= rng.uniform(0.9, 1.1)
    return Kp


def config(rng, N):
    """One camera-object configuration: normalised (with perturbed K) points and the true pose."""
    K = K_true()
    c = np.array([0, 0, 400.0])
    while True:
        az, el = rng.uniform(0, 2 * np.pi), np.deg2rad(rng.uniform(10, 40))
        d = np.array([np.sin(el) * np.cos(az), np.sin(el) * np.sin(az), -np.cos(el)])
        C2 = c + rng.uniform(300, 500) * d            # centre of view 2 in view-1 coordinates
        z = (c - C2) / np.linalg.norm(c - C2)         # optical axis of view 2
        x = np.cross([0, 1.0, 0], z)
        x /= np.linalg.norm(x)
        y = np.cross(z, x)
        Rw = np.vstack([x, y, z])                    # rows: view-2 axes in view-1 coordinates
        roll = rot_axis([0, 0, 1], np.deg2rad(rng.uniform(-15, 15)))
        R = roll @ Rw                                # X2 = R (X1 - C2)
        t = -R @ C2
        pts1, pts2 = [], []
        tries = 0
        while len(pts1) < N and tries < 20000:
            tries += 1
            u = rng.normal(size=3)
            X = c + 150 * rng.uniform() ** (1 / 3) * u / np.linalg.norm(u)
            Y = R @ X + t
            if X[2] <= 0 or Y[2] <= 0:
                continue
            p1 = K @ X
            p2 = K @ Y
            p1, p2 = p1[:2] / p1[2], p2[:2] / p2[2]
            if 0 <= p1[0] <= 800 and 0 <= p1[1] <= 600 and 0 <= p2[0] <= 800 and 0 <= p2[1] <= 600:
                pts1.append(p1)
                pts2.append(p2)
        if len(pts1) == N:
            break
    p1 = np.array(pts1) + rng.uniform(-1, 1, size=(N, 2))
    p2 = np.array(pts2) + rng.uniform(-1, 1, size=(N, 2))
    K1, K2 = perturb_K(rng, K), perturb_K(rng, K)
    x1 = cpose.normalize_points(K1, p1)
    x2 = cpose.normalize_points(K2, p2)
    return x1, x2, R, t / np.linalg.norm(t)


# ---- estimators: each returns (R, t) or None -------------------------------------------------
def est_cpose(method):
    def f(x1, x2):
        try:
            r = cpose.relative_pose(x1, x2, method=method)
        except cpose.Error:
            return None  # counted as a failure (error pi)
        return r.R, r.t
    return f


def est_cv2(method):
    def f(x1, x2):
        if cv2 is None:
            return None
        a, b = x1[:, :2].copy(), x2[:, :2].copy()
        flag = cv2.LMEDS if method == "lmeds" else cv2.RANSAC
        E, mask = cv2.findEssentialMat(a, b, np.eye(3), method=flag, prob=0.999, threshold=1e3)
        if E is None or E.shape[0] < 3:
            return None
        _, R, t, _ = cv2.recoverPose(E[:3], a, b, np.eye(3))
        return R, t.ravel()
    return f


def est_poselib_8pt(x1, x2):
    if poselib is None or len(x1) < 8:
        return None
    poses = poselib.relpose_8pt(x1, x2)
    if not poses:
        return None
    return poses[0].R, poses[0].t


def est_poselib_ransac(x1, x2):
    if poselib is None:
        return None
    cam = {"model": "PINHOLE", "width": 2, "height": 2, "params": [1.0, 1.0, 0.0, 0.0]}
    pose, info = poselib.estimate_relative_pose(x1[:, :2], x2[:, :2], cam, cam,
                                                {"max_epipolar_error": 1.0}, {})
    return pose.R, pose.t


METHODS = [("LIN (cpose)", est_cpose("lin")), ("EMMG (cpose)", est_cpose("emmg")),
           ("cv2 LMEDS", est_cv2("lmeds")), ("cv2 RANSAC all-inlier", est_cv2("ransac")),
           ("poselib relpose_8pt", est_poselib_8pt), ("poselib estimate_relative_pose", est_poselib_ransac)]


def synthetic(trials, seed):
    rng = np.random.default_rng(seed)
    out = {}
    for N in (7, 8, 9, 12):
        cfgs = [config(rng, N) for _ in range(trials)]
        res = {}
        for name, f in progress(METHODS, f"relpose synthetic N={N} (methods)"):
            er, et, ts, fails = [], [], [], 0
            for x1, x2, R, t in cfgs:
                t0 = time.perf_counter()
                r = f(x1, x2)
                ts.append(time.perf_counter() - t0)
                if r is None:
                    fails += 1
                    er.append(np.pi)  # a failure counts as the worst-case error (paper: range 0..pi)
                    et.append(np.pi)
                    continue
                a, b = errors(r[0], r[1], R, t)
                er.append(a)
                et.append(b)
            res[name] = dict(er_mean=float(np.mean(er)), er_median=float(np.median(er)),
                             et_mean=float(np.mean(et)), et_median=float(np.median(et)),
                             time_us_median=1e6 * float(np.median(ts)), failures=fails)
        # EMMG reaches a local minimum: its eta never exceeds LIN's
        worse = 0
        for x1, x2, _, _ in cfgs:
            try:
                lin = cpose.relative_pose(x1, x2, "lin")
                em = cpose.relative_pose(x1, x2, "emmg")
                worse += em.cost > lin.cost * (1 + 1e-12)
            except cpose.Error:
                pass
        res["_emmg_cost_above_lin"] = int(worse)
        out[N] = res
    return out


def real_data(use_shared):
    rows = []
    if use_shared:
        src = []
        for name in vgg_data.DATASETS:
            ds = vgg_data.load_dataset(name)
            src += [(name, p["i"], p["j"], p) for p in vgg_data.pairs(ds)]
    else:
        src = [(n, i, j, dict(p1=d["p1"], p2=d["p2"], K1=d["K1"], K2=d["K2"], R=d["R"], t=d["t"]))
               for n, i, j, d in vgg_data.shipped_pairs()]
    for name, i, j, p in progress(src, "relpose real pairs"):
        x1 = cpose.normalize_points(p["K1"], p["p1"])
        x2 = cpose.normalize_points(p["K2"], p["p2"])
        N = len(x1)
        row = dict(dataset=name, i=i, j=j, n=N)
        Eg = skew(p["t"]) @ p["R"]
        row["zeta_gt"] = float(np.sqrt(cpose.algebraic_error(x1, x2, Eg) / N))
        for key, method in (("lin", "lin"), ("emmg", "emmg")):
            try:
                r = cpose.relative_pose(x1, x2, method=method)
                er, et = errors(r.R, r.t, p["R"], p["t"])
                row[key] = dict(er_deg=np.rad2deg(er), et_deg=np.rad2deg(et), zeta=float(np.sqrt(r.cost / N)),
                                iterations=r.iterations)
            except cpose.Error as e:
                row[key] = dict(error=str(e))
        if cv2 is not None:
            E, _ = cv2.findEssentialMat(x1[:, :2].copy(), x2[:, :2].copy(), np.eye(3), cv2.RANSAC, 0.999, 1e-3)
            _, R, t, _ = cv2.recoverPose(E[:3], x1[:, :2].copy(), x2[:, :2].copy(), np.eye(3))
            er, et = errors(R, t.ravel(), p["R"], p["t"])
            row["cv2_ransac_1e-3"] = dict(er_deg=np.rad2deg(er), et_deg=np.rad2deg(et))
        rows.append(row)
    return rows


def timing_8pt(reps=20000, batches=15, seed=7):
    """Same-run side by side of the bare 8-point solvers on 8 points (call overhead included): cpose
    through cffi with pre-made pointers (overhead of an empty cffi call subtracted and reported) and
    poselib.essential_matrix_8pt (pybind11)."""
    rng = np.random.default_rng(seed)
    x1, x2, _, _ = config(rng, 8)
    a, b = np.ascontiguousarray(x1), np.ascontiguousarray(x2)
    pa, pb = cpose.ffi.cast("double *", cpose.ffi.from_buffer(a)), cpose.ffi.cast("double *", cpose.ffi.from_buffer(b))
    E = cpose.ffi.new("double[9]")
    f8, fv = cpose.lib.cpose_essential_8pt, cpose.lib.cpose_version_number
    out = {}

    def run(fn):
        ts = []
        for _ in progress(range(batches), "8-point timing (batches)"):
            t0 = time.perf_counter()
            for _ in range(reps):
                fn()
            ts.append((time.perf_counter() - t0) / reps * 1e6)
        return float(np.median(ts))
    out["cpose_essential_8pt_us"] = run(lambda: f8(pa, pb, 8, E))
    out["cffi_empty_call_us"] = run(lambda: fv())
    if poselib is not None:
        out["poselib_essential_matrix_8pt_us"] = run(lambda: poselib.essential_matrix_8pt(a, b))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=100, help="configurations per N (paper: 100)")
    ap.add_argument("--seed", type=int, default=2024)
    ap.add_argument("--shipped", action="store_true", help="real data from data/vgg instead of ../shared")
    ap.add_argument("--json", default=os.path.join(HERE, "results", "relpose.json"))
    a = ap.parse_args(argv)
    tm = timing_8pt(reps=max(1000, 200 * a.trials))
    print("## 8-point on 8 points, same run, per call (us):", {k: round(v, 3) for k, v in tm.items()})
    if "poselib_essential_matrix_8pt_us" in tm:
        net = tm["cpose_essential_8pt_us"] - tm["cffi_empty_call_us"]
        print(f"cpose (net of the empty cffi call) {net:.3f} us, poselib (with pybind11 overhead) "
              f"{tm['poselib_essential_matrix_8pt_us']:.3f} us, ratio {net / tm['poselib_essential_matrix_8pt_us']:.2f}\n")
    syn = synthetic(a.trials, a.seed)
    print(f"## Synthetic, paper Section IV-A protocol, {a.trials} configurations per N (radians)\n")
    print("| N | method | eps_r mean | eps_r median | eps_t mean | eps_t median | paper mean eps_r / eps_t | "
          "median time (us) | failures |")
    print("|---|---|---|---|---|---|---|---|---|")
    for N, res in syn.items():
        for name, _ in METHODS:
            r = res[name]
            pap = ""
            if name.startswith("LIN"):
                pap = "%.3f / %.3f" % PAPER[N]["LIN"]
            elif name.startswith("EMMG"):
                pap = "%.3f / %.3f" % PAPER[N]["EMMG"]
            print(f"| {N} | {name} | {r['er_mean']:.3f} | {r['er_median']:.3f} | {r['et_mean']:.3f} | "
                  f"{r['et_median']:.3f} | {pap} | {r['time_us_median']:.1f} | {r['failures']} |")
        print(f"| {N} | (paper, convex SDP) | | | | | %.3f / %.3f | | |" % PAPER[N]["SDP"])
    print("\nEMMG eta above LIN eta (should be 0):", {N: r["_emmg_cost_above_lin"] for N, r in syn.items()})
    use_shared = not a.shipped and os.path.isdir(vgg_data.SHARED)
    rows = real_data(use_shared)
    print(f"\n## Real data ({'../shared/data, all pairs' if use_shared else 'data/vgg shipped pairs'}), "
          "errors in degrees, zeta of eq. 38\n")
    print("| pair | N | LIN eps_r | LIN eps_t | EMMG eps_r | EMMG eps_t | cv2 RANSAC eps_r / eps_t | "
          "zeta LIN | zeta EMMG | zeta ground truth | EMMG its |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        L, M = r["lin"], r["emmg"]
        c = r.get("cv2_ransac_1e-3", {})
        if "error" in L or "error" in M:
            def cell(d):
                return d["error"].split(": ", 1)[-1] if "error" in d else f"{d['er_deg']:.3f} / {d['et_deg']:.3f}"
            print(f"| {r['dataset']} {r['i']}-{r['j']} | {r['n']} | LIN: {cell(L)} | | EMMG: {cell(M)} | | | | | "
                  f"{r['zeta_gt']:.3e} | |")
            continue
        print(f"| {r['dataset']} {r['i']}-{r['j']} | {r['n']} | {L['er_deg']:.3f} | {L['et_deg']:.3f} | "
              f"{M['er_deg']:.3f} | {M['et_deg']:.3f} | {c.get('er_deg', float('nan')):.3f} / "
              f"{c.get('et_deg', float('nan')):.3f} | {L['zeta']:.3e} | {M['zeta']:.3e} | {r['zeta_gt']:.3e} | "
              f"{M['iterations']} |")
    ok = [r for r in rows if "error" not in r["lin"] and "error" not in r["emmg"]]
    for ds in ("house", "college"):
        sel = [r for r in ok if r["dataset"] == ds]
        if sel:
            print(f"\n{ds}: {len(sel)} pairs, median LIN eps_r/eps_t "
                  f"{np.median([r['lin']['er_deg'] for r in sel]):.3f}/{np.median([r['lin']['et_deg'] for r in sel]):.3f} deg, "
                  f"EMMG {np.median([r['emmg']['er_deg'] for r in sel]):.3f}/{np.median([r['emmg']['et_deg'] for r in sel]):.3f} deg, "
                  f"zeta EMMG <= zeta LIN in {sum(r['emmg']['zeta'] <= r['lin']['zeta'] for r in sel)}/{len(sel)}, "
                  f"zeta EMMG <= zeta GT in {sum(r['emmg']['zeta'] <= r['zeta_gt'] for r in sel)}/{len(sel)}")
    os.makedirs(os.path.dirname(a.json), exist_ok=True)
    with open(a.json, "w") as f:
        json.dump(dict(trials=a.trials, seed=a.seed, timing_8pt=tm, synthetic={str(k): v for k, v in syn.items()}, real=rows), f,
                  indent=1, default=float)
    return 0


if __name__ == "__main__":
    sys.exit(main())
