"""Planar homography: DLT estimation and decomposition H = R + (t/d) n^T (numpy in, numpy out).

Points are (n,2) inhomogeneous or (n,3) homogeneous normalised image points / bearings with
x2 ~ H x1. Motion convention: X2 = R X1 + t, the plane n^T X1 = d in view-1 coordinates.
"""
import numpy as np

from ._common import Pose, as_array, check, dptr, ffi, lib, points3

__all__ = ["HomographyMotion", "homography_dlt", "homography_decompose", "homography_decompose_known_plane"]


# layout of cpose_homography_motion in doubles (all offsets are multiples of 8 bytes)
_SIZE = ffi.sizeof("cpose_homography_motion")
_OFF_R = ffi.offsetof("cpose_homography_motion", "R") // 8
_OFF_T = ffi.offsetof("cpose_homography_motion", "t_over_d") // 8
_OFF_N = ffi.offsetof("cpose_homography_motion", "normal") // 8
assert _SIZE % 8 == 0


class HomographyMotion:
    """One solution of H / sigma2(H) = R + (t/d) n^T: `R` (3,3), `t_over_d` (3,), unit `normal` (3,)
    in view-1 coordinates, `pure_rotation` (True when t = 0 and the normal is undefined: zeros) and
    `ambiguous` (True on both of two solutions returned with points that the two views cannot tell
    apart: the two-fold planar ambiguity, see homography_decompose)."""

    __slots__ = ("R", "t_over_d", "normal", "pure_rotation", "ambiguous")

    def __init__(self, R, t_over_d, normal, pure_rotation=False, ambiguous=False):
        self.R = np.array(R, dtype=np.float64).reshape(3, 3)
        self.t_over_d = np.array(t_over_d, dtype=np.float64).reshape(3)
        self.normal = np.array(normal, dtype=np.float64).reshape(3)
        self.pure_rotation = bool(pure_rotation)
        self.ambiguous = bool(ambiguous)

    @classmethod
    def _list_from_c(cls, out, k):
        """The first k entries of a cpose_homography_motion[4], with one copy of the C buffer."""
        buf = np.frombuffer(ffi.buffer(out, k * _SIZE), dtype=np.float64).reshape(k, _SIZE // 8).copy()
        Rs = buf[:, _OFF_R:_OFF_R + 9].reshape(k, 3, 3)
        ts = buf[:, _OFF_T:_OFF_T + 3]
        ns = buf[:, _OFF_N:_OFF_N + 3]
        res = []
        for i in range(k):
            m = cls.__new__(cls)
            m.R, m.t_over_d, m.normal = Rs[i], ts[i], ns[i]
            m.pure_rotation = out[i].pure_rotation != 0
            m.ambiguous = out[i].ambiguous != 0
            res.append(m)
        return res

    def homography(self):
        """R + (t/d) n^T (equal to H / sigma2(H) up to the sign of H)."""
        return self.R + np.outer(self.t_over_d, self.normal)

    def __repr__(self):
        return (f"HomographyMotion(R={self.R.tolist()}, t_over_d={self.t_over_d.tolist()}, "
                f"normal={self.normal.tolist()}, pure_rotation={self.pure_rotation}, ambiguous={self.ambiguous})")


def _pair(x1, x2):
    a, b = points3(x1, "x1"), points3(x2, "x2")
    if a.shape[0] != b.shape[0]:
        raise ValueError(f"x1 and x2 must have the same number of points, got {a.shape[0]} and {b.shape[0]}")
    return a, b


def homography_dlt(x1, x2):
    """Homography H (3,3) with x2 ~ H x1 from n >= 4 pairs: normalised DLT (least squares for n > 4).
    Unit Frobenius norm, sign such that most pairs have x2^T H x1 > 0. Raises cpose.Error."""
    a, b = _pair(x1, x2)
    H = np.empty(9)
    check(lib.cpose_homography_dlt(dptr(a), dptr(b), a.shape[0], dptr(H)), "homography_dlt")
    return H.reshape(3, 3)


def homography_decompose(H, x1=None, x2=None):
    """Decompose H into a list of HomographyMotion.

    Without points: the four solutions of H (the caller's sign, any scale); the first two are the
    physically distinct motions with normal[2] >= 0, the last two the same with (-t/d, -n).
    With points (both x1 and x2): the sign of H is fixed by the points and only the solutions with
    every point in front of both cameras are returned (1 or 2, best first). Two solutions are the
    two-fold planar ambiguity (both have `ambiguous` True): for points on the plane the two views
    cannot tell them apart (a known normal, a third view or a prior must); they are ordered by the
    epipolar residual, which ranks the true motion first only when the points have parallax off the
    plane (a coin toss for planar points).
    A pure rotation returns one solution with pure_rotation True. Raises cpose.Error."""
    Hm = as_array(H, (3, 3), "H")
    out = ffi.new("cpose_homography_motion[4]")
    if (x1 is None) != (x2 is None):
        raise ValueError("give both x1 and x2, or neither")
    if x1 is None:
        k = check(lib.cpose_homography_decompose(dptr(Hm), ffi.NULL, ffi.NULL, 0, out), "homography_decompose")
    else:
        a, b = _pair(x1, x2)
        k = check(lib.cpose_homography_decompose(dptr(Hm), dptr(a), dptr(b), a.shape[0], out),
                  "homography_decompose")
    return HomographyMotion._list_from_c(out, k)


def homography_decompose_known_plane(H, plane):
    """Pose (cpose.Pose) from a homography and the known plane (pi_bar, pi_0), pi_bar^T X = pi_0 in
    source coordinates: R X + t = H X / lambda on the plane for H = lambda (R + t pi_bar^T / pi_0),
    lambda > 0 (the caller's sign: -H is the homography of a different pose). Raises cpose.Error."""
    Hm = as_array(H, (3, 3), "H")
    P = as_array(plane, (4,), "plane")
    pose = ffi.new("cpose_pose *")
    check(lib.cpose_homography_decompose_known_plane(dptr(Hm), dptr(P), pose), "homography_decompose_known_plane")
    return Pose._from_c(pose)
