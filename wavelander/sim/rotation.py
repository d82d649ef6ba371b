"""Batched rotation helpers on NumPy arrays (quaternions are w, x, y, z as in MuJoCo)."""

from __future__ import annotations

import numpy as np


def quat_to_mat(q: np.ndarray) -> np.ndarray:
    """Rotation matrices [..., 3, 3] of unit quaternions [..., 4]."""
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def mat_vec(m: np.ndarray, v: np.ndarray) -> np.ndarray:
    """m @ v for stacks [..., 3, 3] and [..., 3], written out so each row's result depends on that row only."""
    return m[..., 0] * v[..., 0, None] + m[..., 1] * v[..., 1, None] + m[..., 2] * v[..., 2, None]


def mat_t_vec(m: np.ndarray, v: np.ndarray) -> np.ndarray:
    """m^T @ v for stacks [..., 3, 3] and [..., 3]."""
    return m[..., 0, :] * v[..., 0, None] + m[..., 1, :] * v[..., 1, None] + m[..., 2, :] * v[..., 2, None]
