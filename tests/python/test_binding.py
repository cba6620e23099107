"""The binding itself: version, status strings, errors, array helpers."""
import numpy as np
import pytest

import cpose
from cpose import _common


def test_version_matches_header():
    assert cpose.__version__ == "0.1.0"
    assert cpose.lib.cpose_version_number() == 100


def test_status_strings_are_distinct():
    codes = [cpose.lib.CPOSE_ERR_INVALID_ARG, cpose.lib.CPOSE_ERR_NONFINITE, cpose.lib.CPOSE_ERR_DEGENERATE,
             cpose.lib.CPOSE_ERR_NO_CONVERGENCE, cpose.lib.CPOSE_ERR_BUFFER_TOO_SMALL,
             cpose.lib.CPOSE_ERR_TOO_FEW_POINTS, cpose.lib.CPOSE_ERR_NO_SOLUTION, cpose.lib.CPOSE_ERR_SINGULAR,
             cpose.lib.CPOSE_ERR_NOT_SUPPORTED]
    texts = [cpose.ffi.string(cpose.lib.cpose_status_str(c)).decode() for c in codes]
    assert len(set(texts)) == len(codes)
    assert cpose.ffi.string(cpose.lib.cpose_status_str(3)).decode() == "ok"
    assert cpose.ffi.string(cpose.lib.cpose_status_str(-1000)).decode() == "unknown error"


def test_error_is_value_error_with_status_text():
    with pytest.raises(ValueError) as info:
        _common.check(cpose.lib.CPOSE_ERR_DEGENERATE, "solver")
    err = info.value
    assert isinstance(err, cpose.Error)
    assert err.status == cpose.lib.CPOSE_ERR_DEGENERATE
    assert "degenerate geometry" in str(err) and "solver" in str(err)
    assert _common.check(4) == 4


def test_points3_accepts_2d_and_homogeneous():
    x = np.arange(6.0).reshape(3, 2)
    h = _common.points3(x)
    assert h.shape == (3, 3) and np.all(h[:, 2] == 1) and h.flags.c_contiguous
    assert _common.points3(h) is not None
    with pytest.raises(ValueError):
        _common.points3(np.zeros((3, 4)))


def test_pose_transform():
    R = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])
    p = cpose.Pose(R, [1, 2, 3])
    np.testing.assert_allclose(p.transform([[1.0, 0, 0]]), [[1, 3, 3]])
