"""The vehicle behind `wavelander sim-mavlink`: the evaluation's MuJoCo quadrotor above its wave-driven pad, flown
by the evaluation's velocity, attitude and mixer stages from a velocity setpoint (the autopilot's part of the
cascade; the lateral SE(2) loop runs in the offboard node).

The endpoint only needs the small `Plant` interface, so another vehicle model plugs in without touching it.
Touchdown is the first gear-pad contact (wavelander.sim.contact); the plant freezes there, as an evaluation
episode ends there, and reports the evaluation's touchdown metrics.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from wavelander.attitude import quat_from_roll_pitch, tilt_from_quat
from wavelander.config import RootConfig
from wavelander.control.cascade import Gains, attitude_torque, desired_acceleration, desired_rotation, limit_tilt, mix
from wavelander.evaluation.protocol import gear_kinematics
from wavelander.platform_motion import platform_motion
from wavelander.sim.contact import sphere_contacts
from wavelander.sim.rotation import quat_to_mat
from wavelander.sim.scene import BatchScene
from wavelander.sim.vehicle import load_vehicle
from wavelander.wave import episode_rngs


class Plant(Protocol):
    """A vehicle and its pad, advanced one physics step at a time from a world (ENU) velocity setpoint."""

    dt: float
    time: float
    touchdown: dict | None
    """The touchdown metrics once the gear has touched the pad (the plant stops moving then), else None."""

    def step(self, v_ref: np.ndarray, motors: bool = True) -> None:
        """One physics step towards v_ref; motors=False (disarmed) cuts the thrust."""
        ...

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
        init_offset: tuple[float, float],
        wave_seed: int,
        duration_s: float,
    ) -> None:
        e = config.eval
        self.dt = e.physics_dt
        self.time = 0.0
        self.touchdown: dict | None = None
        self.half_size, self.thickness = e.pad_half_size_m, e.pad_thickness_m
        self.success_threshold = e.success_threshold
        self.model = load_vehicle(config.vehicle, self.dt)
        self.gains = Gains.from_config(config.vehicle)
        self.scene = BatchScene(self.model, 1, self.half_size, self.thickness, self.dt)
        wave = config.wave
        rngs = episode_rngs(config.seed, [wave_seed])
        steps = int(np.ceil(duration_s / wave.dt)) + 2
        trajectory = platform_motion(wave, rngs, steps)
        self.wave_dt, self.wave_pose, self.wave_rate = wave.dt, trajectory.pose[0], trajectory.rate[0]
        qpos = np.zeros((1, 7))
        qpos[0, :2] = init_offset
        qpos[0, 2] = self.wave_pose[0, 0] + init_height - self.model.gear_point[2]
        qpos[0, 3] = 1.0
        self.scene.set_state(qpos, np.zeros((1, 6)))
        self.integral = np.zeros((1, 3))
        self.previous_error: np.ndarray | None = None
        self._pad_at(0.0)

    def _pad_at(self, t: float) -> None:
        k, frac = divmod(t / self.wave_dt, 1.0)
        k = min(int(k), len(self.wave_pose) - 2)
        pose = (1.0 - frac) * self.wave_pose[k] + frac * self.wave_pose[k + 1]
        self.pad_heave_rate = float(self.wave_rate[k, 0])
        self.pad_quat = quat_from_roll_pitch(pose[1:2], pose[2:3])
        self.pad_rotation = quat_to_mat(self.pad_quat)
        self.pad_position = np.array([[0.0, 0.0, pose[0]]])
        self.scene.set_pads(self.pad_position, self.pad_quat)

    def vehicle(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        position, rotation, velocity, omega = self.scene.state()
        return position[0], velocity[0], rotation[0], omega[0]

    def pad(self) -> tuple[np.ndarray, np.ndarray]:
        return self.pad_position[0].copy(), self.pad_rotation[0].copy()

    def step(self, v_ref: np.ndarray, motors: bool = True) -> None:
        """Contact check, then one physics step of the velocity loop towards v_ref (ENU, m/s); with the motors
        off (a disarmed vehicle) no thrust and no torque."""
        if self.touchdown is not None:
            return
        self._pad_at(self.time)
        position, rotation, velocity, omega = self.scene.state()
        touching = sphere_contacts(
            position, rotation, self.pad_position, self.pad_rotation, self.model, self.half_size, self.thickness
        )[0]
        if touching.any():
            self.touchdown = self._metrics(position, rotation, velocity, omega, touching)
            return
        g = self.gains
        error = np.asarray(v_ref, dtype=float)[None] - velocity
        self.integral = np.clip(self.integral + g.vel_ki * error * self.dt, -g.vel_integral_max, g.vel_integral_max)
        rate = np.zeros_like(error) if self.previous_error is None else (error - self.previous_error) / self.dt
        self.previous_error = error
        a_des = limit_tilt(desired_acceleration(error, self.integral, rate, g, self.scene.gravity), g)
        z_des = a_des / np.linalg.norm(a_des, axis=-1, keepdims=True)
        thrust = self.model.mass * np.maximum((a_des * rotation[:, :, 2]).sum(-1), 0.0)
        torque = attitude_torque(rotation, omega, desired_rotation(z_des), self.model.inertia, g)
        command = mix(thrust, torque, self.model)
        self.scene.apply(command if motors else np.zeros_like(command), rotation)
        self.scene.step()
        self.time += self.dt

    def _metrics(self, position, rotation, velocity, omega, touching) -> dict:
        """The evaluation's touchdown metrics (wavelander.evaluation.protocol) for this one episode."""
        gear, gear_velocity = gear_kinematics(position, rotation, velocity, omega, self.model)
        body_z, pad_z = rotation[0, :, 2], self.pad_rotation[0, :, 2]
        mismatch = float(np.arccos(np.clip(body_z @ pad_z, -1.0, 1.0)))
        return {
            "time_to_touchdown": self.time,
            "theta_td": mismatch,
            "success": mismatch <= self.success_threshold,
            "pad_tilt_td": float(tilt_from_quat(self.pad_quat)[0]),
            "impact_speed": float(self.pad_heave_rate - gear_velocity[0, 2]),
            "lateral_offset": float(np.hypot(*(gear[0, :2] - self.pad_position[0, :2]))),
            "h_td": float(gear[0, 2] - self.pad_position[0, 2]),
            "contact": "gear" if touching[self.model.is_gear].any() else "hull",
        }
