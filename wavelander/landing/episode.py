"""The paired-seed episode that evaluation and deployment both fly: seed i's initial state and the step rates.

Seed i (under the master seed) fixes an episode's pad motion (wavelander.motion.platform.episode_motion), its
initial state and its observation noise, each from its own stream, so that every strategy, vehicle and stage
(`eval`, `render`, `eval-perception`) meets the same conditions.
"""

from __future__ import annotations

import numpy as np

from wavelander.config import RootConfig
from wavelander.errors import ConfigError


def episode_streams(seed: int, episode: int) -> tuple[np.random.Generator, np.random.Generator]:
    """Initial-state and observation-noise generators of one episode, children of SeedSequence([seed, episode])
    (the pad's stream is that SeedSequence itself, as in multisine.episode_rngs)."""
    init, noise = np.random.SeedSequence([seed, episode]).spawn(2)
    return np.random.default_rng(init), np.random.default_rng(noise)


def initial_conditions(config: RootConfig, seeds: int) -> np.ndarray:
    """[S, 3] initial height h0 and horizontal offset (x, y) from the pad centre of each seed."""
    e = config.eval
    out = np.zeros((seeds, 3))
    for i in range(seeds):
        rng, _ = episode_streams(config.seed, i)
        height = rng.uniform(e.init_height_min, e.init_height_max)
        radius = rng.uniform(e.init_offset_min, e.init_offset_max)
        angle = rng.uniform(0.0, 2 * np.pi)
        out[i] = height, radius * np.cos(angle), radius * np.sin(angle)
    return out


def check_rates(config: RootConfig, wave_dt: float) -> tuple[int, int]:
    """Physics steps per control period and per wave step; both must be whole numbers."""
    dt = config.eval.physics_dt
    ratios = []
    for name, period in (("control_dt", config.control_dt), ("wave.dt", wave_dt)):
        ratio = round(period / dt)
        if ratio < 1 or abs(ratio * dt - period) > 1e-9:
            raise ConfigError(
                f"{name}={period} is not a whole multiple of eval.physics_dt={dt}",
                fix="choose eval.physics_dt dividing control_dt and wave.dt (e.g. 0.002)",
            )
        ratios.append(ratio)
    return ratios[0], ratios[1]
