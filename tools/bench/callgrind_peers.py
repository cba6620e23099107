#!/usr/bin/env python3
"""Instructions per call of the peers' solvers (PoseLib from PyPI) on the instances of
tools/bench/bench_minimal_callgrind.c, counted inside the solver function only.

callgrind runs the Python driver with --toggle-collect on one C/C++ function, so only the
instructions executed inside that function (and its callees: PoseLib's output vector, libm) are
collected; the numpy/pybind11/cffi conversions around the call are not. Instructions per call =
collected / N. The same count for cpose's own functions through the same driver is a check of the
method against tools/bench/callgrind_minimal.sh (difference of N and 2N calls in C).

    .venv/bin/python tools/bench/callgrind_peers.py [BUILD_DIR] [N]

BUILD_DIR holds bench_minimal_callgrind (default ./build), N calls per count (default 1000). Needs
valgrind, poselib and the cpose extension (bindings/python, in place or installed).
"""
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

# (label, protocol of bench_minimal_callgrind, function to collect, driver call)
CASES = [
    ("cpose_p3p", "p3p", "cpose_p3p", "cpose_p3p"),
    ("poselib::p3p", "p3p", "poselib::p3p(*", "poselib_p3p"),
    ("cpose_p3p", "p3p_persp", "cpose_p3p", "cpose_p3p"),
    ("poselib::p3p", "p3p_persp", "poselib::p3p(*", "poselib_p3p"),
    ("cpose_gp3p_rays (default)", "gp3p_default", "cpose_gp3p_rays", "cpose_gp3p"),
    ("poselib::gp3p", "gp3p_default", "poselib::gp3p(*", "poselib_gp3p"),
]


def load(path):
    """(n, 4, 3, 3): per instance X (world points), O (ray origins), D (directions), F (bearings)."""
    return np.fromfile(path, dtype=np.float64).reshape(-1, 4, 3, 3)


def drive(which, path, n):
    """N calls of one solver on the dumped instances (run under callgrind by main)."""
    A = load(path)
    X, O, D, F = (np.ascontiguousarray(A[:, k]) for k in range(4))
    unit = lambda V: V / np.linalg.norm(V, axis=2, keepdims=True)  # noqa: E731
    if which.startswith("poselib"):
        import poselib
        Fu, Du = unit(F), unit(D)
        # lists of 3-vectors, converted before the loop: pybind11's conversion is outside the count anyway
        args = [([Fu[i][j] for j in range(3)], [X[i][j] for j in range(3)]) for i in range(len(X))]
        gargs = [([O[i][j] for j in range(3)], [Du[i][j] for j in range(3)], [X[i][j] for j in range(3)])
                 for i in range(len(X))]
        if which == "poselib_p3p":
            for c in range(n):
                poselib.p3p(*args[c % len(X)])
        else:
            for c in range(n):
                poselib.gp3p(*gargs[c % len(X)])
    else:
        sys.path.insert(0, os.path.join(ROOT, "bindings", "python"))
        from cpose._common import ffi, lib
        out = ffi.new("cpose_pose[8]")
        ptr = lambda V: [ffi.from_buffer("double[]", V[i]) for i in range(len(V))]  # noqa: E731
        Xp, Op, Dp, Fp = ptr(X), ptr(O), ptr(D), ptr(F)
        if which == "cpose_p3p":
            for c in range(n):
                i = c % len(X)
                lib.cpose_p3p(Xp[i], Fp[i], out)
        else:
            for c in range(n):
                i = c % len(X)
                lib.cpose_gp3p_rays(Xp[i], Op[i], Dp[i], 0, out)


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--drive":
        drive(sys.argv[2], sys.argv[3], int(sys.argv[4]))
        return
    build = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build")
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
    bench = os.path.join(build, "bench_minimal_callgrind")
    tmp = tempfile.mkdtemp()
    print(f"{'solver':<28} {'protocol':<14} {'instr/call':>11}")
    rows = {}
    for label, proto, fn, which in CASES:
        path = os.path.join(tmp, proto + ".bin")
        if not os.path.exists(path):
            subprocess.run([bench, proto, "1", "--dump", path], check=True)
        r = subprocess.run(["valgrind", "--tool=callgrind", f"--toggle-collect={fn}",
                            f"--callgrind-out-file={os.path.join(tmp, 'cg.out')}", sys.executable,
                            os.path.abspath(__file__), "--drive", which, path, str(n)],
                           capture_output=True, text=True)
        m = re.search(r"Collected : (\d+)", r.stderr)
        if r.returncode != 0 or not m:
            print(f"{label:<28} {proto:<14} failed: {r.stderr[-300:]}")
            continue
        per = int(m.group(1)) / n
        rows[(label, proto)] = per
        print(f"{label:<28} {proto:<14} {per:11.0f}", flush=True)
    for proto, a, b in (("p3p", "cpose_p3p", "poselib::p3p"), ("p3p_persp", "cpose_p3p", "poselib::p3p"),
                        ("gp3p_default", "cpose_gp3p_rays (default)", "poselib::gp3p")):
        if (a, proto) in rows and (b, proto) in rows:
            print(f"ratio {a} / {b} on {proto}: {rows[(a, proto)] / rows[(b, proto)]:.3f}")


if __name__ == "__main__":
    main()
