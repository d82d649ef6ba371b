"""The paired-seed episode protocol: all episodes of one vehicle ticked in lock-step in batched MuJoCo models.

Seed i (under the master seed) fixes an episode's pad motion, its initial state and its observation noise
(wavelander.landing.episode), so every strategy and vehicle meets the same conditions and no other episode,
batch size or thread count shifts them. Per physics step: pad pose from the wave trajectory (interpolated as
WaveTrajectory.at does), touchdown check (wavelander.landing.touchdown, as the deploy plant), strategy at the
control rate, cascaded controller, one mj_step for the whole batch.
"""

from __future__ import annotations

import multiprocessing.synchronize
import threading
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from wavelander.config import RootConfig
from wavelander.config.vehicle import VehicleConfig
from wavelander.control.cascade import CascadedController, Gains
from wavelander.errors import ConfigError
from wavelander.evaluation.disturbances import (
    ObservationChannel,
    disturbance_rng,
    draw_disturbance,
    gust_force,
    latency_ticks,
)
from wavelander.evaluation.settle import NOT_SETTLED, Settler
from wavelander.evaluation.strategies import STRATEGIES, Strategy
from wavelander.evaluation.strategies.oracle import PadFuture
from wavelander.landing.attitude import tilt_from_quat
from wavelander.landing.episode import check_rates, episode_streams
from wavelander.landing.observation import OBSERVATION_SIZE, build_observation, observation_size, pad_angles
from wavelander.landing.touchdown import PadFrame, gear_kinematics, pad_frame, touchdown_metrics
from wavelander.motion.drift import deck_drift
from wavelander.motion.multisine import WaveTrajectory, interpolate
from wavelander.sim.contact import sphere_contacts
from wavelander.sim.scene import BatchScene
from wavelander.sim.vehicle import Vehicle, max_collective_thrust, scaled_vehicle

NO_TOUCHDOWN = {
    "success": False,
    "theta_td": float("nan"),
    "pad_tilt_td": float("nan"),
    "impact_speed": float("nan"),
    "touchdown_normal_speed": float("nan"),
    "touchdown_tangential_speed": float("nan"),
    "lateral_offset": float("nan"),
    "h_td": float("nan"),
    "contact": "none",
}
"""The touchdown columns of an episode that timed out."""
NONFINITE = {**NO_TOUCHDOWN, "contact": "nonfinite_command"}
"""The touchdown columns of an episode ended because its strategy commanded NaN or inf (a named failure)."""


@dataclass(frozen=True)
class EpisodeSpec:
    """One episode of the grid."""

    vehicle: str
    wave: str
    strategy: str
    seed: int


@dataclass
class Trace:
    """Per-control-step record of one traced episode."""

    spec: EpisodeSpec
    columns: dict[str, list[float]] = field(
        default_factory=lambda: {k: [] for k in ("t", "h", "hdot", "v_ref", "tilt", "engaged", "contact")}
    )

    def add(self, **values: float) -> None:
        """Append one value per column."""
        for key, value in values.items():
            self.columns[key].append(float(value))


def check_can_hover(vehicle: Vehicle, vehicle_cfg: VehicleConfig, mass_scale: float, gravity: float = 9.81) -> None:
    """A vehicle whose actuators cannot lift its true weight with a margin (vehicle.min_thrust_to_weight) could
    only sink or sit out the episode: refuse it before any episode flies."""
    ratio = max_collective_thrust(vehicle) / (vehicle.mass * mass_scale * gravity)
    if ratio < vehicle_cfg.min_thrust_to_weight:
        heaviest = max_collective_thrust(vehicle) / (vehicle.mass * gravity * vehicle_cfg.min_thrust_to_weight)
        raise ConfigError(
            f"vehicle {vehicle.name} cannot hover at eval.disturbance.mass_scale={mass_scale:g}: its thrust-to-weight "
            f"ratio is {ratio:.2f}, below vehicle.min_thrust_to_weight={vehicle_cfg.min_thrust_to_weight:g}",
            fix=f"use eval.disturbance.mass_scale <= {heaviest:.2f} for {vehicle.name}, or a vehicle with more thrust",
        )


def observation_noise(config: RootConfig, seed: int, steps: int, size: int = OBSERVATION_SIZE) -> np.ndarray:
    """[steps, size] Gaussian noise on the observation of one episode (zeros unless eval.obs_noise): the paper's
    [h, hdot, tilt, tilt_rate] first, then the attitude kind's four, drawn after them, so the paper's columns are
    the same draws whichever kind a grid builds."""
    if not config.eval.obs_noise:
        return np.zeros((steps, size))
    _, rng = episode_streams(config.seed, seed)
    draws = [rng.standard_normal((steps, OBSERVATION_SIZE)) for _ in range(size // OBSERVATION_SIZE)]
    scale = np.array([config.env.obs_noise_height] * 2 + [config.env.obs_noise_attitude] * (size - 2))
    return np.concatenate(draws, axis=1) * scale


class EpisodeBatch:
    """B episodes of one vehicle in one batched scene, with every per-episode array the loop needs."""

    PER_EPISODE = (
        "ids", "pose", "rate", "strategy_of", "noise", "engaged", "aligned_ticks", "align_time",
        "previous_angles", "v_ref_z", "going_up", "retreats", "change_sum", "acting_ticks", "max_tilt", "max_body_tilt",
        "done", "gust_start", "gust_direction", "nonfinite",
    )  # fmt: skip
    """Per-episode arrays (first axis = episode), shrunk together when finished episodes are dropped."""

    def __init__(
        self,
        specs: list[EpisodeSpec],
        config: RootConfig,
        vehicle: Vehicle,
        vehicle_cfg: VehicleConfig,
        tracks: dict[str, WaveTrajectory],
        starts: np.ndarray,
        shared: Mapping[str, object],
    ) -> None:
        e = config.eval
        n = len(specs)
        self.config = config
        self.vehicle = vehicle
        self.ids = np.arange(n)
        self.pose = np.stack([tracks[s.wave].pose[tracks[s.wave].row(s.seed)] for s in specs])
        self.rate = np.stack([tracks[s.wave].rate[tracks[s.wave].row(s.seed)] for s in specs])
        self.drift = deck_drift(e.disturbance)
        self.strategy_names = sorted({s.strategy for s in specs})
        self.strategy_of = np.array([self.strategy_names.index(s.strategy) for s in specs])
        self.pad_future = None
        if "oracle" in self.strategy_names:
            mine = self.strategy_of == self.strategy_names.index("oracle")
            self.pad_future = PadFuture.over(vehicle, next(iter(tracks.values())).dt, self.pose[mine])
            shared = {**shared, "oracle": self.pad_future}
        self.strategies: list[Strategy] = [
            STRATEGIES[name](config, int((self.strategy_of == k).sum()), shared.get(name))
            for k, name in enumerate(self.strategy_names)
        ]
        flown: Any = shared.get("wavelander") if "wavelander" in self.strategy_names else None  # ExportedPolicy
        self.observation = "paper" if flown is None else flown.observation  # the policy's kind; rules read 4 columns
        size = observation_size(self.observation)
        control_steps = int(np.ceil(e.time_limit_s / config.control_dt)) + 1
        self.noise = np.stack([observation_noise(config, s.seed, control_steps, size) for s in specs])
        draws = [
            draw_disturbance(e.disturbance, disturbance_rng(config.seed, s.seed), control_steps, size) for s in specs
        ]
        self.channel = ObservationChannel(latency_ticks(e.disturbance, config.control_dt), draws)
        self.gust_start = np.array([d.gust_start for d in draws])
        self.gust_direction = np.array([d.gust_direction for d in draws])
        check_can_hover(vehicle, vehicle_cfg, e.disturbance.mass_scale)
        self.physical = scaled_vehicle(vehicle, e.disturbance.mass_scale)
        self.settler = Settler(e.settle, vehicle_cfg, self.physical, e.physics_dt, e.pad_half_size_m, e.pad_thickness_m)
        self.engaged = np.zeros(n, dtype=bool)
        self.aligned_ticks = np.zeros(n, dtype=int)
        self.align_time = np.full(n, np.nan)
        self.previous_angles = np.zeros((n, 3))
        self.v_ref_z = np.zeros(n)
        self.going_up = np.zeros(n, dtype=bool)
        self.retreats = np.zeros(n, dtype=int)
        self.change_sum = np.zeros(n)
        self.acting_ticks = np.zeros(n, dtype=int)
        self.max_tilt = np.zeros(n)
        self.max_body_tilt = np.zeros(n)
        self.done = np.zeros(n, dtype=bool)
        self.nonfinite = np.zeros(n, dtype=bool)
        self.controller = CascadedController(vehicle, Gains.from_config(vehicle_cfg), n, e.physics_dt)
        self.scene = BatchScene(self.physical, n, e.pad_half_size_m, e.pad_thickness_m, e.physics_dt)
        start = starts[[s.seed for s in specs]]
        heave0 = self.pose[:, 0, 0]
        qpos = np.zeros((n, 7))
        qpos[:, 0:2] = start[:, 1:3]
        qpos[:, 2] = heave0 + start[:, 0] - vehicle.gear_point[2]
        qpos[:, 3] = 1.0
        qvel = np.zeros((n, 6))
        qvel[:, :2] = self.drift.velocity_at(0.0)
        self.scene.set_state(qpos, qvel)

    def local_rows(self, k: int, mask: np.ndarray) -> np.ndarray:
        """Row indices, within strategy k's own arrays, of the slots selected by mask."""
        mine = self.strategy_of == k
        return (np.cumsum(mine) - 1)[mine & mask]

    def keep(self, mask: np.ndarray) -> None:
        """Drop finished episodes: rebuild the scene with the survivors' exact state and shrink every array."""
        for k, strategy in enumerate(self.strategies):
            strategy.keep(mask[self.strategy_of == k])
        for name in self.PER_EPISODE:
            setattr(self, name, getattr(self, name)[mask])
        self.controller.keep(mask)
        self.channel.keep(mask)
        qpos, qvel, rotor = self.scene.qpos[mask].copy(), self.scene.qvel[mask].copy(), self.scene.rotor[mask]
        e = self.config.eval
        self.scene = BatchScene(self.physical, int(mask.sum()), e.pad_half_size_m, e.pad_thickness_m, e.physics_dt)
        self.scene.set_state(qpos, qvel, rotor)


def simulate(
    specs: list[EpisodeSpec],
    config: RootConfig,
    vehicle: Vehicle,
    vehicle_cfg: VehicleConfig,
    tracks: dict[str, WaveTrajectory],
    starts: np.ndarray,
    shared: Mapping[str, object],
    on_finish: Callable[[list[dict]], None],
    traces: dict[int, Trace] | None = None,
    stop: threading.Event | multiprocessing.synchronize.Event | None = None,
) -> None:
    """Run the episodes `specs` of one vehicle to touchdown or time-out, reporting each finished episode's row.

    traces maps indices into specs to Trace records to fill; a set `stop` event ends the run early (another
    worker failed or was interrupted). The pads translate as eval.disturbance's deck motion says.
    """
    e = config.eval
    wave_dt = next(iter(tracks.values())).dt
    per_control, per_wave = check_rates(config, wave_dt)
    hold_ticks = round(e.align_hold_s / config.control_dt)
    limit_steps = round(e.time_limit_s / e.physics_dt)
    batch = EpisodeBatch(specs, config, vehicle, vehicle_cfg, tracks, starts, shared)
    traces = traces or {}
    step = 0
    while not batch.done.all() and not (stop is not None and stop.is_set()):
        active = ~batch.done
        if e.compact_fraction > 0 and active.sum() < e.compact_fraction * len(active):
            batch.keep(active)
        t = step * e.physics_dt
        pad_xy = np.broadcast_to(batch.drift.position(t), (len(batch.ids), 2))
        pad_vxy = np.broadcast_to(batch.drift.velocity_at(t), (len(batch.ids), 2))
        pad = pad_frame(*interpolate(batch.pose, batch.rate, step, per_wave), pad_xy, pad_vxy)
        body = batch.scene.state()
        position, rotation, velocity, omega = body
        gear, gear_velocity = gear_kinematics(position, rotation, velocity, omega, vehicle)
        h = gear[:, 2] - pad.position[:, 2]
        hdot = gear_velocity[:, 2] - pad.heave_rate
        tilt = tilt_from_quat(pad.quat)
        batch.max_tilt = np.maximum(batch.max_tilt, tilt)
        batch.max_body_tilt = np.maximum(batch.max_body_tilt, np.arccos(np.clip(rotation[:, 2, 2], -1.0, 1.0)))
        touching = sphere_contacts(
            position, rotation, pad.position, pad.rotation, vehicle, e.pad_half_size_m, e.pad_thickness_m
        )
        landed = touching.any(axis=1) & ~batch.done
        broken = batch.nonfinite & ~batch.done & ~landed
        timed_out = ~batch.done & ~landed & ~broken & (step >= limit_steps)
        finished = landed | timed_out | broken
        if finished.any():
            threshold = e.success_threshold
            touchdowns = iter(touchdown_metrics(np.flatnonzero(landed), body, pad, touching, vehicle, threshold))
            rows = []
            for i in np.flatnonzero(finished):
                spec = specs[batch.ids[i]]
                ok = bool(landed[i])
                touchdown = next(touchdowns) if ok else NONFINITE if broken[i] else NO_TOUCHDOWN
                settled = NOT_SETTLED
                if ok:
                    qpos, qvel = batch.scene.qpos[i], batch.scene.qvel[i]
                    pose, rate, rotor = batch.pose[i], batch.rate[i], batch.scene.rotor[i]
                    settled = batch.settler(qpos, qvel, pose, rate, step, per_wave, batch.drift, e.physics_dt, rotor)
                rows.append(
                    {
                        "vehicle": spec.vehicle,
                        "wave": spec.wave,
                        "strategy": spec.strategy,
                        "seed": spec.seed,
                        "landed": ok,
                        **touchdown,
                        **settled,
                        "time_to_touchdown": t if ok else float("nan"),
                        "align_time": float(batch.align_time[i]),
                        "max_pad_tilt": float(batch.max_tilt[i]),
                        "max_body_tilt": float(batch.max_body_tilt[i]),
                        "retreats": int(batch.retreats[i]),
                        "command_change": float(batch.change_sum[i] / max(batch.acting_ticks[i] - 1, 1)),
                    }
                )
                trace = traces.get(int(batch.ids[i]))
                if trace is not None and ok:
                    trace.add(t=t, h=h[i], hdot=hdot[i], v_ref=batch.v_ref_z[i], tilt=tilt[i], engaged=1, contact=1)
            batch.done |= finished
            on_finish(rows)
        if step % per_control == 0:
            _control_tick(batch, step // per_control, t, h, hdot, pad, position, velocity, hold_ticks)
            for i in np.flatnonzero(~batch.done):
                trace = traces.get(int(batch.ids[i]))
                if trace is not None:
                    trace.add(
                        t=t,
                        h=h[i],
                        hdot=hdot[i],
                        v_ref=batch.v_ref_z[i],
                        tilt=tilt[i],
                        engaged=batch.engaged[i],
                        contact=0,
                    )
        ctrl = batch.controller(position, velocity, rotation, omega, pad_xy, pad_vxy, batch.v_ref_z)
        batch.scene.apply(ctrl, rotation)
        if e.disturbance.gust_accel > 0:
            mass = np.full(len(batch.ids), batch.physical.mass)
            batch.scene.xfrc[:, :3] += gust_force(t, batch.gust_start, batch.gust_direction, e.disturbance, mass)
        batch.scene.set_pads(pad.position, pad.quat)
        batch.scene.step()
        step += 1


def _control_tick(
    batch: EpisodeBatch,
    tick: int,
    t: float,
    h: np.ndarray,
    hdot: np.ndarray,
    pad: PadFrame,
    position: np.ndarray,
    velocity: np.ndarray,
    hold_ticks: int,
) -> None:
    """Strategy step at the control rate: observation, lateral-alignment latch, v_ref_z, retreat count."""
    config, e = batch.config, batch.config.eval
    if tick == 0:
        batch.previous_angles = pad_angles(pad.quat)
    obs, batch.previous_angles = build_observation(
        h, hdot, pad.quat, batch.previous_angles, config.control_dt, batch.observation
    )
    obs = batch.channel(tick, obs + batch.noise[:, tick])
    offset = np.hypot(*(position[:, :2] - pad.position[:, :2]).T)
    speed = np.hypot(*(velocity[:, :2] - pad.horizontal_velocity).T)
    aligned = (offset <= e.align_radius_m) & (speed <= e.align_speed_mps)
    batch.aligned_ticks = np.where(aligned, batch.aligned_ticks + 1, 0)
    engage = ~batch.engaged & ~batch.done & (batch.aligned_ticks > hold_ticks)
    if engage.any():
        batch.engaged |= engage
        batch.align_time[engage] = t
        for k, strategy in enumerate(batch.strategies):
            rows = batch.local_rows(k, engage)
            if rows.size:
                strategy.engage(rows)
    if batch.pad_future is not None:
        batch.pad_future.time = t
    acting = batch.engaged & ~batch.done
    v_ref = np.zeros(len(h))
    for k, strategy in enumerate(batch.strategies):
        mask = acting & (batch.strategy_of == k)
        if mask.any():
            v_ref[mask] = strategy.command(batch.local_rows(k, mask), obs[mask])
    broken = acting & ~np.isfinite(v_ref)
    batch.nonfinite |= broken
    v_ref[broken] = 0.0
    up = v_ref > e.retreat_speed_mps
    batch.retreats += up & ~batch.going_up & acting & (h < e.retreat_height_m)
    batch.going_up = up
    following = acting & (batch.acting_ticks > 0)
    batch.change_sum += np.where(following, np.abs(v_ref - batch.v_ref_z), 0.0)
    batch.acting_ticks += acting
    batch.v_ref_z = v_ref
