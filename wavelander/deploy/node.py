"""The MAVLink offboard node (stage `fly`) that lands with an exported policy above ArduPilot or PX4.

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

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from wavelander import atomic
from wavelander.config import RootConfig
from wavelander.config.deploy import DeployConfig
from wavelander.deploy.commander import Commander, Decision, build_commander, guard_setpoint
from wavelander.deploy.mavlink import (
    ARDUCOPTER_GUIDED,
    COMPANION_COMPONENT,
    MAV_AUTOPILOT_PX4,
    MAV_CMD_COMPONENT_ARM_DISARM,
    MAV_CMD_DO_SET_MODE,
    MAV_FRAME_LOCAL_NED,
    MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
    MAV_RESULT_ACCEPTED,
    PX4_MAIN_OFFBOARD,
    VELOCITY_ONLY_MASK,
    open_connection,
)
from wavelander.deploy.telemetry import Telemetry
from wavelander.errors import WavelanderError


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
    nonfinite_telemetry: int = 0
    """State messages dropped for a non-finite field (Telemetry.nonfinite)."""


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
        """'px4' or 'ardupilot': the configured autopilot, else the one the heartbeat names."""
        if self.cfg.autopilot != "auto":
            return self.cfg.autopilot
        return "px4" if self.tel.autopilot == MAV_AUTOPILOT_PX4 else "ardupilot"

    def in_offboard_mode(self) -> bool:
        """Whether the autopilot is in GUIDED (ArduPilot) or OFFBOARD (PX4)."""
        if self.flavour() == "px4":
            return (self.tel.custom_mode >> 16) & 0xFF == PX4_MAIN_OFFBOARD
        return self.tel.custom_mode == ARDUCOPTER_GUIDED

    def _request(self, command: int, params: tuple[float, ...], done: Callable[[], bool], what: str) -> bool:
        """Send a COMMAND_LONG, then hold until done(); resend it while the autopilot is silent, up to
        command_attempts times; a denial, or silence after the last attempt, is reported."""
        self.tel.acks.pop(command, None)
        refused = lambda: self.tel.acks.get(command, MAV_RESULT_ACCEPTED) != MAV_RESULT_ACCEPTED  # noqa: E731
        for confirmation in range(self.cfg.command_attempts):
            self.link.command(self.tel, command, *params, confirmation=confirmation)
            if self._hold_until(lambda: done() or refused(), self.cfg.command_timeout_s):
                if not refused():
                    return True
                break
        result = self.tel.acks.get(command)
        waited = (confirmation + 1) * self.cfg.command_timeout_s
        if result is None:  # the request or its ack was lost: nothing says the autopilot refused
            self._event(f"no answer from the autopilot to {what} within {waited:.1f} s; holding")
        else:
            self._event(f"the autopilot refused {what} (MAV_RESULT {result} within {waited:.1f} s); holding")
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
        finally:
            self.result.nonfinite_telemetry = self.tel.nonfinite
            if self.tel.nonfinite:
                count = self.tel.nonfinite
                self._event(f"{count} telemetry message(s) with a non-finite field or a zero tag quaternion dropped")
        return self.result

    def _land(self) -> None:
        dt = self.commander.dt
        start = next_tick = time.monotonic()
        last_kind = ""
        while time.monotonic() - start < self.cfg.max_duration_s:
            now = time.monotonic()
            self.link.poll(self.tel, now)
            if self.tel.landed:
                since = now - start  # the node's own clock, from its first tick: not the simulated episode's time
                self._event(f"touchdown reported by the autopilot {since:.2f} s after this node started; disarming")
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


def build_node(
    config: RootConfig, log: Callable[[str], None] = print, commander: Commander | None = None
) -> OffboardNode:
    """The node of a composed config, on the link config.deploy.connect (with `commander`, or the one
    build_commander makes)."""
    cfg = config.deploy
    commander = commander if commander is not None else build_commander(config, log)
    return OffboardNode(Link(cfg.connect, baud=cfg.baud), commander, cfg, log)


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
        "nonfinite_telemetry": result.nonfinite_telemetry,
    }
    path = ctx.run_dir / "flight.json"
    atomic.write_json(path, summary)
    ctx.log_metrics({k: float(v) for k, v in summary.items() if isinstance(v, int)})
    ctx.log_artifact(path)
    return summary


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
        """One velocity-only SET_POSITION_TARGET_LOCAL_NED to the vehicle."""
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

    def command(self, tel: Telemetry, command: int, *params: float, confirmation: int = 0) -> None:
        """One COMMAND_LONG to the vehicle, unused parameters zero; confirmation counts retransmissions."""
        values = [float(p) for p in params] + [0.0] * (7 - len(params))
        self.conn.mav.command_long_send(*tel.target, command, confirmation, *values)

    def close(self) -> None:
        """Close the connection."""
        self.conn.close()
