"""Minimal generalized absolute pose (gP3P, Miraldo & Araujo homography method; issue 3).

Conventions (include/cpose/gp3p.h): row i of each (3,3) array is item i; lines are Plücker
(d, m) with m = x × d for any point x on the line (camera frame); poses map world to camera,
p_cam = R p_world + t.
"""
import numpy as np

from ._common import Pose, as_array, check, dptr, ffi, lib

__all__ = ["gp3p", "gp3p_rays", "gp3p_batch"]

_METHODS = {None: 0, "pep14": lib.CPOSE_GP3P_PEP14, "octic": lib.CPOSE_GP3P_OCTIC}


_POSE_SIZE = 12  # cpose_pose = {double R[9]; double t[3]}
assert ffi.sizeof("cpose_pose") == _POSE_SIZE * 8


def _out(k):
    """numpy buffer for k cpose_pose structs and the pointer to pass to C."""
    buf = np.empty((k, _POSE_SIZE))
    return buf, ffi.from_buffer("cpose_pose[]", buf)


def _poses(buf, n):
    out = []
    R = buf[:n, :9].reshape(n, 3, 3)
    t = buf[:n, 9:]
    for i in range(n):  # Pose without re-validating its fields: they come straight from C
        p = Pose.__new__(Pose)
        p.R = R[i]
        p.t = t[i]
        out.append(p)
    return out


def _mat33(a, name):
    """(3,3) float64 C-contiguous array and a double* view of it."""
    arr = np.ascontiguousarray(a, dtype=np.float64)
    if arr.shape != (3, 3):
        raise ValueError(f"{name}: expected shape (3, 3), got {arr.shape}")
    return ffi.from_buffer("double[]", arr)


def gp3p(points_world, line_dirs, line_moments):
    """All poses (list of Pose, at most 8) with point i on Plücker line i (d_i, m_i); the default
    (octic) route, as gp3p_rays(..., method=None)."""
    P = _mat33(points_world, "points_world")
    D = _mat33(line_dirs, "line_dirs")
    M = _mat33(line_moments, "line_moments")
    buf, out = _out(8)
    n = check(lib.cpose_gp3p(P, D, M, out), "cpose_gp3p")
    return _poses(buf, n)


def gp3p_rays(points_world, origins, dirs, front_only=False, method=None, polish=False):
    """Poses for rays origin_i + s dir_i (directions need not be unit). front_only keeps poses with
    every point ahead along its ray. method:
      None or "octic": the default, fast route (degree-8 polynomial, pose directly on the known plane);
      "pep14": the paper's four steps (14x14 polynomial eigenvalue problem, Ma et al.'s homography
               decomposition with the known plane, Gauss-Newton polish), 4-6x slower.
    Both return the same solution sets (tools/bench/results/gp3p.md). polish=True adds one Gauss-Newton
    step on the incidences to every pose (CPOSE_GP3P_POLISH; the pep14 route always does it)."""
    if method not in _METHODS:
        raise ValueError(f"method: expected one of {sorted(k for k in _METHODS if k)} or None, got {method!r}")
    P = _mat33(points_world, "points_world")
    O = _mat33(origins, "origins")
    D = _mat33(dirs, "dirs")
    flags = (_METHODS[method] | (lib.CPOSE_FRONT_ONLY if front_only else 0)
             | (lib.CPOSE_GP3P_POLISH if polish else 0))
    buf, out = _out(8)
    n = check(lib.cpose_gp3p_rays(P, O, D, flags, out), "cpose_gp3p_rays")
    return _poses(buf, n)


def gp3p_batch(points_world, line_dirs, line_moments):
    """n problems in one C call (default route): inputs (n,3,3) -> (R (n,8,3,3), t (n,8,3), count (n,)).
    Unused slots are NaN; count[i] < 0 is the cpose_status of a problem that failed."""
    P = as_array(points_world, (None, 3, 3), "points_world")
    n = P.shape[0]
    D = as_array(line_dirs, (n, 3, 3), "line_dirs")
    M = as_array(line_moments, (n, 3, 3), "line_moments")
    poses = np.empty((max(n, 1), 8, _POSE_SIZE), dtype=np.float64)
    counts = np.zeros(max(n, 1), dtype=np.intc)
    check(lib.cpose_gp3p_batch(dptr(P), dptr(D), dptr(M), n,
                               ffi.cast("cpose_pose *", ffi.from_buffer(poses)),
                               ffi.cast("int *", ffi.from_buffer(counts))), "cpose_gp3p_batch")
    counts = counts[:n].astype(np.int64)
    R = poses[:n, :, :9].reshape(n, 8, 3, 3).copy()
    t = poses[:n, :, 9:].copy()
    valid = np.arange(8)[None, :] < np.maximum(counts, 0)[:, None]
    R[~valid] = np.nan
    t[~valid] = np.nan
    return R, t, counts
