"""`gymnasium.make_vec("wavelander/Landing-v0", num_envs=N)`: the training env's batch as a Gymnasium VectorEnv.

Every env resets inside the step that ends its episode (as rsl-rl expects), which is Gymnasium's SAME_STEP
autoreset, declared both as the `autoreset_mode` attribute and in the metadata, as Gymnasium's own vector envs do:
the returned observation is the next episode's first, and info["final_obs"] (with its mask info["_final_obs"])
holds the ended episode's last one. info["critic"] is the privileged critic state
(LandingEnv's "critic" observation); info["final_info"] carries, for ended episodes, their last critic state,
whether they touched down and whether that touchdown was a success (tilt <= eval.success_threshold), with its mask
info["_final_info"].

Seeds: one batch, one generator, so reset(seed=s) seeds the whole batch; a list of num_envs seeds is accepted as
Gymnasium's vector envs accept it, [s, s+1, ..., s+N-1] (the list Gymnasium makes of s) meaning seed=s and any other
list one batch seeded from the whole list. Env i's episodes then depend on the whole list, not on seed[i] alone.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import torch
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space
from tensordict import TensorDict

from wavelander.config.root import RootConfig
from wavelander.errors import ActionError, ConfigError
from wavelander.gym.render import landing_frame
from wavelander.gym.spaces import action_space, landing_config, observation_space
from wavelander.training.env import LandingEnv


class LandingVectorEnv(VectorEnv):
    """num_envs landings stepped together by one LandingEnv; reset(seed=s) replays LandingEnv(config, N, seed=s)."""

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": ["rgb_array"], "render_fps": 50}  # noqa: RUF012 (Gymnasium declares it an instance attribute, set on the class)
    autoreset_mode = AutoresetMode.SAME_STEP
    """Read by wrappers (TorchRL's GymWrapper, Gymnasium's vector wrappers) as on Gymnasium's own vector envs."""

    def __init__(
        self,
        num_envs: int = 1,
        overrides: Sequence[str] = (),
        device: str = "cpu",
        config: RootConfig | None = None,
        render_mode: str | None = None,
    ) -> None:
        if not isinstance(num_envs, int) or num_envs < 1:
            raise ConfigError(f"num_envs={num_envs!r} is not a positive integer", fix="pass num_envs=1 or more")
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ConfigError(
                f"render_mode={render_mode!r} is not supported", fix="pass render_mode='rgb_array' or None"
            )
        self.config = landing_config(overrides) if config is None else config
        self.num_envs = num_envs
        self.device = device
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": round(1 / self.config.control_dt)}
        self.single_observation_space = observation_space(self.config)
        self.single_action_space = action_space(self.config)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.landing = LandingEnv(self.config, num_envs, device, seed=self.config.seed)
        self._critic = self._numpy(self.landing.get_observations()["critic"])

    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start every env afresh: with seed s exactly as LandingEnv(config, num_envs, seed=s) starts (a list of
        seeds as the module docstring says); without a seed, from the next draw of the env's generator."""
        seed = self._batch_seed(seed)
        super().reset(seed=seed)
        if seed is None:
            seed = int(self.np_random.integers(2**31 - 1))
        self.landing = LandingEnv(self.config, self.num_envs, self.device, seed=seed)
        obs = self.landing.get_observations()
        self._critic = self._numpy(obs["critic"])
        return self._numpy(obs["policy"]), {"critic": self._critic, "_critic": self._all()}

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """One control step of every env; actions [N, 1] in m/s (clipped to the action space, as in training). A
        wrong shape or a non-finite action is an ActionError: NaN would fly on as NaN observations until time-out."""
        values = np.asarray(actions, dtype=np.float32)
        if values.shape not in ((self.num_envs, 1), (self.num_envs,)):
            raise ActionError(
                f"actions of shape {values.shape} for {self.num_envs} envs, expected ({self.num_envs}, 1)",
                fix="pass one vertical velocity (m/s) per env, e.g. envs.action_space.sample()",
            )
        if not np.isfinite(values).all():
            row = int(np.flatnonzero(~np.isfinite(values.reshape(-1)))[0])
            raise ActionError(
                f"action {values.reshape(-1)[row]} for env {row} is not finite",
                fix="check the policy's output for NaN or inf (its weights or its observation normaliser)",
            )
        action = torch.as_tensor(values, device=self.device)
        obs, reward, done, extras = self.landing.step(action.reshape(self.num_envs, 1))
        outcome = extras["outcome"]
        terminated = self._numpy(outcome["contact"])
        truncated = self._numpy(extras["time_outs"])
        self._critic = self._numpy(obs["critic"])
        info: dict[str, Any] = {"critic": self._critic, "_critic": self._all()}
        ended = self._numpy(done.bool())
        if ended.any():
            final = extras["final_obs"]
            info["final_obs"], info["_final_obs"] = self._rows(final["policy"], ended, as_objects=True), ended
            success = outcome["contact"] & (outcome["tilt"] <= self.config.eval.success_threshold)
            info["final_info"] = {
                "critic": self._rows(final["critic"], ended),
                "_critic": ended,
                "touchdown": terminated & ended,
                "_touchdown": ended,
                "success": self._numpy(success) & ended,
                "_success": ended,
            }
            info["_final_info"] = ended
        return self._numpy(obs["policy"]), self._numpy(reward).astype(np.float64), terminated, truncated, info

    def render(self) -> tuple[np.ndarray, ...] | None:
        """One rgb_array frame per env of its current state (wavelander.gym.render), or None without render_mode."""
        if self.render_mode is None:
            return None
        return tuple(landing_frame(float(row[0]), float(row[2])) for row in self._critic)

    def set_tilt_scale(self, tilt_scale: float) -> None:
        """Scale the pad tilt bounds of episodes that start from now on (the training curriculum's hook)."""
        self.landing.set_tilt_scale(tilt_scale)

    def _batch_seed(self, seed: int | list[int | None] | None) -> int | None:
        """The batch's seed of reset's seed argument (the module docstring's rule)."""
        if not isinstance(seed, (list, tuple)):
            return seed
        if len(seed) != self.num_envs:
            raise ConfigError(
                f"reset got {len(seed)} seeds for {self.num_envs} envs", fix="pass one seed per env, or one int"
            )
        if all(s is None for s in seed):
            return None
        seeds = [s for s in seed if s is not None]
        if len(seeds) < len(seed):
            raise ConfigError(f"reset got seeds {seed} with some None", fix="pass all seeds, none, or one int")
        if seeds == list(range(seeds[0], seeds[0] + self.num_envs)):
            return seeds[0]
        return int(np.random.SeedSequence(seeds).generate_state(1)[0])

    def _rows(self, values: torch.Tensor, ended: np.ndarray, as_objects: bool = False) -> np.ndarray:
        """Rows of the ended envs (given in ended-index order) placed at their env index."""
        rows = self._numpy(values)
        if as_objects:
            placed = np.full(self.num_envs, None, dtype=object)
            for row, index in zip(rows, np.flatnonzero(ended), strict=True):
                placed[index] = row
            return placed
        full = np.zeros((self.num_envs, rows.shape[1]), dtype=rows.dtype)
        full[ended] = rows
        return full

    def _all(self) -> np.ndarray:
        return np.ones(self.num_envs, dtype=bool)

    @staticmethod
    def _numpy(value: torch.Tensor | TensorDict) -> np.ndarray:
        return np.asarray(value.detach().cpu().numpy())
