"""The node's view of the vehicle: the latest of every MAVLink message it reads, with receive times."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from wavelander.deploy.frames import FLU_FRD, attitude_to_quat_enu, ned_to_enu, quat_to_mat
from wavelander.deploy.mavlink import (
    MAV_FRAME_BODY_FRD,
    MAV_LANDED_STATE_IN_AIR,
    MAV_LANDED_STATE_ON_GROUND,
    MAV_MODE_FLAG_SAFETY_ARMED,
)

FINITE_FIELDS = {
    "LOCAL_POSITION_NED": ("x", "y", "z", "vx", "vy", "vz"),
    "ATTITUDE": ("roll", "pitch", "yaw"),
    "LANDING_TARGET": ("x", "y", "z", "q"),
}
"""Fields of each state message the node uses, all of which must be finite for it to be taken in."""
QUATERNION_NORM_MIN = 0.5
"""A LANDING_TARGET q shorter than this is no orientation (a unit quaternion's norm is 1; [0, 0, 0, 0] is what a
publisher without one may send) and is dropped as a non-finite message is."""


@dataclass
class Telemetry:
    """The latest of everything the autopilot and the tag publisher sent, with local receive times."""

    last_message: float | None = None
    heartbeat_time: float | None = None
    target: tuple[int, int] = (1, 1)
    autopilot: int | None = None
    armed: bool = False
    custom_mode: int = -1
    position_time: float | None = None
    position: np.ndarray = field(default_factory=lambda: np.zeros(3))
    velocity: np.ndarray = field(default_factory=lambda: np.zeros(3))
    attitude_time: float | None = None
    rotation: np.ndarray = field(default_factory=lambda: np.eye(3))
    tag_time: float | None = None
    tag_stamp: float = -1.0
    tag_position: np.ndarray = field(default_factory=lambda: np.zeros(3))
    tag_rotation: np.ndarray = field(default_factory=lambda: np.eye(3))
    landed: bool = False
    """The autopilot reports the vehicle on the ground after having reported it in the air (a node started on the
    ground never takes that for a touchdown)."""
    airborne: bool = False
    acks: dict[int, int] = field(default_factory=dict)
    nonfinite: int = 0
    """Position, attitude and tag messages dropped for a NaN or infinite field, or a tag quaternion that is no
    rotation: one would poison the tag filter and the lateral integral for the rest of the flight."""

    def absorb(self, msg: Any, now: float) -> None:
        """Fold one received MAVLink message in (ENU/FLU from here on)."""
        kind = msg.get_type()
        if kind == "BAD_DATA":
            return
        self.last_message = now
        if kind == "HEARTBEAT":
            if msg.autopilot == 8 or msg.type == 6:  # MAV_AUTOPILOT_INVALID / MAV_TYPE_GCS: not a flight controller
                return
            self.heartbeat_time = now
            self.target = (msg.get_srcSystem(), msg.get_srcComponent())
            self.autopilot = msg.autopilot
            self.armed = bool(msg.base_mode & MAV_MODE_FLAG_SAFETY_ARMED)
            self.custom_mode = msg.custom_mode
        elif kind in FINITE_FIELDS and not np.isfinite(np.hstack([getattr(msg, f) for f in FINITE_FIELDS[kind]])).all():
            self.nonfinite += 1
        elif kind == "LANDING_TARGET" and np.linalg.norm(np.asarray(msg.q, dtype=float)) < QUATERNION_NORM_MIN:
            self.nonfinite += 1  # no rotation: normalising it gives NaN
        elif kind == "LOCAL_POSITION_NED":
            self.position_time = now
            self.position = ned_to_enu(np.array([msg.x, msg.y, msg.z]))
            self.velocity = ned_to_enu(np.array([msg.vx, msg.vy, msg.vz]))
        elif kind == "ATTITUDE":
            self.attitude_time = now
            self.rotation = quat_to_mat(attitude_to_quat_enu(msg.roll, msg.pitch, msg.yaw))
        elif kind == "LANDING_TARGET" and msg.frame == MAV_FRAME_BODY_FRD and msg.position_valid:
            self.tag_time = now
            self.tag_stamp = msg.time_usec * 1e-6
            self.tag_position = FLU_FRD @ np.array([msg.x, msg.y, msg.z])
            self.tag_rotation = FLU_FRD @ quat_to_mat(np.array(msg.q, dtype=float))
        elif kind == "EXTENDED_SYS_STATE":
            self.airborne |= msg.landed_state == MAV_LANDED_STATE_IN_AIR
            self.landed = self.airborne and msg.landed_state == MAV_LANDED_STATE_ON_GROUND
        elif kind == "COMMAND_ACK":
            self.acks[msg.command] = msg.result
