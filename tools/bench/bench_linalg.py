"""Python-level timing of the linalg kernels through the cffi binding, side by side with numpy
(LAPACK/OpenBLAS) and OpenCV in ONE run; prints median microseconds per call and ratios.

    PYTHONPATH=bindings/python .venv/bin/python tools/bench/bench_linalg.py [--trials N]

Times are this thread's CPU time (time.thread_time), so run with OPENBLAS_NUM_THREADS=1 for a
fair single-thread comparison (OpenBLAS worker threads would not be counted). From Python the per-call overhead (array checks, cffi, numpy allocation) is part of every figure,
for cpose and the peers alike; the C-level figures are from tools/bench/bench_linalg.c.
Writes tools/bench/results/linalg_py.json (untracked).
"""
import argparse
import json
import os
import time

import numpy as np

import cpose

try:
    import cv2
except ImportError:  # optional peer
    cv2 = None


def median_us(fn, inputs, trials):
    ts = []
    for _ in range(trials):
        t0 = time.thread_time()  # CPU time of this thread: robust to a loaded shared machine
        for a in inputs:
            fn(a)
        ts.append((time.thread_time() - t0) / len(inputs) * 1e6)
    return float(np.median(ts))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=21)
    ap.add_argument("--batch", type=int, default=200)
    args = ap.parse_args()
    rng = np.random.default_rng(1)

    def sym(n):
        a = rng.standard_normal((n, n))
        return a + a.T

    cases = {
        "sym3_eig": ([sym(3) for _ in range(args.batch)],
                     {"cpose": cpose.sym3_eig, "numpy.eigh": np.linalg.eigh,
                      "cv2.eigen": (lambda a: cv2.eigen(a)) if cv2 else None}),
        "sym_eig(30)": ([sym(30) for _ in range(args.batch // 4)],
                        {"cpose": cpose.sym_eig, "numpy.eigh": np.linalg.eigh,
                         "cv2.eigen": (lambda a: cv2.eigen(a)) if cv2 else None}),
        "eig(14)": ([rng.standard_normal((14, 14)) for _ in range(args.batch // 4)],
                    {"cpose": cpose.eig, "numpy.eig": np.linalg.eig,
                     "cv2.eigenNonSymmetric": (lambda a: cv2.eigenNonSymmetric(a)) if cv2 else None}),
        "nullspace(9x10)": ([rng.standard_normal((9, 6)) @ rng.standard_normal((6, 10)) for _ in range(args.batch)],
                            {"cpose": lambda a: cpose.nullspace(a, 4),
                             "numpy.svd": lambda a: np.linalg.svd(a)[2][-4:].T,
                             "cv2.SVDecomp": (lambda a: cv2.SVDecomp(a, flags=cv2.SVD_FULL_UV)) if cv2 else None}),
    }
    out = {}
    print(f"{'kernel':18s} {'impl':24s} {'median us':>10s} {'ratio to cpose':>15s}")
    for name, (inputs, impls) in cases.items():
        base = None
        out[name] = {}
        for impl, fn in impls.items():
            if fn is None:
                continue
            fn(inputs[0])
            t = median_us(fn, inputs, args.trials)
            base = t if base is None else base
            out[name][impl] = t
            print(f"{name:18s} {impl:24s} {t:10.2f} {t / base:15.2f}")
    os.makedirs(os.path.join(os.path.dirname(__file__), "results"), exist_ok=True)
    with open(os.path.join(os.path.dirname(__file__), "results", "linalg_py.json"), "w") as f:
        json.dump({"trials": args.trials, "median_us_per_call": out}, f, indent=2)


if __name__ == "__main__":
    main()
