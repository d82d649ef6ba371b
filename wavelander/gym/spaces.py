"""The task's spaces and config, shared by the Gymnasium and SB3 faces."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from gymnasium import spaces

from wavelander.config.compose import compose
from wavelander.config.root import RootConfig
from wavelander.landing.observation import observation_size
from wavelander.stages.composition import stage_overrides


def landing_config(overrides: Sequence[str] = ()) -> RootConfig:
    """The config `wavelander train` would compose from these overrides (the training wave distribution unless a
    wave is given); a bad override is the same one-line ConfigError as on the command line."""
    if isinstance(overrides, str):
        overrides = [overrides]
    return compose(stage_overrides("train", list(overrides)))


def observation_space(config: RootConfig) -> spaces.Box:
    """[h (m), hdot (m/s), tilt (rad), tilt_rate (rad/s)] (env.observation=attitude: then roll, pitch (rad) and
    their rates (rad/s)), unbounded (noise and heave can take h below zero)."""
    return spaces.Box(-np.inf, np.inf, shape=(observation_size(config.env.observation),), dtype=np.float32)


def action_space(config: RootConfig) -> spaces.Box:
    """The vertical velocity reference in m/s, within the training's action clip."""
    clip = config.env.action_clip
    return spaces.Box(-clip, clip, shape=(1,), dtype=np.float32)
