"""Start a training run from an exported policy (policy.pt, or the folder holding it with its policy.json).

The shipped policy comes as an export, not as a training checkpoint: its actor (normaliser, GRU, MLP) is all that
deployment needs, and all that is kept. `init_from=<policy folder>` (or `init_from=shipped`) copies those weights
into the new run's actor; the critic, the action noise (ppo.init_noise_std), the optimiser, the iteration count and
the curriculum start afresh. A fine-tune from an export therefore wants a smaller initial noise than training from
scratch, or the first iterations explore far from the policy it starts from.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import torch
from torch import nn

from wavelander.errors import CheckpointError
from wavelander.policies import shipped_policy

EXPORTED_TO_ACTOR = {"normalizer.": "obs_normalizer.", "rnn.": "rnn.rnn.", "mlp.": "mlp."}
"""Prefixes of the exported module's parameters (training.export.InferencePolicy) and those of rsl-rl's actor."""


def exported_policy_file(source: str) -> Path | None:
    """The policy.pt that init_from names when it names an export ('shipped', a policy folder or its policy.pt
    with policy.json beside it); None for a training checkpoint or run."""
    path = Path(shipped_policy()) if source == "shipped" else Path(source)
    if path.is_dir() and (path / "policy.json").is_file():
        path = path / "policy.pt"
    if path.name == "policy.pt" and (path.parent / "policy.json").is_file():
        if not path.is_file():
            raise CheckpointError(
                f"exported policy {path} does not exist", fix="export the run again, or check the path"
            )
        return path
    return None


def load_exported_actor(actor: nn.Module, policy_file: Path) -> None:
    """Copy the exported policy's normaliser, GRU and MLP weights into rsl-rl's actor, shapes checked."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            exported = torch.jit.load(str(policy_file), map_location="cpu").state_dict()
    except (RuntimeError, ValueError) as error:
        raise CheckpointError(
            f"{policy_file} is not an exported policy ({str(error).splitlines()[0]})",
            fix="give init_from a policy folder written by `wavelander export`, or a training checkpoint",
        ) from None
    target = actor.state_dict()
    renamed = {}
    for name, value in exported.items():
        prefix = next((p for p in EXPORTED_TO_ACTOR if name.startswith(p)), None)
        key = None if prefix is None else EXPORTED_TO_ACTOR[prefix] + name[len(prefix) :]
        if key not in target or target[key].shape != value.shape:
            raise CheckpointError(
                f"{policy_file} does not fit this run's actor ({name} {tuple(value.shape)})",
                fix="train with the exported policy's network sizes (policy.json, ppo.actor_hidden_dims)",
            )
        renamed[key] = value.to(target[key].device)
    missing = {k for k in target if not k.startswith("distribution.")} - set(renamed)
    if missing:
        raise CheckpointError(
            f"{policy_file} lacks actor weights {sorted(missing)[:3]}", fix="export the policy with this version"
        )
    actor.load_state_dict({**target, **renamed})
