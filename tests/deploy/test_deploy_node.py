"""The offboard node's decisions and the tag transform chain, without sockets: every safety rule on its own."""

from __future__ import annotations

import numpy as np
import pytest
from helpers.commander import DT, GEAR, DescendPolicy, fly_fresh, make_commander, telemetry_over_pad

from wavelander.config.deploy import DeployConfig
from wavelander.config.vehicle import VehicleConfig
from wavelander.deploy.commander import Commander, guard_setpoint
from wavelander.deploy.estimator import DOWNWARD_CAMERA, R_TAG_PAD, Extrinsics, PadFilter, pad_geometry, tag_in_body
from wavelander.deploy.frames import euler_to_mat, quat_to_mat
from wavelander.deploy.telemetry import Telemetry
from wavelander.landing.attitude import quat_from_roll_pitch, tilt_from_quat


def test_fresh_estimate_lets_the_policy_descend_after_warm_up_in_ned_signs():
    commander, policy = make_commander()
    decisions = fly_fresh(commander, 10)
    assert [d.mode for d in decisions[:2]] == ["wait", "wait"]  # warming up: no descent
    assert all(d.v_ned[2] == 0 for d in decisions[:2])
    assert decisions[-1].mode == "policy"
    assert decisions[-1].v_ned[2] == pytest.approx(0.4)  # ENU -0.4 m/s is NED +0.4 (down)
    assert policy.resets == 1  # the GRU starts afresh at engagement


@pytest.mark.parametrize(("failsafe", "expected_down"), [("climb", -0.3), ("hold", 0.0)], ids=["climb", "hold"])
def test_stale_tag_commands_the_failsafe_and_never_descends(failsafe, expected_down):
    commander, _ = make_commander(failsafe=failsafe, climb_speed_mps=0.3)
    fly_fresh(commander, 10)
    tel = telemetry_over_pad(0.2, stamp=0.2)
    later = 0.2 + commander.cfg.tag_timeout_s + 0.01
    tel.last_message = tel.position_time = tel.attitude_time = later  # the vehicle streams, the tag is gone
    decision = commander.tick(tel, later)
    assert decision.mode == "failsafe"
    assert "tag" in decision.reason
    assert decision.v_ned == pytest.approx([0.0, 0.0, expected_down])


def test_stale_vehicle_state_and_lost_link_are_failsafes_with_their_reason():
    commander, _ = make_commander()
    tel = telemetry_over_pad(0.0)
    assert "vehicle state stale" in commander.tick(tel, 0.3).reason
    assert "link lost" in commander.tick(tel, 2.0).reason


def test_after_a_gap_the_node_warms_up_and_realigns_before_descending_again():
    commander, policy = make_commander()
    fly_fresh(commander, 10)
    assert commander.tick(telemetry_over_pad(0.2, stamp=0.2), 1.0).mode == "failsafe"
    again = fly_fresh(commander, 10, start=1.0)
    assert again[0].mode == "wait" and again[0].v_ned[2] <= 0
    assert again[-1].mode == "policy"
    assert policy.resets == 2


def test_a_vehicle_off_the_pad_aligns_before_descending():
    commander, _ = make_commander()
    for k in range(20):
        now = k * DT
        tel = telemetry_over_pad(now, stamp=now)
        tel.tag_position = np.array([0.0, 0.3, -1.05])  # pad 0.3 m to the vehicle's left: north when yaw is 0
        decision = commander.tick(tel, now)
        assert decision.mode == "wait"
        assert decision.v_ned[2] == 0.0
    assert decision.v_ned[1] == pytest.approx(0.0)
    assert decision.v_ned[0] > 0  # towards the pad: north in NED (level vehicle facing east in ENU)


def test_guard_clamps_descent_only_on_stale_data():
    assert guard_setpoint([0.1, 0.2, 0.5], fresh=False) == pytest.approx([0.1, 0.2, 0.0])
    assert guard_setpoint([0.1, 0.2, 0.5], fresh=True) == pytest.approx([0.1, 0.2, 0.5])
    assert guard_setpoint([0.0, 0.0, -0.3], fresh=False) == pytest.approx([0.0, 0.0, -0.3])


def test_transform_chain_recovers_height_tilt_and_lateral_error_of_a_tilted_vehicle():
    """A vehicle rolled and pitched above a tilted pad: build the camera's view from the truth, then invert it."""
    r_world_body = euler_to_mat(0.15, -0.1, 0.7)
    body = np.array([0.2, -0.1, 1.3])
    gear_world = body + r_world_body @ GEAR
    pad_position = np.array([0.05, 0.1, 0.2])
    pad_quat = np.asarray(quat_from_roll_pitch(np.float64(0.2), np.float64(-0.12)))
    r_world_pad = quat_to_mat(pad_quat)
    ext = Extrinsics(r_body_cam=DOWNWARD_CAMERA, p_body_cam=np.array([0.03, 0.0, -0.02]))
    r_world_cam = r_world_body @ ext.r_body_cam
    cam_world = body + r_world_body @ ext.p_body_cam
    p_cam_tag = r_world_cam.T @ (pad_position - cam_world)
    r_cam_tag = r_world_cam.T @ r_world_pad @ R_TAG_PAD
    r_body_pad, p_body_tag = tag_in_body(r_cam_tag, p_cam_tag, ext)
    g = pad_geometry(p_body_tag, r_body_pad, r_world_body, GEAR)
    assert g.h == pytest.approx(gear_world[2] - pad_position[2], abs=1e-12)
    assert g.lateral_error == pytest.approx(pad_position[:2] - body[:2], abs=1e-12)
    assert tilt_from_quat(g.pad_quat) == pytest.approx(tilt_from_quat(pad_quat), abs=1e-12)


def test_filter_lag_matches_its_stated_value_and_rates_converge():
    period, alpha = 1 / 30, 0.5
    f = PadFilter(alpha, period)
    speed = -0.3
    for k in range(200):
        t = k * period
        geometry = pad_geometry(np.array([0.0, 0.0, -(1.0 + speed * t) - 0.05]), np.eye(3), np.eye(3), GEAR)
        state = f.update(t, geometry)
    lag_h, lag_rate = f.lag_s
    assert lag_h == pytest.approx(period * (1 - alpha) / alpha)
    assert state.hdot == pytest.approx(speed, rel=1e-6)
    measured_lag = (state.h - (1.0 + speed * state.t)) / -speed
    assert measured_lag == pytest.approx(lag_h, rel=1e-3)
    assert lag_rate > lag_h


def test_climb_failsafe_is_bounded_then_holds():
    commander, _ = make_commander(failsafe="climb", failsafe_climb_s=1.0)
    tel = telemetry_over_pad(0.0)
    tel.tag_time = None  # never seen
    assert commander.tick(tel, 0.0).v_ned[2] < 0  # climbing
    tel.last_message = tel.position_time = tel.attitude_time = 1.5
    assert commander.tick(tel, 1.5).v_ned == pytest.approx([0.0, 0.0, 0.0])  # the outage lasts: hold
    fresh = fly_fresh(commander, 3, start=2.0)
    assert fresh[-1].mode != "failsafe"
    assert commander.outage_start is None  # a new outage climbs again


def test_telemetry_reads_mavlink_messages_into_enu_and_ignores_a_ground_start():
    pytest.importorskip("pymavlink")
    from wavelander.deploy.mavlink import encode_landing_target, open_connection

    mav = open_connection("udpout:127.0.0.1:9", 1, 1).mav  # encoding only: nothing is sent
    tel = Telemetry()
    tel.absorb(mav.local_position_ned_encode(0, 1.0, 2.0, -3.0, 0.1, 0.2, 0.3), 1.0)
    assert tel.position == pytest.approx([2.0, 1.0, 3.0])  # north 1, east 2, 3 m up
    assert tel.velocity == pytest.approx([0.2, 0.1, -0.3])
    r_body_pad = euler_to_mat(0.1, -0.2, 0.0)
    message = encode_landing_target(mav, 5_000_000, r_body_pad, np.array([0.1, 0.2, -1.0]))
    assert (message.frame, message.x, message.y, message.z) == (12, pytest.approx(0.1), pytest.approx(-0.2), 1.0)
    tel.absorb(message, 1.0)
    assert tel.tag_position == pytest.approx([0.1, 0.2, -1.0], abs=1e-6)  # through FRD on the wire and back
    assert tel.tag_rotation == pytest.approx(r_body_pad, abs=1e-6)
    assert tel.tag_stamp == pytest.approx(5.0)
    tel.absorb(mav.extended_sys_state_encode(0, 1), 1.0)  # on the ground before any flight: not a touchdown
    assert not tel.landed
    tel.absorb(mav.extended_sys_state_encode(0, 2), 2.0)
    tel.absorb(mav.extended_sys_state_encode(0, 1), 3.0)
    assert tel.landed


def ros_pose(x, y, z, quat=(1.0, 0.0, 0.0, 0.0), stamp=0.0):
    """A stand-in for geometry_msgs/PoseStamped (ROS 2 is not installed here)."""
    from types import SimpleNamespace as N

    w, qx, qy, qz = quat
    sec = int(stamp)
    return N(
        header=N(stamp=N(sec=sec, nanosec=round((stamp - sec) * 1e9))),
        pose=N(position=N(x=x, y=y, z=z), orientation=N(w=w, x=qx, y=qy, z=qz)),
    )


def test_ros2_adapters_feed_the_same_commander_and_publish_enu():
    from types import SimpleNamespace as N

    from wavelander.deploy.ros2_node import absorb_pad, absorb_pose, absorb_velocity, setpoint

    commander, _ = make_commander(failsafe="climb", climb_speed_mps=0.3)
    tel = Telemetry()
    for k in range(10):
        now = k * DT
        absorb_pose(tel, ros_pose(0.0, 0.0, 1.05), now)
        absorb_velocity(tel, N(twist=N(linear=N(x=0.0, y=0.0, z=0.0))), now)
        absorb_pad(tel, ros_pose(0.0, 0.0, -1.05, stamp=now), now)
        decision = commander.tick(tel, now)
    assert tel.tag_stamp == pytest.approx(9 * DT)
    assert decision.mode == "policy"
    assert vars(setpoint(decision)) == pytest.approx({"x": 0.0, "y": 0.0, "z": -0.4})  # ENU: down is negative
    stale = commander.tick(tel, 1.0)
    assert vars(setpoint(stale))["z"] == pytest.approx(0.3)  # climbing away


class FakeLink:
    """A link whose autopilot is ArduPilot in GUIDED, armed, streaming fresh state over the pad; `script(n, tel)`
    runs at the n-th poll to inject a fault."""

    def __init__(self, script) -> None:
        self.polls = 0
        self.sent: list[np.ndarray] = []
        self.script = script

    def poll(self, tel: Telemetry, now: float) -> None:
        self.polls += 1
        fresh = telemetry_over_pad(now, stamp=now)
        for name in ("last_message", "position_time", "attitude_time", "tag_time", "tag_stamp", "tag_position"):
            setattr(tel, name, getattr(fresh, name))
        tel.heartbeat_time, tel.autopilot, tel.armed, tel.custom_mode = now, 3, True, 4
        self.script(self.polls, tel)

    def send_velocity(self, tel: Telemetry, v_ned: np.ndarray) -> None:
        self.sent.append(np.array(v_ned))

    def command(self, tel: Telemetry, command: int, *params: float, confirmation: int = 0) -> None:
        pass


def fake_node(script):
    from wavelander.deploy.node import OffboardNode

    commander, _ = make_commander(max_duration_s=3.0)
    link = FakeLink(script)
    return OffboardNode(link, commander, commander.cfg, log=lambda _: None), link


def test_ctrl_c_leaves_the_vehicle_holding():
    def interrupt(n, tel):
        if n == 60:
            raise KeyboardInterrupt

    node, link = fake_node(interrupt)
    with pytest.raises(KeyboardInterrupt):
        node.fly()
    assert node.result.outcome == "interrupted"
    assert any(v[2] > 0 for v in link.sent)  # it was descending
    assert all(v == pytest.approx([0.0, 0.0, 0.0]) for v in link.sent[-3:])


class LossyCommandLink(FakeLink):
    """An ArduPilot in LOITER whose radio loses the first `lost` COMMAND_LONGs; the next one switches it to GUIDED."""

    def __init__(self, lost: int) -> None:
        super().__init__(lambda n, tel: None)
        self.lost = lost
        self.confirmations: list[int] = []

    def poll(self, tel: Telemetry, now: float) -> None:
        super().poll(tel, now)
        tel.custom_mode = 4 if len(self.confirmations) > self.lost else 5

    def command(self, tel: Telemetry, command: int, *params: float, confirmation: int = 0) -> None:
        self.confirmations.append(confirmation)


def connect_through(link: LossyCommandLink, **changes):
    from wavelander.deploy.node import OffboardNode

    commander, _ = make_commander(**changes)
    node = OffboardNode(link, commander, commander.cfg, log=lambda _: None)
    return node.connect(), node


def test_a_lost_mode_command_is_sent_again_with_its_confirmation_counted():
    link = LossyCommandLink(lost=1)
    connected, _ = connect_through(link, command_timeout_s=0.2)
    assert connected
    assert link.confirmations == [0, 1]


def test_a_mode_command_that_stays_unanswered_is_reported_after_its_last_attempt():
    link = LossyCommandLink(lost=2)
    connected, node = connect_through(link, command_timeout_s=0.1, command_attempts=2)
    assert not connected
    assert link.confirmations == [0, 1]
    assert "no answer from the autopilot to the GUIDED mode within 0.2 s" in node.result.events[-1]
    assert "refused" not in node.result.events[-1]  # the request or its ack was lost, nothing was refused


def test_pilot_switching_out_of_guided_stops_the_node():
    sent_at_switch = []

    def override(n, tel):
        if n == 61:
            sent_at_switch.append(len(link.sent))
        if n > 60:
            tel.custom_mode = 5  # LOITER

    node, link = fake_node(override)
    result = node.fly()
    assert result.outcome == "mode_changed"
    assert "left the offboard mode" in result.events[-1]
    assert len(link.sent) == sent_at_switch[0]  # not one setpoint after the switch


def test_tilt_rate_seen_by_the_policy_is_smooth_with_30_hz_tags_and_50_hz_control():
    """A pad rolling at 0.5 rad/s, measured at 30 Hz, ticked at 50 Hz: the backward-difference tilt rate must not
    alternate between 0 (no new tag) and 5/3 of the truth (a 33 ms change over a 20 ms period)."""
    seen = []

    class Recording(DescendPolicy):
        def act(self, obs: np.ndarray) -> np.ndarray:
            seen.append(obs[0].copy())
            return np.array([0.0])

    commander = Commander(DeployConfig(), Recording(), VehicleConfig(), GEAR, DT, 0.05, 0.1, 0.0)
    period = 1 / 30
    tel = telemetry_over_pad(0.0)
    for k in range(100):
        now = k * DT
        stamp = np.floor(now / period) * period
        tel.last_message = tel.heartbeat_time = tel.position_time = tel.attitude_time = now
        tel.tag_time, tel.tag_stamp = stamp, stamp
        tel.tag_rotation = quat_to_mat(np.asarray(quat_from_roll_pitch(np.float64(0.1 + 0.5 * stamp), np.float64(0))))
        commander.tick(tel, now)
    rates = np.array(seen)[-40:, 3]
    assert rates == pytest.approx(np.full(40, 0.5), abs=0.1)


def test_an_attitude_policy_sees_the_pads_roll_pitch_and_their_rates_from_the_tag():
    """A policy trained on env.observation=attitude gets its 8 entries in the node too: the paper's four, then the
    pad's roll (rolling at 0.5 rad/s here), pitch and their rates."""
    seen = []

    class Attitude(DescendPolicy):
        observation = "attitude"

        def act(self, obs: np.ndarray) -> np.ndarray:
            seen.append(obs[0].copy())
            return np.array([0.0])

    commander = Commander(DeployConfig(), Attitude(), VehicleConfig(), GEAR, DT, 0.05, 0.1, 0.0)
    tel = telemetry_over_pad(0.0)
    for k in range(60):
        now = k * DT
        tel.last_message = tel.heartbeat_time = tel.position_time = tel.attitude_time = now
        tel.tag_time, tel.tag_stamp = now, now
        tel.tag_rotation = quat_to_mat(np.asarray(quat_from_roll_pitch(np.float64(0.1 + 0.5 * now), np.float64(0))))
        commander.tick(tel, now)
    last = np.array(seen)[-20:]
    assert last.shape == (20, 8)
    assert last[:, 6] == pytest.approx(np.full(20, 0.5), abs=0.1)  # roll rate
    assert last[:, 7] == pytest.approx(np.zeros(20), abs=0.05)  # pitch rate
    assert np.abs(last[:, 4]) == pytest.approx(last[:, 2], abs=1e-6)  # |roll| is the tilt with pitch 0
