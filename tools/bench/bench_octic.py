#!/usr/bin/env python3
"""gP3P fast path (issue 9): the octic root finder vs the paper's 14x14 PEP, on the same instances.

Protocol (Miraldo & Araujo Sec. V-A, as tools/bench/bench_gp3p.py): camera-frame points uniform in a
cube of side 500 centred at the camera origin, a random unit direction d per point and the ray
origin x = p - u d (u ~ U[0, 100], so the ground truth is ahead on every ray), a uniform random
rotation and a translation in U[-250, 250]^3; p_w = R^T (p_c - t). Both methods go through
cpose.gp3p_rays(..., method=...) (so the same setup, null space, polish and decomposition), and
poselib.gp3p on the same instances for reference.

Reported per method: median / 99th percentile geodesic rotation error of the pose closest to the
ground truth, fraction of trials without a pose within 1e-6 (angle and |dt| / 500), mean number of
solutions without / with the orientation constraint (paper Table II: 3.686 / 2.909), and the
fraction of trials on which the octic and the PEP14 paths return the same solution set (same count,
every pose matched within 1e-6). Python time per call is printed for information (binding overhead
included; the C instruction counts are in tools/bench/callgrind_minimal.sh).

usage: bench_octic.py [--trials N] [--seed S] [--json PATH]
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

L = 500.0
TOL = 1e-6


def same_set(a, b):
    if len(a) != len(b):
        return False
    return all(min((float(rot_angle(R, R2)) + np.linalg.norm(t - t2) / L for R2, t2 in b), default=np.inf) <= TOL
               for R, t in a)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--trials", type=int, default=100000)
    ap.add_argument("--seed", type=int, default=9)
    ap.add_argument("--json", default=os.path.join(HERE, "..", "..", "results", "bench_octic.json"))
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    n = args.trials
    R = rotations(rng, n)
    t = rng.uniform(-250, 250, (n, 3))
    Pc = rng.uniform(-250, 250, (n, 3, 3))
    D = rng.standard_normal((n, 3, 3))
    D /= np.linalg.norm(D, axis=2, keepdims=True)
    O = Pc - rng.uniform(0, 100, (n, 3, 1)) * D
    X = np.einsum("nji,nkj->nki", R, Pc - t[:, None, :])

    methods = ["octic", "pep14"]
    stats = {m: dict(err=[], fail=0, nsol=0, nfront=0, time=0.0) for m in methods + (["poselib"] if poselib else [])}
    same = 0
    for k in progress(range(n), "octic / pep14 / poselib"):
        Xk, Ok, Dk = np.ascontiguousarray(X[k]), np.ascontiguousarray(O[k]), np.ascontiguousarray(D[k])
        sets = {}
        for m in methods:
            t0 = time.perf_counter()
            sols = [(p.R, p.t) for p in cpose.gp3p_rays(Xk, Ok, Dk, method=m)]
            stats[m]["time"] += time.perf_counter() - t0
            stats[m]["nfront"] += len(cpose.gp3p_rays(Xk, Ok, Dk, front_only=True, method=m))
            sets[m] = sols
        if poselib:
            t0 = time.perf_counter()
            ps = poselib.gp3p(list(Ok), list(Dk), list(Xk))
            stats["poselib"]["time"] += time.perf_counter() - t0
            sets["poselib"] = [(p.R, p.t) for p in ps]
            # PoseLib returns every real solution (no orientation test): count those in front
            nf = 0
            for Rp, tp in sets["poselib"]:
                pc = Xk @ Rp.T + tp
                nf += bool(np.all(np.sum(Dk * (pc - Ok), axis=1) > 0))
            stats["poselib"]["nfront"] += nf
        for m, sols in sets.items():
            st = stats[m]
            st["nsol"] += len(sols)
            best = min(((float(rot_angle(Rs, R[k])), np.linalg.norm(ts - t[k]) / L) for Rs, ts in sols),
                       default=(np.inf, np.inf), key=lambda e: max(e))
            st["err"].append(best[0])
            if not (best[0] <= TOL and best[1] <= TOL):
                st["fail"] += 1
        same += same_set(sets["octic"], sets["pep14"]) and same_set(sets["pep14"], sets["octic"])
    report = {"trials": n, "seed": args.seed, "same_solution_sets_octic_pep14": same / n}
    print(f"gP3P, {n} trials (seed {args.seed}); octic and PEP14 return the same solution set on "
          f"{100.0 * same / n:.3f} % of the trials")
    print(f"{'method':8s} {'median rot':>11s} {'p99 rot':>10s} {'fail frac':>10s} {'mean #sol':>10s} {'front':>7s} "
          f"{'us/call(py)':>11s}")
    for m, st in stats.items():
        e = np.array(st["err"])
        fe = e[np.isfinite(e)]
        r = dict(median_rot_err=float(np.median(fe)), p99_rot_err=float(np.percentile(fe, 99)),
                 fail_fraction=st["fail"] / n, mean_solutions=st["nsol"] / n, mean_solutions_front=st["nfront"] / n,
                 us_per_call_python=1e6 * st["time"] / n)
        report[m] = r
        print(f"{m:8s} {r['median_rot_err']:11.3e} {r['p99_rot_err']:10.3e} {r['fail_fraction']:10.2e} "
              f"{r['mean_solutions']:10.4f} {r['mean_solutions_front']:7.4f} {r['us_per_call_python']:11.2f}")
    os.makedirs(os.path.dirname(os.path.abspath(args.json)), exist_ok=True)
    with open(args.json, "w") as f:
        json.dump(report, f, indent=2)
    print(f"wrote {os.path.abspath(args.json)}")


if __name__ == "__main__":
    main()
