"""Start a training run from an exported policy (policy.pt, or the folder holding it with its policy.json).

The shipped policy comes as an export, not as a training checkpoint: its actor (normaliser, GRU, MLP) is all that
deployment needs, and all that is kept. `init_from=<policy folder>` (or `init_from=shipped`) copies those weights
into the new run's actor; the critic, the action noise (ppo.init_noise_std), the optimiser, the iteration count and
the curriculum start afresh. A fine-tune from an export therefore wants a smaller initial noise than training from
scratch, or the first iterations explore far from the policy it starts from.

A start from a training checkpoint whose critic saw fewer inputs (a run that adds env.critic_foresight_s) widens the
critic's input layer (`widen_critic_input`) instead of refusing it.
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


def widen_critic_input(state: dict[str, torch.Tensor], observations: torch.Tensor) -> dict[str, torch.Tensor]:
    """A checkpoint's critic weights for this run's wider critic input: the inputs it lacks (at the end, as
    env.critic_foresight_s appends them) get zero weight in the first layer, so its values are unchanged at first,
    and normaliser statistics from `observations` (the run's first critic observations, [N, inputs]) so that they
    arrive at unit scale. A critic with more inputs than the run's is a CheckpointError."""
    first = "rnn.rnn.weight_ih_l0" if "rnn.rnn.weight_ih_l0" in state else "mlp.0.weight"
    have, want = int(state[first].shape[1]), int(observations.shape[1])
    if have == want:
        return state
    if have > want:
        raise CheckpointError(
            f"the checkpoint's critic sees {have} inputs, this run's {want}",
            fix="start with the checkpoint's env settings (env.critic_foresight_s, env.observation)",
        )
    extra = observations[:, have:].to(state[first].device)
    mean = extra.mean(0, keepdim=True)
    var = extra.var(0, unbiased=False, keepdim=True)
    weight = state[first]
    widened = dict(state)
    widened[first] = torch.cat([weight, weight.new_zeros(weight.shape[0], want - have)], dim=1)
    widened["obs_normalizer._mean"] = torch.cat([state["obs_normalizer._mean"], mean], dim=1)
    widened["obs_normalizer._var"] = torch.cat([state["obs_normalizer._var"], var], dim=1)
    widened["obs_normalizer._std"] = torch.cat([state["obs_normalizer._std"], var.sqrt()], dim=1)
    return widened
