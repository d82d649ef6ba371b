"""Frame conversions at the MAVLink boundary, and nowhere else.

Inside wavelander the world is MuJoCo's z-up frame read as ENU (x east, y north, z up) and the body frame is FLU
(x forward, y left, z up); quaternions are (w, x, y, z). MAVLink local frames are NED (x north, y east, z down)
with FRD bodies, and ATTITUDE is Z-Y-X Euler (roll, pitch, yaw) of the FRD body in NED. Both axis swaps are
their own inverses, so each pair of functions below shares one matrix.
"""

from __future__ import annotations

import numpy as np

ENU_NED = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
"""Maps ENU vectors to NED and back (symmetric and its own inverse)."""
FLU_FRD = np.diag([1.0, -1.0, -1.0])
"""Maps FLU body vectors to FRD and back."""


def enu_to_ned(v: np.ndarray) -> np.ndarray:
    """World vectors [..., 3] from ENU to NED."""
    return np.asarray(v, dtype=float) @ ENU_NED.T


def ned_to_enu(v: np.ndarray) -> np.ndarray:
    """World vectors [..., 3] from NED to ENU."""
    return np.asarray(v, dtype=float) @ ENU_NED.T


def flu_to_frd(v: np.ndarray) -> np.ndarray:
    """Body vectors (or body angular rates) [..., 3] from FLU to FRD."""
    return np.asarray(v, dtype=float) @ FLU_FRD.T


def frd_to_flu(v: np.ndarray) -> np.ndarray:
    """Body vectors (or body angular rates) [..., 3] from FRD to FLU."""
    return np.asarray(v, dtype=float) @ FLU_FRD.T


def quat_to_mat(q: np.ndarray) -> np.ndarray:
    """Rotation matrix [3, 3] of a unit quaternion (w, x, y, z)."""
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def mat_to_quat(m: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z), w >= 0, of a rotation matrix [3, 3] (Shepperd's method, stable near 180 deg)."""
    m = np.asarray(m, dtype=float)
    trace = np.trace(m)
    if trace > 0:
        s = 2.0 * np.sqrt(1.0 + trace)
        q = [s / 4, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = [(m[2, 1] - m[1, 2]) / s, s / 4, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s]
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = [(m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, s / 4, (m[1, 2] + m[2, 1]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = [(m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, s / 4]
    quat = np.array(q)
    return quat if quat[0] >= 0 else -quat


def euler_to_mat(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """R = Rz(yaw) Ry(pitch) Rx(roll): the Z-Y-X Euler convention of MAVLink's ATTITUDE."""
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def mat_to_euler(m: np.ndarray) -> tuple[float, float, float]:
    """Z-Y-X Euler angles (roll, pitch, yaw) of a rotation matrix."""
    roll = float(np.arctan2(m[2, 1], m[2, 2]))
    pitch = float(np.arcsin(np.clip(-m[2, 0], -1.0, 1.0)))
    yaw = float(np.arctan2(m[1, 0], m[0, 0]))
    return roll, pitch, yaw


def rotation_ned_frd_to_enu_flu(r_ned_frd: np.ndarray) -> np.ndarray:
    """Body-to-world rotation of an FRD body in NED, re-expressed for an FLU body in ENU."""
    return ENU_NED @ r_ned_frd @ FLU_FRD


def rotation_enu_flu_to_ned_frd(r_enu_flu: np.ndarray) -> np.ndarray:
    """Body-to-world rotation of an FLU body in ENU, re-expressed for an FRD body in NED."""
    return ENU_NED @ r_enu_flu @ FLU_FRD


def attitude_to_quat_enu(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Quaternion (w, x, y, z) of the FLU body in ENU from MAVLink ATTITUDE angles (FRD body in NED)."""
    return mat_to_quat(rotation_ned_frd_to_enu_flu(euler_to_mat(roll, pitch, yaw)))


def quat_enu_to_attitude(q: np.ndarray) -> tuple[float, float, float]:
    """MAVLink ATTITUDE angles (roll, pitch, yaw of the FRD body in NED) of an FLU-in-ENU quaternion."""
    return mat_to_euler(rotation_enu_flu_to_ned_frd(quat_to_mat(q)))


def small_rotation(axis_angle: np.ndarray) -> np.ndarray:
    """Rotation matrix of an axis-angle vector (Rodrigues), for orientation noise."""
    angle = float(np.linalg.norm(axis_angle))
    if angle < 1e-12:
        return np.eye(3)
    k = axis_angle / angle
    skew = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * skew + (1 - np.cos(angle)) * skew @ skew
