#!/usr/bin/env python3
"""Homography decomposition: exactness on random planar scenes and time, cpose vs PoseLib vs OpenCV.

Scenes (the same for every method, and the same distribution as tools/bench/bench_homography.c):
plane n^T X1 = d (n uniform, d log-uniform in [0.1, 10]), rotation angle uniform in [0, pi], translation
of uniform direction with |t|/d log-uniform in [1e-6, 1e3] (about 14 % with the cameras on opposite sides
of the plane, det H < 0), H = lambda (R + (t/d) n^T), lambda = 10^U(-3, 3) > 0.
A scene fails for a method when none of its candidates is within --tol (default 1e-9) of the true motion
in the scale-aware error max(angle(R, R0), |t/d - t0/d| / max(1, |t0/d|), angle(n, n0) min(1, |t0/d|));
failures are also counted with the looser criterion "rotation error > 0.01 deg" (the issue's OpenCV figure).
  cpose     cpose.homography_decompose(H): four solutions, the caller's sign
  cpose+pts cpose.homography_decompose(+-H, x1, x2), 8 plane points, random sign of H
  poselib   poselib.motion_from_homography(H)
  opencv    cv2.decomposeHomographyMat(H, I)
Time: median per call through Python (same H for all), and the C median from tools/bench/bench_homography.c
(built in the given build directory) in the same run.
With --callgrind, also the C instructions per call from valgrind --tool=callgrind (bench_homography
--calls N and 2N: (I(2N) - I(N)) / N, a figure the machine's load does not change).
Usage: bench_homography.py [--trials N] [--timing N] [--tol T] [--build DIR] [--c-trials N] [--callgrind]
"""
import argparse
import json
import os
import re
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "bindings", "python"))
import cpose  # noqa: E402
from progress import progress  # noqa: E402  (tools/bench/progress.py)

import cv2  # noqa: E402
import poselib  # noqa: E402


def scenes(rng, N):
    n = rng.normal(size=(N, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    d = 10 ** rng.uniform(-1, 1, N)
    ax = rng.normal(size=(N, 3))
    ax /= np.linalg.norm(ax, axis=1, keepdims=True)
    th = rng.uniform(0, np.pi, N)
    S = np.zeros((N, 3, 3))
    S[:, 0, 1], S[:, 0, 2], S[:, 1, 2] = -ax[:, 2], ax[:, 1], -ax[:, 0]
    S = S - S.transpose(0, 2, 1)
    R = np.eye(3) + np.sin(th)[:, None, None] * S + (1 - np.cos(th))[:, None, None] * S @ S
    u = rng.normal(size=(N, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    t = (d * 10 ** rng.uniform(-6, 3, N))[:, None] * u
    lam = 10 ** rng.uniform(-3, 3, N)
    H = lam[:, None, None] * (R + t[:, :, None] * n[:, None, :] / d[:, None, None])
    # 8 plane points in a disc of radius d around d n, bearings x1 = X1, x2 = X2
    a = np.where(np.abs(n[:, :1]) > 0.6, [[0.0, 1, 0]], [[1.0, 0, 0]])
    e1 = np.cross(n, a)
    e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
    e2 = np.cross(n, e1)
    r = d[:, None] * np.sqrt(rng.uniform(size=(N, 8)))
    ph = rng.uniform(0, 2 * np.pi, (N, 8))
    X1 = (d[:, None] * n)[:, None, :] + (r * np.cos(ph))[..., None] * e1[:, None] + (r * np.sin(ph))[..., None] * e2[:, None]
    X2 = np.einsum("nij,nkj->nki", R, X1) + t[:, None, :]
    sign = np.where(rng.uniform(size=N) < 0.5, -1.0, 1.0)
    return dict(R=R, t=t, n=n, d=d, H=H, X1=X1, X2=X2, sign=sign)


def rot_angle(Ra, Rb):
    M = Ra.T @ Rb
    # atan2 form: accurate for tiny angles as well
    w = np.array([M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]])
    return np.arctan2(np.linalg.norm(w), np.trace(M) - 1)


def err(R, td, nrm, R0, td0, n0):
    ntd = np.linalg.norm(td0)
    eR = rot_angle(R, R0)
    et = np.linalg.norm(td - td0) / max(1.0, ntd)
    c = np.cross(nrm, n0)
    en = np.arctan2(np.linalg.norm(c), nrm @ n0) * min(1.0, ntd)
    return max(eR, et, en), eR


def evaluate(S, N, tol):
    names = ["cpose", "cpose+pts", "poselib", "opencv"]
    fail = {k: 0 for k in names}
    fail_pos = {k: 0 for k in names}  # among the scenes with det H > 0 (cameras on the same side)
    fail_rot_pos = {k: 0 for k in names}
    fail_rot = {k: 0 for k in names}
    worst = {k: 0.0 for k in names}
    I3 = np.eye(3)
    for i in progress(range(N), "homography scenes"):
        R0, n0 = S["R"][i], S["n"][i]
        td0 = S["t"][i] / S["d"][i]
        H = S["H"][i]
        cands = {}
        cands["cpose"] = [(m.R, m.t_over_d, m.normal) for m in cpose.homography_decompose(H)]
        try:
            ms = cpose.homography_decompose(S["sign"][i] * H, S["X1"][i], S["X2"][i])
            cands["cpose+pts"] = [(m.R, m.t_over_d, m.normal) for m in ms]
        except cpose.Error:
            cands["cpose+pts"] = []
        poses, normals = poselib.motion_from_homography(H)
        cands["poselib"] = [(p.R, p.t, normals[k]) for k, p in enumerate(poses)]
        _, Rs, ts, ns = cv2.decomposeHomographyMat(H, I3)
        cands["opencv"] = [(Rs[k], ts[k].ravel(), ns[k].ravel()) for k in range(len(Rs))]
        pos = np.linalg.det(H) > 0
        for k in names:
            best, bestR = np.inf, np.inf
            for R, td, nrm in cands[k]:
                e, eR = err(R, td, nrm, R0, td0, n0)
                best, bestR = min(best, e), min(bestR, eR)
            if not best <= tol:
                fail[k] += 1
                fail_pos[k] += int(pos)
            if not bestR <= np.radians(0.01):
                fail_rot[k] += 1
                fail_rot_pos[k] += int(pos)
            if np.isfinite(best):
                worst[k] = max(worst[k], best)
    return fail, fail_rot, worst, fail_pos, fail_rot_pos


def time_python(S, reps):
    Hs = [S["H"][i] for i in range(min(reps, len(S["H"])))]
    I3 = np.eye(3)
    out = {}
    for name, fn in [("cpose", lambda H: cpose.homography_decompose(H)),
                     ("poselib", lambda H: poselib.motion_from_homography(H)),
                     ("opencv", lambda H: cv2.decomposeHomographyMat(H, I3))]:
        meds = []
        for _ in range(7):
            t0 = time.perf_counter()
            for H in Hs:
                fn(H)
            meds.append((time.perf_counter() - t0) / len(Hs))
        out[name] = float(np.median(meds)) * 1e9
    return out


def time_c(build, c_trials):
    exe = os.path.join(build, "bench_homography")
    if not os.path.exists(exe):
        return None, None
    r = subprocess.run([exe, "--trials", str(c_trials), "--timing", "200000"], capture_output=True, text=True)
    m = re.search(r"decompose ([0-9.]+) ns, decompose\+8 pts ([0-9.]+) ns, known plane ([0-9.]+) ns", r.stdout)
    return (dict(decompose=float(m.group(1)), decompose_8pts=float(m.group(2)), known_plane=float(m.group(3)))
            if m else None), r.stdout


def callgrind_c(build, n=20000):
    """Instructions per call of each C entry point: callgrind totals for n and 2n calls, differenced."""
    exe = os.path.join(build, "bench_homography")
    if not os.path.exists(exe):
        return None
    out = {}
    for mode in ("nopts", "pts", "known"):
        tot = []
        for calls in (n, 2 * n):
            cg = os.path.join(ROOT, "tools", "bench", "results", f"callgrind_homography_{mode}_{calls}.out")
            subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={cg}", exe, "--calls", str(calls),
                            "--mode", mode], capture_output=True, check=True)
            with open(cg) as f:
                tot.append(int(next(line for line in f if line.startswith("summary:")).split()[1]))
            os.remove(cg)
        out[mode] = (tot[1] - tot[0]) / n
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--trials", type=int, default=100000)
    ap.add_argument("--timing", type=int, default=2000, help="distinct H per timing loop")
    ap.add_argument("--tol", type=float, default=1e-9)
    ap.add_argument("--seed", type=int, default=20261212)
    ap.add_argument("--build", default=os.path.join(ROOT, "build-homog"))
    ap.add_argument("--c-trials", type=int, default=0, help="exactness scenes for the C program (0: timing only)")
    ap.add_argument("--callgrind", action="store_true", help="C instructions per call (valgrind)")
    ap.add_argument("--json", default=os.path.join(ROOT, "tools", "bench", "results", "homography.json"))
    args = ap.parse_args()

    rng = np.random.default_rng(args.seed)
    S = scenes(rng, args.trials)
    neg = float(np.mean(np.linalg.det(S["H"]) < 0))
    t0 = time.time()
    fail, fail_rot, worst, fail_pos, fail_rot_pos = evaluate(S, args.trials, args.tol)
    npos = int(np.sum(np.linalg.det(S["H"]) > 0))
    print(f"{args.trials} scenes (det H < 0 in {100 * neg:.1f} %), tol {args.tol:g}  [{time.time() - t0:.0f} s]")
    print(f"{'':<10} {'all scenes':^40}  {'det H > 0 only (' + str(npos) + ')':^30}")
    print(f"{'method':<10} {'fail (tol)':>11} {'per 1e6':>9} {'fail (>0.01 deg)':>17}  {'fail (tol)':>11} {'fail (>0.01 deg)':>17} {'worst err':>10}")
    for k in fail:
        print(f"{k:<10} {fail[k]:11d} {1e6 * fail[k] / args.trials:9.1f} {fail_rot[k]:17d}  {fail_pos[k]:11d} "
              f"{fail_rot_pos[k]:17d} {worst[k]:10.2e}")
    tp = time_python(S, args.timing)
    tc, c_out = time_c(args.build, args.c_trials)
    print("\ntime per decomposition, median (Python call incl. binding overhead):")
    for k, v in tp.items():
        print(f"  {k:<8} {v / 1e3:7.2f} us   ratio to cpose {v / tp['cpose']:.2f}")
    if tc:
        print(f"C (bench_homography): decompose {tc['decompose']:.0f} ns, with 8 points {tc['decompose_8pts']:.0f} ns, "
              f"known plane {tc['known_plane']:.0f} ns; cv2 via Python / cpose C = {tp['opencv'] / tc['decompose']:.1f}")
        if args.c_trials:
            print(c_out)
    ic = callgrind_c(args.build) if args.callgrind else None
    if ic:
        print(f"C instructions per call (callgrind, 40000 - 20000 calls): decompose {ic['nopts']:.0f}, with 8 points "
              f"{ic['pts']:.0f}, known plane {ic['known']:.0f}")
    os.makedirs(os.path.dirname(args.json), exist_ok=True)
    with open(args.json, "w") as f:
        json.dump(dict(trials=args.trials, tol=args.tol, det_negative_fraction=neg, failures=fail,
                       failures_rot_0p01deg=fail_rot, worst=worst,
                       det_positive_scenes=npos, failures_det_positive=fail_pos, failures_rot_det_positive=fail_rot_pos, python_ns=tp, c_ns=tc, c_instructions=ic), f, indent=1)


if __name__ == "__main__":
    main()
