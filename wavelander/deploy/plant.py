"""The vehicle behind `wavelander sim-mavlink`: the evaluation's MuJoCo quadrotor above its wave-driven pad, flown
by the evaluation's CascadedController with its lateral position loop opened (`velocity_loop_gains`): the
autopilot's part of the cascade, tracking a velocity setpoint; the lateral SE(2) loop runs in the offboard node.

The endpoint only needs the small `Plant` interface, so another vehicle model plugs in without touching it.
Touchdown is the first gear-pad contact (wavelander.sim.contact); the plant freezes there, as an evaluation
episode ends there, and reports the evaluation's touchdown metrics (wavelander.landing.touchdown).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Protocol

import numpy as np

from wavelander.config import RootConfig
from wavelander.config.vehicle import VehicleConfig
from wavelander.control.cascade import CascadedController, Gains
from wavelander.landing.episode import check_rates
from wavelander.landing.touchdown import PadFrame, pad_frame, touchdown_metrics
from wavelander.motion.drift import deck_drift
from wavelander.motion.platform import episode_motion
from wavelander.sim.contact import sphere_contacts
from wavelander.sim.scene import BatchScene
from wavelander.sim.vehicle import load_vehicle


def velocity_loop_gains(cfg: VehicleConfig) -> Gains:
    """The vehicle's cascade gains with the lateral position loop opened: zero PID gains, the horizontal setpoint
    fed forward at gain 1 and no speed limit, so that CascadedController tracks a full velocity setpoint."""
    return dataclasses.replace(
        Gains.from_config(cfg), lateral=np.zeros(3), lateral_feedforward=1.0, lateral_speed_max=np.inf
    )


class Plant(Protocol):
    """A vehicle and its pad, advanced one physics step at a time from a world (ENU) velocity setpoint."""

    dt: float
    time: float
    touchdown: dict | None
    """The touchdown metrics once the gear has touched the pad (the plant stops moving then), else None."""
    command: np.ndarray
    """The last velocity setpoint stepped towards (ENU, m/s)."""

    def step(self, v_ref: np.ndarray, motors: bool = True) -> None:
        """Advance one physics step towards the world velocity setpoint v_ref [3] (m/s); motors=False (disarmed)
        cuts the thrust."""

    def vehicle(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Body-origin position [3], world velocity [3], body-to-world rotation [3, 3], body angular velocity [3]."""
        ...

    def pad(self) -> tuple[np.ndarray, np.ndarray]:
        """Pad reference point [3] and pad rotation [3, 3]."""
        ...


class CascadePlant:
    """One evaluation vehicle (wavelander.sim) with the autopilot's velocity loop, above one wave-driven pad."""

    def __init__(
        self,
        config: RootConfig,
        init_height: float,
        init_offset: Sequence[float],
        wave_seed: int,
        duration_s: float,
    ) -> None:
        e = config.eval
        self.dt = e.physics_dt
        self.steps = 0
        self.time = 0.0
        self.touchdown: dict | None = None
        self.command = np.zeros(3)
        """The last velocity setpoint flown (ENU, m/s), for the render's overlay."""
        self.half_size, self.thickness = e.pad_half_size_m, e.pad_thickness_m
        self.success_threshold = e.success_threshold
        self.model = load_vehicle(config.vehicle, self.dt)
        self.scene = BatchScene(self.model, 1, self.half_size, self.thickness, self.dt)
        self.controller = CascadedController(
            self.model, velocity_loop_gains(config.vehicle), 1, self.dt, self.scene.gravity
        )
        _, self.per_wave = check_rates(config, config.wave.dt)
        self.motion = episode_motion(config.seed, config.wave, [wave_seed], duration_s)
        self.drift = deck_drift(config.eval.disturbance)
        qpos = np.zeros((1, 7))
        qpos[0, :2] = init_offset
        qpos[0, 2] = self.motion.pose[0, 0, 0] + init_height - self.model.gear_point[2]
        qpos[0, 3] = 1.0
        qvel = np.zeros((1, 6))
        qvel[0, :2] = self.drift.velocity_at(0.0)
        self.scene.set_state(qpos, qvel)
        self.pad_now = self._pad_at(0)

    def _pad_at(self, step: int) -> PadFrame:
        t = step * self.dt
        pad = pad_frame(
            *self.motion.at(step, self.per_wave), self.drift.position(t)[None], self.drift.velocity_at(t)[None]
        )
        self.scene.set_pads(pad.position, pad.quat)
        return pad

    def vehicle(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Body-origin position, world velocity, body-to-world rotation and body angular velocity."""
        position, rotation, velocity, omega = self.scene.state()
        return position[0], velocity[0], rotation[0], omega[0]

    def pad(self) -> tuple[np.ndarray, np.ndarray]:
        """Pad centre and pad rotation as of the last step."""
        return self.pad_now.position[0].copy(), self.pad_now.rotation[0].copy()

    def step(self, v_ref: np.ndarray, motors: bool = True) -> None:
        """Contact check, then one physics step of the velocity loop towards v_ref (ENU, m/s); with the motors
        off (a disarmed vehicle) no thrust and no torque."""
        if self.touchdown is not None:
            return
        self.command = np.asarray(v_ref, dtype=float).copy()
        pad = self.pad_now = self._pad_at(self.steps)
        body = self.scene.state()
        position, rotation, velocity, omega = body
        touching = sphere_contacts(
            position, rotation, pad.position, pad.rotation, self.model, self.half_size, self.thickness
        )
        if touching.any():
            (metrics,) = touchdown_metrics([0], body, pad, touching, self.model, self.success_threshold)
            self.touchdown = {"time_to_touchdown": self.time, **metrics}
            return
        setpoint = np.asarray(v_ref, dtype=float)[None]
        ctrl = self.controller(position, velocity, rotation, omega, position[:, :2], setpoint[:, :2], setpoint[:, 2])
        self.scene.apply(ctrl if motors else np.zeros_like(ctrl), rotation)
        self.scene.step()
        self.steps += 1
        self.time = self.steps * self.dt
