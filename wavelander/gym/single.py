"""`gymnasium.make("wavelander/Landing-v0")`: one landing, a LandingVectorEnv of one env seen as a Gymnasium Env."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium
import numpy as np

from wavelander.config.root import RootConfig
from wavelander.errors import ActionError
from wavelander.gym.vector import LandingVectorEnv


class LandingGymEnv(gymnasium.Env):
    """A single landing; the step that ends an episode returns its last observation, and reset() starts the next."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}  # noqa: RUF012 (Gymnasium declares it an instance attribute, set on the class)

    def __init__(
        self,
        overrides: Sequence[str] = (),
        device: str = "cpu",
        config: RootConfig | None = None,
        render_mode: str | None = None,
    ) -> None:
        self.vector = LandingVectorEnv(1, overrides, device=device, config=config, render_mode=render_mode)
        self.config = self.vector.config
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": self.vector.metadata["render_fps"]}
        self.observation_space = self.vector.single_observation_space
        self.action_space = self.vector.single_action_space

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        """A new episode: seeded from seed when given, else from the next draw of this env's generator."""
        super().reset(seed=seed)
        episode_seed = int(self.np_random.integers(2**31 - 1)) if seed is None else seed
        obs, info = self.vector.reset(seed=episode_seed)
        return obs[0], {"critic": info["critic"][0]}

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict]:
        """One control step; action [1] in m/s (a wrong shape or a non-finite value is an ActionError)."""
        value = np.asarray(action, dtype=np.float32)
        if value.shape not in ((1,), ()):
            raise ActionError(
                f"action of shape {value.shape}, expected (1,)", fix="pass np.array([v], dtype=np.float32), v in m/s"
            )
        obs, reward, terminated, truncated, info = self.vector.step(value.reshape(1, 1))
        if terminated[0] or truncated[0]:
            final = info["final_info"]
            ended = {key: final[key][0] for key in ("critic", "touchdown", "success")}
            return info["final_obs"][0], float(reward[0]), bool(terminated[0]), bool(truncated[0]), ended
        return obs[0], float(reward[0]), False, False, {"critic": info["critic"][0]}

    def render(self) -> np.ndarray | None:
        """The rgb_array frame of the current state (wavelander.gym.render), or None without render_mode."""
        frames = self.vector.render()
        return None if frames is None else frames[0]
