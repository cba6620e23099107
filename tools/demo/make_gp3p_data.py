#!/usr/bin/env python3
"""Derive the bundled gP3P demo files data/gp3p/*.csv from ../shared/data/derived/*_rig_gpnp.npz.

Each source file groups three calibrated views of a VGG sequence (Model House views 0, 4, 8;
Merton College I views 0, 1, 2) as a rigid 3-camera rig: rays in the rig frame, world points,
and the ground-truth rig pose p_rig = R X + t. The CSV keeps world points and rays only.
"""
import argparse
import os

import numpy as np

HEADER = """# cpose gp3p correspondences v1
# source: {src}
# {credit}
# columns: X,Y,Z (world point), ox,oy,oz (ray origin, rig frame), dx,dy,dz (ray direction, rig frame), cam
# R and t lines: ground-truth pose p_rig = R X + t (row-major R)
R,{R}
t,{t}
"""
CREDITS = {
    "house": "Oxford Visual Geometry Group, Model House sequence (research use with citation); views {v} as a rig",
    "college": "Oxford Visual Geometry Group, Merton College I (research use with citation); views {v} as a rig",
}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--shared", default=os.path.join(os.path.dirname(__file__), "..", "..", "..", "shared", "data"))
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "..", "data", "gp3p"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    for name in ("house", "college"):
        src = os.path.join(args.shared, "derived", f"{name}_rig_gpnp.npz")
        d = np.load(src)
        R, t = d["R_rig_world_gt"], d["t_rig_world_gt"]
        with open(os.path.join(args.out, f"{name}_rig.csv"), "w") as f:
            f.write(HEADER.format(src=f"shared/data/derived/{name}_rig_gpnp.npz",
                                  credit=CREDITS[name].format(v=" ".join(map(str, d["views"]))),
                                  R=",".join(f"{v:.17g}" for v in R.ravel()),
                                  t=",".join(f"{v:.17g}" for v in t)))
            f.write("X,Y,Z,ox,oy,oz,dx,dy,dz,cam\n")
            for X, o, r, c in zip(d["X"], d["ray_origin_rig"], d["ray_dir_rig"], d["cam_id"]):
                f.write(",".join(f"{v:.17g}" for v in (*X, *o, *r)) + f",{int(c)}\n")


if __name__ == "__main__":
    main()
