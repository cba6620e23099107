"""Loader for the Oxford VGG "Model House" and "Merton College I" two-view data, and the CSV format
of data/vgg/ (see data/README.md, section "Two-view correspondences").

    python tools/bench/vgg_data.py --check              # reprojection / cheirality sanity figures
    python tools/bench/vgg_data.py --export data/vgg    # write the shipped CSV subset

Ground truth: each P = K [R | t] by RQ decomposition with K's diagonal positive and det R = +1.
The house world is mirrored (all points come out behind the cameras with det R = +1); the loader
detects this from the 3D points and reflects the world (X -> -X, i.e. t -> -t with the same K, R).
Relative pose of views (i, j): X_j = R_ij X_i + t_ij with R_ij = R_j R_i^T, t_ij = t_j - R_ij t_i,
scaled to |t_ij| = 1. Pixels are normalised with the full K^-1 (house K has skew).
"""
import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SHARED = os.environ.get("CPOSE_SHARED_DATA", os.path.join(os.path.dirname(ROOT), "shared", "data"))

DATASETS = {
    "house": dict(n_views=10, P="vgg_house/3D/house.{:03d}.P", corners="vgg_house/correspondences/house.{:03d}.corners",
                  nview="vgg_house/correspondences/house.nview-corners", p3d="vgg_house/3D/house.p3d",
                  title="Oxford VGG Model House", first=0),
    "college": dict(n_views=3, P="vgg_college/2D/{:03d}.P", corners="vgg_college/2D/{:03d}.corners",
                    nview="vgg_college/2D/nview-corners", p3d="vgg_college/3D/p3d",
                    title="Oxford VGG Merton College I", first=1),
}


def rq3(M):
    """M = K R with K upper triangular (positive diagonal) and R orthogonal."""
    Pf = np.flipud(np.eye(3))
    Q, U = np.linalg.qr((Pf @ M).T)
    K = Pf @ U.T @ Pf
    R = Pf @ Q.T
    S = np.diag(np.sign(np.diag(K)))
    return K @ S, S @ R


def decompose_P(P):
    """P (3x4) -> K (K[2,2] = 1), R (det +1), t with P ~ K [R | t]."""
    P = np.asarray(P, dtype=np.float64)
    if np.linalg.det(P[:, :3]) < 0:
        P = -P
    K, R = rq3(P[:, :3])
    t = np.linalg.solve(K, P[:, 3])
    s = K[2, 2]
    return K / s, R, t


def load_dataset(name, root=SHARED):
    d = DATASETS[name]
    cams, corners = [], []
    for v in range(d["n_views"]):
        idx = v + d["first"]
        P = np.loadtxt(os.path.join(root, d["P"].format(idx)))
        cams.append(decompose_P(P))
        corners.append(np.loadtxt(os.path.join(root, d["corners"].format(idx))).reshape(-1, 2))
    rows = []
    with open(os.path.join(root, d["nview"])) as f:
        for line in f:
            tok = line.split()
            if tok:
                rows.append([-1 if s == "*" else int(s) for s in tok])
    nview = np.array(rows, dtype=int)
    X = np.loadtxt(os.path.join(root, d["p3d"])).reshape(-1, 3)
    # mirrored world: if most points are behind the cameras, reflect X -> -X (t -> -t)
    depth_sign = []
    for v, (K, R, t) in enumerate(cams):
        seen = nview[:, v] >= 0
        depth_sign.append(np.median(np.sign((X[seen] @ R.T + t)[:, 2])))
    mirrored = np.mean(depth_sign) < 0
    if mirrored:
        cams = [(K, R, -t) for (K, R, t) in cams]
        X = -X
    return dict(name=name, title=d["title"], cams=cams, corners=corners, nview=nview, X=X, mirrored=mirrored)


def relative_gt(cam_i, cam_j):
    _, Ri, ti = cam_i
    _, Rj, tj = cam_j
    R = Rj @ Ri.T
    t = tj - R @ ti
    return R, t / np.linalg.norm(t)


def pairs(ds, all_pairs=True):
    """Yield dict(i, j, p1, p2 (pixels), K1, K2, R, t) for every view pair with >= 7 matches."""
    n = len(ds["cams"])
    for i in range(n):
        for j in range(i + 1, n):
            if not all_pairs and j != i + 1:
                continue
            m = (ds["nview"][:, i] >= 0) & (ds["nview"][:, j] >= 0)
            if m.sum() < 7:
                continue
            p1 = ds["corners"][i][ds["nview"][m, i]]
            p2 = ds["corners"][j][ds["nview"][m, j]]
            R, t = relative_gt(ds["cams"][i], ds["cams"][j])
            yield dict(name=ds["name"], i=i, j=j, p1=p1, p2=p2, K1=ds["cams"][i][0], K2=ds["cams"][j][0],
                       R=R, t=t, X=ds["X"][m])


def normalise(K, p):
    x = np.hstack([p, np.ones((len(p), 1))]) @ np.linalg.inv(K).T
    return x / x[:, 2:]


# ---- CSV format of data/vgg/ ------------------------------------------------------------------
def write_pair_csv(path, pair, source):
    with open(path, "w") as f:
        f.write("# cpose two-view correspondences, format 1 (data/README.md)\n")
        f.write(f"# source: {source}, views {pair['i']} and {pair['j']}; Oxford Visual Geometry Group, "
                "research use with citation (data/vgg/README.md)\n")
        for key in ("K1", "K2", "R"):
            f.write(key + "," + ",".join(repr(float(v)) for v in np.asarray(pair[key]).reshape(9)) + "\n")
        f.write("t," + ",".join(repr(float(v)) for v in pair["t"]) + "\n")
        f.write("x1,y1,x2,y2\n")
        for a, b in zip(pair["p1"], pair["p2"]):
            f.write(",".join(repr(float(v)) for v in (a[0], a[1], b[0], b[1])) + "\n")


def read_pair_csv(path):
    """-> dict(K1, K2, R, t (ground truth X2 = R X1 + t, |t| = 1), p1, p2 (pixels, (n,2)))."""
    out, rows = {}, []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            tok = line.split(",")
            if tok[0] in ("K1", "K2", "R"):
                out[tok[0]] = np.array([float(v) for v in tok[1:]]).reshape(3, 3)
            elif tok[0] == "t":
                out["t"] = np.array([float(v) for v in tok[1:]])
            elif tok[0] == "x1":
                continue
            else:
                rows.append([float(v) for v in tok])
    a = np.array(rows).reshape(-1, 4)
    out["p1"], out["p2"] = a[:, :2], a[:, 2:]
    return out


SHIPPED = {"house": [(i, i + 1) for i in range(9)] + [(0, 4), (0, 9)], "college": [(0, 1), (0, 2), (1, 2)]}


def shipped_pairs(data_dir=os.path.join(ROOT, "data", "vgg")):
    """The shipped CSV pairs as (name, i, j, dict)."""
    for name, lst in SHIPPED.items():
        for i, j in lst:
            path = os.path.join(data_dir, f"{name}_{i}_{j}.csv")
            if os.path.exists(path):
                yield name, i, j, read_pair_csv(path)


def _check(root):
    for name in DATASETS:
        ds = load_dataset(name, root)
        errs, front = [], []
        for v, (K, R, t) in enumerate(ds["cams"]):
            seen = ds["nview"][:, v] >= 0
            Y = ds["X"][seen] @ R.T + t
            p = Y @ K.T
            p = p[:, :2] / p[:, 2:]
            errs.append(np.median(np.linalg.norm(p - ds["corners"][v][ds["nview"][seen, v]], axis=1)))
            front.append(np.mean(Y[:, 2] > 0))
        print(f"{name}: mirrored={ds['mirrored']} median reprojection px per view "
              f"{np.round(errs, 3).tolist()} fraction in front {np.round(front, 3).tolist()}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", default=SHARED)
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--export", metavar="DIR")
    a = ap.parse_args(argv)
    if a.check:
        _check(a.root)
    if a.export:
        os.makedirs(a.export, exist_ok=True)
        for name, lst in SHIPPED.items():
            ds = load_dataset(name, a.root)
            for pr in pairs(ds):
                if (pr["i"], pr["j"]) in lst:
                    write_pair_csv(os.path.join(a.export, f"{name}_{pr['i']}_{pr['j']}.csv"), pr, ds["title"])
        print("wrote", a.export)
    return 0


if __name__ == "__main__":
    sys.exit(main())
