"""MAVLink constants, the LANDING_TARGET encoding the node reads, and opening a MAVLink 2 connection."""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from wavelander.deploy.frames import FLU_FRD, mat_to_quat
from wavelander.errors import WavelanderError

VELOCITY_ONLY_MASK = 0b0000_1101_1100_0111
"""SET_POSITION_TARGET type_mask ignoring position, acceleration, yaw and yaw rate: velocity only (3527)."""

MAV_FRAME_LOCAL_NED = 1

MAV_FRAME_BODY_FRD = 12

MAV_AUTOPILOT_ARDUPILOTMEGA = 3

MAV_AUTOPILOT_PX4 = 12

MAV_MODE_FLAG_CUSTOM_MODE_ENABLED = 1

MAV_MODE_FLAG_SAFETY_ARMED = 128

MAV_CMD_DO_SET_MODE = 176

MAV_CMD_COMPONENT_ARM_DISARM = 400

MAV_RESULT_ACCEPTED = 0

MAV_LANDED_STATE_ON_GROUND = 1

MAV_LANDED_STATE_IN_AIR = 2

ARDUCOPTER_GUIDED = 4
"""ArduCopter's GUIDED custom mode."""

PX4_MAIN_OFFBOARD = 6
"""PX4's OFFBOARD main mode; PX4's custom_mode carries the main mode in bits 16-23."""

COMPANION_COMPONENT = 191
"""MAV_COMP_ID_ONBOARD_COMPUTER: the node speaks as the companion computer of the vehicle's system."""


def encode_landing_target(mav: Any, t_usec: int, r_body_pad: np.ndarray, p_body_pad: np.ndarray) -> Any:
    """The tag estimate as the node reads it: LANDING_TARGET in BODY_FRD with the pad reference point (x, y, z)
    and the pad's orientation q relative to the body (what a camera process running TagDetector publishes)."""
    x, y, z = (float(c) for c in FLU_FRD @ np.asarray(p_body_pad))
    q = [float(c) for c in mat_to_quat(FLU_FRD @ np.asarray(r_body_pad))]
    distance = float(np.linalg.norm(p_body_pad))
    return mav.landing_target_encode(t_usec, 0, MAV_FRAME_BODY_FRD, 0.0, 0.0, distance, 0.0, 0.0, x, y, z, q, 2, 1)


def open_connection(connect: str, system: int, component: int, baud: int = 115200) -> Any:
    """A MAVLink 2 pymavlink connection (LANDING_TARGET's x, y, z and q are MAVLink 2 extension fields)."""
    try:
        from pymavlink import mavutil
    except ImportError:
        raise WavelanderError(
            "pymavlink is not installed", fix="pip install 'wavelander[deploy]' (or pip install pymavlink)"
        ) from None
    os.environ["MAVLINK20"] = "1"
    try:
        return mavutil.mavlink_connection(
            connect, baud=baud, source_system=system, source_component=component, dialect="ardupilotmega"
        )
    except (OSError, ValueError) as error:
        raise WavelanderError(
            f"cannot open MAVLink connection '{connect}' ({error})",
            fix="use e.g. udpin:127.0.0.1:14540, udpout:HOST:PORT, tcp:HOST:PORT or a serial device",
        ) from None
