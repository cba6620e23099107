#!/usr/bin/env python3
"""gP3P accuracy / solution-count / speed benchmark on the protocol of Miraldo & Araujo, Sec. V-A.

Protocol: camera-frame points uniform in a cube of side 500 centred at the camera origin, a random
unit direction per point and a line reference point x = p - u d (u ~ U[0, 100], so the ground truth
is "ahead" on every ray), a random rotation (uniform on SO(3)) and translation (U[-250, 250]^3); the
world points are p_w = R^T (p_c - t). Central case: the same points, lines through the origin.
A perspective variant (points with z in [100, 600]) lets cv2.solveP3P (image points) take part.

For every trial and every solver: the pose closest to the ground truth (smallest
max(angle, |dt| / 500)) gives the geodesic rotation error (rad) and the translation error |dt|;
a trial FAILS when no pose is within 1e-6 (angle <= 1e-6 and |dt| / 500 <= 1e-6). For cpose every
returned pose is also checked: rotation to 1e-12 and incidence distance / (500 + |p_c|) <= 1e-9.
Counts of real solutions with and without the orientation constraint d.(p_c - x) > 0 are averaged
(paper Table II). Solution sets are compared pose by pose (1e-6). Timing: the whole batch in one C
call (cpose.gp3p_batch), and per call from Python for cpose, PoseLib and OpenCV alike.

usage: bench_gp3p.py [--trials N] [--seed S] [--json PATH]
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
from cpose._common import dptr, ffi, lib  # noqa: E402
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

L = 500.0          # cube side: translation errors are judged relative to it
FAIL_TOL = 1e-6


# ---- instances -----------------------------------------------------------------------------------
def instances(rng, n, central=False, perspective=False):
    pc = rng.uniform(-L / 2, L / 2, (n, 3, 3))
    if perspective:
        pc[:, :, 2] = rng.uniform(100, 600, (n, 3))
    if central:
        d = pc / np.linalg.norm(pc, axis=2, keepdims=True)
        x = np.zeros_like(pc)
    else:
        d = rng.standard_normal((n, 3, 3))
        d /= np.linalg.norm(d, axis=2, keepdims=True)
        x = pc - rng.uniform(0, 100, (n, 3, 1)) * d
    m = np.cross(x, d)
    if central:
        m[:] = 0.0
    R = rotations(rng, n)
    t = rng.uniform(-L / 2, L / 2, (n, 3))
    pw = np.einsum("nji,nkj->nki", R, pc - t[:, None, :])   # R^T (p_c - t), rows
    return dict(pw=pw, d=d, m=m, x=x, R=R, t=t, pc=pc)


# ---- metrics -------------------------------------------------------------------------------------
def best_errors(Rs, ts, counts, I):
    """Rs (n,k,3,3), ts (n,k,3) NaN-padded -> rotation error, translation error, fail flags."""
    ang = rot_angle(Rs, I["R"][:, None])
    dt = np.linalg.norm(ts - I["t"][:, None], axis=-1)
    score = np.fmax(ang, dt / L)
    score = np.where(np.isnan(score), np.inf, score)
    k = np.argmin(score, axis=1)
    idx = np.arange(len(k))
    e_rot, e_t, best = ang[idx, k], dt[idx, k], score[idx, k]
    fail = ~(best <= FAIL_TOL)
    return e_rot, e_t, fail


def front_mask(Rs, ts, I):
    pc = np.einsum("nkij,nlj->nkli", Rs, I["pw"]) + ts[:, :, None, :]
    dep = np.einsum("nkli,nli->nkl", pc - I["x"][:, None], I["d"])
    return np.all(dep > 0, axis=2)


def incidences(Rs, ts, I):
    pc = np.einsum("nkij,nlj->nkli", Rs, I["pw"]) + ts[:, :, None, :]
    r = np.cross(I["d"][:, None], pc) + I["m"][:, None]
    return np.linalg.norm(r, axis=-1) / (L + np.linalg.norm(pc, axis=-1))


def summary(e_rot, e_t, fail):
    ok = ~fail
    q = [10, 50, 90, 99, 99.9]
    return {
        "trials": int(len(fail)), "failures": int(fail.sum()), "failure_fraction": float(fail.mean()),
        "rot_median": float(np.median(e_rot[ok])), "t_median": float(np.median(e_t[ok])),
        "rot_percentiles": dict(zip(map(str, q), map(float, np.percentile(e_rot[ok], q)))),
        "t_percentiles": dict(zip(map(str, q), map(float, np.percentile(e_t[ok], q)))),
        "rot_max_ok": float(e_rot[ok].max()), "t_max_ok": float(e_t[ok].max()),
        "rot_log10_hist": np.histogram(np.log10(np.maximum(e_rot[ok], 1e-18)), bins=np.arange(-18, -5))[0].tolist(),
    }


def pad(list_of_lists, k):
    n = len(list_of_lists)
    R = np.full((n, k, 3, 3), np.nan)
    t = np.full((n, k, 3), np.nan)
    c = np.zeros(n, dtype=int)
    for i, poses in enumerate(list_of_lists):
        c[i] = len(poses)
        for j, (Ri, ti) in enumerate(poses[:k]):
            R[i, j], t[i, j] = Ri, ti
    return R, t, c


def same_sets(RA, tA, cA, RB, tB, cB, tol=FAIL_TOL):
    """Per trial: equal counts and every pose of A matches one of B (rotation and t / L)."""
    ang = rot_angle(RA[:, :, None], RB[:, None, :])
    dt = np.linalg.norm(tA[:, :, None] - tB[:, None, :], axis=-1) / L
    close = np.fmax(ang, dt) <= tol
    close &= ~np.isnan(ang)
    found = close.any(axis=2) | (np.arange(RA.shape[1])[None, :] >= cA[:, None])
    return (cA == cB) & found.all(axis=1)


# ---- solvers -------------------------------------------------------------------------------------
CHUNK = 10  # short chunks: each fits in one scheduler slice on the loaded machine


def timed(fn, sl, desc=None):
    """Run fn(i) for i in sl; per-call time = median over chunks of CHUNK calls of the chunk time /
    CHUNK (the machine is shared: the median discards chunks that were preempted)."""
    out, per = [], []
    sl = list(sl)
    desc = desc or sys._getframe(1).f_code.co_name  # the caller (run_poselib_gp3p, ...) names the bar
    for c0 in progress(range(0, len(sl), CHUNK), desc, total=len(sl), step=CHUNK):
        chunk = sl[c0:c0 + CHUNK]
        t0 = time.perf_counter()
        for i in chunk:
            out.append(fn(i))
        per.append((time.perf_counter() - t0) / len(chunk))
    return out, float(np.median(per))


def run_cpose_batch(I):
    R, t, c = cpose.gp3p_batch(I["pw"], I["d"], I["m"])
    per = []
    for c0 in range(0, min(len(c), 20000), 50):  # timing: median over batches of 50
        t0 = time.perf_counter()
        cpose.gp3p_batch(I["pw"][c0:c0 + 50], I["d"][c0:c0 + 50], I["m"][c0:c0 + 50])
        per.append((time.perf_counter() - t0) / len(I["pw"][c0:c0 + 50]))
    return R, t, c, float(np.median(per))


def run_cpose_rays(I, method, sl):
    return timed(lambda i: [(p.R, p.t) for p in cpose.gp3p_rays(I["pw"][i], I["x"][i], I["d"][i], method=method)], sl)


def run_cpose_single(I, sl):
    return timed(lambda i: cpose.gp3p(I["pw"][i], I["d"][i], I["m"][i]), sl)[1]


def run_cpose_p3p(I, sl):
    if not hasattr(lib, "cpose_p3p"):
        return None, None
    buf = ffi.new("cpose_pose[4]")

    def one(i):
        pw = np.ascontiguousarray(I["pw"][i])
        b = np.ascontiguousarray(I["pc"][i])
        n = lib.cpose_p3p(dptr(pw), dptr(b), buf)
        return [(np.frombuffer(ffi.buffer(buf[j].R), dtype=np.float64).reshape(3, 3).copy(),
                 np.frombuffer(ffi.buffer(buf[j].t), dtype=np.float64).copy()) for j in range(max(n, 0))]
    return timed(one, sl)


def run_poselib_gp3p(I, sl):
    return timed(lambda i: [(p.R, p.t) for p in poselib.gp3p(I["x"][i], I["d"][i], I["pw"][i])], sl)


def run_poselib_p3p(I, sl):
    return timed(lambda i: [(p.R, p.t) for p in poselib.p3p(I["d"][i], I["pw"][i])], sl)


def run_cv2_p3p(I, sl):
    K = np.eye(3)

    def one(i):
        img = I["pc"][i][:, :2] / I["pc"][i][:, 2:3]
        n, rvecs, tvecs = cv2.solveP3P(I["pw"][i], img, K, None, flags=cv2.SOLVEPNP_P3P)
        return [(cv2.Rodrigues(rv)[0], tv.ravel()) for rv, tv in zip(rvecs, tvecs)]
    return timed(one, sl)


# ---- main ----------------------------------------------------------------------------------------
def general_case(rng, n, res, log):
    I = instances(rng, n)
    sl = range(n)
    R, t, c, t_batch = run_cpose_batch(I)
    assert np.all(c >= 0), f"statuses {np.unique(c[c < 0])}"
    R2, t2, c2, _ = run_cpose_batch(I)
    det = bool(np.array_equal(c, c2) and np.array_equal(np.nan_to_num(R), np.nan_to_num(R2))
               and np.array_equal(np.nan_to_num(t), np.nan_to_num(t2)))
    valid = np.arange(8)[None] < c[:, None]
    inc = incidences(np.nan_to_num(R), np.nan_to_num(t), I)[valid]
    orth = np.abs(np.einsum("nkji,nkjl->nkil", R, R) - np.eye(3))[valid].max()
    fm = front_mask(np.nan_to_num(R), np.nan_to_num(t), I) & valid
    s = summary(*best_errors(R, t, c, I))
    s.update(mean_solutions=float(c.mean()), mean_solutions_front=float(fm.sum(1).mean()),
             max_incidence=float(inc.max()), incidence_over_1e9=int((inc > 1e-9).sum()),
             max_orthogonality=float(orth), deterministic=det, time_batch_us=t_batch * 1e6,
             time_single_us=run_cpose_single(I, range(min(n, 20000))) * 1e6)
    res["cpose_gp3p"] = s
    log(f"cpose gp3p (default = octic):  {fmt(s)}  sols {s['mean_solutions']:.3f} / front "
        f"{s['mean_solutions_front']:.3f}  max inc {s['max_incidence']:.1e}  det {det}  "
        f"{t_batch * 1e6:.2f} us/call (batch)  {s['time_single_us']:.2f} us/call (python)")
    pep14_case(I, sl, R, t, c, res, log, "cpose_gp3p_pep14", "cpose gp3p (pep14)")

    if poselib is not None:
        pl, t_pl = run_poselib_gp3p(I, sl)
        Rp, tp, cp = pad(pl, 8)
        fmp = front_mask(np.nan_to_num(Rp), np.nan_to_num(tp), I) & (np.arange(8)[None] < cp[:, None])
        s = summary(*best_errors(Rp, tp, cp, I))
        s.update(mean_solutions=float(cp.mean()), mean_solutions_front=float(fmp.sum(1).mean()),
                 time_single_us=t_pl * 1e6, same_set_as_cpose=float(same_sets(R, t, c, Rp, tp, cp).mean()))
        res["poselib_gp3p"] = s
        log(f"poselib gp3p:        {fmt(s)}  sols {s['mean_solutions']:.3f} / front "
            f"{s['mean_solutions_front']:.3f}  same set {s['same_set_as_cpose']:.5f}  {t_pl * 1e6:.2f} us/call (python)")
        log(f"  ratios cpose/poselib: median rot {res['cpose_gp3p']['rot_median'] / s['rot_median']:.3f}, "
            f"failures {res['cpose_gp3p']['failures']} vs {s['failures']}, python time "
            f"{res['cpose_gp3p']['time_single_us'] / s['time_single_us']:.2f}")


def pep14_case(I, sl, R, t, c, res, log, key, label):
    """The paper's route (method="pep14") on the same instances: errors, incidences, same set as the
    default (octic) route."""
    pe, t_pe = run_cpose_rays(I, "pep14", sl)
    Rq, tq, cq = pad(pe, 8)
    valid = np.arange(8)[None] < cq[:, None]
    inc = incidences(np.nan_to_num(Rq), np.nan_to_num(tq), I)[valid]
    fm = front_mask(np.nan_to_num(Rq), np.nan_to_num(tq), I) & valid
    s = summary(*best_errors(Rq, tq, cq, I))
    s.update(mean_solutions=float(cq.mean()), mean_solutions_front=float(fm.sum(1).mean()),
             max_incidence=float(inc.max()), incidence_over_1e9=int((inc > 1e-9).sum()),
             time_single_us=t_pe * 1e6, same_set_as_default=float(same_sets(R, t, c, Rq, tq, cq).mean()))
    res[key] = s
    log(f"{label}:  {fmt(s)}  sols {s['mean_solutions']:.3f} / front {s['mean_solutions_front']:.3f}  max inc "
        f"{s['max_incidence']:.1e}  same set as default {s['same_set_as_default']:.5f}  "
        f"{t_pe * 1e6:.2f} us/call (python, rays)")


def central_case(rng, n, res, log, perspective):
    key = "perspective" if perspective else "central"
    I = instances(rng, n, central=True, perspective=perspective)
    sl = range(n)
    R, t, c, t_batch = run_cpose_batch(I)
    assert np.all(c >= 0)
    valid = np.arange(8)[None] < c[:, None]
    inc = incidences(np.nan_to_num(R), np.nan_to_num(t), I)[valid]
    fm = front_mask(np.nan_to_num(R), np.nan_to_num(t), I) & valid
    s = summary(*best_errors(R, t, c, I))
    s.update(mean_solutions=float(c.mean()), mean_solutions_front=float(fm.sum(1).mean()),
             max_incidence=float(inc.max()), pairs=bool(np.all(c % 2 == 0)), time_batch_us=t_batch * 1e6)
    res[f"cpose_gp3p_{key}"] = s
    log(f"[{key}] cpose gp3p (default):  {fmt(s)}  sols {s['mean_solutions']:.3f} / front {s['mean_solutions_front']:.3f}"
        f"  max inc {s['max_incidence']:.1e}  {t_batch * 1e6:.2f} us/call (batch)")
    pep14_case(I, sl, R, t, c, res, log, f"cpose_gp3p_pep14_{key}", f"[{key}] cpose gp3p (pep14)")
    # front-only poses of cpose as a set (for comparison with the P3P solvers)
    Rf = np.where(fm[:, :, None, None], R, np.nan)
    tf = np.where(fm[:, :, None], t, np.nan)
    order = np.argsort(~fm, axis=1, kind="stable")
    Rf = np.take_along_axis(Rf, order[:, :, None, None], 1)[:, :4]
    tf = np.take_along_axis(tf, order[:, :, None], 1)[:, :4]
    cf = fm.sum(1)
    peers = []
    p3, t_p3 = run_cpose_p3p(I, sl)
    if p3 is not None:
        peers.append(("cpose p3p", p3, t_p3))
    if poselib is not None:
        peers.append(("poselib p3p", *run_poselib_p3p(I, sl)))
    if cv2 is not None and perspective:
        peers.append(("cv2 solveP3P", *run_cv2_p3p(I, sl)))
    for name, out, tm in peers:
        Rp, tp, cp = pad(out, 4)
        s = summary(*best_errors(Rp, tp, cp, I))
        s.update(mean_solutions=float(cp.mean()), time_single_us=tm * 1e6,
                 same_set_as_cpose_front=float(same_sets(Rf, tf, cf, Rp, tp, cp).mean()))
        res[f"{name.replace(' ', '_')}_{key}"] = s
        log(f"[{key}] {name:<13} {fmt(s)}  sols {s['mean_solutions']:.3f}  same set as cpose-front "
            f"{s['same_set_as_cpose_front']:.5f}  {tm * 1e6:.2f} us/call (python)")


def interleaved_timing(rng, n, res, log):
    """Per-call times from Python, interleaved chunk by chunk so that the (shared, noisy) machine load
    hits every solver alike; median over chunks of CHUNK calls. 'raw' = the C function through cffi
    without the numpy wrapper."""
    G = instances(rng, n)
    C = instances(rng, n, central=True, perspective=True)
    out = ffi.new("cpose_pose[8]")
    P, D, M, X = (np.ascontiguousarray(G[k]) for k in ("pw", "d", "m", "x"))
    Pc, Bc = np.ascontiguousarray(C["pw"]), np.ascontiguousarray(C["pc"])
    K = np.eye(3)
    fns = {
        "cpose.gp3p (default)": lambda i: cpose.gp3p(P[i], D[i], M[i]),
        "cpose.gp3p_rays pep14": lambda i: cpose.gp3p_rays(P[i], X[i], D[i], method="pep14"),
        "raw cpose_gp3p (default)": lambda i: lib.cpose_gp3p(dptr(P[i]), dptr(D[i]), dptr(M[i]), out),
        "raw cpose_gp3p_rays pep14": lambda i: lib.cpose_gp3p_rays(dptr(P[i]), dptr(X[i]), dptr(D[i]),
                                                                   lib.CPOSE_GP3P_PEP14, out),
    }
    if poselib is not None:
        fns["poselib.gp3p"] = lambda i: poselib.gp3p(X[i], D[i], P[i])
    if hasattr(lib, "cpose_p3p"):
        fns["raw cpose_p3p"] = lambda i: lib.cpose_p3p(dptr(Pc[i]), dptr(Bc[i]), out)
    if poselib is not None:
        fns["poselib.p3p"] = lambda i: poselib.p3p(C["d"][i], Pc[i])
    if cv2 is not None:
        fns["cv2.solveP3P"] = lambda i: cv2.solveP3P(Pc[i], Bc[i][:, :2] / Bc[i][:, 2:3], K, None,
                                                     flags=cv2.SOLVEPNP_P3P)
    per = {k: [] for k in fns}
    for c0 in progress(range(0, n, CHUNK), "interleaved timing", total=n, step=CHUNK):
        for name, fn in fns.items():
            t0 = time.perf_counter()
            for i in range(c0, min(n, c0 + CHUNK)):
                fn(i)
            per[name].append((time.perf_counter() - t0) / (min(n, c0 + CHUNK) - c0))
    tm = {k: float(np.median(v)) * 1e6 for k, v in per.items()}
    res["timing_us"] = tm
    log("per-call time from Python, interleaved (median over chunks of %d):" % CHUNK)
    for k, v in tm.items():
        log(f"  {k:<28} {v:8.2f} us")
    if "poselib.gp3p" in tm:
        log(f"  ratio cpose.gp3p (default) / poselib.gp3p = {tm['cpose.gp3p (default)'] / tm['poselib.gp3p']:.2f}, "
            f"pep14 rays / poselib.gp3p = {tm['cpose.gp3p_rays pep14'] / tm['poselib.gp3p']:.2f}")


def fmt(s):
    return (f"fail {s['failures']}/{s['trials']} ({s['failure_fraction']:.1e})  median rot {s['rot_median']:.2e}"
            f"  median t {s['t_median']:.2e}  p99 rot {s['rot_percentiles']['99']:.1e}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=100000)
    ap.add_argument("--seed", type=int, default=20260101)
    ap.add_argument("--json", default=os.path.join(HERE, "results", "gp3p.json"))
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    res = {"trials": args.trials, "seed": args.seed,
           "poselib": getattr(poselib, "__version__", None), "cv2": getattr(cv2, "__version__", None)}
    log = print
    log(f"gP3P benchmark: {args.trials} trials, seed {args.seed}")
    general_case(rng, args.trials, res, log)
    central_case(rng, args.trials, res, log, perspective=False)
    central_case(rng, args.trials, res, log, perspective=True)
    interleaved_timing(rng, min(args.trials, 20000), res, log)
    os.makedirs(os.path.dirname(args.json), exist_ok=True)
    with open(args.json, "w") as f:
        json.dump(res, f, indent=1)
    log(f"wrote {args.json}")


if __name__ == "__main__":
    main()
