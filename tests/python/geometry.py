"""Random rotations shared by the pytest files (seeded numpy generators in, 3x3 arrays out)."""
import numpy as np


def skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def quat_rotation(rng):
    """Uniform on SO(3): a normalised Gaussian quaternion."""
    q = rng.standard_normal(4)
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def axis_rotation(rng, angle=None, max_angle=np.pi):
    """Rotation about a random axis (drawn first) by `angle`, or by an angle uniform in [0, max_angle]."""
    a = rng.normal(size=3)
    a /= np.linalg.norm(a)
    if angle is None:
        angle = rng.uniform(0, max_angle)
    K = skew(a)
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K
