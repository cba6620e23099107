#!/usr/bin/env python3
"""N homography decompositions through Python with one method, for instruction counts under callgrind.

Instructions per call = (count(N=3000) - count(N=1000)) / 2000, minus the same for method "none":
    for m in cpose opencv poselib none; do for N in 1000 3000; do
      valgrind --tool=callgrind --callgrind-out-file=/tmp/cg_$m_$N.out \\
        .venv/bin/python tools/bench/callgrind_homography_py.py $m $N 2>&1 | grep Collected; done; done
Scenes from tools/bench/bench_homography.py (seed 5).
"""
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(HERE)), "bindings", "python"))
sys.path.insert(0, HERE)
import bench_homography as b  # noqa: E402
import cpose  # noqa: E402
import cv2  # noqa: E402
import poselib  # noqa: E402

method, N = sys.argv[1], int(sys.argv[2])
S = b.scenes(np.random.default_rng(5), 3000)
I3 = np.eye(3)
f = {"cpose": lambda H: cpose.homography_decompose(H), "opencv": lambda H: cv2.decomposeHomographyMat(H, I3),
     "poselib": lambda H: poselib.motion_from_homography(H), "none": lambda H: None}[method]
for H in [S["H"][i] for i in range(N)]:
    f(H)
