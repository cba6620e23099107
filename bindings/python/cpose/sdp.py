"""Global minimum of the algebraic error through Chesi's convex relaxation, with a certificate (issue 6).

`relpose_sdp(x1, x2)` (or `relative_pose(x1, x2, method="sdp")`) returns an `SdpRelativePose`: the
`RelativePose` fields plus `lower_bound` (rigorous lower bound s_cert on min eta), `gap`
((eta - s_cert) / eta), `certified` (gap <= gap_tol), `path` ("fast": first-order certificate,
"full": the interior-point certificate, "search": a better minimum found by the multi-start search),
`iterations`, and the residuals of the certificate.
"""
import numpy as np

from ._common import check, dptr, ffi, lib
from .relpose import RelativePose, _pair

__all__ = ["relpose_sdp", "SdpRelativePose", "SDP_PATH_FAST", "SDP_PATH_FULL", "SDP_PATH_SEARCH"]

SDP_PATH_FAST = lib.CPOSE_SDP_PATH_FAST
SDP_PATH_FULL = lib.CPOSE_SDP_PATH_FULL
SDP_PATH_SEARCH = lib.CPOSE_SDP_PATH_SEARCH
_PATH_NAMES = {SDP_PATH_FAST: "fast", SDP_PATH_FULL: "full", SDP_PATH_SEARCH: "search"}


class SdpRelativePose(RelativePose):
    """RelativePose with the certificate of the convex relaxation."""

    __slots__ = ("lower_bound", "gap", "certified", "path", "primal_residual", "dual_residual")

    def __repr__(self):
        return (f"SdpRelativePose(cost={self.cost:.6g}, lower_bound={self.lower_bound:.6g}, gap={self.gap:.2e}, "
                f"certified={self.certified}, path={self.path!r}, iterations={self.iterations}, "
                f"R={self.R.tolist()}, t={self.t.tolist()})")


def _relative_pose_sdp(x1, x2, full_sdp=False, gap_tol=1e-6, max_iterations=0, use_lapacke=False):
    """x1, x2: normalised homogeneous (n,3) float64 C-contiguous arrays (as prepared by relative_pose)."""
    a = np.ascontiguousarray(x1, dtype=np.float64)
    b = np.ascontiguousarray(x2, dtype=np.float64)
    if a.shape != b.shape or a.ndim != 2 or a.shape[1] != 3:
        raise ValueError(f"x1, x2 must both be (n,3), got {a.shape} and {b.shape}")
    opt = ffi.new("cpose_sdp_options *", {"gap_tol": float(gap_tol), "max_iterations": int(max_iterations),
                                          "full_sdp": int(bool(full_sdp)), "use_lapacke": int(bool(use_lapacke))})
    res = ffi.new("cpose_relpose_result *")
    rep = ffi.new("cpose_sdp_report *")
    check(lib.cpose_relpose_sdp(dptr(a), dptr(b), a.shape[0], opt, res, rep), "cpose_relpose_sdp")
    base = RelativePose._from_c(res, "sdp")
    out = SdpRelativePose(base.R, base.t, base.E, base.cost, rep.iterations, "sdp")
    out.lower_bound = float(rep.lower_bound)
    out.gap = float(rep.gap)
    out.certified = bool(rep.certified)
    out.path = _PATH_NAMES.get(rep.path, str(rep.path))
    out.primal_residual = float(rep.primal_residual)
    out.dual_residual = float(rep.dual_residual)
    out.extra = {"lower_bound": out.lower_bound, "gap": out.gap, "certified": out.certified,
                 "path": out.path, "iterations": out.iterations}
    return out


def relpose_sdp(x1, x2, full_sdp=False, gap_tol=1e-6, K1=None, K2=None, max_iterations=0):
    """Global minimiser of eta = sum (x2^T E x1)^2 over E = [t]x R, |t| = 1 (Chesi, eq. 34) with a
    certificate. Points normalised (n,2)/(n,3) unless K1 / K2 are given (then pixels).
    full_sdp: skip the fast structure-aware path. Raises cpose.Error on invalid input."""
    a, b = _pair(x1, x2, K1, K2)
    return _relative_pose_sdp(a, b, full_sdp=full_sdp, gap_tol=gap_tol, max_iterations=max_iterations)
