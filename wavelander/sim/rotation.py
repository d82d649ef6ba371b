"""Batched rotation helpers on NumPy arrays (quaternions are w, x, y, z as in MuJoCo).

Written with elementwise operations and fixed-order sums over the last axis, so that each row's result depends
on that row only, whatever the batch size (results must not change with how episodes are batched).
"""

from __future__ import annotations

import numpy as np

from wavelander.sim.kernels import floats, quat_rows_to_mat


def quat_to_mat(q: np.ndarray) -> np.ndarray:
    """Rotation matrices [..., 3, 3] of unit quaternions [..., 4]."""
    rows = floats(q).reshape(-1, 4)
    m = np.empty((rows.shape[0], 3, 3))
    quat_rows_to_mat(rows, m)
    return m.reshape(*q.shape[:-1], 3, 3)


def mat_vec(m: np.ndarray, v: np.ndarray) -> np.ndarray:
    """m @ v for stacks [..., 3, 3] and [..., 3] (broadcasting)."""
    return (m * v[..., None, :]).sum(-1)


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product of stacks [..., 3] (np.cross is slow on small batches)."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out
