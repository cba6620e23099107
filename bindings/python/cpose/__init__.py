"""cpose: camera pose estimation in C99, driven from Python through cffi (numpy in, numpy out)."""
from ._common import Error, Pose, ffi, lib

__version__ = ffi.string(lib.cpose_version()).decode()

# Each module adds its public names here, one line per module.
