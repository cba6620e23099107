"""Shared pieces of the Python binding: the cffi handles, errors, array conversion, Pose."""
import os
import sys

import numpy as np

# An in-place development build (cpose_build.py --inplace) may lack functions still being written:
# bind lazily there. Installed packages carry no marker and bind strictly.
if os.path.exists(os.path.join(os.path.dirname(__file__), "_dev_build")):
    _flags = sys.getdlopenflags()
    sys.setdlopenflags(os.RTLD_LAZY | os.RTLD_GLOBAL)
    from ._cpose import ffi, lib  # noqa: E402
    sys.setdlopenflags(_flags)
else:
    from ._cpose import ffi, lib  # noqa: E402

__all__ = ["ffi", "lib", "Error", "check", "as_array", "dptr", "Pose", "points3"]


class Error(ValueError):
    """A cpose C function returned a negative status; `status` holds the code."""

    def __init__(self, status, where=""):
        self.status = int(status)
        text = ffi.string(lib.cpose_status_str(self.status)).decode()
        super().__init__(f"{where}: {text} (status {self.status})" if where else f"{text} (status {self.status})")


def check(status, where=""):
    """Return status if it is a count >= 0, raise Error otherwise."""
    if status < 0:
        raise Error(status, where)
    return status


def as_array(a, shape=None, name="array"):
    """C-contiguous float64 copy-if-needed of a, checked against shape (None entries are free)."""
    arr = np.ascontiguousarray(a, dtype=np.float64)
    if shape is not None:
        if arr.ndim != len(shape) or any(s is not None and s != d for s, d in zip(shape, arr.shape)):
            raise ValueError(f"{name}: expected shape {shape}, got {arr.shape}")
    return arr


def dptr(arr):
    """double* into a C-contiguous float64 numpy array (the array must outlive the call)."""
    return ffi.cast("double *", ffi.from_buffer(arr))


def points3(x, name="points"):
    """(n,2) or (n,3) points -> C-contiguous (n,3) homogeneous float64 array."""
    arr = np.asarray(x, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] not in (2, 3):
        raise ValueError(f"{name}: expected shape (n,2) or (n,3), got {arr.shape}")
    if arr.shape[1] == 2:
        arr = np.hstack([arr, np.ones((arr.shape[0], 1))])
    return np.ascontiguousarray(arr)


class Pose:
    """Rigid transformation p_cam = R p_world + t."""

    __slots__ = ("R", "t")

    def __init__(self, R, t):
        self.R = np.array(R, dtype=np.float64).reshape(3, 3)
        self.t = np.array(t, dtype=np.float64).reshape(3)

    @classmethod
    def _from_c(cls, p):
        return cls(np.frombuffer(ffi.buffer(p.R), dtype=np.float64).copy(),
                   np.frombuffer(ffi.buffer(p.t), dtype=np.float64).copy())

    def transform(self, X):
        """Apply the pose to points X (n,3)."""
        return np.asarray(X) @ self.R.T + self.t

    def __repr__(self):
        return f"Pose(R={self.R.tolist()}, t={self.t.tolist()})"
