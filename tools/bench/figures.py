#!/usr/bin/env python3
"""Figures of the papers, reproduced with cpose beside the peers (PNG, matplotlib).

  fig2_gp3p_errors.png     Miraldo & Araujo Fig. 2 (a-c): log10 distributions of the rotation,
                           translation and point-distance (eq. 40) errors, on the paper's protocol
                           (general lines: cpose PEP14 / OCTIC, poselib.gp3p) and on central
                           perspective data (cpose p3p, poselib.p3p, cv2.solveP3P).
  fig3_gp3p_solutions.png  Fig. 3: number of real solutions without / with the orientation constraint.
  fig_minimal_time.png     time per call through Python, same instances, cpose vs peers.
  fig_relpose_table1.png   Chesi Table I (mean eps_r, eps_t per N) for the paper and for cpose,
                           from results/relpose.json and results/sdp.json if present.
  fig_relpose_time_vs_n.png  time of the essential-matrix methods versus N, from
                           results/relpose_c.json if present.

Usage: tools/bench/figures.py [--trials N] [--results DIR]
"""
import argparse
import json
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import bench_gp3p as bg  # noqa: E402  (instance generator, peers and metrics of the gP3P benchmark)
from progress import progress  # noqa: E402  (tools/bench/progress.py; bg.timed shows one bar per solver)

PAPER_TABLE1 = {  # Chesi Table I, mean eps_r / eps_t (rad)
    "LIN": {7: (.391, .353), 8: (.324, .282), 9: (.192, .153), 12: (.122, .083)},
    "EMMG": {7: (.382, .285), 8: (.293, .253), 9: (.186, .137), 12: (.106, .067)},
    "SDP": {7: (.235, .150), 8: (.152, .097), 9: (.114, .073), 12: (.085, .057)},
}


def point_error(Rs, ts, counts, I):
    """Eq. 40 (with the paper's typo fixed: p = R p_w + t): mean distance of the three points in the
    camera frame, for the pose closest to the ground truth."""
    e_rot, e_t, fail = bg.best_errors(Rs, ts, counts, I)
    ang = bg.rot_angle(Rs, I["R"][:, None])
    dt = np.linalg.norm(ts - I["t"][:, None], axis=-1)
    score = np.where(np.isnan(np.fmax(ang, dt / bg.L)), np.inf, np.fmax(ang, dt / bg.L))
    k = np.argmin(score, axis=1)
    idx = np.arange(len(k))
    Rb, tb = np.nan_to_num(Rs[idx, k]), np.nan_to_num(ts[idx, k])
    pc = np.einsum("nij,nkj->nki", Rb, I["pw"]) + tb[:, None]
    e_p = np.linalg.norm(pc - I["pc"], axis=-1).mean(axis=1)
    return e_rot, e_t, e_p, fail


def run_list(fn, n, label):
    out = []
    for i in progress(range(n), label):
        out.append(fn(i))
    return out


def gp3p_figures(n, outdir, seed):
    rng = np.random.default_rng(seed)
    I = bg.instances(rng, n)
    series, timing = {}, {}
    R, t, c = bg.cpose.gp3p_batch(I["pw"], I["d"], I["m"])
    series["cpose gp3p (default)"] = (R, t, c)
    for method in ("pep14", "octic"):
        out, tm = bg.timed(lambda i: [(p.R, p.t) for p in bg.cpose.gp3p_rays(I["pw"][i], I["x"][i], I["d"][i],
                                                                             method=method)], range(n),
                           desc=f"cpose gp3p {method}")
        series[f"cpose gp3p {method}"] = bg.pad(out, 8)
        timing[f"cpose gp3p {method}"] = tm
    if bg.poselib is not None:
        out, tm = bg.run_poselib_gp3p(I, range(n))
        series["poselib.gp3p"] = bg.pad(out, 8)
        timing["poselib.gp3p"] = tm
    Ic = bg.instances(rng, n, central=True, perspective=True)
    cseries = {}
    out, tm = bg.run_cpose_p3p(Ic, range(n))
    cseries["cpose p3p"] = bg.pad(out, 4)
    timing["cpose p3p"] = tm
    if bg.poselib is not None:
        out, tm = bg.run_poselib_p3p(Ic, range(n))
        cseries["poselib.p3p"] = bg.pad(out, 4)
        timing["poselib.p3p"] = tm
    if bg.cv2 is not None:
        out, tm = bg.run_cv2_p3p(Ic, range(n))
        cseries["cv2.solveP3P"] = bg.pad(out, 4)
        timing["cv2.solveP3P"] = tm

    fig, axes = plt.subplots(2, 3, figsize=(15, 8))
    bins = np.arange(-18, -3, 0.25)
    summary = {}
    for row, (S, inst, title) in enumerate(((series, I, "generalized (paper protocol)"),
                                            (cseries, Ic, "central, perspective"))):
        for name, (Rs, ts, cs) in S.items():
            e = point_error(Rs, ts, cs, inst)
            ok = ~e[3]
            summary[f"{title}: {name}"] = dict(failures=int(e[3].sum()), rot_median=float(np.median(e[0][ok])),
                                               t_median=float(np.median(e[1][ok])),
                                               points_median=float(np.median(e[2][ok])))
            for col, (err, what) in enumerate(zip(e[:3], ("rotation (rad)", "translation", "points, eq. 40"))):
                axes[row, col].hist(np.log10(np.maximum(err[ok], 1e-18)), bins=bins, histtype="step",
                                    label=name, linewidth=1.4)
                axes[row, col].set_title(f"{title}: {what}", fontsize=10)
                axes[row, col].set_xlabel("log10 error")
    for ax in axes.ravel():
        ax.legend(fontsize=8)
        ax.set_ylabel("trials")
    fig.suptitle(f"Miraldo & Araujo Fig. 2 reproduced: numerical errors over {n} trials "
                 "(paper medians: rotation 1.4e-13, translation 2.3e-11, points 9.4e-12)")
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "fig2_gp3p_errors.png"), dpi=110)
    plt.close(fig)

    # Fig. 3: number of solutions without / with the orientation constraint ("camera looks ahead").
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for name in [k for k in series if k in ("cpose gp3p (default)", "poselib.gp3p")]:
        Rs, ts, cs = series[name]
        valid = np.arange(Rs.shape[1])[None] < cs[:, None]
        front = (bg.front_mask(np.nan_to_num(Rs), np.nan_to_num(ts), I) & valid).sum(1)
        for ax, cnt, what in ((axes[0], cs, "without"), (axes[1], front, "with")):
            ax.hist(cnt, bins=np.arange(-0.5, 9.5, 1), histtype="step", linewidth=1.6,
                    label=f"{name} (mean {cnt.mean():.3f})")
            ax.set_title(f"{what} orientation constraint (paper Table II: "
                         f"{'3.686' if what == 'without' else '2.909'})", fontsize=10)
            ax.set_xlabel("number of real solutions")
            summary[f"solutions {what} constraint: {name}"] = float(cnt.mean())
    for ax in axes:
        ax.legend(fontsize=8)
    fig.suptitle("Miraldo & Araujo Fig. 3 reproduced")
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "fig3_gp3p_solutions.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 4))
    names = list(timing)
    ax.barh(names, [timing[k] * 1e6 for k in names])
    ax.set_xlabel("µs per call through Python (median of 10-call chunks)")
    ax.set_title("Minimal solvers, same instances")
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "fig_minimal_time.png"), dpi=110)
    plt.close(fig)
    summary["time_us"] = {k: v * 1e6 for k, v in timing.items()}
    return summary


def relpose_figures(resdir, outdir):
    made = []
    rel = os.path.join(resdir, "relpose.json")
    sdp = os.path.join(resdir, "sdp.json")
    rows = {}
    if os.path.exists(rel):
        syn = json.load(open(rel)).get("synthetic", {})
        for N, d in syn.items():
            for m in ("LIN (cpose)", "EMMG (cpose)"):
                if m in d:
                    rows.setdefault(m, {})[int(N)] = (d[m]["er_mean"], d[m]["et_mean"])
    if os.path.exists(sdp):
        sd = json.load(open(sdp))
        for N, d in (sd.get("table1") or sd.get("synthetic") or {}).items():
            for m, v in d.items():
                if isinstance(v, dict) and "er_mean" in v and "SDP" in m.upper():
                    rows.setdefault("SDP (cpose)", {})[int(N)] = (v["er_mean"], v["et_mean"])
    if rows:
        fig, axes = plt.subplots(1, 2, figsize=(12, 4))
        Ns = [7, 8, 9, 12]
        for name, vals in list(PAPER_TABLE1.items()):
            for k, ax in enumerate(axes):
                ax.plot(Ns, [vals[N][k] for N in Ns], "--o", label=f"paper {name}")
        for name, vals in rows.items():
            for k, ax in enumerate(axes):
                ns = [N for N in Ns if N in vals]
                ax.plot(ns, [vals[N][k] for N in ns], "-s", label=name)
        for ax, what in zip(axes, ("mean eps_r (rad)", "mean eps_t (rad)")):
            ax.set_xlabel("N")
            ax.set_ylabel(what)
            ax.legend(fontsize=7)
        fig.suptitle("Chesi Table I: paper vs cpose (synthetic protocol of Sec. IV-A)")
        fig.tight_layout()
        fig.savefig(os.path.join(outdir, "fig_relpose_table1.png"), dpi=110)
        plt.close(fig)
        made.append("fig_relpose_table1.png")
    relc = os.path.join(resdir, "relpose_c.json")
    if os.path.exists(relc):
        d = json.load(open(relc))
        fig, ax = plt.subplots(figsize=(7, 4))
        by = {}
        for r in d.get("rows", []):
            by.setdefault(r["function"], []).append((r["n"], r["median_us"]))
        for f, pts in by.items():
            pts.sort()
            if len(pts) > 1:
                ax.loglog(*zip(*pts), "-o", label=f)
        ax.set_xlabel("N")
        ax.set_ylabel("median µs per estimate (C)")
        ax.legend(fontsize=8)
        ax.set_title("Essential-matrix methods: time versus N")
        fig.tight_layout()
        fig.savefig(os.path.join(outdir, "fig_relpose_time_vs_n.png"), dpi=110)
        plt.close(fig)
        made.append("fig_relpose_time_vs_n.png")
    return made


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--trials", type=int, default=20000)
    ap.add_argument("--seed", type=int, default=20261212)
    ap.add_argument("--results", default=os.path.join(ROOT, "results"))
    args = ap.parse_args()
    os.makedirs(args.results, exist_ok=True)
    summary = gp3p_figures(args.trials, args.results, args.seed)
    summary["relpose_figures"] = relpose_figures(args.results, args.results)
    with open(os.path.join(args.results, "figures.json"), "w") as f:
        json.dump(summary, f, indent=1)
    for k, v in summary.items():
        print(f"{k}: {v}")


if __name__ == "__main__":
    main()
