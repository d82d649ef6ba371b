"""Touchdown, defined once for evaluation and deployment: the pad's frame, the landing gear's motion and the
metrics of the first gear-pad contact.

Success is theta_td <= eval.success_threshold (0.10 rad, the paper's Sec. IV): the angle between the body z axis
and the pad normal at first contact. Training, `wavelander waves` (the calm fraction) and every stage read that
one config field.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

from wavelander.landing.attitude import quat_from_roll_pitch, tilt_from_quat
from wavelander.sim.kernels import floats, gear_motion
from wavelander.sim.rotation import quat_to_mat
from wavelander.sim.vehicle import Vehicle


@dataclass(frozen=True)
class PadFrame:
    """The pads of B episodes at one instant."""

    position: np.ndarray
    """[B, 3] world position of the pad centre (its heave on z)."""
    quat: np.ndarray
    """[B, 4] orientation (w, x, y, z) from roll and pitch."""
    rotation: np.ndarray
    """[B, 3, 3] pad-to-world rotation."""
    heave_rate: np.ndarray
    """[B] vertical velocity of the pad in m/s."""
    horizontal_velocity: np.ndarray
    """[B, 2] world velocity of the pad in the horizontal plane (its deck drift), m/s."""
    pose: np.ndarray
    """[B, 3] heave, roll, pitch, from which the frame was made."""
    rate: np.ndarray
    """[B, 3] their rates."""

    @property
    def velocity(self) -> np.ndarray:
        """[B, 3] world velocity of the pad centre (its deck drift, its heave rate), m/s."""
        return np.concatenate([self.horizontal_velocity, self.rate[:, :1]], axis=1)

    @property
    def angular_velocity(self) -> np.ndarray:
        """[B, 3] world angular velocity of the pad, rad/s: with R = Ry(pitch) Rx(roll), it is
        pitch_rate e_y + roll_rate Ry(pitch) e_x. Derived when read (at touchdown), not every physics step."""
        pitch, roll_rate, pitch_rate = self.pose[:, 2], self.rate[:, 1], self.rate[:, 2]
        return np.stack([roll_rate * np.cos(pitch), pitch_rate, -roll_rate * np.sin(pitch)], axis=1)

    def point_velocity(self, point: np.ndarray) -> np.ndarray:
        """World velocity [B, 3] of the pad's material point at world positions point [B, 3]."""
        return self.velocity + np.cross(self.angular_velocity, point - self.position)


def pad_frame(pose: np.ndarray, rate: np.ndarray, pad_xy: np.ndarray, pad_vxy: np.ndarray | None = None) -> PadFrame:
    """The pad frame from a platform pose and rate [B, 3] (heave, roll, pitch) and its horizontal position and
    velocity [B, 2] (a still deck where no velocity is given)."""
    quat = quat_from_roll_pitch(pose[:, 1], pose[:, 2])
    position = np.concatenate([pad_xy, pose[:, :1]], axis=1)
    return PadFrame(
        position=position,
        quat=quat,
        rotation=quat_to_mat(quat),
        heave_rate=rate[:, 0],
        horizontal_velocity=np.zeros_like(pad_xy) if pad_vxy is None else pad_vxy,
        pose=pose,
        rate=rate,
    )


def gear_kinematics(
    position: np.ndarray, rotation: np.ndarray, velocity: np.ndarray, omega: np.ndarray, vehicle: Vehicle
) -> tuple[np.ndarray, np.ndarray]:
    """World position and velocity [B, 3] of the lowest landing-gear point."""
    gear, gear_velocity = np.empty(position.shape), np.empty(position.shape)
    gear_motion(
        floats(position), floats(rotation), floats(velocity), floats(omega), floats(vehicle.gear_point), gear,
        gear_velocity,
    )  # fmt: skip
    return gear, gear_velocity


def touchdown_metrics(
    rows: Iterable[int],
    body: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    pad: PadFrame,
    touching: np.ndarray,
    vehicle: Vehicle,
    threshold: float,
) -> list[dict[str, Any]]:
    """Touchdown metrics of the episodes `rows` of a batch at first contact.

    body: position, rotation, velocity, omega [B, ...] as BatchScene.state gives them; touching [B, S]: which
    collision spheres touch the pad. Each row: success, theta_td (rad), pad_tilt_td (rad), impact_speed (m/s,
    positive when closing), the gear point's velocity relative to the pad's point under it (touchdown_normal_speed
    along the pad normal, positive when closing, and touchdown_tangential_speed in the pad plane, m/s),
    lateral_offset (m, gear point to pad centre), h_td (m) and contact ('gear' or 'hull').
    """
    position, rotation, velocity, omega = body
    gear, gear_velocity = gear_kinematics(position, rotation, velocity, omega, vehicle)
    relative = gear_velocity - pad.point_velocity(gear)
    normal = pad.rotation[:, :, 2]
    closing_normal = -(relative * normal).sum(-1)
    sliding = np.linalg.norm(relative + closing_normal[:, None] * normal, axis=-1)
    mismatch = np.arccos(np.clip((rotation[:, :, 2] * pad.rotation[:, :, 2]).sum(-1), -1.0, 1.0))
    tilt = tilt_from_quat(pad.quat)
    closing = -(gear_velocity[:, 2] - pad.heave_rate)
    height = gear[:, 2] - pad.position[:, 2]
    return [
        {
            "success": bool(mismatch[i] <= threshold),
            "theta_td": float(mismatch[i]),
            "pad_tilt_td": float(tilt[i]),
            "impact_speed": float(closing[i]),
            "touchdown_normal_speed": float(closing_normal[i]),
            "touchdown_tangential_speed": float(sliding[i]),
            "lateral_offset": float(np.hypot(*(gear[i, :2] - pad.position[i, :2]))),
            "h_td": float(height[i]),
            "contact": "gear" if touching[i, vehicle.is_gear].any() else "hull",
        }
        for i in rows
    ]
