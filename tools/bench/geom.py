"""Rotations for the benchmarks: seeded uniform samples and the geodesic angle (numpy in, numpy out)."""
import numpy as np


def rotations(rng, n):
    """n rotations uniform on SO(3) (normalised Gaussian quaternions), shape (n, 3, 3)."""
    q = rng.standard_normal((n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    R = np.empty((n, 3, 3))
    R[:, 0] = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], 1)
    R[:, 1] = np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], 1)
    R[:, 2] = np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], 1)
    return R


def rot_angle(R1, R2):
    """Geodesic angle between rotations (broadcast), accurate for tiny angles (atan2 form)."""
    M = np.einsum("...ji,...jk->...ik", R1, R2)
    tr = M[..., 0, 0] + M[..., 1, 1] + M[..., 2, 2]
    v = np.stack([M[..., 2, 1] - M[..., 1, 2], M[..., 0, 2] - M[..., 2, 0], M[..., 1, 0] - M[..., 0, 1]], -1)
    return np.arctan2(0.5 * np.linalg.norm(v, axis=-1), 0.5 * (tr - 1.0))
