"""The rules of PX4 and ArduCopter that a companion computer meets, as `wavelander sim-mavlink` imitates them.

Each face answers what its autopilot decides from a MAVLink message alone: which custom_mode a mode command
means, whether it may enter the offboard mode, what a SET_POSITION_TARGET_LOCAL_NED asks for and what the
autopilot does with one it cannot use, whether a disarm is allowed, and when a landed vehicle disarms itself.
Sources (read for these rules):
- PX4 `src/modules/mavlink/mavlink_receiver.cpp` (handle_message_set_position_target_local_ned: LOCAL_NED and
  BODY_NED only, ignored fields become NaN, "invalid" / "coordinate frame unsupported" STATUSTEXT and the
  message dropped), Commander (disarm refused unless landed or param2 = 21196, TEMPORARILY_REJECTED;
  COM_DISARM_LAND 2 s), the Offboard mode docs (a setpoint stream above 2 Hz before and during OFFBOARD,
  COM_OF_LOSS_T 1 s, then the offboard-loss failsafe).
- ArduCopter `GCS_Mavlink.cpp` (setpoints only in GUIDED, frames LOCAL_NED, LOCAL_OFFSET_NED, BODY_NED,
  BODY_OFFSET_NED, body frames rotated by yaw, an unusable mask stops the vehicle: mode_guided.init),
  GCS_Common (disarm in flight only with 21196, else MAV_RESULT_FAILED), LAND mode disarming at touchdown,
  DISARM_DELAY 10 s, and the "Copter Commands in Guided Mode" docs (velocity mask 0x0DC7).
Neither face flies position, acceleration-only or attitude targets: the endpoint's plant takes a velocity
setpoint, so those are refused with a STATUSTEXT that names sim-mavlink, not the autopilot.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from wavelander.errors import WavelanderError

try:
    from pymavlink import mavutil
    from pymavlink.dialects.v20 import ardupilotmega as mavlink
except ImportError:
    raise WavelanderError(
        "pymavlink is not installed", fix="pip install 'wavelander[deploy]' (or pip install pymavlink)"
    ) from None

FORCE_ARM_DISARM = 21196
"""param2 of MAV_CMD_COMPONENT_ARM_DISARM that forces arming or disarming past the checks (PX4 and ArduPilot)."""

POSITION_IGNORE = (
    mavlink.POSITION_TARGET_TYPEMASK_X_IGNORE
    | mavlink.POSITION_TARGET_TYPEMASK_Y_IGNORE
    | mavlink.POSITION_TARGET_TYPEMASK_Z_IGNORE
)
VELOCITY_IGNORE = (
    mavlink.POSITION_TARGET_TYPEMASK_VX_IGNORE
    | mavlink.POSITION_TARGET_TYPEMASK_VY_IGNORE
    | mavlink.POSITION_TARGET_TYPEMASK_VZ_IGNORE
)
ACCELERATION_IGNORE = (
    mavlink.POSITION_TARGET_TYPEMASK_AX_IGNORE
    | mavlink.POSITION_TARGET_TYPEMASK_AY_IGNORE
    | mavlink.POSITION_TARGET_TYPEMASK_AZ_IGNORE
)
YAW_IGNORE = mavlink.POSITION_TARGET_TYPEMASK_YAW_IGNORE
YAW_RATE_IGNORE = mavlink.POSITION_TARGET_TYPEMASK_YAW_RATE_IGNORE
VELOCITY_CONTROL_MASK = POSITION_IGNORE | ACCELERATION_IGNORE | YAW_IGNORE | YAW_RATE_IGNORE
"""Velocity only (0x0DC7 = 3527): ArduCopter's documented "use velocity" mask, and PX4's velocity setpoint."""

PX4_OFFBOARD_STREAM_S = 0.5
"""PX4 enters and keeps OFFBOARD only while setpoints arrive above 2 Hz: the newest must be younger than this."""
PX4_OFFBOARD_LOSS_S = 1.0
"""COM_OF_LOSS_T default: without a setpoint for this long in OFFBOARD, PX4 runs its offboard-loss failsafe."""
PX4_DISARM_LAND_S = 2.0
"""COM_DISARM_LAND default: PX4 disarms this long after it detects the landing."""
ARDUCOPTER_DISARM_DELAY_S = 10.0
"""DISARM_DELAY default: ArduCopter disarms a landed vehicle this long after touchdown (LAND mode: at once)."""


def px4_mode(main: int, sub: int = 0) -> int:
    """PX4's custom_mode: the main mode in bits 16-23, the sub mode in bits 24-31."""
    return main << 16 | sub << 24


@dataclass(frozen=True)
class SetpointVerdict:
    """What an autopilot makes of one SET_POSITION_TARGET_LOCAL_NED."""

    velocity_ned: np.ndarray | None
    """The NED velocity it will fly (m/s), or None when it cannot use the message."""
    problem: str = ""
    """Why not, as the autopilot (or, for what the endpoint does not fly, sim-mavlink) reports it."""
    stops_vehicle: bool = False
    """ArduCopter answers an unusable GUIDED target by stopping (hold); PX4 drops the message."""


def _frame_velocity(msg: Any, rotation: np.ndarray) -> np.ndarray:
    return rotation @ np.array([msg.vx, msg.vy, msg.vz], dtype=np.float64)


def yaw_rotation(yaw: float) -> np.ndarray:
    """Rotation by yaw about NED z: ArduCopter's rotate_body_frame_to_NE (vertical left as sent)."""
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class AutopilotFace:
    """One autopilot's answers (PX4 or ArduCopter); the endpoint owns the state they are asked about."""

    name: str
    autopilot: int
    offboard_mode: int
    land_mode: int
    hold_mode: int
    initial_mode: int
    disarm_refused_result: int
    land_speed_mps: float
    """Descent speed of the land mode (MAV_CMD_NAV_LAND)."""
    flight_sw_version: int
    streams_home: bool

    def mode_from_command(self, param2: float, param3: float) -> int:
        """custom_mode requested by MAV_CMD_DO_SET_MODE's custom mode and sub mode (params 2 and 3)."""
        raise NotImplementedError

    def mode_name(self, custom_mode: int) -> str:
        """The mode's name as this autopilot spells it."""
        raise NotImplementedError

    def setpoint(self, msg: Any, r_ned_frd: np.ndarray, yaw: float) -> SetpointVerdict:
        """This autopilot's verdict on a SET_POSITION_TARGET_LOCAL_NED (see AutopilotFace)."""
        raise NotImplementedError

    def auto_disarm_s(self, custom_mode: int) -> float:
        """How long after touchdown the autopilot disarms by itself."""
        raise NotImplementedError


def _unflown(mask: int) -> str:
    """The endpoint's own refusal for targets its velocity-driven plant cannot fly (not an autopilot rule)."""
    if not mask & POSITION_IGNORE:
        what = "position"
    elif mask & VELOCITY_IGNORE != VELOCITY_IGNORE:
        what = "partial velocity"
    else:
        what = "acceleration-only"
    return f"sim-mavlink flies velocity targets only: {what} setpoints are not implemented"


class Px4Face(AutopilotFace):
    """PX4 v1.15 multicopter: OFFBOARD mode, NED frames LOCAL_NED and BODY_NED."""

    name = "px4"
    autopilot = mavlink.MAV_AUTOPILOT_PX4
    offboard_mode = px4_mode(mavutil.PX4_CUSTOM_MAIN_MODE_OFFBOARD)
    land_mode = px4_mode(mavutil.PX4_CUSTOM_MAIN_MODE_AUTO, mavutil.PX4_CUSTOM_SUB_MODE_AUTO_LAND)
    hold_mode = px4_mode(mavutil.PX4_CUSTOM_MAIN_MODE_AUTO, mavutil.PX4_CUSTOM_SUB_MODE_AUTO_LOITER)
    initial_mode = px4_mode(mavutil.PX4_CUSTOM_MAIN_MODE_POSCTL)
    disarm_refused_result = mavlink.MAV_RESULT_TEMPORARILY_REJECTED
    land_speed_mps = 0.7  # MPC_LAND_SPEED default
    flight_sw_version = 1 << 24 | 15 << 16 | 0 << 8 | mavlink.FIRMWARE_VERSION_TYPE_OFFICIAL
    streams_home = True

    def mode_from_command(self, param2: float, param3: float) -> int:
        """PX4's or ArduCopter's custom_mode for a DO_SET_MODE request (see AutopilotFace)."""
        return px4_mode(int(param2), int(param3))

    def mode_name(self, custom_mode: int) -> str:
        """The mode's name as this autopilot spells it."""
        main, sub = (custom_mode >> 16) & 0xFF, (custom_mode >> 24) & 0xFF
        return {
            self.offboard_mode: "OFFBOARD",
            self.land_mode: "LAND",
            self.hold_mode: "HOLD",
            self.initial_mode: "POSCTL",
        }.get(custom_mode, f"main {main} sub {sub}")

    def setpoint(self, msg: Any, r_ned_frd: np.ndarray, yaw: float) -> SetpointVerdict:
        """This autopilot's verdict on a SET_POSITION_TARGET_LOCAL_NED (see AutopilotFace)."""
        mask = msg.type_mask
        if msg.coordinate_frame == mavlink.MAV_FRAME_LOCAL_NED:
            rotation = np.eye(3)
        elif msg.coordinate_frame == mavlink.MAV_FRAME_BODY_NED:
            rotation = r_ned_frd  # PX4 rotates BODY_NED velocity by the full attitude
        else:
            return SetpointVerdict(
                None, f"SET_POSITION_TARGET_LOCAL_NED coordinate frame {msg.coordinate_frame} unsupported"
            )
        if mask & (POSITION_IGNORE | VELOCITY_IGNORE | ACCELERATION_IGNORE) == (
            POSITION_IGNORE | VELOCITY_IGNORE | ACCELERATION_IGNORE
        ):
            return SetpointVerdict(None, "SET_POSITION_TARGET_LOCAL_NED invalid")
        if mask & ACCELERATION_IGNORE != ACCELERATION_IGNORE and mask & mavlink.POSITION_TARGET_TYPEMASK_FORCE_SET:
            return SetpointVerdict(None, "SET_POSITION_TARGET_LOCAL_NED force not supported")
        if mask & POSITION_IGNORE != POSITION_IGNORE or mask & VELOCITY_IGNORE:
            return SetpointVerdict(None, _unflown(mask))
        return SetpointVerdict(_frame_velocity(msg, rotation))

    def auto_disarm_s(self, custom_mode: int) -> float:
        """This autopilot's auto-disarm delay after touchdown (see AutopilotFace)."""
        return PX4_DISARM_LAND_S


class ArduCopterFace(AutopilotFace):
    """ArduCopter 4.5: GUIDED mode, frames LOCAL_NED, LOCAL_OFFSET_NED, BODY_NED and BODY_OFFSET_NED."""

    name = "ardupilot"
    autopilot = mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA
    offboard_mode = mavlink.COPTER_MODE_GUIDED
    land_mode = mavlink.COPTER_MODE_LAND
    hold_mode = mavlink.COPTER_MODE_LOITER
    initial_mode = mavlink.COPTER_MODE_LOITER
    disarm_refused_result = mavlink.MAV_RESULT_FAILED
    land_speed_mps = 0.5  # LAND_SPEED default, 50 cm/s
    flight_sw_version = 4 << 24 | 5 << 16 | 0 << 8 | mavlink.FIRMWARE_VERSION_TYPE_OFFICIAL
    streams_home = False
    frames = (
        mavlink.MAV_FRAME_LOCAL_NED,
        mavlink.MAV_FRAME_LOCAL_OFFSET_NED,
        mavlink.MAV_FRAME_BODY_NED,
        mavlink.MAV_FRAME_BODY_OFFSET_NED,
    )

    def mode_from_command(self, param2: float, param3: float) -> int:
        """PX4's or ArduCopter's custom_mode for a DO_SET_MODE request (see AutopilotFace)."""
        return int(param2)

    def mode_name(self, custom_mode: int) -> str:
        """The mode's name as this autopilot spells it."""
        modes = mavlink.enums["COPTER_MODE"]
        return modes[custom_mode].name.removeprefix("COPTER_MODE_") if custom_mode in modes else f"mode {custom_mode}"

    def setpoint(self, msg: Any, r_ned_frd: np.ndarray, yaw: float) -> SetpointVerdict:
        """This autopilot's verdict on a SET_POSITION_TARGET_LOCAL_NED (see AutopilotFace)."""
        mask = msg.type_mask
        if msg.coordinate_frame not in self.frames:
            return SetpointVerdict(None, f"coordinate frame {msg.coordinate_frame} not accepted", stops_vehicle=True)
        force = mask & mavlink.POSITION_TARGET_TYPEMASK_FORCE_SET
        if force and not mask & ACCELERATION_IGNORE:
            return SetpointVerdict(None, "force setpoints not accepted")  # ArduCopter drops it, no stop
        # ArduCopter treats a group as ignored when any of its bits is set
        position, velocity = not mask & POSITION_IGNORE, not mask & VELOCITY_IGNORE
        acceleration = not mask & ACCELERATION_IGNORE
        if not (position or velocity or acceleration):
            return SetpointVerdict(None, "no position, velocity or acceleration", stops_vehicle=True)
        if position or not velocity:
            return SetpointVerdict(None, _unflown(mask))
        body = msg.coordinate_frame in (mavlink.MAV_FRAME_BODY_NED, mavlink.MAV_FRAME_BODY_OFFSET_NED)
        return SetpointVerdict(_frame_velocity(msg, yaw_rotation(yaw) if body else np.eye(3)))

    def auto_disarm_s(self, custom_mode: int) -> float:
        """This autopilot's auto-disarm delay after touchdown (see AutopilotFace)."""
        return 0.0 if custom_mode == self.land_mode else ARDUCOPTER_DISARM_DELAY_S


def face(name: str) -> AutopilotFace:
    """The face of deploy.sim.autopilot ('px4' or 'ardupilot')."""
    return Px4Face() if name == "px4" else ArduCopterFace()
