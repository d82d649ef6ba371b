"""Sensing and actuation disturbances for the generalisation suite: pure pieces the protocol plugs in.

- ObservationChannel: what a strategy receives instead of the clean observation: delayed by whole control ticks,
  with extra Gaussian noise, and held at the last delivered value when a tick's observation is dropped.
- gust_force: a horizontal "1-cosine" discrete gust (the shape of the discrete-gust requirements, e.g. MIL-F-8785C
  and EASA CS-25.341), F(t) = m a_peak (1 - cos(2 pi (t - t0) / T)) / 2 for t0 <= t <= t0 + T, from a per-episode
  direction and onset.
- a mass off the nominal one is simulated by wavelander.sim.vehicle.scaled_vehicle; the controller's
  hover-thrust estimate learns the true weight in flight.
- Each episode's draws (noise, drop-outs, gust onset and direction) come from its own generator, the third child
  of SeedSequence([seed, episode]) (the protocol's initial-state and noise streams are the first two), so a
  disturbance never shifts another stream and the same seed meets the same disturbance under every strategy.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wavelander.config.disturbance import DisturbanceConfig


def disturbance_rng(seed: int, episode: int) -> np.random.Generator:
    """Episode `episode`'s disturbance generator: child 2 of SeedSequence([seed, episode])."""
    return np.random.default_rng(np.random.SeedSequence([seed, int(episode)], spawn_key=(2,)))


@dataclass(frozen=True)
class EpisodeDisturbance:
    """One episode's draws: observation noise [steps, observation size], dropped ticks [steps], gust onset (s) and
    direction (rad)."""

    noise: np.ndarray
    dropped: np.ndarray
    gust_start: float
    gust_direction: float


def draw_disturbance(cfg: DisturbanceConfig, rng: np.random.Generator, steps: int, size: int = 4) -> EpisodeDisturbance:
    """Draw an episode's disturbances for `steps` control ticks, always in the same order from rng; the noise on
    an attitude observation's four extra entries (size 8) is drawn last, so the other draws stay as they are."""
    scale = np.array([cfg.obs_noise_height] * 2 + [cfg.obs_noise_attitude] * (size - 2))
    noise = rng.standard_normal((steps, 4))
    dropped = rng.uniform(0.0, 1.0, steps) < cfg.dropout_prob
    dropped[0] = False
    start = rng.uniform(cfg.gust_start_min_s, cfg.gust_start_max_s)
    direction = rng.uniform(0.0, 2 * np.pi)
    if size > 4:
        noise = np.concatenate([noise, rng.standard_normal((steps, size - 4))], axis=1)
    noise = noise * scale
    return EpisodeDisturbance(noise=noise, dropped=dropped, gust_start=float(start), gust_direction=float(direction))


def latency_ticks(cfg: DisturbanceConfig, control_dt: float) -> int:
    """Observation delay in whole control periods."""
    return round(cfg.obs_latency_s / control_dt)


class ObservationChannel:
    """The sensing path of n episodes, ticked once per control period: delay, extra noise, drop-outs (hold)."""

    def __init__(self, delay: int, draws: list[EpisodeDisturbance]) -> None:
        self.delay = delay
        self.noise = np.stack([d.noise for d in draws])
        self.dropped = np.stack([d.dropped for d in draws])
        self.buffer: np.ndarray | None = None
        self.last: np.ndarray | None = None

    def keep(self, mask: np.ndarray) -> None:
        """Drop the rows where mask is False (batch compaction)."""
        self.noise, self.dropped = self.noise[mask], self.dropped[mask]
        if self.buffer is not None and self.last is not None:
            self.buffer, self.last = self.buffer[mask], self.last[mask]

    def __call__(self, tick: int, obs: np.ndarray) -> np.ndarray:
        """Observation [n, size] delivered at control tick `tick` (0, 1, ... in order) given the true one."""
        if self.buffer is None or self.last is None:
            self.buffer = np.repeat(obs[:, None], self.delay + 1, axis=1)
            self.last = obs
        self.buffer = np.concatenate([self.buffer[:, 1:], obs[:, None]], axis=1)
        fresh = self.buffer[:, 0] + self.noise[:, tick]
        last: np.ndarray = np.where(self.dropped[:, tick, None], self.last, fresh)
        self.last = last
        return last


def gust_force(
    t: float, start: np.ndarray, direction: np.ndarray, cfg: DisturbanceConfig, mass: np.ndarray
) -> np.ndarray:
    """World force [n, 3] in N at time t of gusts with onsets start [n] (s) and directions [n] (rad) on true
    masses mass [n] (kg); zero outside each gust."""
    phase = np.clip((t - start) / cfg.gust_duration_s, 0.0, 1.0)
    magnitude = mass * cfg.gust_accel * 0.5 * (1.0 - np.cos(2 * np.pi * phase))
    return np.stack([magnitude * np.cos(direction), magnitude * np.sin(direction), np.zeros_like(magnitude)], axis=1)
