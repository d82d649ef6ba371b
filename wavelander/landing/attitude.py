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


def gear_clearance(half_span: Any, roll: Any, pitch: Any) -> Any:
    """Height of the gear's centre above the pad's centre at which a level vehicle's first foot meets the pad.

    The feet are at the corners (+-half_span, +-half_span) of a square aligned with the pad's axes, as the
    simulator's landing gear is; the plane's height under a foot at (x, y) is -(n_x x + n_y y) / n_z, and the
    highest of the four is half_span (|n_x| + |n_y|) / n_z. The feet's sphere radius adds rho (1/n_z - 1), under
    0.1 mm at the tilts that decide success, and is left out. A half-span of 0 is the paper's point gear (h <= 0).
    """
    xp = _backend(roll)
    normal = normal_from_roll_pitch(roll, pitch)
    return half_span * (xp.abs(normal[..., 0]) + xp.abs(normal[..., 1])) / normal[..., 2]


def tilt_rate(tilt: Any, previous_tilt: Any, dt: float) -> Any:
    """Tilt rate as the policy sees it: the backward difference over one control period, unfiltered."""
    return (tilt - previous_tilt) / dt
