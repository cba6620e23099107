"""cpose: camera pose estimation in C99, driven from Python through cffi (numpy in, numpy out)."""
from ._common import Error, Pose, ffi, lib

__version__ = ffi.string(lib.cpose_version()).decode()

# Each module adds its public names here, one line per module.
from .relpose import RelativePose, algebraic_error, essential_7pt, essential_8pt, normalize_points, relative_pose  # noqa: F401
from .gp3p import gp3p, gp3p_batch, gp3p_rays  # noqa: F401
from .homography import HomographyMotion, homography_decompose, homography_decompose_known_plane, homography_dlt  # noqa: F401
from .linalg import eig, kabsch, lu_solve, nearest_rotation, nullspace, svd, sym3_eig, sym_eig  # noqa: F401
from .sdp import SDP_PATH_FAST, SDP_PATH_FULL, SDP_PATH_SEARCH, SdpRelativePose, relpose_sdp  # noqa: F401
from .p3p import p3p  # noqa: F401
