"""`wavelander sim-mavlink`: MAVLink-in-the-loop against our own MuJoCo vehicle model (not ArduPilot or PX4 SITL).

No autopilot SITL binary can be installed here, so this endpoint stands in for one at the MAVLink interface a
companion computer or ground station uses, posing as PX4 or ArduCopter (`autopilot_faces`: their mode, setpoint,
arming and landing rules) with the telemetry their clients expect (`telemetry_messages`). What it implements and
what it does not, message by message: wavelander/deploy/README.md.

The clock starts when a client first speaks (its first HEARTBEAT, or any message from a client that sends none):
until then the vehicle waits where it starts and only the streams go out. After touchdown the vehicle rests on
the pad and the endpoint stays up until it is disarmed (by the client, or by the autopilot's own auto-disarm),
then lingers so that the disarmed HEARTBEAT gets out. Latency and loss apply to every message in both
directions. The vehicle runs in real time.
"""

from __future__ import annotations

import heapq
import itertools
import threading
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from wavelander.config.deploy import MavlinkSimConfig
from wavelander.deploy import telemetry_messages as tm
from wavelander.deploy.autopilot_faces import (
    FORCE_ARM_DISARM,
    PX4_OFFBOARD_LOSS_S,
    PX4_OFFBOARD_STREAM_S,
    SetpointVerdict,
    face,
    mavlink,
)
from wavelander.deploy.endpoint_report import EndpointReport
from wavelander.deploy.frames import (
    enu_to_ned,
    flu_to_frd,
    ned_to_enu,
    rotation_enu_flu_to_ned_frd,
    small_rotation,
)
from wavelander.deploy.loop import true_tag
from wavelander.deploy.mavlink import encode_landing_target, open_connection
from wavelander.deploy.plant import Plant

M = mavlink
REQUESTS = {
    M.MAV_CMD_REQUEST_MESSAGE: None,
    M.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES: M.MAVLINK_MSG_ID_AUTOPILOT_VERSION,
    M.MAV_CMD_GET_HOME_POSITION: M.MAVLINK_MSG_ID_HOME_POSITION,
}
"""Commands that ask for one message: the id it names in param1 (None), or the one the legacy command means."""
PHYSICS_SLICE_S = 0.02
"""At most this much simulated time per pass of the serving loop: on a loaded CPU the vehicle falls behind real
time rather than the link going silent (a client drops a system after 3 s without a HEARTBEAT)."""
STATUSTEXT_REPEAT_S = 1.0
"""The same STATUSTEXT goes out at most once per this long (a rejected 20 Hz stream would flood the link)."""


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
        self.conn = open_connection(cfg.connect, system=1, component=M.MAV_COMP_ID_AUTOPILOT1)
        self.face = face(cfg.autopilot)
        lat, lon, alt = (float(c) for c in cfg.origin)
        self.origin = (lat, lon, alt)
        self.armed = cfg.start_armed
        self.custom_mode = self.face.initial_mode
        self.setpoint = np.zeros(3)
        self.setpoint_time = -np.inf
        self.stream_time = -np.inf
        """When the last usable setpoint arrived (PX4's offboard proof of life)."""
        self.client: tuple[int, int] = (0, 0)
        self.clock_start: float | None = None
        self.landed_at: float | None = None
        self.disarmed_at: float | None = None
        self.report = EndpointReport()
        self._queue: list[tuple[float, int, str, Any]] = []
        self._order = itertools.count()
        self._said: dict[str, float] = {}
        self._track_due = 0.0
        self._now = 0.0
        """Seconds since serve() started (the boot time of time_boot_ms and of the stream schedule)."""
        self.period = self._default_periods()
        self._due = dict.fromkeys(self.period, 0.0)

    def _default_periods(self) -> dict[int, float | None]:
        """Stream periods (s) per message id, as the imitated autopilot streams them to a companion; None: only
        on request. SET_MESSAGE_INTERVAL changes them."""
        cfg = self.cfg
        hz = {
            M.MAVLINK_MSG_ID_HEARTBEAT: 1.0,
            M.MAVLINK_MSG_ID_SYS_STATUS: 1.0,
            M.MAVLINK_MSG_ID_EXTENDED_SYS_STATE: 1.0,
            M.MAVLINK_MSG_ID_BATTERY_STATUS: 1.0,
            M.MAVLINK_MSG_ID_GPS_RAW_INT: 5.0,
            M.MAVLINK_MSG_ID_LOCAL_POSITION_NED: cfg.position_rate_hz,
            M.MAVLINK_MSG_ID_GLOBAL_POSITION_INT: cfg.position_rate_hz,
            M.MAVLINK_MSG_ID_ATTITUDE: cfg.attitude_rate_hz,
            M.MAVLINK_MSG_ID_ATTITUDE_QUATERNION: cfg.attitude_rate_hz if self.face.name == "px4" else None,
            M.MAVLINK_MSG_ID_POSITION_TARGET_LOCAL_NED: 10.0,
            M.MAVLINK_MSG_ID_HOME_POSITION: 0.5 if self.face.streams_home else None,
            M.MAVLINK_MSG_ID_LANDING_TARGET: cfg.tag_rate_hz,
            M.MAVLINK_MSG_ID_AUTOPILOT_VERSION: None,
        }
        return {k: None if v is None else 1.0 / v for k, v in hz.items()}

    def offboard(self) -> bool:
        return self.custom_mode == self.face.offboard_mode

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
                if dropout is None or self.clock(now) < dropout:
                    self.conn.mav.send(msg)
            else:
                self._handle(msg, self.clock(now))

    def clock(self, now: float) -> float:
        """Seconds since the client's first message (0 before it)."""
        return 0.0 if self.clock_start is None else now - self.clock_start

    def _say(self, now: float, text: str, severity: int = M.MAV_SEVERITY_CRITICAL) -> None:
        """STATUSTEXT to the client, as the autopilot reports a refusal or a failsafe."""
        if text not in self.report.problems:
            self.report.problems.append(text)
        if now - self._said.get(text, -np.inf) >= STATUSTEXT_REPEAT_S:
            self._said[text] = now
            self._later(now, "out", self.conn.mav.statustext_encode(severity, text.encode()[:50]))

    def _ours(self, msg: Any) -> bool:
        """Addressed to this vehicle (system 1, its autopilot) or broadcast."""
        return msg.target_system in (0, 1) and getattr(msg, "target_component", 0) in (0, M.MAV_COMP_ID_AUTOPILOT1)

    def _handle(self, msg: Any, t: float) -> None:
        kind = msg.get_type()
        self.client = (msg.get_srcSystem(), msg.get_srcComponent())
        if kind == "SET_POSITION_TARGET_LOCAL_NED" and self._ours(msg):
            self._setpoint(msg, t)
        elif kind in ("COMMAND_LONG", "COMMAND_INT") and self._ours(msg):
            result = self._command(msg, t) if _finite_parameters(msg) else self._refuse_nonfinite(kind)
            self.report.commands.append((msg.command, result))
            self._ack(msg.command, result)
        elif kind == "SET_MODE" and msg.target_system in (0, 1):
            result = self._set_mode(msg.base_mode, msg.custom_mode, t)
            ack = M.MAVLINK_MSG_ID_SET_MODE if self.face.name == "ardupilot" else M.MAV_CMD_DO_SET_MODE
            self._ack(ack, result)
        elif kind == "PING" and msg.target_system == 0:
            reply = self.conn.mav.ping_encode(msg.time_usec, msg.seq, *self.client)
            self._later(self._now, "out", reply)

    def _refuse_nonfinite(self, kind: str) -> int:
        """A command with an infinite parameter: no autopilot acts on it, and rounding it would raise."""
        self.report.commands_nonfinite += 1
        self._say(self._now, f"{kind} parameter not finite")
        return M.MAV_RESULT_DENIED

    def _ack(self, command: int, result: int) -> None:
        self._later(self._now, "out", self.conn.mav.command_ack_encode(command, result, 0, 0, *self.client))

    def _attitude(self) -> tuple[np.ndarray, float]:
        """The FRD body in NED and the yaw, from the plant."""
        _, _, rotation, _ = self.plant.vehicle()
        r_ned_frd = rotation_enu_flu_to_ned_frd(rotation)
        return r_ned_frd, float(np.arctan2(r_ned_frd[1, 0], r_ned_frd[0, 0]))

    def _setpoint(self, msg: Any, t: float) -> None:
        verdict = self.face.setpoint(msg, *self._attitude())
        if verdict.velocity_ned is not None and not np.isfinite(verdict.velocity_ned).all():
            self.report.setpoints_nonfinite += 1
            verdict = SetpointVerdict(None, "SET_POSITION_TARGET_LOCAL_NED velocity not finite")
        if verdict.velocity_ned is None:
            self.report.setpoints_rejected += 1
            self._say(self._now, verdict.problem)
            if verdict.stops_vehicle and self.offboard():
                self.setpoint, self.setpoint_time = np.zeros(3), t
            return
        if self.face.name == "ardupilot" and not self.offboard():
            self.report.setpoints_ignored += 1
            return
        self.stream_time = t
        self.setpoint, self.setpoint_time = verdict.velocity_ned, t
        self.report.setpoints_accepted += 1
        self.report.descent_setpoints += int(verdict.velocity_ned[2] > 0)

    def _set_mode(self, base_mode: int, custom_mode: int, t: float) -> int:
        if self.cfg.refuse_mode or not int(base_mode) & M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED:
            return M.MAV_RESULT_DENIED
        entering_offboard = custom_mode == self.face.offboard_mode
        if entering_offboard and self.face.name == "px4" and t - self.stream_time >= PX4_OFFBOARD_STREAM_S:
            self._say(self._now, "Switching to Offboard is currently not available")
            return M.MAV_RESULT_TEMPORARILY_REJECTED
        if entering_offboard and not self.offboard() and self.face.name == "ardupilot":
            self.setpoint, self.setpoint_time = np.zeros(3), t  # GUIDED starts by holding position
        self.custom_mode = custom_mode
        return M.MAV_RESULT_ACCEPTED

    def _command(self, msg: Any, t: float) -> int:
        command = msg.command
        param1, param2, param3 = (_number(getattr(msg, f"param{i}")) for i in (1, 2, 3))
        if command == M.MAV_CMD_DO_SET_MODE:
            return self._set_mode(int(param1), self.face.mode_from_command(param2, param3), t)
        if command == M.MAV_CMD_NAV_LAND:
            self.custom_mode = self.face.land_mode
            return M.MAV_RESULT_ACCEPTED
        if command == M.MAV_CMD_COMPONENT_ARM_DISARM:
            return self._arm_disarm(param1, param2, t)
        if command in REQUESTS:
            wanted = REQUESTS[command] or round(param1)
            message = tm.vehicle_message(self, wanted, self._now) if wanted in self.period else None
            if message is None:
                return M.MAV_RESULT_UNSUPPORTED
            self._later(self._now, "out", message)
            return M.MAV_RESULT_ACCEPTED
        if command == M.MAV_CMD_SET_MESSAGE_INTERVAL:
            wanted, interval_us = round(param1), param2
            if wanted not in self.period:
                return M.MAV_RESULT_UNSUPPORTED
            default = self._default_periods()[wanted]
            self.period[wanted] = None if interval_us < 0 else default if interval_us == 0 else interval_us * 1e-6
            self._due[wanted] = self._now
            return M.MAV_RESULT_ACCEPTED
        if command == M.MAV_CMD_GET_MESSAGE_INTERVAL:
            wanted = round(param1)
            period = self.period.get(wanted)
            interval = 0 if wanted not in self.period else -1 if period is None else round(period * 1e6)
            self._later(self._now, "out", self.conn.mav.message_interval_encode(wanted, interval))
            return M.MAV_RESULT_ACCEPTED
        return M.MAV_RESULT_UNSUPPORTED

    def _arm_disarm(self, param1: float, param2: float, t: float) -> int:
        """Arming and disarming by the autopilots' rules: a disarm in the air only with the force code."""
        if round(param1) == 1:
            if self.cfg.refuse_arm:
                return M.MAV_RESULT_DENIED
            self.armed = True
            return M.MAV_RESULT_ACCEPTED
        if not self.armed:
            return M.MAV_RESULT_ACCEPTED
        if self.plant.touchdown is None and round(param2) != FORCE_ARM_DISARM:
            self._say(self._now, "Disarming denied: not landed")
            return self.face.disarm_refused_result
        self._disarm(t, "client")
        return M.MAV_RESULT_ACCEPTED

    def _disarm(self, t: float, by: str) -> None:
        self.armed = False
        if self.plant.touchdown is not None:
            self.disarmed_at, self.report.disarmed_by = t, by

    def _command_velocity(self, t: float) -> np.ndarray:
        """ENU velocity the vehicle flies now: the landing descent in the land mode, the setpoint while valid in
        the offboard mode, else hold."""
        if self.custom_mode == self.face.land_mode:
            return np.array([0.0, 0.0, -self.face.land_speed_mps])
        if self.offboard() and t - self.setpoint_time <= self.cfg.setpoint_timeout_s:
            return ned_to_enu(self.setpoint)
        self.report.holds += 1
        return np.zeros(3)

    def _fly(self, t: float) -> None:
        """Physics up to t, then the autopilot's own reactions: PX4's offboard loss, touchdown, auto-disarm."""
        if self.face.name == "px4" and self.offboard() and t - self.stream_time > PX4_OFFBOARD_LOSS_S:
            self.custom_mode = self.face.hold_mode
            self._say(self._now, "Failsafe: offboard control lost, holding")
        until = min(t, self.plant.time + PHYSICS_SLICE_S)
        while self.plant.touchdown is None and self.plant.time + self.plant.dt <= until:
            v = self._command_velocity(t) if self.armed else np.zeros(3)
            self.plant.step(v, motors=self.armed)
            if self.plant.time >= self._track_due:
                self._track_due = self.plant.time + 0.1
                position, _, rotation, _ = self.plant.vehicle()
                h = (position + rotation @ self.gear_point)[2] - self.plant.pad()[0][2]
                self.report.track.append((self.plant.time, float(h), float(v[2])))
        if self.plant.touchdown is not None and self.landed_at is None:
            self.landed_at = t
            self.report.touchdown = self.plant.touchdown
            self._due[M.MAVLINK_MSG_ID_EXTENDED_SYS_STATE] = self._now  # the landed state goes out at once
            if not self.armed:
                self.disarmed_at = t
        landed_s = None if self.landed_at is None else t - self.landed_at
        if self.armed and landed_s is not None and landed_s >= self.face.auto_disarm_s(self.custom_mode):
            self._disarm(t, "autopilot")

    def state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity (NED), FRD-in-NED rotation and FRD rates; at rest once landed."""
        position, velocity, rotation, omega = self.plant.vehicle()
        if self.plant.touchdown is not None:
            velocity, omega = np.zeros(3), np.zeros(3)
        return enu_to_ned(position), enu_to_ned(velocity), rotation, flu_to_frd(omega)

    def _publish(self, now: float) -> None:
        for msg_id, period in self.period.items():
            if period is not None and now >= self._due[msg_id]:
                self._due[msg_id] = now + period
                message = tm.vehicle_message(self, msg_id, now)
                if message is not None:
                    self._later(now, "out", message)

    def landing_target(self) -> Any:
        """The pad seen from the body (FRD), as a camera process running the tag estimator would report it
        (None when the tag is not seen)."""
        seen = self.measure(self.plant)
        if seen is None:
            return None
        r_body_pad, p_body = seen
        p_body = p_body + self.rng.normal(0.0, self.cfg.tag_noise_m, 3)
        r_body_pad = r_body_pad @ small_rotation(self.rng.normal(0.0, self.cfg.tag_noise_rad, 3))
        return encode_landing_target(self.conn.mav, int(self.plant.time * 1e6), r_body_pad, p_body)

    def serve(self, stop: threading.Event | None = None, linger_s: float = 1.0) -> EndpointReport:
        """Run in real time: wait (at most duration_s) for a client, then serve until duration_s on its clock,
        `stop`, or linger_s after the vehicle is disarmed on the pad."""
        try:
            if self.perception is not None:
                self.measure = self.perception()
            boot = time.monotonic()
            while True:
                self._now = now = time.monotonic() - boot
                t = self.clock(now)
                waited = now if self.clock_start is None else t
                if (stop is not None and stop.is_set()) or waited > self.cfg.duration_s:
                    break
                if self.disarmed_at is not None and t - self.disarmed_at > linger_s:
                    break
                while (msg := self.conn.recv_match(blocking=False)) is not None:
                    if msg.get_type() == "BAD_DATA":
                        continue
                    if self.clock_start is None:
                        self.clock_start = now
                        self.report.client_at = now
                    self._later(now, "in", msg)
                self._deliver(now)
                if self.clock_start is not None:
                    self._fly(self.clock(now))
                self._publish(now)
                time.sleep(0.0005)
        finally:
            # The renderer's GL context belongs to this thread and must be freed here, before the interpreter's
            # teardown terminates the EGL display.
            close = getattr(self.measure, "close", None)
            if close is not None:
                close()
            self.conn.close()
        self.report.touchdown = self.plant.touchdown
        return self.report


def _finite_parameters(msg: Any) -> bool:
    """No parameter of a COMMAND_LONG (param1-7) or COMMAND_INT (param1-4, z) is infinite; NaN is "unused"."""
    values = [getattr(msg, name, 0.0) for name in (*(f"param{i}" for i in range(1, 8)), "z")]
    return not any(isinstance(v, float) and np.isinf(v) for v in values)


def _number(value: float) -> float:
    """A command parameter, NaN (MAVSDK's "unused") read as 0."""
    return 0.0 if np.isnan(value) else float(value)
