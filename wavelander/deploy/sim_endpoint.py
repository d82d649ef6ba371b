"""`wavelander sim-mavlink`: MAVLink-in-the-loop against our own MuJoCo vehicle model (not ArduPilot or PX4 SITL).

No autopilot SITL binary can be installed here, so this endpoint stands in for one at the MAVLink interface the
offboard node uses, and nothing more: HEARTBEAT (1 Hz), LOCAL_POSITION_NED and ATTITUDE (50 Hz by default),
EXTENDED_SYS_STATE (1 Hz and at touchdown), LANDING_TARGET (the tag estimate a camera process would publish,
from the simulator's state with optional noise), COMMAND_ACK for mode changes and arming. It accepts
SET_POSITION_TARGET_LOCAL_NED with the velocity-only mask in LOCAL_NED and counts anything else as rejected;
without a valid setpoint for setpoint_timeout_s (or outside GUIDED/OFFBOARD, or disarmed) the vehicle holds.
Latency and loss apply to every message in both directions. The vehicle runs in real time.
"""

from __future__ import annotations

import heapq
import itertools
import json
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from typing import Any

import numpy as np

from wavelander.config import RootConfig
from wavelander.config.deploy import MavlinkSimConfig
from wavelander.deploy.frames import enu_to_ned, flu_to_frd, mat_to_quat, ned_to_enu, quat_enu_to_attitude
from wavelander.deploy.loop import true_tag
from wavelander.deploy.mavlink import (
    ARDUCOPTER_GUIDED,
    MAV_AUTOPILOT_ARDUPILOTMEGA,
    MAV_AUTOPILOT_PX4,
    MAV_CMD_COMPONENT_ARM_DISARM,
    MAV_CMD_DO_SET_MODE,
    MAV_FRAME_LOCAL_NED,
    MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
    MAV_MODE_FLAG_SAFETY_ARMED,
    MAV_RESULT_ACCEPTED,
    PX4_MAIN_OFFBOARD,
    VELOCITY_ONLY_MASK,
    encode_landing_target,
    open_connection,
)
from wavelander.deploy.plant import CascadePlant, Plant

MAV_RESULT_DENIED = 2
MAV_RESULT_UNSUPPORTED = 3
MAV_LANDED_STATE_ON_GROUND = 1
MAV_LANDED_STATE_IN_AIR = 2
ARDUCOPTER_LOITER = 5
PX4_MAIN_POSCTL = 3
PX4_SETPOINT_STREAM_S = 0.5
"""PX4 refuses OFFBOARD unless setpoints arrived within this long (it needs a stream before the switch)."""


@dataclass
class EndpointReport:
    """What the endpoint saw: setpoints, commands, the vehicle's path and its touchdown."""

    setpoints_accepted: int = 0
    setpoints_rejected: int = 0
    descent_setpoints: int = 0
    commands: list[tuple[int, int]] = field(default_factory=list)
    """(command, MAV_RESULT) of every COMMAND_LONG answered."""
    holds: int = 0
    """Physics steps flown on the hold fallback (no valid setpoint, wrong mode or disarmed)."""
    touchdown: dict | None = None
    track: list[tuple[float, float, float]] = field(default_factory=list)
    """(time, gear height above the pad, commanded vertical velocity ENU) at 10 Hz."""


class MavlinkEndpoint:
    """The autopilot side of the link in front of a Plant, served in real time."""

    def __init__(
        self,
        plant: Plant,
        cfg: MavlinkSimConfig,
        gear_point: np.ndarray,
        seed: int = 0,
        perception: Callable[[], Callable[[Plant], Any]] | None = None,
    ) -> None:
        """perception() is called in the serving thread (GL contexts belong to one thread) and gives the tag
        measurement function; None publishes the simulator's own tag pose (plus the configured noise)."""
        self.plant = plant
        self.perception = perception
        self.measure: Callable[[Plant], Any] = true_tag
        self.cfg = cfg
        self.gear_point = np.asarray(gear_point, dtype=float)
        self.rng = np.random.default_rng(seed)
        self.conn = open_connection(cfg.connect, system=1, component=1)
        self.px4 = cfg.autopilot == "px4"
        self.armed = cfg.start_armed
        self.custom_mode = PX4_MAIN_POSCTL << 16 if self.px4 else ARDUCOPTER_LOITER
        self.setpoint = np.zeros(3)
        self.setpoint_time = -np.inf
        self.report = EndpointReport()
        self._queue: list[tuple[float, int, str, Any]] = []
        self._order = itertools.count()
        self._due = {"heartbeat": 0.0, "position": 0.0, "attitude": 0.0, "tag": 0.0, "sys": 0.0, "track": 0.0}

    def offboard(self) -> bool:
        if self.px4:
            return (self.custom_mode >> 16) & 0xFF == PX4_MAIN_OFFBOARD
        return self.custom_mode == ARDUCOPTER_GUIDED

    def _lost(self) -> bool:
        return self.rng.random() < self.cfg.loss

    def _later(self, now: float, direction: str, msg: Any) -> None:
        """Queue a message for delivery after the configured latency (or drop it)."""
        if not self._lost():
            heapq.heappush(self._queue, (now + self.cfg.latency_s, next(self._order), direction, msg))

    def _deliver(self, now: float) -> None:
        while self._queue and self._queue[0][0] <= now:
            _, _, direction, msg = heapq.heappop(self._queue)
            if direction == "out":
                dropout = self.cfg.link_dropout_after_s
                if dropout is None or now < dropout:
                    self.conn.mav.send(msg)
            else:
                self._handle(msg, now)

    def _handle(self, msg: Any, now: float) -> None:
        kind = msg.get_type()
        if kind == "SET_POSITION_TARGET_LOCAL_NED":
            if msg.type_mask == VELOCITY_ONLY_MASK and msg.coordinate_frame == MAV_FRAME_LOCAL_NED:
                self.setpoint = np.array([msg.vx, msg.vy, msg.vz])
                self.setpoint_time = now
                self.report.setpoints_accepted += 1
                self.report.descent_setpoints += msg.vz > 0
            else:
                self.report.setpoints_rejected += 1
        elif kind == "COMMAND_LONG":
            result = self._command(msg, now)
            self.report.commands.append((msg.command, result))
            self._later(now, "out", self.conn.mav.command_ack_encode(msg.command, result))

    def _command(self, msg: Any, now: float) -> int:
        if msg.command == MAV_CMD_DO_SET_MODE:
            if self.cfg.refuse_mode or not int(msg.param1) & MAV_MODE_FLAG_CUSTOM_MODE_ENABLED:
                return MAV_RESULT_DENIED
            if self.px4:
                if int(msg.param2) == PX4_MAIN_OFFBOARD and now - self.setpoint_time > PX4_SETPOINT_STREAM_S:
                    return MAV_RESULT_DENIED
                self.custom_mode = int(msg.param2) << 16 | int(msg.param3) << 24
            else:
                self.custom_mode = int(msg.param2)
            return MAV_RESULT_ACCEPTED
        if msg.command == MAV_CMD_COMPONENT_ARM_DISARM:
            if msg.param1 == 1 and self.cfg.refuse_arm:
                return MAV_RESULT_DENIED
            self.armed = msg.param1 == 1
            return MAV_RESULT_ACCEPTED
        return MAV_RESULT_UNSUPPORTED

    def _command_velocity(self, now: float) -> np.ndarray:
        """ENU velocity the vehicle flies now: the setpoint while valid, else hold."""
        valid = self.armed and self.offboard() and now - self.setpoint_time <= self.cfg.setpoint_timeout_s
        if not valid:
            self.report.holds += 1
            return np.zeros(3)
        return ned_to_enu(self.setpoint)

    def _publish(self, now: float) -> None:
        cfg, mav, boot_ms = self.cfg, self.conn.mav, int(now * 1000)
        position, velocity, rotation, omega = self.plant.vehicle()
        if now >= self._due["heartbeat"]:
            self._due["heartbeat"] = now + 1.0
            base = MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | (MAV_MODE_FLAG_SAFETY_ARMED if self.armed else 0)
            autopilot = MAV_AUTOPILOT_PX4 if self.px4 else MAV_AUTOPILOT_ARDUPILOTMEGA
            self._later(now, "out", mav.heartbeat_encode(2, autopilot, base, self.custom_mode, 4))
        if now >= self._due["position"]:
            self._due["position"] = now + 1.0 / cfg.position_rate_hz
            p, v = enu_to_ned(position), enu_to_ned(velocity)
            self._later(now, "out", mav.local_position_ned_encode(boot_ms, *map(float, p), *map(float, v)))
        if now >= self._due["attitude"]:
            self._due["attitude"] = now + 1.0 / cfg.attitude_rate_hz
            roll, pitch, yaw = quat_enu_to_attitude(mat_to_quat(rotation))
            rates = flu_to_frd(omega)
            self._later(now, "out", mav.attitude_encode(boot_ms, roll, pitch, yaw, *map(float, rates)))
        dropout = cfg.tag_dropout_after_s
        if now >= self._due["tag"] and (dropout is None or now < dropout):
            self._due["tag"] = now + 1.0 / cfg.tag_rate_hz
            message = self._landing_target()
            if message is not None:
                self._later(now, "out", message)
        landed = self.plant.touchdown is not None
        if now >= self._due["sys"] or (landed and self.report.touchdown is None):
            self._due["sys"] = now + 1.0
            state = MAV_LANDED_STATE_ON_GROUND if landed else MAV_LANDED_STATE_IN_AIR
            self._later(now, "out", mav.extended_sys_state_encode(0, state))
            self.report.touchdown = self.plant.touchdown

    def _landing_target(self) -> Any:
        """The pad seen from the body (FRD), as a camera process running the tag estimator would report it
        (None when the tag is not seen)."""
        seen = self.measure(self.plant)
        if seen is None:
            return None
        r_body_pad, p_body = seen
        p_body = p_body + self.rng.normal(0.0, self.cfg.tag_noise_m, 3)
        r_body_pad = r_body_pad @ _small_rotation(self.rng.normal(0.0, self.cfg.tag_noise_rad, 3))
        return encode_landing_target(self.conn.mav, int(self.plant.time * 1e6), r_body_pad, p_body)

    def serve(self, stop: threading.Event | None = None, linger_s: float = 1.0) -> EndpointReport:
        """Run in real time until duration_s, `stop`, or linger_s after touchdown."""
        if self.perception is not None:
            self.measure = self.perception()
        start = time.monotonic()
        landed_at = None
        while True:
            now = time.monotonic() - start
            if now > self.cfg.duration_s or (stop is not None and stop.is_set()):
                break
            if landed_at is not None and now - landed_at > linger_s:
                break
            while (msg := self.conn.recv_match(blocking=False)) is not None:
                if msg.get_type() != "BAD_DATA":
                    self._later(now, "in", msg)
            self._deliver(now)
            while self.plant.touchdown is None and self.plant.time + self.plant.dt <= now:
                v = self._command_velocity(now)
                self.plant.step(v)
                if self.plant.time >= self._due["track"]:
                    self._due["track"] = self.plant.time + 0.1
                    position, _, rotation, _ = self.plant.vehicle()
                    h = (position + rotation @ self.gear_point)[2] - self.plant.pad()[0][2]
                    self.report.track.append((self.plant.time, float(h), float(v[2])))
            if self.plant.touchdown is not None and landed_at is None:
                landed_at = now
            self._publish(now)
            time.sleep(0.0005)
        self.report.touchdown = self.plant.touchdown
        if isinstance(self.measure, RenderedTag):
            self.measure.close()
        self.conn.close()
        return self.report


def _small_rotation(axis_angle: np.ndarray) -> np.ndarray:
    """Rotation matrix of an axis-angle vector (Rodrigues), for orientation noise."""
    angle = float(np.linalg.norm(axis_angle))
    if angle < 1e-12:
        return np.eye(3)
    k = axis_angle / angle
    skew = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * skew + (1 - np.cos(angle)) * skew @ skew


class RenderedTag:
    """Tag measurements from the detector on the rendered onboard frame. Its GL context belongs to the thread
    that built it: build, call and close it in the rendering thread."""

    def __init__(self, config: RootConfig) -> None:
        from wavelander.deploy.perception import TagDetector, extrinsics
        from wavelander.deploy.render import RenderScene

        self.scene = RenderScene(config)
        self.detector = TagDetector(config.deploy.tags, self.scene.intrinsics, extrinsics(config.deploy))

    def __call__(self, plant: Plant) -> Any:
        position, _, rotation, _ = plant.vehicle()
        self.scene.show(position, rotation, *plant.pad())
        return self.detector.measure(self.scene.onboard_gray())

    def close(self) -> None:
        self.scene.close()


def build_endpoint(config: RootConfig) -> MavlinkEndpoint:
    """The endpoint of a composed config: the composed vehicle and wave, the episode of deploy.sim.wave_seed, and
    the tag from the simulator's state or (deploy.sim.perception=apriltag) from rendered onboard frames."""
    sim = config.deploy.sim
    plant = CascadePlant(config, sim.init_height_m, tuple(sim.init_offset_m), sim.wave_seed, sim.duration_s)
    perception = partial(RenderedTag, config) if sim.perception == "apriltag" else None
    return MavlinkEndpoint(plant, sim, plant.model.gear_point, seed=config.seed, perception=perception)


def write_report(report: EndpointReport, ctx: Any) -> dict:
    """endpoint.json in the run folder; touchdown metrics and counts to MLflow."""
    summary = {
        "touchdown": report.touchdown,
        "setpoints_accepted": report.setpoints_accepted,
        "setpoints_rejected": report.setpoints_rejected,
        "descent_setpoints": report.descent_setpoints,
        "hold_steps": report.holds,
        "commands": report.commands,
        "track": report.track,
    }
    path = ctx.run_dir / "endpoint.json"
    path.write_text(json.dumps(summary, indent=2))
    metrics = {k: float(v) for k, v in summary.items() if isinstance(v, int)}
    if report.touchdown is not None:
        metrics.update({f"td_{k}": float(v) for k, v in report.touchdown.items() if not isinstance(v, str)})
    ctx.log_metrics(metrics)
    ctx.log_artifact(path)
    return summary


def sim_mavlink(
    config: RootConfig,
    ctx: Any,
    with_node: bool = False,
    connect: str | None = None,
    autopilot: str | None = None,
    latency_s: float | None = None,
    loss: float | None = None,
    perception: str | None = None,
) -> None:
    """Stage `sim-mavlink`: serve our MuJoCo vehicle over MAVLink; each option given (not None) overrides the
    field of config.deploy.sim of the same name. with_node also runs `fly` against it in this process, over
    loopback UDP (the node's deploy.connect must be the udpin side of deploy.sim.connect)."""
    options = {
        "connect": connect,
        "autopilot": autopilot,
        "latency_s": latency_s,
        "loss": loss,
        "perception": perception,
    }
    for key, value in options.items():
        if value is not None:
            setattr(config.deploy.sim, key, value)
    endpoint = build_endpoint(config)
    ctx.console.print(
        f"MAVLink-in-the-loop against wavelander's own {config.vehicle.name} model (not ArduPilot/PX4 SITL), "
        f"posing as {config.deploy.sim.autopilot} on {config.deploy.sim.connect}"
    )
    if with_node:
        from wavelander.deploy.node import build_node, write_flight

        holder: dict[str, EndpointReport] = {}
        stop = threading.Event()
        thread = threading.Thread(target=lambda: holder.update(report=endpoint.serve(stop)), daemon=True)
        thread.start()
        node = build_node(config, ctx.console.print)
        try:
            write_flight(node.fly(), ctx)
        finally:
            node.link.close()
            thread.join(
                timeout=2.0 if endpoint.plant.touchdown else 0.0
            )  # it lingers 1 s after touchdown for the disarm
            stop.set()
            thread.join(timeout=5.0)
        report = holder["report"]
    else:
        report = endpoint.serve()
    summary = write_report(report, ctx)
    td = summary["touchdown"]
    if td is None:
        ctx.console.print("no touchdown")
    else:
        ctx.console.print(
            f"touchdown after {td['time_to_touchdown']:.2f} s: theta_td {td['theta_td']:.3f} rad "
            f"({'success' if td['success'] else 'failure'}), impact {td['impact_speed']:.2f} m/s, "
            f"lateral offset {td['lateral_offset'] * 100:.1f} cm"
        )
