"""Central P3P (cpose_p3p, src/gp3p/p3p.c): pose from three world points and three bearings.

Row i of each (3,3) array is item i; bearings are directions from the camera centre (need not be
unit); poses map world to camera, p_cam = R p_world + t. Only poses with all three points in front
of the camera are returned (at most 4).
"""
import numpy as np

from ._common import Pose, check, ffi, lib

__all__ = ["p3p"]

_POSE_SIZE = 12  # cpose_pose = {double R[9]; double t[3]}


_ndarray = np.ndarray
_f64 = np.dtype(np.float64)
_from_buffer = ffi.from_buffer
_cast = ffi.cast


def _mat33(a, name):
    if type(a) is _ndarray and a.dtype == _f64 and a.shape == (3, 3) and a.flags.c_contiguous:
        return a  # fast path: no copy, no conversion
    arr = np.ascontiguousarray(a, dtype=np.float64)
    if arr.shape != (3, 3):
        raise ValueError(f"{name}: expected shape (3, 3), got {arr.shape}")
    return arr


def p3p(points_world, bearings):
    """All poses (list of Pose, at most 4) that map world point i onto the ray of bearing i, in front.

    Raises cpose.Error for NaN/Inf input or degenerate geometry (coincident or collinear points,
    zero or parallel bearings)."""
    X = _mat33(points_world, "points_world")
    F = _mat33(bearings, "bearings")
    buf = np.empty((4, _POSE_SIZE))
    n = lib.cpose_p3p(_from_buffer("double[]", X), _from_buffer("double[]", F),
                      _cast("cpose_pose *", _from_buffer(buf)))
    if n < 0:
        check(n, "cpose_p3p")
    out = []
    for i in range(n):  # fields straight from C: no re-validation
        p = Pose.__new__(Pose)
        p.R = buf[i, :9].reshape(3, 3)
        p.t = buf[i, 9:]
        out.append(p)
    return out
