"""Export the trained actor: exported/policy.pt (TorchScript), exported/policy.onnx and exported/policy.json.

Both files compute forward(obs [B, 4], hidden [L, B, H]) -> (raw mean action [B, 1], new hidden [L, B, H]) with
the observation normaliser baked in and any batch size; hidden is zeros at an episode's start and the consumer
clips the action to +-action_clip. rsl-rl's own JIT export keeps the hidden state inside the module at batch
size 1, so this module makes it explicit instead; validation runs the same module, so what is validated is what
is exported.
"""

from __future__ import annotations

import contextlib
import copy
import logging
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import torch
from rsl_rl.models import RNNModel
from tensordict import TensorDict
from torch import nn

from wavelander import atomic
from wavelander.config.root import RootConfig
from wavelander.errors import CheckpointError
from wavelander.landing.observation import OBSERVATIONS, observation_size
from wavelander.runtime.provenance import git_state
from wavelander.training.checkpoint import load_checkpoint

ONNX_INPUTS = ("obs", "h_in")
ONNX_OUTPUTS = ("actions", "h_out")
"""Names in policy.onnx; `actions` as rsl-rl's and Isaac Lab's exporters name it."""


class InferencePolicy(nn.Module):
    """The deterministic actor with an explicit GRU state: normaliser -> GRU -> MLP -> mean action."""

    def __init__(self, actor: RNNModel) -> None:
        super().__init__()
        self.normalizer = copy.deepcopy(actor.obs_normalizer).cpu()
        self.rnn = copy.deepcopy(actor.rnn.rnn).cpu()
        self.mlp = copy.deepcopy(actor.mlp).cpu()
        self.output = actor.distribution.as_deterministic_output_module()
        self.eval()

    def forward(self, obs: torch.Tensor, hidden: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """One control step of B episodes."""
        latent, hidden_out = self.rnn(self.normalizer(obs).unsqueeze(0), hidden)
        return self.output(self.mlp(latent.squeeze(0))), hidden_out

    def initial_hidden(self, batch: int, device: str | torch.device = "cpu") -> torch.Tensor:
        """Zero GRU state for B new episodes."""
        return torch.zeros(self.rnn.num_layers, batch, self.rnn.hidden_size, device=device)


def architecture(config: RootConfig) -> dict[str, Any]:
    """The actor's shape, stored in checkpoints so that export needs nothing but the checkpoint."""
    ppo = config.ppo
    return {
        "hidden_dims": list(ppo.actor_hidden_dims),
        "activation": ppo.activation,
        "obs_normalization": ppo.obs_normalization,
        "rnn_type": "gru",
        "rnn_hidden_dim": ppo.rnn_hidden_dim,
        "rnn_num_layers": ppo.rnn_num_layers,
        "init_std": ppo.init_noise_std,
        "observation": config.env.observation,
    }


ARCHITECTURE_KEYS = (
    "hidden_dims",
    "activation",
    "obs_normalization",
    "rnn_type",
    "rnn_hidden_dim",
    "rnn_num_layers",
    "init_std",
)
"""What architecture() records: everything export needs to rebuild the actor."""


def actor_kwargs(arch: dict[str, Any]) -> dict[str, Any]:
    """rsl-rl RNNModel keyword arguments of an architecture dict."""
    return {
        "hidden_dims": list(arch["hidden_dims"]),
        "activation": arch["activation"],
        "obs_normalization": arch["obs_normalization"],
        "distribution_cfg": {"class_name": "GaussianDistribution", "init_std": arch["init_std"]},
        "rnn_type": arch["rnn_type"],
        "rnn_hidden_dim": arch["rnn_hidden_dim"],
        "rnn_num_layers": arch["rnn_num_layers"],
    }


def actor_from_checkpoint(payload: dict[str, Any]) -> RNNModel:
    """Rebuild the actor of a loaded checkpoint."""
    arch = payload["infos"]["architecture"]
    obs = TensorDict({"policy": torch.zeros(1, observation_size(arch.get("observation", "paper")))}, batch_size=[1])
    actor = RNNModel(obs, {"actor": ["policy"]}, "actor", 1, **actor_kwargs(arch))
    try:
        actor.load_state_dict(payload["actor_state_dict"])
    except RuntimeError as error:
        raise CheckpointError(
            f"the checkpoint's actor does not match its stored architecture ({str(error).splitlines()[0]})",
            fix="export a checkpoint written by this version of wavelander",
        ) from None
    return actor


EXPORTER_LOGGERS = ("torch.onnx", "torch.export", "torch._dynamo", "onnxscript", "onnx_ir")
"""Loggers of the ONNX exporter: it reports its internal steps (tens of warning and INFO lines, some over a
thousand characters) that say nothing about the exported policy, which the export checks itself."""


@contextlib.contextmanager
def _quiet_exporter() -> Iterator[None]:
    """Silence the TorchScript and ONNX exporters' warnings and log lines for the block; errors still raise."""
    loggers = [logging.getLogger(name) for name in EXPORTER_LOGGERS]
    levels = [logger.level for logger in loggers]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for logger in loggers:
            logger.setLevel(logging.ERROR)
        try:
            yield
        finally:
            for logger, level in zip(loggers, levels, strict=True):
                logger.setLevel(level)


def write_exported(policy: InferencePolicy, out_dir: Path, metadata: dict[str, Any]) -> Path:
    """Write policy.pt, policy.onnx and policy.json into out_dir and return it."""
    out_dir.mkdir(parents=True, exist_ok=True)
    policy = policy.cpu().eval()
    with _quiet_exporter():
        _write_modules(policy, out_dir)
    atomic.write_json(out_dir / "policy.json", metadata)
    return out_dir


def _write_modules(policy: InferencePolicy, out_dir: Path) -> None:
    torch.jit.script(policy).save(str(out_dir / "policy.pt"))
    obs = torch.zeros(2, policy.rnn.input_size)
    hidden = policy.initial_hidden(2)
    batch = torch.export.Dim("batch", min=1)
    torch.onnx.export(
        policy,
        (obs, hidden),
        str(out_dir / "policy.onnx"),
        input_names=list(ONNX_INPUTS),
        output_names=list(ONNX_OUTPUTS),
        dynamic_shapes={"obs": {0: batch}, "hidden": {1: batch}},
        opset_version=18,
        dynamo=True,
        external_data=False,
        verbose=False,
    )


def policy_metadata(
    config: RootConfig, payload: dict[str, Any], checkpoint: Path, source_mlflow_run_id: str | None = None
) -> dict:
    """The policy.json contract read by evaluation and deployment. The source is named by ids and paths relative
    to its run folder (<output_dir>/train/<source_run>/<checkpoint>), never by this machine's absolute paths."""
    run_dir = checkpoint.resolve().parent.parent
    arch = payload["infos"]["architecture"]
    names, units = OBSERVATIONS[arch.get("observation", "paper")]
    return {
        "observation": list(names),
        "units": list(units),
        "action_clip": payload["infos"].get("action_clip", config.env.action_clip),
        "control_dt": payload["infos"].get("control_dt", config.control_dt),
        "command_rate_max": payload["infos"].get("command_rate_max", config.env.command_rate_max),
        "rnn_type": arch["rnn_type"],
        "rnn_hidden_dim": arch["rnn_hidden_dim"],
        "rnn_num_layers": arch["rnn_num_layers"],
        "obs_size": len(names),
        "source_run": run_dir.name,
        "source_mlflow_run_id": source_mlflow_run_id,
        "git_commit": git_state()[0],
        "checkpoint": checkpoint.resolve().relative_to(run_dir).as_posix(),
        "iteration": int(payload["iter"]),
        "validation_success": payload["infos"].get("validation_success"),
    }


def exportable_payload(checkpoint: Path) -> dict[str, Any]:
    """The checkpoint's contents, or CheckpointError if it is not a training checkpoint that records its network
    and has finite actor weights (checked before an export stage opens its run, and again by every export)."""
    payload = load_checkpoint(checkpoint)
    infos = payload["infos"]
    arch = infos.get("architecture") if isinstance(infos, dict) else None
    missing = ARCHITECTURE_KEYS if not isinstance(arch, dict) else tuple(k for k in ARCHITECTURE_KEYS if k not in arch)
    if missing:
        raise CheckpointError(
            f"checkpoint {checkpoint} does not record its network ({', '.join(missing)} missing from its infos' "
            "architecture), so it cannot be rebuilt for export",
            fix="export a checkpoint written by `wavelander train` (model_<iteration>.pt or best.pt of a run)",
        )
    broken = [k for k, v in payload["actor_state_dict"].items() if v.is_floating_point() and not v.isfinite().all()]
    if broken:
        raise CheckpointError(
            f"checkpoint {checkpoint} has non-finite actor weights ({', '.join(broken[:3])}): its policy would "
            "command NaN",
            fix="export an earlier checkpoint of the run (model_<iteration>.pt) whose weights are finite",
        )
    return payload


def export_checkpoint(
    config: RootConfig, checkpoint: Path, out_dir: Path, source_mlflow_run_id: str | None = None
) -> Path:
    """Export one checkpoint file into out_dir (source_mlflow_run_id: the MLflow run that trained it, if known)."""
    payload = exportable_payload(checkpoint)
    policy = InferencePolicy(actor_from_checkpoint(payload))
    return write_exported(policy, out_dir, policy_metadata(config, payload, checkpoint, source_mlflow_run_id))
