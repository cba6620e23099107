"""Relative pose from two-view correspondences: LIN 8-point / 7-point, EMMG (issue 5).

Conventions (include/cpose/relpose.h): x2^T E x1 = 0, X2 = R X1 + t, E = [t]x R, |t| = 1, points
normalised (x = K^-1 p) unless K1/K2 are given, (n,2) or homogeneous (n,3).
"""
import numpy as np

from ._common import Error, as_array, check, dptr, ffi, lib, points3

__all__ = ["essential_8pt", "essential_7pt", "relative_pose", "normalize_points", "algebraic_error",
           "RelativePose", "RELPOSE_7PT_SINGULAR_VALUES", "RELPOSE_7PT_MIN_COST"]

RELPOSE_7PT_SINGULAR_VALUES = lib.CPOSE_RELPOSE_7PT_SINGULAR_VALUES
RELPOSE_7PT_MIN_COST = lib.CPOSE_RELPOSE_7PT_MIN_COST


class RelativePose:
    """Result of relative_pose: R (3,3), t (3,) unit, E (3,3) = [t]x R, cost = eta (eq. 9),
    iterations (EMMG / SDP; 0 for LIN), method, and `extra` for method-specific reports."""

    __slots__ = ("R", "t", "E", "cost", "iterations", "method", "extra")

    def __init__(self, R, t, E, cost, iterations=0, method="", extra=None):
        self.R = np.asarray(R, dtype=np.float64).reshape(3, 3)
        self.t = np.asarray(t, dtype=np.float64).reshape(3)
        self.E = np.asarray(E, dtype=np.float64).reshape(3, 3)
        self.cost = float(cost)
        self.iterations = int(iterations)
        self.method = method
        self.extra = extra

    @classmethod
    def _from_c(cls, res, method):
        def arr(buf, n):
            return np.frombuffer(ffi.buffer(buf), dtype=np.float64, count=n).copy()
        return cls(arr(res.R, 9), arr(res.t, 3), arr(res.E, 9), res.cost, res.iterations, method)

    def __repr__(self):
        return (f"RelativePose(method={self.method!r}, cost={self.cost:.6g}, iterations={self.iterations}, "
                f"R={self.R.tolist()}, t={self.t.tolist()})")


def normalize_points(K, p):
    """Pixels p (n,2) -> normalised homogeneous points (n,3) with the full K^-1 (skew honoured)."""
    K = as_array(K, (3, 3), "K")
    p = as_array(p, (None, 2), "p")
    x = np.empty((p.shape[0], 3))
    check(lib.cpose_normalize_points(dptr(K), dptr(p), p.shape[0], dptr(x)), "cpose_normalize_points")
    return x


def _points(x, K, name):
    if K is None:
        return points3(x, name)
    arr = np.asarray(x, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] not in (2, 3):
        raise ValueError(f"{name}: expected shape (n,2) or (n,3), got {arr.shape}")
    if arr.shape[1] == 3:  # homogeneous pixels
        arr = arr[:, :2] / arr[:, 2:3]
    return normalize_points(K, arr)


def _pair(x1, x2, K1=None, K2=None):
    a = _points(x1, K1, "x1")
    b = _points(x2, K2, "x2")
    if a.shape != b.shape:
        raise ValueError(f"x1 and x2 must have the same number of points, got {a.shape[0]} and {b.shape[0]}")
    return a, b


def essential_8pt(x1, x2, K1=None, K2=None):
    """LIN 8-point (n >= 8): closest essential matrix (singular values 1, 1, 0), (3,3)."""
    a, b = _pair(x1, x2, K1, K2)
    E = np.empty(9)
    check(lib.cpose_essential_8pt(dptr(a), dptr(b), a.shape[0], dptr(E)), "cpose_essential_8pt")
    return E.reshape(3, 3)


def essential_7pt(x1, x2, K1=None, K2=None):
    """LIN 7-point (exactly 7 points): list of up to three essential matrices, the paper's choice first."""
    a, b = _pair(x1, x2, K1, K2)
    if a.shape[0] != 7:
        raise Error(lib.CPOSE_ERR_TOO_FEW_POINTS if a.shape[0] < 7 else lib.CPOSE_ERR_INVALID_ARG,
                    "cpose_essential_7pt needs exactly 7 points")
    E = np.empty((3, 9))
    m = check(lib.cpose_essential_7pt(dptr(a), dptr(b), ffi.cast("double (*)[9]", ffi.from_buffer(E))),
              "cpose_essential_7pt")
    return [E[i].reshape(3, 3).copy() for i in range(m)]


def algebraic_error(x1, x2, E, K1=None, K2=None):
    """eta = sum_i (x2_i^T E x1_i)^2 (paper eq. 9)."""
    a, b = _pair(x1, x2, K1, K2)
    E = as_array(E, (3, 3), "E")
    out = ffi.new("double *")
    check(lib.cpose_relpose_algebraic_error(dptr(a), dptr(b), a.shape[0], dptr(E), out),
          "cpose_relpose_algebraic_error")
    return float(out[0])


def relative_pose(x1, x2, method="lin", K1=None, K2=None, init=None, max_iterations=0, rel_tol=0.0,
                  rule_7pt=RELPOSE_7PT_SINGULAR_VALUES, **kwargs):
    """Relative pose (R, t) with X2 = R X1 + t, |t| = 1.

    method: "lin" (8-point, or 7-point for 7 points), "emmg" (Riemannian LM on SO(3) x S^2 from LIN or
    from init = (R, t) / Pose), or "sdp" (the convex relaxation, cpose.sdp). Points are normalised
    camera coordinates unless K1 / K2 are given (then pixels). Raises cpose.Error on failure.
    """
    a, b = _pair(x1, x2, K1, K2)
    n = a.shape[0]
    if method == "sdp":
        from . import sdp  # hook: the SDP module implements the convex relaxation (issue 6)
        return sdp._relative_pose_sdp(a, b, **kwargs)
    if kwargs:
        raise TypeError(f"unexpected arguments for method {method!r}: {sorted(kwargs)}")
    res = ffi.new("cpose_relpose_result *")
    if method == "lin":
        if n == 7:
            st = lib.cpose_relpose_7pt(dptr(a), dptr(b), int(rule_7pt), res)
        else:
            st = lib.cpose_relpose_lin(dptr(a), dptr(b), n, res)
        check(st, "cpose_relpose_lin")
    elif method == "emmg":
        pinit = ffi.NULL
        if init is not None:
            R0, t0 = (init.R, init.t) if hasattr(init, "R") else init
            pinit = ffi.new("cpose_pose *")
            pinit.R = [float(v) for v in np.asarray(R0, dtype=np.float64).reshape(9)]
            pinit.t = [float(v) for v in np.asarray(t0, dtype=np.float64).reshape(3)]
        opt = ffi.new("cpose_relpose_options *", {"max_iterations": int(max_iterations),
                                                   "rel_tol": float(rel_tol), "flags": 0})
        check(lib.cpose_relpose_emmg(dptr(a), dptr(b), n, pinit, opt, res), "cpose_relpose_emmg")
    else:
        raise ValueError(f"unknown method {method!r} (expected 'lin', 'emmg' or 'sdp')")
    return RelativePose._from_c(res, method)
