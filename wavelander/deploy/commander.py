"""The node's decisions from telemetry (`Commander`), free of I/O so that every rule is testable without a socket."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from wavelander.config import RootConfig
from wavelander.config.deploy import DeployConfig
from wavelander.config.vehicle import VehicleConfig
from wavelander.control.cascade import Gains, lateral_velocity_reference
from wavelander.deploy.estimator import PadFilter, pad_geometry
from wavelander.deploy.frames import enu_to_ned
from wavelander.deploy.telemetry import Telemetry
from wavelander.landing.observation import build_observation, pad_angles


class Policy(Protocol):
    """What the node needs of an exported policy (wavelander.landing.policy.ExportedPolicy)."""

    observation: str
    """The observation kind it was trained on (landing/observation.py)."""

    def reset(self, n: int) -> None:
        """Start n fresh episodes (zero recurrent state)."""

    def act(self, obs: np.ndarray) -> np.ndarray:
        """Raw vertical velocity command [n] for observations [n, entries of its kind]."""


@dataclass(frozen=True)
class Decision:
    """One control tick's output: the NED velocity setpoint and why."""

    v_ned: np.ndarray
    mode: str
    """'failsafe', 'wait' (fresh but not yet allowed to descend: warming up or aligning) or 'policy'."""
    reason: str = ""


def guard_setpoint(v_ned: np.ndarray, fresh: bool) -> np.ndarray:
    """The last line of defence: a setpoint built without a fresh estimate never descends (NED z > 0), and a
    non-finite component is never sent (it becomes 0: hold on that axis)."""
    v = np.array(v_ned, dtype=float)
    v[~np.isfinite(v)] = 0.0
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
        self.gains = Gains.from_config(gains)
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
        self.previous_angles: np.ndarray | None = None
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
        return Decision(guard_setpoint(enu_to_ned(np.array([0.0, 0.0, climb])), fresh=False), "failsafe", reason)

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
        assert tel.tag_time is not None  # staleness() found a fresh tag
        state = self.filter.predict(min(now - tel.tag_time, self.cfg.tag_timeout_s))
        h, hdot = np.array([state.h]), np.array([state.hdot])
        pad_quat = state.pad_quat[None]
        if self.previous_angles is None:
            self.previous_angles = pad_angles(pad_quat)
        obs, self.previous_angles = build_observation(
            h, hdot, pad_quat, self.previous_angles, self.dt, self.policy.observation
        )
        pad_velocity = tel.velocity[:2] + state.lateral_rate
        v_xy = self.lateral(state.lateral_error, state.lateral_rate, pad_velocity)
        aligned = (
            np.hypot(*state.lateral_error) <= self.align_radius_m
            and np.hypot(*state.lateral_rate) <= self.align_speed_mps
        )
        self.aligned_ticks = self.aligned_ticks + 1 if aligned else 0
        if not self.engaged and self.aligned_ticks > self.hold_ticks:
            self.engaged = True
            self.policy.reset(1)
        if not self.engaged:
            return Decision(enu_to_ned(np.array([*v_xy, 0.0])), "wait", "aligning")
        v_z = float(self.policy.act(obs.astype(np.float32))[0])
        if not np.isfinite(v_z):
            return self.failsafe(f"policy output is non-finite ({v_z}) for observation {obs[0].round(3).tolist()}", now)
        return Decision(enu_to_ned(np.array([*v_xy, v_z])), "policy", f"engaged: h={state.h:.3f} m")

    def lateral(self, error: np.ndarray, rate: np.ndarray, pad_velocity: np.ndarray) -> np.ndarray:
        """The paper's SE(2) PID v_xy = Kp e + Ki int(e) + Kd de/dt with the vehicle's gains, norm-limited, plus
        deploy.pad_velocity_feedforward times the tag-estimated pad velocity: the evaluation cascade's lateral loop
        (which feeds forward the true pad velocity); like the cascade, the integral stands still while the speed
        limit is active (no wind-up)."""
        g = self.gains
        feedforward = self.cfg.pad_velocity_feedforward * pad_velocity
        v, limited = lateral_velocity_reference(error[None], rate[None], self.integral[None], np.zeros((1, 2)), g)
        if not limited[0]:
            self.integral = np.clip(self.integral + error * self.dt, -g.lateral_integral_max, g.lateral_integral_max)
        return v[0] + feedforward


def gear_offset(config: RootConfig) -> np.ndarray:
    """p_body->gear: the configured offset, or the lowest landing-gear point of the composed vehicle model."""
    if config.deploy.gear_offset_m is not None:
        return np.asarray(config.deploy.gear_offset_m, dtype=float)
    from wavelander.sim.vehicle import load_vehicle

    return load_vehicle(config.vehicle, config.eval.physics_dt).gear_point


def build_commander(config: RootConfig, log: Callable[[str], None] = print) -> Commander:
    """The node's decision core for a composed config: its policy (checked against control_dt), gains and the
    evaluation's lateral-alignment rule."""
    from wavelander.landing.policy import choose_policy, load_policy

    cfg = config.deploy
    choice = choose_policy(cfg.policy, config.output_dir, cfg.backend)
    policy = load_policy(str(choice.path), config.output_dir, cfg.backend, config.control_dt)
    if cfg.policy is None:  # the CLI names the policy it resolved before the run
        log(choice.line())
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
