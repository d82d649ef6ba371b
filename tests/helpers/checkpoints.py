"""A training checkpoint in the layout `wavelander train` writes: what export accepts, without a training."""

from __future__ import annotations

from pathlib import Path

import torch
from rsl_rl.models import RNNModel
from tensordict import TensorDict

from wavelander.config import compose
from wavelander.training.checkpoint import save_atomic
from wavelander.training.export import actor_kwargs, architecture


def write_checkpoint(path: Path, iteration: int = 1) -> Path:
    """A checkpoint of the default config's actor, freshly initialised, at path (its folders made); returns path."""
    torch.manual_seed(0)
    arch = architecture(compose([]))
    obs = TensorDict({"policy": torch.zeros(1, 4)}, batch_size=[1])
    actor = RNNModel(obs, {"actor": ["policy"]}, "actor", 1, **actor_kwargs(arch))
    payload = {"actor_state_dict": actor.state_dict(), "critic_state_dict": {}, "iter": iteration}
    save_atomic({**payload, "infos": {"architecture": arch}}, path)
    return path
