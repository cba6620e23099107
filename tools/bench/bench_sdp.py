"""Chesi's convex relaxation (issue 6): cpose.relpose_sdp against an independent reference (cvxpy +
Clarabel solving the same 30 x 30 SDP of eq. 34), Table I beside LIN / EMMG and the paper, Table II's
zeta on the VGG pairs.

    PYTHONPATH=bindings/python .venv/bin/python tools/bench/bench_sdp.py --trials 100
    PYTHONPATH=bindings/python .venv/bin/python tools/bench/bench_sdp.py --trials 5      # quick

Scenes: the paper's protocol (Section IV-A) with the camera placement of tools/bench/bench_relpose.py
(imported, not duplicated). Per N in 7, 8, 9, 12, 100, 1000: fraction with |eta_cpose / eta_ref - 1|
<= 1e-6 (eta_ref: Clarabel's optimum of the LMI, which the relaxation's tightness makes the global
minimum), fraction certified (gap <= 1e-6), the failing instances, time per call (Python wall clock,
for C timings see tools/bench/bench_sdp.c) and Clarabel's solve time. Writes results/sdp.json.
"""
import argparse
import itertools
import json
import os
import sys
import time
import warnings

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(HERE)), "bindings", "python"))

import cpose  # noqa: E402
import bench_relpose as br  # noqa: E402  (scene generator, errors, paper values)
import vgg_data  # noqa: E402
from progress import progress  # noqa: E402  (tools/bench/progress.py)

import cvxpy as cp  # noqa: E402

QPAIRS = [(a, b) for a in range(4) for b in range(a, 4)]


def _omega(r):
    w, x, y, z = r
    return np.array([[w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z]])


def _model():
    """Reference model built independently of the C tables: L fitted from samples, S, Q basis."""
    rng = np.random.default_rng(0)
    Y, E = [], []
    for _ in range(80):
        r, t = rng.normal(size=4), rng.normal(size=3)
        Y.append(np.kron([r[a] * r[b] for a, b in QPAIRS], t))
        E.append((br.skew(t) @ _omega(r)).ravel())
    L = np.round(np.linalg.lstsq(np.array(Y), np.array(E), rcond=None)[0].T)
    S = np.diag(np.kron([1.0 if a == b else 2.0 for a, b in QPAIRS], np.ones(3)))
    expo = []
    for a, b in QPAIRS:
        for j in range(3):
            e = np.zeros(7, int)
            e[a] += 1
            e[b] += 1
            e[4 + j] += 1
            expo.append(e)
    classes = {}
    for i, j in itertools.combinations_with_replacement(range(30), 2):
        classes.setdefault(tuple(expo[i] + expo[j]), []).append((i, j))
    basis = []
    for mem in classes.values():
        i0, j0 = mem[0]
        for i, j in mem[1:]:
            B = np.zeros((30, 30))
            B[i, j] += 0.5
            B[j, i] += 0.5
            B[i0, j0] -= 0.5
            B[j0, i0] -= 0.5
            basis.append(B)
    return L, S, np.array(basis)


L_REF, S_REF, QB_REF = _model()


_PROB = {}


def _problem():
    """The LMI as a DPP-parametrised cvxpy problem, canonicalised once and re-solved per instance."""
    if not _PROB:
        Pt, St = cp.Parameter((30, 30), symmetric=True), cp.Parameter((30, 30), symmetric=True)
        Bt = cp.Parameter((900, 255))
        a, s = cp.Variable(255), cp.Variable()
        Z = Pt - s * St + cp.reshape(Bt @ a, (30, 30), order="C")
        _PROB.update(prob=cp.Problem(cp.Maximize(s), [(Z + Z.T) / 2 >> 0]), Pt=Pt, St=St, Bt=Bt, s=s, a=a)
    return _PROB


def _clarabel(x1, x2, scale):
    """Clarabel on max s s.t. P/scale - s S + Q(alpha) >= 0, congruence-scaled by (P/scale + S)^(-1/2)
    (without it Clarabel fails or is off by ~1e-2: min eta is ~1e-8 of lambda_max(P)). Returns Clarabel's
    value and the rigorous bound rebuilt from its multipliers (the issue's rule: Z = P/scale - s S +
    Q(alpha), s_cert = s + min(0, lambda_min(Z)), valid as |y| <= 1 and y^T S y = 1 on the constraint
    set), both times scale, its solve time and iterations."""
    A = np.einsum("ni,nj->nij", x2, x1).reshape(-1, 9)
    P = L_REF.T @ (A.T @ A) @ L_REF / scale
    w, V = np.linalg.eigh(P + S_REF)
    T = V @ np.diag(w ** -0.5) @ V.T
    pr = _problem()
    pr["Pt"].value = (T @ P @ T + (T @ P @ T).T) / 2
    pr["St"].value = (T @ S_REF @ T + (T @ S_REF @ T).T) / 2
    pr["Bt"].value = np.einsum("ij,kjl,lm->kim", T, QB_REF, T).reshape(255, 900).T
    prob = pr["prob"]
    nan = float("nan")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:  # tight tolerances first (the comparison is at 1e-6 relative), defaults if that fails
            prob.solve(solver=cp.CLARABEL, tol_gap_abs=1e-11, tol_gap_rel=1e-11, tol_feas=1e-11,
                       tol_ktratio=1e-9, max_iter=100)
            if prob.status not in ("optimal", "optimal_inaccurate"):
                raise cp.error.SolverError(prob.status)
        except cp.error.SolverError:
            try:
                prob.solve(solver=cp.CLARABEL)
            except cp.error.SolverError:
                return nan, nan, nan, 0
    s, a = pr["s"].value, pr["a"].value
    if s is None or a is None:
        return nan, nan, float(prob.solver_stats.solve_time or nan), 0
    Z = P - float(s) * S_REF + np.einsum("k,kij->ij", a, QB_REF)
    lam = float(np.linalg.eigvalsh((Z + Z.T) / 2)[0])
    return (float(s) * scale, (float(s) + min(0.0, lam)) * scale, float(prob.solver_stats.solve_time),
            int(prob.solver_stats.num_iters or 0))


def reference(x1, x2, eta, tol=1e-6):
    """The reference lower bound: the best rigorous bound from Clarabel's multipliers over up to three
    scalings of the LMI (eta, 10 eta, trace C), the later ones only when the first is not within tol of
    eta (a rigorous bound never exceeds min eta, so retrying can only tighten it, never fake agreement).
    Returns (bound, Clarabel's own value at the first scaling, first solve time, first iterations,
    number of solves)."""
    A = np.einsum("ni,nj->nij", x2, x1).reshape(-1, 9)
    best, first = -np.inf, None
    scales = (eta, 10.0 * eta, float(np.trace(A.T @ A)))
    for j, scale in enumerate(scales):
        raw, cert, t, it = _clarabel(x1, x2, scale)
        if first is None:
            first = (raw, t, it)
        if cert == cert:  # not NaN
            best = max(best, cert)
        if best >= eta * (1 - tol):
            break
    return (best if np.isfinite(best) else float("nan")), first[0], first[1], first[2], j + 1


def run_synthetic(trials, big_trials, seed):
    rng = np.random.default_rng(seed)
    out = {}
    for N in (7, 8, 9, 12, 100, 1000):
        T = trials if N <= 12 else big_trials
        rows, errs = [], {"LIN": [], "EMMG": [], "SDP": []}
        for k in progress(range(T), f"SDP + Clarabel N={N}"):
            x1, x2, Rg, tg = br.config(rng, N)
            t0 = time.perf_counter()
            r = cpose.relpose_sdp(x1, x2)
            dt = time.perf_counter() - t0
            ref, ref_raw, ref_t, ref_it, ref_n = reference(x1, x2, r.cost)
            rel = r.cost / ref - 1 if ref > 0 else float("nan")
            rel_raw = r.cost / ref_raw - 1 if ref_raw > 0 else float("nan")
            rows.append(dict(k=k, cost=r.cost, ref=ref, rel=rel, ref_raw=ref_raw, rel_raw=rel_raw,
                             ref_solves=ref_n, lower=r.lower_bound, gap=r.gap,
                             certified=bool(r.certified), path=r.path, time_ms=1e3 * dt,
                             ref_time_ms=1e3 * ref_t, ref_iters=ref_it))
            if N <= 12:
                for name, meth in (("LIN", "lin"), ("EMMG", "emmg")):
                    try:
                        q = cpose.relative_pose(x1, x2, method=meth)
                        errs[name].append(br.errors(q.R, q.t, Rg, tg))
                    except cpose.Error:
                        errs[name].append((np.pi, np.pi))
                errs["SDP"].append(br.errors(r.R, r.t, Rg, tg))
        within = [abs(w["rel"]) <= 1e-6 for w in rows]
        cert = [w["certified"] for w in rows]
        res = dict(trials=T, within_1e6=float(np.mean(within)), certified=float(np.mean(cert)),
                   within_1e6_raw=float(np.mean([abs(w["rel_raw"]) <= 1e-6 for w in rows])),
                   time_ratio_median=float(np.nanmedian([w["ref_time_ms"] / w["time_ms"] for w in rows])),
                   paths={p: sum(w["path"] == p for w in rows) for p in ("fast", "full", "search")},
                   time_ms_median=float(np.median([w["time_ms"] for w in rows])),
                   time_ms_median_fast=float(np.median([w["time_ms"] for w in rows if w["path"] == "fast"] or [np.nan])),
                   ref_time_ms_median=float(np.nanmedian([w["ref_time_ms"] for w in rows])),
                   ref_iters_median=float(np.median([w["ref_iters"] for w in rows])),
                   below_ref=int(sum(w["rel"] < -1e-6 for w in rows)),
                   failing=[w for w in rows if not abs(w["rel"]) <= 1e-6 or not w["certified"]])  # NaN ref included
        if N <= 12:
            for name, v in errs.items():
                v = np.array(v)
                res[name] = dict(er_mean=float(v[:, 0].mean()), er_median=float(np.median(v[:, 0])),
                                 et_mean=float(v[:, 1].mean()), et_median=float(np.median(v[:, 1])))
        out[N] = res
        print(f"N={N:4d} T={T}: within 1e-6 of Clarabel {100 * res['within_1e6']:.1f}% (rigorous reference; "
              f"of Clarabel's own value at the first scaling {100 * res['within_1e6_raw']:.1f}%)  certified "
              f"{100 * res['certified']:.1f}%  paths {res['paths']}  median {res['time_ms_median']:.2f} ms/call "
              f"(Python)  Clarabel {res['ref_time_ms_median']:.0f} ms, {res['ref_iters_median']:.0f} it "
              f"(median time ratio Clarabel / cpose {res['time_ratio_median']:.0f}x)", flush=True)
        for w in res["failing"]:
            print(f"    fail k={w['k']}: eta/ref-1 = {w['rel']:+.2e} (Clarabel's value: {w['rel_raw']:+.2e}, "
                  f"{w['ref_solves']} solves)  gap {w['gap']:.2e}  path {w['path']}  certified {w['certified']}")
    return out


def print_table1(out):
    print("\nTable I (mean / median, rad): cpose LIN, EMMG, SDP; paper's mean in brackets")
    print(f"{'N':>3} {'method':6} {'eps_r mean':>11} {'eps_r med':>10} {'eps_t mean':>11} {'eps_t med':>10}   paper (eps_r, eps_t)")
    for N in (7, 8, 9, 12):
        for name in ("LIN", "EMMG", "SDP"):
            v = out[N][name]
            p = br.PAPER[N][name]
            print(f"{N:3d} {name:6} {v['er_mean']:11.3f} {v['er_median']:10.3f} {v['et_mean']:11.3f} "
                  f"{v['et_median']:10.3f}   ({p[0]:.3f}, {p[1]:.3f})")


def run_real():
    rows = []
    for name in vgg_data.DATASETS:
        try:
            ds = vgg_data.load_dataset(name)
        except Exception as e:  # pragma: no cover - data missing
            print(f"{name}: {e}")
            continue
        for p in vgg_data.pairs(ds):
            x1 = cpose.normalize_points(p["K1"], p["p1"])
            x2 = cpose.normalize_points(p["K2"], p["p2"])
            N = len(x1)
            row = dict(dataset=name, i=p["i"], j=p["j"], n=N)
            for key in ("lin", "emmg"):
                try:
                    row[key] = float(np.sqrt(cpose.relative_pose(x1, x2, method=key).cost / N))
                except cpose.Error:
                    row[key] = float("nan")
            r = cpose.relpose_sdp(x1, x2)
            row.update(sdp=float(np.sqrt(r.cost / N)), certified=bool(r.certified), gap=r.gap, path=r.path,
                       er_deg=float(np.rad2deg(br.errors(r.R, r.t, p["R"], p["t"])[0])),
                       et_deg=float(np.rad2deg(br.errors(r.R, r.t, p["R"], p["t"])[1])))
            rows.append(row)
    print("\nTable II (zeta, eq. 38) on the VGG pairs")
    for name in vgg_data.DATASETS:
        rr = [r for r in rows if r["dataset"] == name]
        if not rr:
            continue
        print(f"{name}: {len(rr)} pairs, N {min(r['n'] for r in rr)}..{max(r['n'] for r in rr)}; "
              f"certified {sum(r['certified'] for r in rr)}/{len(rr)}")
        for r in rr:
            print(f"  {r['i']}-{r['j']} N={r['n']:4d}  LIN {r['lin']:.3e}  EMMG {r['emmg']:.3e}  SDP {r['sdp']:.3e}  "
                  f"gap {r['gap']:.1e} ({r['path']})  eps_r {r['er_deg']:.2f} deg  eps_t {r['et_deg']:.2f} deg")
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=100, help="configurations per N (paper: 100)")
    ap.add_argument("--big-trials", type=int, default=None, help="configurations for N = 100, 1000 (default: --trials)")
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--no-real", action="store_true")
    ap.add_argument("--json", default=os.path.join(HERE, "results", "sdp.json"))
    args = ap.parse_args(argv)
    out = run_synthetic(args.trials, args.big_trials or args.trials, args.seed)
    print_table1(out)
    real = [] if args.no_real else run_real()
    os.makedirs(os.path.dirname(args.json), exist_ok=True)
    with open(args.json, "w") as f:
        json.dump(dict(synthetic={str(k): v for k, v in out.items()}, real=real), f, indent=1, default=float)


if __name__ == "__main__":
    main()
