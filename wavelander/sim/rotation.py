"""Batched rotation helpers on NumPy arrays (quaternions are w, x, y, z as in MuJoCo).

Written with elementwise operations and fixed-order sums over the last axis, so that each row's result depends
on that row only, whatever the batch size (results must not change with how episodes are batched).
"""

from __future__ import annotations

import numpy as np


def quat_to_mat(q: np.ndarray) -> np.ndarray:
    """Rotation matrices [..., 3, 3] of unit quaternions [..., 4]."""
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    m = np.empty((*q.shape[:-1], 3, 3))
    m[..., 0, 0] = 1 - 2 * (y * y + z * z)
    m[..., 0, 1] = 2 * (x * y - w * z)
    m[..., 0, 2] = 2 * (x * z + w * y)
    m[..., 1, 0] = 2 * (x * y + w * z)
    m[..., 1, 1] = 1 - 2 * (x * x + z * z)
    m[..., 1, 2] = 2 * (y * z - w * x)
    m[..., 2, 0] = 2 * (x * z - w * y)
    m[..., 2, 1] = 2 * (y * z + w * x)
    m[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return m


def mat_vec(m: np.ndarray, v: np.ndarray) -> np.ndarray:
    """m @ v for stacks [..., 3, 3] and [..., 3] (broadcasting)."""
    return (m * v[..., None, :]).sum(-1)


def mat_t_vec(m: np.ndarray, v: np.ndarray) -> np.ndarray:
    """m^T @ v for stacks [..., 3, 3] and [..., 3] (broadcasting)."""
    return (np.swapaxes(m, -1, -2) * v[..., None, :]).sum(-1)


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product of stacks [..., 3] (np.cross is slow on small batches)."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out
