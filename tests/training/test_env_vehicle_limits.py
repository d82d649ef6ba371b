"""Thrust limits and rotor lag in the 1-D env: the defaults are today's env bit for bit; the new stages behave."""

from __future__ import annotations

import hashlib

import pytest
import torch

from wavelander.config import compose
from wavelander.stages.composition import stage_overrides
from wavelander.training.env import LandingEnv

# sha256 of a seeded rollout recorded from the env before thrust limits and rotor lag existed (commit cf4b45f).
BEFORE = {
    "paper": "77258e4b61c9c54ea62e2cccc012a56c6c8ad432a6830b9d9abb50ea02aba77e",
    "finetune": "659c1256e14a85b5456f0acdf23350a7b54965cb4a25f656be940b4fdfc7c183",
}


def rollout_digest(overrides: list[str], num_envs: int = 64, steps: int = 300, seed: int = 7) -> str:
    """sha256 of every observation, reward, done flag and vehicle state of a seeded rollout with random actions."""
    env = LandingEnv(compose(stage_overrides("train", [*overrides, "device=cpu"])), num_envs, seed=seed)
    actions = torch.Generator().manual_seed(11)
    digest = hashlib.sha256(env.get_observations()["critic"].numpy().tobytes())
    for _ in range(steps):
        obs, reward, done, _ = env.step(0.5 * torch.randn(num_envs, 1, generator=actions) - 0.1)
        for tensor in (obs["policy"], obs["critic"], reward, done, env.z, env.v):
            digest.update(tensor.contiguous().numpy().tobytes())
    return digest.hexdigest()


@pytest.mark.parametrize(
    ("name", "overrides"), [("paper", ["reward=paper", "ppo=paper"]), ("finetune", ["experiment=finetune"])]
)
def test_the_default_env_replays_the_env_before_thrust_limits_bit_for_bit(name: str, overrides: list[str]) -> None:
    assert rollout_digest(overrides) == BEFORE[name]
