#!/usr/bin/env python3
"""Central P3P: cpose.p3p vs poselib.p3p vs cv2.solveP3P through Python, on the same instances.

Protocols (seeded):
  cube         the paper's protocol (Miraldo & Araujo Sec. V-A) for the central case: camera-frame
               points uniform in a cube of side 500 centred at the camera, bearings = the points, a
               uniform random rotation and a translation in U[-250, 250]^3; p_w = R^T (p_c - t).
               cpose and PoseLib (bearing input) only: the points surround the camera.
  perspective  the same but with z in [100, 600] (points in front of a pinhole camera), so that
               cv2.solveP3P (normalised image points, K = I) takes part.
For every trial and solver the returned pose closest to the ground truth gives the geodesic rotation
error; a trial FAILS when no pose has angle <= 1e-6 and |dt| / 500 <= 1e-6. Solution sets are
compared with cpose's (same count and every pose matched within 1e-6). Time per call: the median
over repetitions of the mean per-call time of a Python loop over all instances (includes each
binding's conversion overhead: the C figures are in callgrind_minimal.sh / bench_minimal_callgrind).

usage: bench_p3p.py [--trials N] [--seed S] [--reps R] [--json PATH]
"""
import argparse
import json
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "bindings", "python"))

import cpose  # noqa: E402
from geom import rot_angle, rotations  # noqa: E402  (tools/bench/geom.py)
from progress import progress  # noqa: E402  (tools/bench/progress.py)

try:
    import poselib
except ImportError:  # pragma: no cover
    poselib = None
try:
    import cv2
except ImportError:  # pragma: no cover
    cv2 = None

L = 500.0
TOL = 1e-6


def instances(rng, n, perspective):
    R = rotations(rng, n)
    t = rng.uniform(-250, 250, (n, 3))
    Pc = rng.uniform(-250, 250, (n, 3, 3))
    if perspective:
        Pc[:, :, 2] = rng.uniform(100, 600, (n, 3))
    X = np.einsum("nji,nkj->nki", R, Pc - t[:, None, :])  # R^T (p - t), row-wise
    return [dict(X=np.ascontiguousarray(X[i]), F=np.ascontiguousarray(Pc[i]), R=R[i], t=t[i]) for i in range(n)]


# ---- the solvers, each returning a list of (R, t) ---------------------------------------------------
def run_cpose(inst):
    return [(p.R, p.t) for p in cpose.p3p(inst["X"], inst["F"])]


def run_poselib(inst):
    F = inst["F"] / np.linalg.norm(inst["F"], axis=1, keepdims=True)
    return [(p.R, p.t) for p in poselib.p3p(F, inst["X"])]


def run_cv2(inst):
    img = (inst["F"][:, :2] / inst["F"][:, 2:3]).reshape(3, 1, 2)
    n, rv, tv = cv2.solveP3P(inst["X"].reshape(3, 1, 3), img, np.eye(3), None, flags=cv2.SOLVEPNP_P3P)
    return [(cv2.Rodrigues(r)[0], np.asarray(tt).ravel()) for r, tt in zip(rv, tv)]


def call_fn(name):
    """The bare call (inputs prepared in advance) that is timed for each solver."""
    if name == "cpose":
        return lambda d: cpose.p3p(d["X"], d["F"])
    if name == "poselib":
        return lambda d: poselib.p3p(d["Fu"], d["X"])
    return lambda d: cv2.solveP3P(d["X3"], d["img"], d["K"], None, flags=cv2.SOLVEPNP_P3P)


def evaluate(name, insts, ref_sets=None):
    fn = {"cpose": run_cpose, "poselib": run_poselib, "cv2": run_cv2}[name]
    errs, fails, counts, same, sets = [], 0, [], 0, []
    for k, d in enumerate(progress(insts, f"{name} accuracy")):
        sols = fn(d)
        sets.append(sols)
        counts.append(len(sols))
        best = min(((float(rot_angle(R, d["R"])), np.linalg.norm(t - d["t"]) / L) for R, t in sols), default=(np.inf, np.inf),
                   key=lambda e: max(e))
        errs.append(best[0])
        if not (best[0] <= TOL and best[1] <= TOL):
            fails += 1
        if ref_sets is not None:
            ref = ref_sets[k]
            if len(ref) == len(sols) and all(
                    min((float(rot_angle(R, R2)) + np.linalg.norm(t - t2) / L for R2, t2 in ref), default=np.inf) <= TOL
                    for R, t in sols):
                same += 1
    errs = np.array(errs)
    finite = errs[np.isfinite(errs)]
    out = dict(median_rot_err=float(np.median(finite)) if finite.size else None,
               p99_rot_err=float(np.percentile(finite, 99)) if finite.size else None,
               fail_fraction=fails / len(insts), mean_solutions=float(np.mean(counts)))
    if ref_sets is not None:
        out["same_solution_set_as_cpose"] = same / len(insts)
    return out, sets


def time_per_call(name, insts, reps):
    prep = []
    for d in insts:
        e = dict(X=d["X"], F=d["F"])
        e["Fu"] = d["F"] / np.linalg.norm(d["F"], axis=1, keepdims=True)
        e["X3"] = d["X"].reshape(3, 1, 3)
        e["img"] = np.ascontiguousarray((d["F"][:, :2] / d["F"][:, 2:3]).reshape(3, 1, 2))
        e["K"] = np.eye(3)
        prep.append(e)
    fn = call_fn(name)
    per = []
    for _ in progress(range(reps), f"{name} timing"):
        t0 = time.perf_counter()
        for e in prep:
            fn(e)
        per.append((time.perf_counter() - t0) / len(prep))
    return float(np.median(per))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--trials", type=int, default=100000)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--json", default=os.path.join(HERE, "..", "..", "results", "bench_p3p.json"))
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    report = {"trials": args.trials, "seed": args.seed}
    for proto in ("cube", "perspective"):
        insts = instances(rng, args.trials, proto == "perspective")
        names = ["cpose"] + (["poselib"] if poselib else []) + (["cv2"] if cv2 and proto == "perspective" else [])
        res, ref = {}, None
        for name in names:
            r, sets = evaluate(name, insts, None if name == "cpose" else ref)
            if name == "cpose":
                ref = sets
            r["us_per_call_python"] = 1e6 * time_per_call(name, insts[: min(len(insts), 20000)], args.reps)
            res[name] = r
        report[proto] = res
        print(f"\n== {proto} protocol, {args.trials} trials ==")
        print(f"{'solver':10s} {'median rot err':>15s} {'p99 rot err':>12s} {'fail frac':>10s} {'mean #sol':>10s} "
              f"{'same set':>9s} {'us/call':>8s} {'ratio':>6s}")
        for name, r in res.items():
            ratio = r["us_per_call_python"] / res["cpose"]["us_per_call_python"]
            print(f"{name:10s} {r['median_rot_err']:15.3e} {r['p99_rot_err']:12.3e} {r['fail_fraction']:10.2e} "
                  f"{r['mean_solutions']:10.4f} {r.get('same_solution_set_as_cpose', 1.0):9.4f} "
                  f"{r['us_per_call_python']:8.3f} {ratio:6.2f}")
    os.makedirs(os.path.dirname(os.path.abspath(args.json)), exist_ok=True)
    with open(args.json, "w") as f:
        json.dump(report, f, indent=2)
    print(f"\nwrote {os.path.abspath(args.json)}")


if __name__ == "__main__":
    main()
