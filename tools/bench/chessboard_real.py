#!/usr/bin/env python3
"""Real-data check of the homography module on OpenCV's chessboard sample images.

Data: Debian's opencv-doc package (examples/data/left*.jpg, left_intrinsics.yml: K, distortion and the
13 board poses of OpenCV's calibration run), OpenCV samples, Apache-2.0 / BSD-3-Clause:
    cd /tmp && apt-get download opencv-doc && dpkg-deb -x opencv-doc*.deb od
Steps (test side: OpenCV only detects and undistorts corners):
  1. cv2.findChessboardCorners + cornerSubPix on every left*.jpg, cv2.undistortPoints -> normalised x.
  2. Single view: board points (X, Y, 1) -> x with cpose.homography_dlt; the board plane Z = 0 passes
     through the board origin (pi_0 = 0, eq. 4 undefined), so the source frame is shifted to Z' = Z + 1:
     plane (0, 0, 1, 1), H ~ [r1 r2 t], and cpose.homography_decompose_known_plane gives (R, t - r3).
     Compared with the board pose of left_intrinsics.yml (and cv2.solvePnP on the same corners).
  3. Two views (consecutive images): H from the corners, cpose.homography_decompose with the points,
     the candidate nearest the relative ground-truth pose is reported with its rank in the output and
     whether the pair came back flagged ambiguous (two candidates with all corners in front: planar
     points cannot separate them); an ambiguous pair is then resolved with the board normal of the
     first view from its single-view known-plane pose (step 2), reported as "by normal".
  4. --write-csv: the derived correspondences for the demo, data/chessboard/*.csv.
Usage: chessboard_real.py [--data DIR] [--write-csv] [--json PATH]
"""
import argparse
import glob
import json
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "bindings", "python"))
import cpose  # noqa: E402

import cv2  # noqa: E402

ATTRIBUTION = ("# Derived from the OpenCV sample images left*.jpg and left_intrinsics.yml (Debian opencv-doc "
               "4.6.0, examples/data), OpenCV, Apache-2.0 / BSD-3-Clause; corners by cv2.findChessboardCorners + "
               "cornerSubPix, undistorted with cv2.undistortPoints (tools/bench/chessboard_real.py)")


def rot_err_deg(Ra, Rb):
    c = (np.trace(Ra.T @ Rb) - 1) / 2
    return float(np.degrees(np.arccos(np.clip(c, -1, 1))))


def load_intrinsics(path):
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_READ)
    K = fs.getNode("camera_matrix").mat()
    dist = fs.getNode("distortion_coefficients").mat().ravel()
    ext = fs.getNode("extrinsic_parameters").mat()
    bw = int(fs.getNode("board_width").real())
    bh = int(fs.getNode("board_height").real())
    sq = fs.getNode("square_size").real()
    fs.release()
    return K, dist, ext, (bw, bh), sq


def detect(path, board):
    img = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
    ok, corners = cv2.findChessboardCorners(img, board)
    if not ok:
        return None
    corners = cv2.cornerSubPix(img, corners, (11, 11), (-1, -1),
                               (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 0.01))
    return corners.reshape(-1, 2)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", default="/tmp/od/usr/share/doc/opencv-doc/examples/data")
    ap.add_argument("--write-csv", action="store_true")
    ap.add_argument("--json", default=os.path.join(ROOT, "tools", "bench", "results", "chessboard_real.json"))
    args = ap.parse_args()

    K, dist, ext, board, sq = load_intrinsics(os.path.join(args.data, "left_intrinsics.yml"))
    # OpenCV's calibration sample lists left01..left14 without left10: 13 frames in that order.
    images = sorted(glob.glob(os.path.join(args.data, "left[0-9][0-9].jpg")))
    assert len(images) == ext.shape[0], (len(images), ext.shape)
    obj = np.array([[j * sq, i * sq] for i in range(board[1]) for j in range(board[0])])

    rows, per_view, det, normal1 = [], [], {}, {}
    print(f"{'image':<10} {'rot err (deg)':>14} {'t err (mm)':>11} {'|t| (mm)':>9} {'PnP rot':>8} {'PnP t':>7}  (vs left_intrinsics.yml)")
    for k, path in enumerate(images):
        name = os.path.basename(path)
        px = detect(path, board)
        if px is None:
            print(f"{name:<10} no corners")
            continue
        xn = cv2.undistortPoints(px.reshape(-1, 1, 2), K, dist).reshape(-1, 2)
        det[name] = (px, xn)
        Rgt, _ = cv2.Rodrigues(ext[k, :3])
        tgt = ext[k, 3:]
        H = cpose.homography_dlt(obj, xn)  # (X, Y) -> homogeneous (X, Y, 1)
        pose = cpose.homography_decompose_known_plane(H, [0, 0, 1, 1])
        R, t = pose.R, pose.t + pose.R[:, 2]  # back from the shifted source frame Z' = Z + 1
        normal1[name] = R[:, 2] * np.sign(R[:, 2] @ t)  # board normal in camera coordinates, n^T X = d > 0
        ok, rv, tv = cv2.solvePnP(np.c_[obj, np.zeros(len(obj))], px, K, dist, flags=cv2.SOLVEPNP_ITERATIVE)
        Rp, _ = cv2.Rodrigues(rv)
        e = dict(image=name, rot_err_deg=rot_err_deg(R, Rgt), t_err_mm=1e3 * float(np.linalg.norm(t - tgt)),
                 t_norm_mm=1e3 * float(np.linalg.norm(tgt)), pnp_rot_err_deg=rot_err_deg(Rp, Rgt),
                 pnp_t_err_mm=1e3 * float(np.linalg.norm(tv.ravel() - tgt)))
        per_view.append(e)
        print(f"{name:<10} {e['rot_err_deg']:14.3f} {e['t_err_mm']:11.2f} {e['t_norm_mm']:9.1f} "
              f"{e['pnp_rot_err_deg']:8.3f} {e['pnp_t_err_mm']:7.2f}")
        for i in range(len(obj)):
            rows.append((name, i, obj[i, 0], obj[i, 1], px[i, 0], px[i, 1], xn[i, 0], xn[i, 1]))

    # two views: consecutive images
    pairs = []
    names = [os.path.basename(p) for p in images]
    print(f"\n{'pair':<20} {'rot err (deg)':>14} {'t/d dir err (deg)':>18} {'normal err (deg)':>17} {'rank':>5} {'#sol':>5}"
          f" {'ambig':>6} {'by normal':>10}")
    for a, b in zip(names[:-1], names[1:]):
        if a not in det or b not in det:
            continue
        ka, kb = names.index(a), names.index(b)
        R1, _ = cv2.Rodrigues(ext[ka, :3])
        R2, _ = cv2.Rodrigues(ext[kb, :3])
        t1, t2 = ext[ka, 3:], ext[kb, 3:]
        R12 = R2 @ R1.T
        t12 = t2 - R12 @ t1
        n1 = R1[:, 2]
        d1 = float(n1 @ t1)
        if d1 < 0:
            n1, d1 = -n1, -d1
        x1, x2 = det[a][1], det[b][1]
        H = cpose.homography_dlt(x1, x2)
        sols = cpose.homography_decompose(H, x1, x2)
        errs = [max(rot_err_deg(s.R, R12), 0) for s in sols]
        j = int(np.argmin(errs))
        s = sols[j]
        td = s.t_over_d
        tdir = np.degrees(np.arccos(np.clip(td @ t12 / (np.linalg.norm(td) * np.linalg.norm(t12)), -1, 1)))
        nerr = np.degrees(np.arccos(np.clip(s.normal @ n1, -1, 1)))
        amb = len(sols) == 2 and sols[0].ambiguous
        # resolution with a known normal: the single-view board normal of the first image
        jn = int(np.argmax([c.normal @ normal1[a] for c in sols]))
        pairs.append(dict(pair=f"{a}->{b}", rot_err_deg=errs[j], tdir_err_deg=float(tdir), normal_err_deg=float(nerr),
                          rank=j + 1, nsol=len(sols), ambiguous=bool(amb), normal_pick_is_true=bool(jn == j),
                          t_over_d_norm_ratio=float(np.linalg.norm(td) / (np.linalg.norm(t12) / d1))))
        print(f"{a + '->' + b:<20} {errs[j]:14.3f} {tdir:18.3f} {nerr:17.3f} {j + 1:5d} {len(sols):5d}"
              f" {'yes' if amb else 'no':>6} {'true' if jn == j else 'wrong':>10}")

    # the shared derived pair (undistorted pixels of left02 -> left01, ground truth from the yml poses)
    npz_path = "/work/shared/data/derived/chess_left02_left01_homography.npz"
    npz = None
    if os.path.exists(npz_path):
        d = np.load(npz_path)
        Ki = np.linalg.inv(d["K"])
        x1 = np.c_[d["pts1"], np.ones(len(d["pts1"]))] @ Ki.T
        x2 = np.c_[d["pts2"], np.ones(len(d["pts2"]))] @ Ki.T
        H = cpose.homography_dlt(x1, x2)
        sols = cpose.homography_decompose(H, x1, x2)
        errs = [rot_err_deg(s.R, d["R12_gt"]) for s in sols]
        j = int(np.argmin(errs))
        s = sols[j]
        td_gt = d["t12_gt"] / d["d1_gt"]
        npz = dict(rot_err_deg=errs[j], rank=j + 1, nsol=len(sols), ambiguous=bool(len(sols) == 2 and sols[0].ambiguous),
                   t_over_d_err=float(np.linalg.norm(s.t_over_d - td_gt)), t_over_d_norm=float(np.linalg.norm(td_gt)),
                   normal_err_deg=float(np.degrees(np.arccos(np.clip(s.normal @ d["n1_gt"], -1, 1)))))
        print(f"\nchess_left02_left01_homography.npz: rotation error {npz['rot_err_deg']:.3f} deg, "
              f"|t/d - gt| {npz['t_over_d_err']:.4f} (|gt| {npz['t_over_d_norm']:.3f}), normal error "
              f"{npz['normal_err_deg']:.3f} deg, candidate {j + 1} of {len(sols)}"
              f"{' (flagged ambiguous)' if npz['ambiguous'] else ''}")

    rot = np.array([e["rot_err_deg"] for e in per_view])
    tr = np.array([e["t_err_mm"] for e in per_view])
    pr = np.array([p["rot_err_deg"] for p in pairs])
    print(f"\nsingle view, {len(per_view)} images: rotation error median {np.median(rot):.3f} deg, max {rot.max():.3f} deg; "
          f"translation error median {np.median(tr):.2f} mm, max {tr.max():.2f} mm")
    print(f"two views, {len(pairs)} pairs: rotation error median {np.median(pr):.3f} deg, max {pr.max():.3f} deg; "
          f"true candidate ranked first in {sum(p['rank'] == 1 for p in pairs)}/{len(pairs)}; "
          f"flagged ambiguous {sum(p['ambiguous'] for p in pairs)}/{len(pairs)} (true first in "
          f"{sum(p['ambiguous'] and p['rank'] == 1 for p in pairs)} of them); known normal picks the true one in "
          f"{sum(p['normal_pick_is_true'] for p in pairs)}/{len(pairs)}")
    os.makedirs(os.path.dirname(args.json), exist_ok=True)
    with open(args.json, "w") as f:
        json.dump(dict(single_view=per_view, two_view=pairs, npz_pair=npz), f, indent=1)

    if args.write_csv:
        out = os.path.join(ROOT, "data", "chessboard")
        os.makedirs(out, exist_ok=True)
        with open(os.path.join(out, "corners.csv"), "w") as f:
            f.write(ATTRIBUTION + "\n")
            f.write("# board_x, board_y in metres on the board plane Z = 0; pixel u, v as detected (distorted);\n")
            f.write("# norm_x, norm_y undistorted normalised image coordinates (K^-1 and distortion removed)\n")
            f.write("image,corner,board_x,board_y,pixel_u,pixel_v,norm_x,norm_y\n")
            for r in rows:
                f.write(f"{r[0]},{r[1]},{r[2]:.6f},{r[3]:.6f},{r[4]:.4f},{r[5]:.4f},{r[6]:.9f},{r[7]:.9f}\n")
        with open(os.path.join(out, "poses.csv"), "w") as f:
            f.write(ATTRIBUTION + "\n")
            f.write("# board pose of each image from left_intrinsics.yml (OpenCV calibration): p_cam = R p_board + t,\n")
            f.write("# R row-major (r00..r22), t in metres; camera: fx fy cx cy and distortion k1 k2 p1 p2 k3 below\n")
            f.write(f"# K {K[0, 0]:.10g} {K[1, 1]:.10g} {K[0, 2]:.10g} {K[1, 2]:.10g}  dist "
                    + " ".join(f"{v:.10g}" for v in dist) + "\n")
            f.write("image," + ",".join(f"r{i}{j}" for i in range(3) for j in range(3)) + ",tx,ty,tz\n")
            for k, name in enumerate(names):
                R, _ = cv2.Rodrigues(ext[k, :3])
                f.write(name + "," + ",".join(f"{v:.12g}" for v in R.ravel()) + ","
                        + ",".join(f"{v:.12g}" for v in ext[k, 3:]) + "\n")
        print(f"wrote {out}/corners.csv, poses.csv")


if __name__ == "__main__":
    main()
