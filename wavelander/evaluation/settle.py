"""Touchdown beyond the first contact (issue 27): the second after it, in MuJoCo with real contacts.

The batched evaluation model has contacts off (wavelander.sim.scene), so an episode ends at its first contact. A
vehicle that touches level can still bounce or tip over. Settler takes a landed episode's exact state into a
one-vehicle model with the MJCF's own gear and hull geoms colliding with a mocap pad (MuJoCo's default friction),
rotors at idle, the pad following its wave motion (its last pose beyond the generated motion), and reports
whether it tipped over (body tilt relative to the pad above tip_over_deg, or a bounce: the lowest contact sphere
rose above rebound_m and came down on the pad again) and the peak rebound. The mocap pad moves kinematically, so
contact sees its position but not its velocity.
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np

from wavelander.config.settle import SettleConfig
from wavelander.config.vehicle import VehicleConfig
from wavelander.landing.touchdown import pad_frame
from wavelander.motion.drift import DeckDrift
from wavelander.sim.scene import contact_scene
from wavelander.sim.vehicle import Vehicle, vehicle_spec

NOT_SETTLED = {"tipped_over": False, "peak_rebound": float("nan")}
"""The settle columns of an episode that did not land, or with eval.settle.duration_s=0."""


class Settler:
    """One contact model of a vehicle over its pad, reused for every landed episode of a batch."""

    def __init__(
        self,
        cfg: SettleConfig,
        vehicle_cfg: VehicleConfig,
        physical: Vehicle,
        physics_dt: float,
        half_size: float,
        thickness: float,
    ) -> None:
        spec = vehicle_spec(vehicle_cfg, physics_dt)
        body = spec.worldbody.first_body()
        body.explicitinertial = True
        body.mass = physical.mass
        body.ipos = physical.com
        body.iquat = physical.iquat
        body.inertia = physical.principal_inertia
        body.fullinertia = np.full(6, np.nan)
        self.cfg = cfg
        self.model = contact_scene(spec, half_size, thickness)
        self.data = mujoco.MjData(self.model)
        self.steps = round(cfg.duration_s / physics_dt)
        low, high = self.model.actuator_ctrlrange.T
        self.idle = low + cfg.idle_fraction * (high - low)
        self.body = 1
        """The vehicle: the model's first body (contact_scene adds the pad after it)."""
        sphere = self.model.geom_type == mujoco.mjtGeom.mjGEOM_SPHERE
        self.spheres = np.flatnonzero((self.model.geom_bodyid == self.body) & (self.model.geom_contype > 0) & sphere)
        self.radius = self.model.geom_size[self.spheres, 0]

    def __call__(
        self,
        qpos: np.ndarray,
        qvel: np.ndarray,
        pose: np.ndarray,
        rate: np.ndarray,
        step: int,
        per_wave: int,
        drift: DeckDrift,
        physics_dt: float,
        rotor: np.ndarray | None = None,
    ) -> dict[str, Any]:
        """tipped_over and peak_rebound (m) of one episode from its state at first contact (free-joint qpos [7],
        qvel [6], and the rotors' delivered outputs [nu] where they lag) at physics step `step`, its pad motion
        pose and rate [T + 1, 3] and its deck's lateral motion.

        A moving deck is settled in the frame that moves on at the deck's velocity at first contact (inertial, so
        the same physics; a sway's slow acceleration left out): the kinematic mocap pad then carries no velocity
        that its contacts cannot see."""
        if self.steps == 0:
            return dict(NOT_SETTLED)
        ticks = step + np.arange(self.steps + 1)
        k = np.minimum(ticks // per_wave, pose.shape[0] - 1)
        frac = np.where(k < pose.shape[0] - 1, (ticks % per_wave) / per_wave, 0.0)[:, None]
        following = pose[np.minimum(k + 1, pose.shape[0] - 1)]
        times = ticks * physics_dt
        carried = drift.velocity_at(times[0])
        pad_xy = drift.position(times) - carried * (times - times[0])[:, None]
        pad = pad_frame((1.0 - frac) * pose[k] + frac * following, rate[k], pad_xy)
        data = self.data
        mujoco.mj_resetData(self.model, data)
        data.qpos[:7], data.qvel[:6] = qpos, qvel
        data.qvel[:2] -= carried
        if self.model.na and rotor is not None:
            data.act[:] = rotor
        data.ctrl[:] = self.idle
        body_z = np.empty((self.steps, 3))
        spheres = np.empty((self.steps, len(self.spheres), 3))
        for j in range(self.steps):
            data.mocap_pos[0], data.mocap_quat[0] = pad.position[j], pad.quat[j]
            mujoco.mj_step(self.model, data)
            body_z[j] = data.xmat[self.body].reshape(3, 3)[:, 2]
            spheres[j] = data.geom_xpos[self.spheres]
        normal = pad.rotation[1:, :, 2]
        upright = (body_z * normal).sum(axis=1)
        offset = spheres - pad.position[1:, None, :]
        clearance = ((offset * normal[:, None, :]).sum(axis=2) - self.radius).min(axis=1)
        lost = np.maximum.accumulate(clearance > self.cfg.rebound_m)
        bounced = bool((lost[:-1] & (clearance[1:] <= 0.0)).any())
        tipped = bool((upright < np.cos(np.radians(self.cfg.tip_over_deg))).any()) or bounced
        return {"tipped_over": tipped, "peak_rebound": float(max(clearance.max(), 0.0))}
