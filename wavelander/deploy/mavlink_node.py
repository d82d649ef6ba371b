"""`wavelander fly`: the MAVLink offboard node that lands with an exported policy above ArduPilot or PX4.

Inputs: LOCAL_POSITION_NED and ATTITUDE from the autopilot, and the tag estimate as LANDING_TARGET (frame
BODY_FRD: x, y, z the pad reference point relative to the body origin, q the pad's orientation in the body frame;
MAVLink 2 fields; `encode_landing_target`), published by another component or by `wavelander sim-mavlink`, or
written straight into the telemetry by the onboard camera (`wavelander.deploy.camera`).
Output: SET_POSITION_TARGET_LOCAL_NED at the control rate with the velocity-only type mask: the lateral SE(2) PID
on the pad error and the policy's vertical velocity, converted from ENU to NED here and nowhere else.

Safety: when the link, the vehicle state or the tag estimate goes stale the node commands the failsafe (hold,
or climb away from the deck), resets the filter and the policy's memory, and re-aligns before it descends again;
a setpoint built on stale data never descends (`guard_setpoint`). A refused mode or arming is reported and
the node holds. If the pilot switches the autopilot out of GUIDED/OFFBOARD, the node stops commanding.
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from wavelander.attitude import tilt_from_quat
from wavelander.config import RootConfig
from wavelander.config.deploy import DeployConfig
from wavelander.config.vehicle import VehicleConfig
from wavelander.deploy.estimator import PadFilter, pad_geometry
from wavelander.deploy.frames import FLU_FRD, attitude_to_quat_enu, enu_to_ned, mat_to_quat, ned_to_enu, quat_to_mat
from wavelander.errors import WavelanderError
from wavelander.observation import build_observation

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


class Policy(Protocol):
    """What the node needs of an exported policy (wavelander.policy.ExportedPolicy)."""

    def reset(self, n: int) -> None: ...

    def act(self, obs: np.ndarray) -> np.ndarray: ...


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
        elif kind == "LOCAL_POSITION_NED":
            self.position_time = now
            self.position = ned_to_enu([msg.x, msg.y, msg.z])
            self.velocity = ned_to_enu([msg.vx, msg.vy, msg.vz])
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


@dataclass(frozen=True)
class Decision:
    """One control tick's output: the NED velocity setpoint and why."""

    v_ned: np.ndarray
    mode: str
    """'failsafe', 'wait' (fresh but not yet allowed to descend: warming up or aligning) or 'policy'."""
    reason: str = ""


def guard_setpoint(v_ned: np.ndarray, fresh: bool) -> np.ndarray:
    """The last line of defence: a setpoint built without a fresh estimate never descends (NED z > 0)."""
    v = np.array(v_ned, dtype=float)
    if not fresh:
        v[2] = min(v[2], 0.0)
    return v


class Commander:
    """The node's decisions from telemetry, free of I/O so that every rule can be tested without a socket."""

    def __init__(
        self,
        cfg: DeployConfig,
        policy: Policy,
        gains: VehicleConfig,
        gear_offset: np.ndarray,
        dt: float,
        align_radius_m: float,
        align_speed_mps: float,
        align_hold_s: float,
    ) -> None:
        self.cfg = cfg
        self.policy = policy
        self.gains = gains
        self.gear_offset = np.asarray(gear_offset, dtype=float)
        self.dt = dt
        self.align_radius_m = align_radius_m
        self.align_speed_mps = align_speed_mps
        self.hold_ticks = round(align_hold_s / dt)
        self.filter = PadFilter(cfg.filter_alpha, cfg.tag_period_s)
        self.outage_start: float | None = None
        self.reset()

    def reset(self) -> None:
        """Forget the filter, the alignment latch, the lateral integral and the tilt history."""
        self.filter.reset()
        self.engaged = False
        self.aligned_ticks = 0
        self.integral = np.zeros(2)
        self.previous_tilt: np.ndarray | None = None
        self.used_stamp = -1.0

    def staleness(self, tel: Telemetry, now: float) -> str:
        """Why the estimate cannot be trusted now ('' when it can)."""
        cfg = self.cfg

        def age(t: float | None) -> float:
            return np.inf if t is None else now - t

        if age(tel.last_message) > cfg.link_timeout_s:
            return f"link lost: nothing received for {age(tel.last_message):.2f} s"
        if max(age(tel.position_time), age(tel.attitude_time)) > cfg.state_timeout_s:
            ages = f"position {age(tel.position_time):.2f} s, attitude {age(tel.attitude_time):.2f} s"
            return f"vehicle state stale: {ages} old"
        if age(tel.tag_time) > cfg.tag_timeout_s:
            return f"tag estimate stale: last seen {age(tel.tag_time):.2f} s ago"
        return ""

    def failsafe(self, reason: str, now: float) -> Decision:
        """Climb (for at most failsafe_climb_s per outage) or hold, and forget everything that assumed a
        continuous estimate."""
        self.reset()
        if self.outage_start is None:
            self.outage_start = now
        climbing = self.cfg.failsafe == "climb" and now - self.outage_start < self.cfg.failsafe_climb_s
        climb = self.cfg.climb_speed_mps if climbing else 0.0
        return Decision(guard_setpoint(enu_to_ned([0.0, 0.0, climb]), fresh=False), "failsafe", reason)

    def tick(self, tel: Telemetry, now: float) -> Decision:
        """One control period: the setpoint from the freshest telemetry."""
        reason = self.staleness(tel, now)
        if reason:
            return self.failsafe(reason, now)
        self.outage_start = None
        if tel.tag_stamp != self.used_stamp:
            self.used_stamp = tel.tag_stamp
            geometry = pad_geometry(tel.tag_position, tel.tag_rotation, tel.rotation, self.gear_offset)
            self.filter.update(tel.tag_stamp, geometry)
        if self.filter.state is None or self.filter.count < self.cfg.warmup_measurements:
            return Decision(np.zeros(3), "wait", "tag filter warming up")
        state = self.filter.predict(min(now - tel.tag_time, self.cfg.tag_timeout_s))
        h, hdot = np.array([state.h]), np.array([state.hdot])
        pad_quat = state.pad_quat[None]
        if self.previous_tilt is None:
            self.previous_tilt = tilt_from_quat(pad_quat)
        obs, self.previous_tilt = build_observation(h, hdot, pad_quat, self.previous_tilt, self.dt)
        v_xy = self.lateral(state.lateral_error, state.lateral_rate)
        aligned = (
            np.hypot(*state.lateral_error) <= self.align_radius_m
            and np.hypot(*state.lateral_rate) <= self.align_speed_mps
        )
        self.aligned_ticks = self.aligned_ticks + 1 if aligned else 0
        if not self.engaged and self.aligned_ticks > self.hold_ticks:
            self.engaged = True
            self.policy.reset(1)
        if not self.engaged:
            return Decision(enu_to_ned([*v_xy, 0.0]), "wait", "aligning")
        v_z = float(self.policy.act(obs.astype(np.float32))[0])
        return Decision(enu_to_ned([*v_xy, v_z]), "policy", f"engaged: h={state.h:.3f} m")

    def lateral(self, error: np.ndarray, rate: np.ndarray) -> np.ndarray:
        """The paper's SE(2) PID v_xy = Kp e + Ki int(e) + Kd de/dt with the vehicle's gains, norm-limited."""
        g = self.gains
        self.integral = np.clip(self.integral + error * self.dt, -g.lateral_integral_max, g.lateral_integral_max)
        v = g.lateral_kp * error + g.lateral_ki * self.integral + g.lateral_kd * rate
        speed = float(np.hypot(*v))
        return v * min(1.0, g.lateral_speed_max / max(speed, 1e-12))


@dataclass
class FlightResult:
    """How a flight ended and what the node did."""

    outcome: str
    """'landed', 'timeout' (failsafe or hold until max_duration_s), 'mode_refused', 'arming_refused',
    'mode_changed' or 'interrupted'."""
    events: list[str]
    ticks: int = 0
    failsafe_ticks: int = 0
    policy_ticks: int = 0
    setpoints: list[tuple[float, str, np.ndarray]] = field(default_factory=list)
    """(time, decision mode, NED velocity) of every setpoint sent."""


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


class Link:
    """A pymavlink connection: non-blocking receive into Telemetry, velocity setpoints and commands out."""

    def __init__(self, connect: str, source_system: int = 1, baud: int = 115200) -> None:
        self.conn = open_connection(connect, source_system, COMPANION_COMPONENT, baud)
        self.start = time.monotonic()

    def poll(self, tel: Telemetry, now: float) -> None:
        """Absorb every message waiting on the socket."""
        while (msg := self.conn.recv_match(blocking=False)) is not None:
            tel.absorb(msg, now)

    def send_velocity(self, tel: Telemetry, v_ned: np.ndarray) -> None:
        boot_ms = int((time.monotonic() - self.start) * 1000) & 0xFFFFFFFF
        self.conn.mav.set_position_target_local_ned_send(
            boot_ms,
            *tel.target,
            MAV_FRAME_LOCAL_NED,
            VELOCITY_ONLY_MASK,
            0.0,
            0.0,
            0.0,
            float(v_ned[0]),
            float(v_ned[1]),
            float(v_ned[2]),
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        )

    def command(self, tel: Telemetry, command: int, *params: float) -> None:
        values = [float(p) for p in params] + [0.0] * (7 - len(params))
        self.conn.mav.command_long_send(*tel.target, command, 0, *values)

    def close(self) -> None:
        self.conn.close()


class OffboardNode:
    """The flight: wait for the autopilot, take GUIDED/OFFBOARD, arm if asked, then land at the control rate."""

    def __init__(self, link: Link, commander: Commander, cfg: DeployConfig, log: Callable[[str], None] = print) -> None:
        self.link = link
        self.commander = commander
        self.cfg = cfg
        self.log = log
        self.tel = Telemetry()
        self.result = FlightResult("timeout", [])

    def _event(self, text: str) -> None:
        self.result.events.append(text)
        self.log(text)

    def _send(self, decision: Decision, fresh: bool) -> None:
        v = guard_setpoint(decision.v_ned, fresh)
        self.link.send_velocity(self.tel, v)
        self.result.setpoints.append((time.monotonic(), decision.mode, v))

    def _hold_until(self, done: Callable[[], bool], timeout: float) -> bool:
        """Stream hold setpoints at the control rate until done() or the timeout (PX4 wants a stream before
        OFFBOARD; both autopilots want one while waiting)."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            self.link.poll(self.tel, time.monotonic())
            if done():
                return True
            self._send(Decision(np.zeros(3), "wait", "hold"), fresh=False)
            time.sleep(self.commander.dt)
        return False

    def flavour(self) -> str:
        if self.cfg.autopilot != "auto":
            return self.cfg.autopilot
        return "px4" if self.tel.autopilot == MAV_AUTOPILOT_PX4 else "ardupilot"

    def in_offboard_mode(self) -> bool:
        if self.flavour() == "px4":
            return (self.tel.custom_mode >> 16) & 0xFF == PX4_MAIN_OFFBOARD
        return self.tel.custom_mode == ARDUCOPTER_GUIDED

    def _request(self, command: int, params: tuple[float, ...], done: Callable[[], bool], what: str) -> bool:
        """Send a COMMAND_LONG, then hold until done(); a denial or silence is reported."""
        self.tel.acks.pop(command, None)
        self.link.command(self.tel, command, *params)
        refused = lambda: self.tel.acks.get(command, MAV_RESULT_ACCEPTED) != MAV_RESULT_ACCEPTED  # noqa: E731
        if self._hold_until(lambda: done() or refused(), self.cfg.command_timeout_s) and not refused():
            return True
        result = self.tel.acks.get(command)
        said = "no answer" if result is None else f"MAV_RESULT {result}"
        self._event(f"the autopilot refused {what} ({said} within {self.cfg.command_timeout_s:.1f} s); holding")
        return False

    def connect(self) -> bool:
        """Wait for the HEARTBEAT, then take the offboard mode and make sure the vehicle is armed."""
        deadline = time.monotonic() + self.cfg.heartbeat_timeout_s
        while self.tel.heartbeat_time is None:
            if time.monotonic() > deadline:
                raise WavelanderError(
                    f"no HEARTBEAT from an autopilot on {self.cfg.connect} within {self.cfg.heartbeat_timeout_s} s",
                    fix="check the connection string and that the autopilot streams to this address",
                )
            self.link.poll(self.tel, time.monotonic())
            time.sleep(0.01)
        flavour = self.flavour()
        self._event(f"autopilot: {flavour} (system {self.tel.target[0]}), armed={self.tel.armed}")
        self._hold_until(lambda: False, 0.5)
        if not self.in_offboard_mode():
            mode = (PX4_MAIN_OFFBOARD, 0) if flavour == "px4" else (ARDUCOPTER_GUIDED, 0)
            name = "OFFBOARD" if flavour == "px4" else "GUIDED"
            if not self._request(
                MAV_CMD_DO_SET_MODE,
                (MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, *mode),
                self.in_offboard_mode,
                f"the {name} mode",
            ):
                self.result.outcome = "mode_refused"
                return False
            self._event(f"mode {name} taken")
        if not self.tel.armed:
            if not self.cfg.arm:
                self.result.outcome = "arming_refused"
                self._event("the vehicle is disarmed and arming was not requested (--arm); holding")
                return False
            if not self._request(MAV_CMD_COMPONENT_ARM_DISARM, (1,), lambda: self.tel.armed, "arming"):
                self.result.outcome = "arming_refused"
                return False
            self._event("armed")
        return True

    def fly(self) -> FlightResult:
        """Connect, then land: one decision per control period until touchdown, a mode change or the limit.

        Ctrl-C leaves the vehicle holding: an autopilot keeps flying the last velocity setpoint for a while
        (ArduPilot GUIDED for 3 s), which must not be a descent.
        """
        try:
            if self.connect():
                self._land()
        except KeyboardInterrupt:
            for _ in range(3):
                self._send(Decision(np.zeros(3), "wait", "interrupted"), fresh=False)
            self._event("interrupted: zero-velocity setpoints sent, the vehicle holds")
            self.result.outcome = "interrupted"
            raise
        return self.result

    def _land(self) -> None:
        dt = self.commander.dt
        start = next_tick = time.monotonic()
        last_kind = ""
        while time.monotonic() - start < self.cfg.max_duration_s:
            now = time.monotonic()
            self.link.poll(self.tel, now)
            if self.tel.landed:
                self._event(f"touchdown reported by the autopilot after {now - start:.2f} s; disarming")
                self._send(Decision(np.zeros(3), "wait", "landed"), fresh=False)
                self.link.command(self.tel, MAV_CMD_COMPONENT_ARM_DISARM, 0)
                self.result.outcome = "landed"
                return
            if self.tel.heartbeat_time is not None and not self.in_offboard_mode():
                self._event("the autopilot left the offboard mode (pilot override?); the node stops commanding")
                self.result.outcome = "mode_changed"
                return
            decision = self.commander.tick(self.tel, now)
            kind = f"{decision.mode}: {decision.reason.split(':')[0]}"
            if kind != last_kind:
                self._event(f"{decision.mode}: {decision.reason}")
                last_kind = kind
            self._send(decision, fresh=decision.mode != "failsafe")
            self.result.ticks += 1
            self.result.failsafe_ticks += decision.mode == "failsafe"
            self.result.policy_ticks += decision.mode == "policy"
            next_tick = max(next_tick + dt, time.monotonic() - dt)  # after a stall, no burst of catch-up ticks
            time.sleep(max(0.0, next_tick - time.monotonic()))
        self._event(f"no touchdown within {self.cfg.max_duration_s:.0f} s; holding")
        self._send(Decision(np.zeros(3), "wait", "timeout"), fresh=False)


def gear_offset(config: RootConfig) -> np.ndarray:
    """p_body->gear: the configured offset, or the lowest landing-gear point of the composed vehicle model."""
    if config.deploy.gear_offset_m is not None:
        return np.asarray(config.deploy.gear_offset_m, dtype=float)
    from wavelander.sim.vehicle import load_vehicle

    return load_vehicle(config.vehicle, config.eval.physics_dt).gear_point


def build_commander(config: RootConfig, log: Callable[[str], None] = print) -> Commander:
    """The node's decision core for a composed config: its policy (checked against control_dt), gains and the
    evaluation's lateral-alignment rule."""
    from wavelander.policy import load_policy

    cfg = config.deploy
    policy = load_policy(cfg.policy, config.output_dir)
    if abs(policy.control_dt - config.control_dt) > 1e-9:
        raise WavelanderError(
            f"the policy was trained at control_dt={policy.control_dt} s, this run uses {config.control_dt} s",
            fix=f"run with control_dt={policy.control_dt}",
        )
    e = config.eval
    commander = Commander(
        cfg,
        policy,
        config.vehicle,
        gear_offset(config),
        config.control_dt,
        e.align_radius_m,
        e.align_speed_mps,
        e.align_hold_s,
    )
    smooth, rates = commander.filter.lag_s
    log(
        f"tag filter lag at {cfg.tag_period_s * 1000:.0f} ms per measurement: {smooth * 1000:.0f} ms on h and tilt, "
        f"{rates * 1000:.0f} ms on their rates"
    )
    return commander


def build_node(config: RootConfig, log: Callable[[str], None] = print) -> OffboardNode:
    """The node of a composed config, on the link config.deploy.connect."""
    cfg = config.deploy
    return OffboardNode(Link(cfg.connect, baud=cfg.baud), build_commander(config, log), cfg, log)


def write_flight(result: FlightResult, ctx: Any) -> dict:
    """flight.json in the run folder and the flight's counts as MLflow metrics."""
    summary = {
        "outcome": result.outcome,
        "events": result.events,
        "ticks": result.ticks,
        "policy_ticks": result.policy_ticks,
        "failsafe_ticks": result.failsafe_ticks,
        "setpoints": len(result.setpoints),
        "stale_descents": sum(1 for _, mode, v in result.setpoints if mode == "failsafe" and v[2] > 0),
    }
    path = ctx.run_dir / "flight.json"
    path.write_text(json.dumps(summary, indent=2))
    ctx.log_metrics({k: float(v) for k, v in summary.items() if isinstance(v, int)})
    ctx.log_artifact(path)
    return summary


def fly(
    config: RootConfig,
    ctx: Any,
    connect: str | None = None,
    policy: str | None = None,
    autopilot: str | None = None,
    arm: bool | None = None,
    failsafe: str | None = None,
    camera: str | None = None,
) -> None:
    """Stage `fly`: land with the exported policy over the MAVLink link of config.deploy; each option given (not
    None) overrides the config field of the same name. With deploy.camera set, the tag comes from that camera in
    this process instead of LANDING_TARGET."""
    options = {
        "connect": connect,
        "policy": policy,
        "autopilot": autopilot,
        "arm": arm,
        "failsafe": failsafe,
        "camera": camera,
    }
    for key, value in options.items():
        if value is not None:
            setattr(config.deploy, key, value)
    node = build_node(config, ctx.console.print)
    camera = None
    if config.deploy.camera is not None:
        from wavelander.deploy.camera import CameraTagSource

        camera = CameraTagSource(config.deploy)
        camera.feed(node.tel)
    try:
        result = node.fly()
    finally:
        node.link.close()
        if camera is not None:
            camera.stop.set()
            ctx.console.print(f"camera: tag found in {camera.detections} of {camera.frames} frames")
    summary = write_flight(result, ctx)
    if result.outcome in ("mode_refused", "arming_refused"):
        raise WavelanderError(f"no landing: {result.events[-1]}", fix="check the autopilot's mode and arming checks")
    ctx.console.print(f"flight outcome: {summary['outcome']} ({summary['policy_ticks']} policy ticks)")
