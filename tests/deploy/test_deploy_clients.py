"""Real MAVLink clients against `sim-mavlink`: MAVSDK flies the PX4 face with its Offboard plugin, pymavlink's
mavutil flies the ArduPilot face as a ground station, and the faces' rules hold message by message.

The endpoint is MAVLink-in-the-loop against wavelander's own MuJoCo vehicle, not ArduPilot or PX4 SITL. Every
socket is on 127.0.0.1 on a free port; each client test runs in real time, well under a minute.
"""

from __future__ import annotations

import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

pytest.importorskip("pymavlink")

from wavelander.config import compose
from wavelander.config.deploy import DeployConfig
from wavelander.config.fields import validate
from wavelander.deploy.autopilot_faces import (
    FORCE_ARM_DISARM,
    VELOCITY_CONTROL_MASK,
    VELOCITY_IGNORE,
    YAW_IGNORE,
    YAW_RATE_IGNORE,
    face,
    mavlink,
)
from wavelander.deploy.frames import euler_to_mat
from wavelander.deploy.mavlink import VELOCITY_ONLY_MASK, open_connection
from wavelander.deploy.sim_session import build_endpoint
from wavelander.deploy.telemetry_messages import ned_to_geodetic
from wavelander.errors import ConfigError

pytestmark = pytest.mark.realtime  # a MAVLink endpoint in wall-clock time: the machine to itself (conftest)

M = mavlink
MAVSDK_VELOCITY_NED = 0x09C7
"""What MAVSDK's Offboard.set_velocity_ned sends: velocity and yaw."""
MAVSDK_VELOCITY_BODY = 0x05C7
"""What MAVSDK's Offboard.set_velocity_body sends (in BODY_NED): velocity and yaw rate."""


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def serve(tmp_path: Path, autopilot: str, **sim):
    """The endpoint posing as `autopilot` on a free loopback port, served in a thread: (port, endpoint, thread,
    holder of its report)."""
    config = compose(["wave.tilt_bound_deg=2", "wave.heave_bound_m=0.02", f"output_dir={tmp_path}"])
    config.deploy = DeployConfig()
    port = free_port()
    config.deploy.sim.connect = f"udpout:127.0.0.1:{port}"
    config.deploy.sim.autopilot = autopilot
    config.deploy.sim.duration_s = 30.0
    for key, value in sim.items():
        setattr(config.deploy.sim, key, value)
    endpoint = build_endpoint(config)
    holder: dict = {}
    thread = threading.Thread(target=lambda: holder.update(report=endpoint.serve()), daemon=True)
    return port, endpoint, thread, holder


def listen(conn, seconds: float) -> None:
    """Read whatever arrives for `seconds`, as a ground station does: a client that stops reading loses messages
    once its socket's ~256 datagrams (about 1 s of the endpoint's streams) are full."""
    deadline = time.monotonic() + seconds
    while (left := deadline - time.monotonic()) > 0:
        conn.recv_match(blocking=True, timeout=left)


def until(condition, timeout: float, period: float = 0.05) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(period)
    return False


def mavsdk_client(port: int) -> None:
    """MAVSDK's own client flying the endpoint on `port`, as its examples fly a vehicle (run as this file's child
    process by fly_mavsdk); it prints "imported" once MAVSDK is loaded, "listening", then "landed"."""
    import mavsdk
    from mavsdk.plugins.action import Action, ActionError
    from mavsdk.plugins.offboard import Offboard, VelocityNedYaw
    from mavsdk.plugins.telemetry import FlightMode, LandedState, Telemetry

    print("imported", flush=True)
    drone = mavsdk.Mavsdk(mavsdk.Configuration.create_with_component_type(mavsdk.ComponentType.GROUND_STATION))
    assert drone.add_any_connection(f"udpin://127.0.0.1:{port}") == mavsdk.ConnectionResult.SUCCESS
    print("listening", flush=True)
    system = drone.first_autopilot(10.0)
    assert system is not None
    telemetry, action, offboard = Telemetry(system), Action(system), Offboard(system)
    # the standard examples' pre-flight wait
    assert until(lambda: telemetry.health().is_global_position_ok and telemetry.health().is_home_position_ok, 10.0)
    home = telemetry.home()
    assert home.latitude_deg == pytest.approx(47.397742) and home.absolute_altitude_m == pytest.approx(488.0)
    assert until(lambda: telemetry.position().relative_altitude_m > 0.5, 3.0)
    action.arm()
    with pytest.raises(ActionError):
        action.disarm()  # in the air, without the force code
    assert until(telemetry.armed, 2.0)
    offboard.set_velocity_ned(VelocityNedYaw(0.0, 0.0, 0.0, 0.0))
    offboard.start()
    assert until(lambda: telemetry.flight_mode() == FlightMode.OFFBOARD, 3.0)
    deadline = time.monotonic() + 20.0
    while telemetry.landed_state() != LandedState.ON_GROUND and time.monotonic() < deadline:
        north_east = telemetry.position_velocity_ned().position  # the pad is at the local origin
        offboard.set_velocity_ned(VelocityNedYaw(-north_east.north_m, -north_east.east_m, 0.3, 0.0))
        time.sleep(0.05)
    assert telemetry.landed_state() == LandedState.ON_GROUND
    time.sleep(0.3)
    at_rest = telemetry.velocity_ned()
    assert (at_rest.north_m_s, at_rest.east_m_s, at_rest.down_m_s) == (0.0, 0.0, 0.0), at_rest
    action.disarm()
    assert until(lambda: not telemetry.armed(), 3.0)
    drone.destroy()
    print("landed", flush=True)


def fly_mavsdk(folder: Path) -> tuple[subprocess.CompletedProcess, threading.Thread, dict]:
    """The endpoint posing as PX4 in a thread of this process, MAVSDK's client in a child: (the child's result,
    the endpoint's thread, the holder of its report). A child that aborts while it loads MAVSDK's native library,
    before its first line, is run once more: this happened once in a full suite under load, inside the C++
    library's load, and only a crash there is retried."""
    for attempt in range(2):
        port, _, thread, holder = serve(folder / str(attempt), "px4")
        command = [sys.executable, __file__, str(port)]
        child = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        assert child.stdout is not None
        first = child.stdout.readline().strip()
        if first == "imported" and child.stdout.readline().strip() == "listening":
            thread.start()
        out, err = child.communicate(timeout=120)
        result = subprocess.CompletedProcess(command, child.returncode, first + "\n" + out, err)
        if first or child.returncode != -signal.SIGABRT or attempt:
            return result, thread, holder
    raise AssertionError("unreachable")


def test_mavsdk_lands_the_px4_face_with_offboard_action_and_telemetry_only(tmp_path):
    pytest.importorskip("mavsdk")
    result, thread, holder = fly_mavsdk(tmp_path)
    assert result.returncode == 0 and result.stdout.split() == ["imported", "landed"], result.stderr[-3000:]
    thread.join(timeout=5.0)
    assert not thread.is_alive()  # it stays up until the disarm, then goes
    report = holder["report"]
    assert report.setpoints_rejected == 0 and report.descent_setpoints > 20
    assert report.touchdown["contact"] == "gear" and report.touchdown["success"]
    assert report.touchdown["lateral_offset"] < 0.05
    assert report.disarmed_by == "client"
    assert "Disarming denied: not landed" in report.problems


def test_mavutil_ground_station_lands_the_ardupilot_face(tmp_path):
    """Mode, arm, MAV_CMD_NAV_LAND as a ground station sends them; the requested and the streamed messages."""
    port, _, thread, holder = serve(tmp_path, "ardupilot", init_height_m=0.6)
    gcs = open_connection(f"udpin:127.0.0.1:{port}", 255, M.MAV_COMP_ID_MISSIONPLANNER)
    thread.start()
    assert gcs.wait_heartbeat(timeout=5.0) is not None
    gcs.mav.heartbeat_send(M.MAV_TYPE_GCS, M.MAV_AUTOPILOT_INVALID, 0, 0, 0)  # starts the clock

    def ack(command: int) -> int:
        reply = gcs.recv_match(type="COMMAND_ACK", condition=f"COMMAND_ACK.command=={command}", blocking=True,
                               timeout=3.0)  # fmt: skip
        assert reply is not None, f"no COMMAND_ACK for {command}"
        return reply.result

    gcs.set_mode("GUIDED")
    assert ack(M.MAV_CMD_DO_SET_MODE) == M.MAV_RESULT_ACCEPTED
    gcs.arducopter_arm()
    assert ack(M.MAV_CMD_COMPONENT_ARM_DISARM) == M.MAV_RESULT_ACCEPTED
    gcs.arducopter_disarm()
    assert ack(M.MAV_CMD_COMPONENT_ARM_DISARM) == M.MAV_RESULT_FAILED  # in the air
    gcs.mav.command_long_send(1, 1, M.MAV_CMD_REQUEST_MESSAGE, 0, M.MAVLINK_MSG_ID_AUTOPILOT_VERSION, 0, 0, 0, 0, 0, 0)
    version = gcs.recv_match(type="AUTOPILOT_VERSION", blocking=True, timeout=3.0)
    assert version.capabilities & M.MAV_PROTOCOL_CAPABILITY_COMMAND_INT
    assert version.flight_sw_version >> 24 == 4  # ArduCopter 4.x
    gcs.mav.command_int_send(1, 1, 0, M.MAV_CMD_SET_MESSAGE_INTERVAL, 0, 0,
                             M.MAVLINK_MSG_ID_ATTITUDE_QUATERNION, 20000, 0, 0, 0, 0, 0)  # fmt: skip
    assert ack(M.MAV_CMD_SET_MESSAGE_INTERVAL) == M.MAV_RESULT_ACCEPTED
    quaternion = gcs.recv_match(type="ATTITUDE_QUATERNION", blocking=True, timeout=2.0)
    assert quaternion is not None and np.linalg.norm([quaternion.q1, quaternion.q2, quaternion.q3, quaternion.q4]) == (
        pytest.approx(1.0, abs=1e-5)
    )
    gcs.mav.ping_send(123456, 7, 0, 0)
    pong = gcs.recv_match(type="PING", blocking=True, timeout=2.0)
    assert (pong.seq, pong.time_usec, pong.target_system) == (7, 123456, 255)
    gcs.mav.command_int_send(1, 1, M.MAV_FRAME_GLOBAL, M.MAV_CMD_NAV_LAND, 0, 0, 0, 0, 0, 0, 0, 0, 0)
    assert ack(M.MAV_CMD_NAV_LAND) == M.MAV_RESULT_ACCEPTED
    heartbeat = gcs.recv_match(type="HEARTBEAT", condition="HEARTBEAT.custom_mode==9", blocking=True, timeout=3.0)
    assert heartbeat is not None and gcs.flightmode == "LAND"
    on_ground = gcs.recv_match(type="EXTENDED_SYS_STATE", condition="EXTENDED_SYS_STATE.landed_state==1",
                               blocking=True, timeout=10.0)  # fmt: skip
    assert on_ground is not None
    assert gcs.recv_match(type="HEARTBEAT", condition="HEARTBEAT.base_mode & 128 == 0", blocking=True, timeout=3.0)
    thread.join(timeout=5.0)
    gcs.close()
    report = holder["report"]
    assert report.touchdown is not None and report.disarmed_by == "autopilot"  # LAND disarms at touchdown
    assert 0.3 < report.touchdown["impact_speed"] < 0.7  # LAND_SPEED 0.5 m/s


def px4_mode_command(conn, main: int) -> None:
    conn.mav.command_long_send(1, 1, M.MAV_CMD_DO_SET_MODE, 0, M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, main, 0, 0, 0, 0, 0)


def velocity(conn, vz: float = 0.0) -> None:
    conn.mav.set_position_target_local_ned_send(
        0, 1, 1, M.MAV_FRAME_LOCAL_NED, VELOCITY_CONTROL_MASK, 0, 0, 0, 0, 0, vz, 0, 0, 0, 0, 0
    )


def test_px4_face_wants_a_setpoint_stream_above_2_hz_and_leaves_offboard_when_it_stops(tmp_path):
    from pymavlink import mavutil

    port, endpoint, thread, _ = serve(tmp_path, "px4", duration_s=8.0)
    client = open_connection(f"udpin:127.0.0.1:{port}", 1, 191)
    thread.start()
    assert client.wait_heartbeat(timeout=5.0) is not None
    offboard = mavutil.PX4_CUSTOM_MAIN_MODE_OFFBOARD

    def mode_result() -> int:
        return client.recv_match(type="COMMAND_ACK", blocking=True, timeout=2.0).result

    px4_mode_command(client, offboard)  # no stream at all
    assert mode_result() == M.MAV_RESULT_TEMPORARILY_REJECTED
    velocity(client)
    listen(client, 0.7)  # a 1.4 Hz stream is too slow
    px4_mode_command(client, offboard)
    assert mode_result() == M.MAV_RESULT_TEMPORARILY_REJECTED
    for _ in range(5):
        velocity(client)
        listen(client, 0.1)
    px4_mode_command(client, offboard)
    assert mode_result() == M.MAV_RESULT_ACCEPTED
    assert endpoint.offboard()
    # the stream stops: after COM_OF_LOSS_T PX4 runs its failsafe and leaves OFFBOARD, visibly
    text = client.recv_match(type="STATUSTEXT", condition="'offboard' in STATUSTEXT.text", blocking=True, timeout=3)
    assert text is not None
    assert not endpoint.offboard()
    heartbeat = client.recv_match(type="HEARTBEAT", blocking=True, timeout=2.0)
    assert (heartbeat.custom_mode >> 16) & 0xFF == mavutil.PX4_CUSTOM_MAIN_MODE_AUTO
    client.close()
    thread.join(timeout=10.0)


def target(mask: int, frame: int = M.MAV_FRAME_LOCAL_NED, v=(1.0, 0.0, 0.5)):
    return SimpleNamespace(type_mask=mask, coordinate_frame=frame, vx=v[0], vy=v[1], vz=v[2])


@pytest.mark.parametrize("autopilot", ["px4", "ardupilot"])
@pytest.mark.parametrize(
    "mask",
    [VELOCITY_CONTROL_MASK, MAVSDK_VELOCITY_NED, VELOCITY_CONTROL_MASK & ~YAW_RATE_IGNORE, VELOCITY_ONLY_MASK],
    ids=["velocity", "velocity+yaw", "velocity+yaw_rate", "node"],
)
def test_both_faces_fly_velocity_targets_with_or_without_yaw(autopilot, mask):
    verdict = face(autopilot).setpoint(target(mask), np.eye(3), 0.0)
    assert verdict.problem == "" and verdict.velocity_ned == pytest.approx([1.0, 0.0, 0.5])


def test_body_frame_velocity_is_rotated_by_the_full_attitude_on_px4_and_by_yaw_on_ardupilot():
    r_ned_frd = euler_to_mat(0.0, 0.3, np.pi / 2)  # pitched up, nose east
    body = target(MAVSDK_VELOCITY_BODY, M.MAV_FRAME_BODY_NED, v=(1.0, 0.0, 0.0))
    px4 = face("px4").setpoint(body, r_ned_frd, np.pi / 2).velocity_ned
    ardupilot = face("ardupilot").setpoint(body, r_ned_frd, np.pi / 2).velocity_ned
    assert px4 == pytest.approx([0.0, np.cos(0.3), -np.sin(0.3)], abs=1e-9)  # forward, tilted up with the body
    assert ardupilot == pytest.approx([0.0, 1.0, 0.0], abs=1e-9)  # forward, level


def test_rejections_are_what_each_autopilot_shows():
    px4, ardupilot = face("px4"), face("ardupilot")
    offset = target(VELOCITY_CONTROL_MASK, M.MAV_FRAME_LOCAL_OFFSET_NED)
    assert (
        px4.setpoint(offset, np.eye(3), 0.0).problem == "SET_POSITION_TARGET_LOCAL_NED coordinate frame 7 unsupported"
    )
    assert ardupilot.setpoint(offset, np.eye(3), 0.0).velocity_ned is not None
    nothing = target(VELOCITY_CONTROL_MASK | VELOCITY_IGNORE)
    assert px4.setpoint(nothing, np.eye(3), 0.0).problem == "SET_POSITION_TARGET_LOCAL_NED invalid"
    stop = ardupilot.setpoint(nothing, np.eye(3), 0.0)
    assert stop.velocity_ned is None and stop.stops_vehicle  # ArduCopter stops on an unusable GUIDED target
    frd = target(VELOCITY_CONTROL_MASK, M.MAV_FRAME_BODY_FRD)
    assert ardupilot.setpoint(frd, np.eye(3), 0.0).stops_vehicle
    position = target(0b0000_1101_1111_1000 & ~YAW_IGNORE)
    for autopilot in (px4, ardupilot):
        assert "sim-mavlink flies velocity targets only" in autopilot.setpoint(position, np.eye(3), 0.0).problem


def test_the_node_sends_the_velocity_mask_both_autopilots_document():
    assert VELOCITY_ONLY_MASK == VELOCITY_CONTROL_MASK == 0x0DC7


def test_forced_disarm_code_is_the_autopilots_magic_number():
    assert FORCE_ARM_DISARM == 21196


def test_geodetic_position_from_the_local_origin():
    origin = (47.397742, 8.545594, 488.0)
    lat, lon, alt = ned_to_geodetic(origin, np.array([0.0, 0.0, -1.5]))
    assert (lat, lon, alt) == (pytest.approx(origin[0]), pytest.approx(origin[1]), pytest.approx(489.5))
    lat, lon, _ = ned_to_geodetic(origin, np.array([100.0, 100.0, 0.0]))
    assert (lat - origin[0]) * 111_200 == pytest.approx(100.0, rel=0.01)  # ~111.2 km per degree of latitude
    assert (lon - origin[1]) * 111_320 * np.cos(np.radians(origin[0])) == pytest.approx(100.0, rel=0.01)


@pytest.mark.parametrize("origin", [[95.0, 0.0, 0.0], [0.0, 200.0, 0.0], [0.0, 0.0, 20000.0], [1.0, 2.0]])
def test_an_origin_off_the_globe_is_a_config_error(origin):
    cfg = DeployConfig()
    cfg.sim.origin = origin
    with pytest.raises(ConfigError, match=r"deploy\.sim\.origin"):
        validate(cfg, "deploy.")


@pytest.mark.parametrize("autopilot", ["px4", "ardupilot"])
def test_sim_mavlink_with_node_lands_on_both_faces(tmp_path, isolated, autopilot):
    """The stage as `wavelander sim-mavlink --with-node --autopilot X` runs it."""
    import json

    pytest.importorskip("torch")
    from helpers.policies import SlowingDescent, save_policy

    from wavelander.deploy.sim_session import sim_mavlink
    from wavelander.runtime.run_context import run_context

    policy = tmp_path / "policy" / "exported"
    save_policy(policy, SlowingDescent())
    config = compose(["wave.tilt_bound_deg=2", "wave.heave_bound_m=0.02", *isolated])
    config.deploy = DeployConfig(policy=str(policy))
    port = free_port()
    config.deploy.connect, config.deploy.sim.connect = f"udpin:127.0.0.1:{port}", f"udpout:127.0.0.1:{port}"
    config.deploy.sim.init_height_m = 0.8
    with run_context(config, "sim-mavlink") as ctx:
        sim_mavlink(config, ctx, with_node=True, autopilot=autopilot)
    flight = json.loads((ctx.run_dir / "flight.json").read_text())
    endpoint = json.loads((ctx.run_dir / "endpoint.json").read_text())
    assert flight["outcome"] == "landed" and endpoint["touchdown"]["success"]
    assert endpoint["setpoints_rejected"] == 0 and endpoint["disarmed_by"] == "client"


if __name__ == "__main__":
    mavsdk_client(int(sys.argv[1]))
