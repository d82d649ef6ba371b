"""The vehicle-state messages a MAVLink client expects beyond the local ones: geodetic position, home, health,
battery, quaternion attitude, version. Pure encoders of the endpoint's state; the endpoint decides when to send.

The local NED frame's origin (the pad's mean centre) sits at a configured geodetic point (deploy.sim.origin).
Local offsets become latitude and longitude through the WGS-84 radii of curvature at the origin, which is exact
to well under a millimetre over the few metres a landing covers.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from wavelander.deploy.autopilot_faces import VELOCITY_CONTROL_MASK, AutopilotFace, mavlink
from wavelander.deploy.frames import mat_to_quat, quat_enu_to_attitude, rotation_enu_flu_to_ned_frd

WGS84_A = 6378137.0
"""WGS-84 semi-major axis, metres."""
WGS84_E2 = 6.69437999014e-3
"""WGS-84 first eccentricity squared."""

SENSORS = (
    mavlink.MAV_SYS_STATUS_SENSOR_3D_GYRO
    | mavlink.MAV_SYS_STATUS_SENSOR_3D_ACCEL
    | mavlink.MAV_SYS_STATUS_SENSOR_3D_MAG
    | mavlink.MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE
    | mavlink.MAV_SYS_STATUS_SENSOR_GPS
    | mavlink.MAV_SYS_STATUS_SENSOR_ANGULAR_RATE_CONTROL
    | mavlink.MAV_SYS_STATUS_SENSOR_ATTITUDE_STABILIZATION
    | mavlink.MAV_SYS_STATUS_SENSOR_Z_ALTITUDE_CONTROL
    | mavlink.MAV_SYS_STATUS_SENSOR_XY_POSITION_CONTROL
    | mavlink.MAV_SYS_STATUS_SENSOR_MOTOR_OUTPUTS
    | mavlink.MAV_SYS_STATUS_AHRS
    | mavlink.MAV_SYS_STATUS_SENSOR_BATTERY
    | mavlink.MAV_SYS_STATUS_PREARM_CHECK
)
"""What SYS_STATUS reports present, enabled and healthy: the simulated vehicle has no failing sensor, so all of
them (MAVSDK's health: gyro, accel, mag from these bits, global and local position from GPS, armable from
PREARM_CHECK)."""
CAPABILITIES = (
    mavlink.MAV_PROTOCOL_CAPABILITY_MAVLINK2
    | mavlink.MAV_PROTOCOL_CAPABILITY_COMMAND_INT
    | mavlink.MAV_PROTOCOL_CAPABILITY_SET_POSITION_TARGET_LOCAL_NED
)
"""AUTOPILOT_VERSION capabilities: only what the endpoint implements (no missions, parameters, FTP, attitude
or global targets), so a client does not try them."""
BATTERY_CELL_MV = 4200
"""The battery is not modelled: a full 3S pack (3 x 4.2 V) that never drains."""
BATTERY_CELLS = 3


def ned_to_geodetic(origin: tuple[float, float, float], ned: np.ndarray) -> tuple[float, float, float]:
    """Latitude and longitude (degrees) and altitude AMSL (m) of a local NED offset from origin (lat, lon, alt)."""
    lat0, lon0, alt0 = origin
    phi = np.radians(lat0)
    w = 1.0 - WGS84_E2 * np.sin(phi) ** 2
    r_north = WGS84_A * (1.0 - WGS84_E2) / w**1.5
    r_east = WGS84_A / np.sqrt(w) * np.cos(phi)
    north, east, down = (float(c) for c in ned)
    return lat0 + np.degrees(north / r_north), lon0 + np.degrees(east / r_east), alt0 - down


def attitude_quaternion(mav: Any, boot_ms: int, r_ned_frd: np.ndarray, rates_frd: np.ndarray) -> Any:
    """ATTITUDE_QUATERNION: the FRD body in NED (w, x, y, z) and body rates."""
    q = mat_to_quat(r_ned_frd)
    return mav.attitude_quaternion_encode(boot_ms, *map(float, q), *map(float, rates_frd))


def global_position_int(
    mav: Any, boot_ms: int, origin: tuple[float, float, float], p_ned: np.ndarray, v_ned: np.ndarray, yaw: float
) -> Any:
    """GLOBAL_POSITION_INT: position from origin, altitude relative to home (the origin), velocity, heading."""
    lat, lon, alt = ned_to_geodetic(origin, p_ned)
    heading = round(np.degrees(yaw) % 360.0 * 100) % 36000
    vx, vy, vz = (round(float(c) * 100) for c in v_ned)
    return mav.global_position_int_encode(
        boot_ms, round(lat * 1e7), round(lon * 1e7), round(alt * 1000), round(-float(p_ned[2]) * 1000), vx, vy, vz,
        heading,
    )  # fmt: skip


def gps_raw_int(mav: Any, time_usec: int, origin: tuple[float, float, float], p_ned: np.ndarray, v_ned: np.ndarray):
    """GPS_RAW_INT: a 3D fix with 12 satellites at the true position (no GPS error is simulated)."""
    lat, lon, alt = ned_to_geodetic(origin, p_ned)
    speed = round(float(np.hypot(v_ned[0], v_ned[1])) * 100)
    course = round(np.degrees(np.arctan2(v_ned[1], v_ned[0])) % 360.0 * 100) % 36000
    return mav.gps_raw_int_encode(
        time_usec, mavlink.GPS_FIX_TYPE_3D_FIX, round(lat * 1e7), round(lon * 1e7), round(alt * 1000), 70, 100,
        speed, course, 12,
    )  # fmt: skip


def home_position(mav: Any, origin: tuple[float, float, float], time_usec: int) -> Any:
    """HOME_POSITION: the local origin (the pad's mean centre), level, no approach vector."""
    lat, lon, alt = origin
    return mav.home_position_encode(
        round(lat * 1e7), round(lon * 1e7), round(alt * 1000), 0.0, 0.0, 0.0, [1.0, 0.0, 0.0, 0.0], 0.0, 0.0, 0.0,
        time_usec,
    )  # fmt: skip


def sys_status(mav: Any) -> Any:
    """SYS_STATUS: every sensor present, enabled and healthy; the battery full; no link errors."""
    voltage = BATTERY_CELL_MV * BATTERY_CELLS
    return mav.sys_status_encode(SENSORS, SENSORS, SENSORS, 0, voltage, -1, 100, 0, 0, 0, 0, 0, 0)


def battery_status(mav: Any) -> Any:
    """BATTERY_STATUS: the same full pack, per cell; current and consumption unknown (-1)."""
    cells = [BATTERY_CELL_MV] * BATTERY_CELLS + [np.iinfo(np.uint16).max] * (10 - BATTERY_CELLS)
    return mav.battery_status_encode(
        0, mavlink.MAV_BATTERY_FUNCTION_ALL, mavlink.MAV_BATTERY_TYPE_LIPO, np.iinfo(np.int16).max, cells, -1, -1,
        -1, 100, 0, mavlink.MAV_BATTERY_CHARGE_STATE_OK,
    )  # fmt: skip


def autopilot_version(mav: Any, face: AutopilotFace) -> Any:
    """AUTOPILOT_VERSION: the imitated autopilot's version and the endpoint's own capabilities."""
    zeros = [0] * 8
    return mav.autopilot_version_encode(CAPABILITIES, face.flight_sw_version, 0, 0, 0, zeros, zeros, zeros, 0, 0, 1)


def vehicle_message(endpoint: Any, msg_id: int, now: float) -> Any:
    """One message of the given id describing the endpoint's vehicle now (None: nothing to say, e.g. no tag seen)."""
    mav, boot_ms, usec = endpoint.conn.mav, int(now * 1000), int(now * 1e6)
    p, v, rotation, rates = endpoint.state()
    landed = endpoint.plant.touchdown is not None
    if msg_id == mavlink.MAVLINK_MSG_ID_HEARTBEAT:
        base = mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | (mavlink.MAV_MODE_FLAG_SAFETY_ARMED if endpoint.armed else 0)
        state = mavlink.MAV_STATE_ACTIVE if endpoint.armed else mavlink.MAV_STATE_STANDBY
        return mav.heartbeat_encode(
            mavlink.MAV_TYPE_QUADROTOR, endpoint.face.autopilot, base, endpoint.custom_mode, state
        )
    if msg_id == mavlink.MAVLINK_MSG_ID_SYS_STATUS:
        return sys_status(mav)
    if msg_id == mavlink.MAVLINK_MSG_ID_EXTENDED_SYS_STATE:
        state = mavlink.MAV_LANDED_STATE_ON_GROUND if landed else mavlink.MAV_LANDED_STATE_IN_AIR
        return mav.extended_sys_state_encode(mavlink.MAV_VTOL_STATE_UNDEFINED, state)
    if msg_id == mavlink.MAVLINK_MSG_ID_BATTERY_STATUS:
        return battery_status(mav)
    if msg_id == mavlink.MAVLINK_MSG_ID_LOCAL_POSITION_NED:
        return mav.local_position_ned_encode(boot_ms, *map(float, p), *map(float, v))
    r_ned_frd = rotation_enu_flu_to_ned_frd(rotation)
    yaw = float(np.arctan2(r_ned_frd[1, 0], r_ned_frd[0, 0]))
    if msg_id == mavlink.MAVLINK_MSG_ID_GLOBAL_POSITION_INT:
        return global_position_int(mav, boot_ms, endpoint.origin, p, v, yaw)
    if msg_id == mavlink.MAVLINK_MSG_ID_GPS_RAW_INT:
        return gps_raw_int(mav, usec, endpoint.origin, p, v)
    if msg_id == mavlink.MAVLINK_MSG_ID_HOME_POSITION:
        return home_position(mav, endpoint.origin, usec)
    if msg_id == mavlink.MAVLINK_MSG_ID_ATTITUDE:
        roll, pitch, yaw = quat_enu_to_attitude(mat_to_quat(rotation))
        return mav.attitude_encode(boot_ms, roll, pitch, yaw, *map(float, rates))
    if msg_id == mavlink.MAVLINK_MSG_ID_ATTITUDE_QUATERNION:
        return attitude_quaternion(mav, boot_ms, r_ned_frd, rates)
    if msg_id == mavlink.MAVLINK_MSG_ID_AUTOPILOT_VERSION:
        return autopilot_version(mav, endpoint.face)
    if msg_id == mavlink.MAVLINK_MSG_ID_POSITION_TARGET_LOCAL_NED:
        if not endpoint.offboard():
            return None
        target = (
            endpoint.setpoint
            if endpoint.clock(now) - endpoint.setpoint_time <= endpoint.cfg.setpoint_timeout_s
            else 0 * p
        )
        return mav.position_target_local_ned_encode(
            boot_ms, mavlink.MAV_FRAME_LOCAL_NED, VELOCITY_CONTROL_MASK, 0, 0, 0, *map(float, target), 0, 0, 0, 0, 0
        )
    if msg_id == mavlink.MAVLINK_MSG_ID_LANDING_TARGET:
        dropout = endpoint.cfg.tag_dropout_after_s
        return endpoint.landing_target() if dropout is None or endpoint.clock(now) < dropout else None
    return None
