"""Quaternion and tilt maths shared by training and evaluation (paper, Eqs. roll, pitch and tilt).

Quaternions are (w, x, y, z), as in MuJoCo. The pad's orientation is yaw-free Z-Y-X Euler: R = Ry(pitch) Rx(roll),
for which the paper's roll and pitch formulas recover the wave model's roll and pitch exactly.
"""

from __future__ import annotations

from typing import Any

from wavelander.motion.multisine import _backend


def quat_from_roll_pitch(roll: Any, pitch: Any) -> Any:
    """Quaternion [..., 4] of R = Ry(pitch) Rx(roll) (yaw zero)."""
    xp = _backend(roll)
    cr, sr = xp.cos(roll / 2), xp.sin(roll / 2)
    cp, sp = xp.cos(pitch / 2), xp.sin(pitch / 2)
    return xp.stack([cr * cp, sr * cp, cr * sp, -sr * sp], -1)


def roll_pitch_from_quat(q: Any) -> tuple[Any, Any]:
    """Roll phi and pitch theta of quaternions [..., 4] by the paper's formulas."""
    xp = _backend(q)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    roll = xp.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    sin_pitch = 2 * (w * y - z * x)
    pitch = xp.arcsin(xp.clip(sin_pitch, -1.0, 1.0))
    return roll, pitch


def tilt_from_quat(q: Any) -> Any:
    """Tilt magnitude sqrt(phi^2 + theta^2) of quaternions [..., 4] (paper, Eq. tilt)."""
    roll, pitch = roll_pitch_from_quat(q)
    return (roll * roll + pitch * pitch) ** 0.5


def normal_from_roll_pitch(roll: Any, pitch: Any) -> Any:
    """Unit normal [..., 3] (third column of R = Ry(pitch) Rx(roll)) of a pad with that roll and pitch."""
    xp = _backend(roll)
    return xp.stack([xp.sin(pitch) * xp.cos(roll), -xp.sin(roll), xp.cos(pitch) * xp.cos(roll)], -1)


def tilt_rate(tilt: Any, previous_tilt: Any, dt: float) -> Any:
    """Tilt rate as the policy sees it: the backward difference over one control period, unfiltered."""
    return (tilt - previous_tilt) / dt
