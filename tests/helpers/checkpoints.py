"""A tiny training checkpoint in the layout `wavelander train` writes: what export accepts, without a training."""

from __future__ import annotations

from pathlib import Path

import torch
from rsl_rl.models import RNNModel
from tensordict import TensorDict

from wavelander.training.checkpoint import save_atomic
from wavelander.training.export import actor_kwargs

ARCHITECTURE = {"hidden_dims": [8], "activation": "elu", "obs_normalization": True, "rnn_type": "gru",
                "rnn_hidden_dim": 8, "rnn_num_layers": 1, "init_std": 1.5}  # fmt: skip
"""A small actor of the paper's kind (a GRU over the 4-entry observation)."""


def write_checkpoint(path: Path, iteration: int = 1) -> Path:
    """A checkpoint with a freshly initialised tiny actor at path (its folders made); returns path."""
    torch.manual_seed(0)
    obs = TensorDict({"policy": torch.zeros(1, 4)}, batch_size=[1])
    actor = RNNModel(obs, {"actor": ["policy"]}, "actor", 1, **actor_kwargs(ARCHITECTURE))
    infos = {"architecture": ARCHITECTURE}
    save_atomic(
        {"actor_state_dict": actor.state_dict(), "critic_state_dict": {}, "iter": iteration, "infos": infos}, path
    )
    return path
