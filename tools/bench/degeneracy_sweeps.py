#!/usr/bin/env python3
"""Near-degenerate sweeps through the Python binding (issue 7).

Each sweep moves a family of exact (noise-free) instances towards a degenerate configuration with a
parameter delta (log-spaced from 1 down to 1e-15) and records, per delta:
  * the fraction of calls that return an error status (cpose.Error),
  * the error of the best returned pose against the ground truth (rotation angle, rad; median and max),
  * the number of WRONG successes.

A success is WRONG when BOTH hold:
  (1) no returned pose is near the truth: rotation error > tol(delta) = 1e-6 + 1e-12 / delta
      (the conditioning of these configurations grows like 1/delta, so an accurate solver loses
      about log10(1/delta) digits of the pose; 1e-12/delta allows three orders of magnitude more
      than the rounding floor eps/delta), and
  (2) the returned poses violate the solver's own equations: incidence distance / scale > 1e-6
      (gP3P, P3P), epipolar residual |x2^T E x1| / (|x1| |x2| |E|) > 1e-6 (relative pose) or the
      homography recomposition |H - mu (R + t n^T / d)| / |H| > 1e-6 (known plane).
A pose that satisfies the equations but is far from the truth is a legitimate other solution of an
ill-posed instance (e.g. the second pose of a near-collinear P3P), not a wrong answer.

Sweeps: collinear (gP3P, P3P: the third point approaches the line of the first two), parallel rays
(gP3P: ray 2 turns towards the direction of ray 1; P3P: bearing 2 approaches bearing 1), plane near
the origin (gP3P: the plane of the world points approaches the world origin -- which must keep
solving --, known-plane decomposition: pi_0 -> 0), baseline -> 0 (relative pose LIN, EMMG, SDP).

Writes results/degeneracy_sweeps.json and results/degeneracy_<sweep>.png, copies the PNGs to
tools/bench/results/figures/, prints a summary table, and exits 1 if any sweep point returned a
wrong pose with success.
Usage: degeneracy_sweeps.py [--trials N] [--sdp-trials N] [--no-plots]
"""
import argparse
import json
import os
import shutil
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
_DEV = os.path.join(ROOT, "bindings", "python")
if any(f.startswith("_cpose") for f in os.listdir(os.path.join(_DEV, "cpose"))):
    sys.path.insert(0, _DEV)  # the in-place development build, else the installed package
import cpose  # noqa: E402
from progress import progress  # noqa: E402  (tools/bench/progress.py)

DELTAS = [10.0 ** -k for k in range(0, 16)]
EQ_TOL = 1e-6


def tol_pose(delta):
    return 1e-6 + 1e-12 / delta


def rot_angle(R1, R2):
    M = R1.T @ R2
    c = np.clip((np.trace(M) - 1) / 2, -1, 1)
    s = np.linalg.norm([M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]]) / 2
    return float(np.arctan2(s, c))


def random_rotation(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def rot_about(axis, angle):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


# ---- gP3P / P3P instances ----------------------------------------------------------------------------
def gp3p_instance(rng, pc, central):
    """Camera-frame points pc (3,3) -> world points, rays (origins, unit dirs), moments, truth."""
    R = random_rotation(rng)
    t = rng.normal(size=3)
    pw = (pc - t) @ R  # R^T (pc - t)
    o = np.zeros((3, 3)) if central else 0.3 * rng.normal(size=(3, 3))
    d = pc - o
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    m = np.cross(o, d)
    return pw, o, d, m, R, t


def incidence(pw, d, m, P):
    """worst distance of R p_i + t to line i, relative to the scene scale"""
    pc = pw @ P.R.T + P.t
    scale = np.linalg.norm(pw - pw.mean(0), axis=1).mean() + np.linalg.norm(pc, axis=1) + np.linalg.norm(P.t)
    r = np.cross(pc, d) - m
    return float(np.max(np.linalg.norm(r, axis=1) / scale))


def run_pose_solver(fn, R, t, eq):
    """-> (status, best rotation error, wrong flag)"""
    try:
        poses = fn()
    except cpose.Error as e:
        return e.status, None, False
    if not poses:
        return 0, None, False
    errs = [rot_angle(P.R, R) + np.linalg.norm(P.t - t) / (1 + np.linalg.norm(t)) for P in poses]
    best = min(errs)
    return len(poses), best, [eq(P) for P in poses]


def sweep_gp3p(rng, trials, kind):
    """kind: collinear | parallel | plane_origin; solvers gp3p (Plücker) and p3p (central)"""
    out = {}
    for solver in (("gp3p",) if kind == "plane_origin" else ("gp3p", "p3p")):
        rows = []
        for delta in progress(DELTAS, f"{kind} sweep, {solver} (deltas)"):
            n_err = n_ok = n_wrong = 0
            errs = []
            for _ in range(trials):
                central = solver == "p3p"
                pc = np.column_stack([rng.uniform(-1, 1, 3), rng.uniform(-1, 1, 3), rng.uniform(4, 6, 3)])
                if kind == "collinear":  # p3 -> on the line p1 p2
                    u = rng.uniform(0.2, 0.8)
                    nrm = np.cross(pc[1] - pc[0], rng.normal(size=3))
                    nrm /= np.linalg.norm(nrm)
                    pc[2] = pc[0] + u * (pc[1] - pc[0]) + delta * np.linalg.norm(pc[1] - pc[0]) * nrm
                elif kind == "parallel":
                    if central:  # bearing 2 -> bearing 1: point 2 moves onto the ray of point 1
                        b1 = pc[0] / np.linalg.norm(pc[0])
                        perp = np.cross(b1, rng.normal(size=3))
                        perp /= np.linalg.norm(perp)
                        pc[1] = b1 * rng.uniform(3, 7) + delta * 2.0 * perp
                pw, o, d, m, R, t = gp3p_instance(rng, pc, central)
                if kind == "parallel" and not central:  # ray 2 turns towards the direction of ray 1
                    v = d[1] - d[0] * (d[0] @ d[1])
                    if np.linalg.norm(v) < 1e-12:
                        v = np.cross(d[0], [1, 0, 0])
                    v /= np.linalg.norm(v)
                    d2 = d[0] + delta * v
                    d2 /= np.linalg.norm(d2)
                    o[1] = pc[1] - 3.0 * d2  # the ray still passes through its point
                    d[1] = d2
                    m[1] = np.cross(o[1], d2)
                if kind == "plane_origin":  # world frame: the plane of the points at distance delta from 0
                    nrm = np.cross(pw[1] - pw[0], pw[2] - pw[0])
                    nrm /= np.linalg.norm(nrm)
                    dist = nrm @ pw[0]
                    shift = (dist - delta * np.sign(dist or 1.0)) * nrm  # move the world origin
                    pw = pw - shift
                    t = t + R @ shift
                eq = lambda P, pw=pw, d=d, m=m: incidence(pw, d, m, P)  # noqa: E731
                if central:
                    st, best, eqs = run_pose_solver(lambda: cpose.p3p(pw, d), R, t, eq)
                else:
                    st, best, eqs = run_pose_solver(lambda: cpose.gp3p(pw, d, m), R, t, eq)
                if st < 0:
                    n_err += 1
                    continue
                n_ok += 1
                if best is not None:
                    errs.append(best)
                near = best is not None and best <= tol_pose(delta)
                if st > 0 and not near and max(eqs) > EQ_TOL:
                    n_wrong += 1
            rows.append(row(delta, trials, n_err, n_ok, n_wrong, errs))
        out[solver] = rows
    return out


def row(delta, trials, n_err, n_ok, n_wrong, errs):
    return {"delta": delta, "trials": trials, "error_fraction": n_err / trials, "successes": n_ok,
            "wrong_successes": n_wrong, "median_err": float(np.median(errs)) if errs else None,
            "max_err": float(np.max(errs)) if errs else None}


# ---- known plane: pi_0 -> 0 ---------------------------------------------------------------------------
def sweep_known_plane(rng, trials):
    rows = []
    for delta in progress(DELTAS, "known-plane sweep (deltas)"):
        n_err = n_ok = n_wrong = 0
        errs = []
        for _ in range(trials):
            R = rot_about(rng.normal(size=3), rng.uniform(0.1, 0.6))
            t = 0.5 * rng.normal(size=3)
            n = np.array([0.2 * rng.normal(), 0.2 * rng.normal(), 1.0])
            n /= np.linalg.norm(n)
            plane = np.append(n, delta)  # pi_0 = delta: the plane approaches the source origin
            H = R + np.outer(t, n) / delta
            try:
                P = cpose.homography_decompose_known_plane(H, plane)
            except cpose.Error:
                n_err += 1
                continue
            n_ok += 1
            err = rot_angle(P.R, R) + np.linalg.norm(P.t - t) / (1 + np.linalg.norm(t))
            errs.append(err)
            M = P.R + np.outer(P.t, plane[:3]) / plane[3]
            mu = np.sum(H * M) / np.sum(M * M)
            recomp = np.linalg.norm(H - mu * M) / np.linalg.norm(H)
            if err > tol_pose(delta) and recomp > EQ_TOL:
                n_wrong += 1
        rows.append(row(delta, trials, n_err, n_ok, n_wrong, errs))
    return {"known_plane": rows}


# ---- relative pose: baseline -> 0 ---------------------------------------------------------------------
def rel_instance(rng, n, baseline):
    R = rot_about(rng.normal(size=3), rng.uniform(0.1, 0.5))
    t = np.array([rng.normal(), rng.normal(), 0.3 * rng.normal()])
    t /= np.linalg.norm(t)
    X = np.column_stack([rng.uniform(-2, 2, n), rng.uniform(-2, 2, n), rng.uniform(4, 8, n)])
    Y = X @ R.T + baseline * t
    return X / X[:, 2:], Y / Y[:, 2:], R, t


def epipolar(x1, x2, E):
    E = np.asarray(E).reshape(3, 3)
    v = np.einsum("ij,jk,ik->i", x2, E, x1)
    return float(np.max(np.abs(v) / (np.linalg.norm(x1, axis=1) * np.linalg.norm(x2, axis=1) * np.linalg.norm(E))))


def sweep_baseline(rng, trials, sdp_trials):
    out = {}
    for method in ("lin", "emmg", "sdp"):
        rows = []
        nt = sdp_trials if method == "sdp" else trials
        for delta in progress(DELTAS, f"baseline sweep, {method} (deltas)"):
            n_err = n_ok = n_wrong = 0
            errs = []
            for _ in range(nt):
                x1, x2, R, t = rel_instance(rng, 20, delta)
                try:
                    res = cpose.relative_pose(x1, x2, method=method)
                except cpose.Error:
                    n_err += 1
                    continue
                n_ok += 1
                # the translation direction is unobservable as delta -> 0: measure R and t both
                err = rot_angle(res.R, R) + min(np.linalg.norm(res.t - t), np.linalg.norm(res.t + t))
                errs.append(err)
                if err > tol_pose(delta) and epipolar(x1, x2, res.E) > EQ_TOL:
                    n_wrong += 1
            rows.append(row(delta, nt, n_err, n_ok, n_wrong, errs))
        out[method] = rows
    return out


def plot(name, title, data, outdir, figdir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    for solver, rows in data.items():
        d = [r["delta"] for r in rows]
        med = [r["median_err"] if r["median_err"] is not None else np.nan for r in rows]
        mx = [r["max_err"] if r["max_err"] is not None else np.nan for r in rows]
        line, = a1.loglog(d, np.maximum(med, 1e-17), "o-", label=f"{solver} median")
        a1.loglog(d, np.maximum(mx, 1e-17), "x--", color=line.get_color(), label=f"{solver} max")
        a2.semilogx(d, [r["error_fraction"] for r in rows], "o-", color=line.get_color(), label=solver)
    a1.loglog(DELTAS, [tol_pose(x) for x in DELTAS], "k:", label="tol(delta)")
    a1.set_xlabel("degeneracy parameter delta")
    a1.set_ylabel("pose error of successes (rad + rel. t)")
    a1.invert_xaxis()
    a1.legend(fontsize=7)
    a2.set_xlabel("degeneracy parameter delta")
    a2.set_ylabel("fraction returning an error status")
    a2.set_ylim(-0.05, 1.05)
    a2.invert_xaxis()
    a2.legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    path = os.path.join(outdir, f"degeneracy_{name}.png")
    fig.savefig(path, dpi=90)
    plt.close(fig)
    shutil.copy(path, os.path.join(figdir, os.path.basename(path)))
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--trials", type=int, default=200)
    ap.add_argument("--sdp-trials", type=int, default=10)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--no-plots", action="store_true")
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    sweeps = {
        "collinear": ("points approaching collinear", sweep_gp3p(rng, args.trials, "collinear")),
        "parallel": ("rays approaching parallel", sweep_gp3p(rng, args.trials, "parallel")),
        "plane_origin": ("plane approaching the origin (gP3P world plane; known-plane pi_0)",
                         {"gp3p": sweep_gp3p(rng, args.trials, "plane_origin")["gp3p"],
                          **sweep_known_plane(rng, args.trials)}),
        "baseline": ("baseline approaching zero (relative pose, 20 points)",
                     sweep_baseline(rng, args.trials, args.sdp_trials)),
    }
    outdir = os.path.join(ROOT, "results")
    figdir = os.path.join(ROOT, "tools", "bench", "results", "figures")
    os.makedirs(outdir, exist_ok=True)
    os.makedirs(figdir, exist_ok=True)
    total_wrong = 0
    print("| sweep | solver | delta where errors start (>= 50% error status) | worst median error (success) | wrong successes |")
    print("|---|---|---|---|---|")
    for name, (title, data) in sweeps.items():
        for solver, rows in data.items():
            wrong = sum(r["wrong_successes"] for r in rows)
            total_wrong += wrong
            start = next((r["delta"] for r in rows if r["error_fraction"] >= 0.5), None)
            meds = [r["median_err"] for r in rows if r["median_err"] is not None]
            print(f"| {name} | {solver} | {start if start is not None else 'never'} | "
                  f"{max(meds) if meds else float('nan'):.2e} | {wrong} |")
        if not args.no_plots:
            plot(name, title, data, outdir, figdir)
    with open(os.path.join(outdir, "degeneracy_sweeps.json"), "w") as f:
        json.dump({"trials": args.trials, "sdp_trials": args.sdp_trials, "seed": args.seed, "eq_tol": EQ_TOL,
                   "tol_pose": "1e-6 + 1e-12/delta", "sweeps": {k: v[1] for k, v in sweeps.items()}}, f, indent=1)
    print(f"\nwrong successes over all sweep points: {total_wrong}")
    return 1 if total_wrong else 0


if __name__ == "__main__":
    sys.exit(main())
