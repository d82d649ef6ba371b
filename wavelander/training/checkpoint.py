"""Checkpoints on disk: atomic writes, safe loading, and finding the one a run folder or MLflow run id means.

A checkpoint is rsl-rl's dict (actor, critic and optimiser state, "iter") with "infos" holding wavelander's
training state (curriculum, best validation, network architecture) as plain values, so that every checkpoint
loads with torch.load(weights_only=True): loading one never runs code from the file. A resume trains the network
a checkpoint holds, so a size given otherwise is refused before the run starts (`check_network`).
"""

from __future__ import annotations

import io
import re
from pathlib import Path
from typing import Any

import torch

from wavelander import atomic
from wavelander.config.root import RootConfig
from wavelander.errors import CheckpointError, ConfigError

CHECKPOINT_DIR = "checkpoints"
"""Folder of a training run that holds its checkpoints."""
BEST = "best.pt"
"""File name of the checkpoint with the best validation success."""
_PERIODIC = re.compile(r"model_(\d+)\.pt$")


def save_atomic(payload: dict[str, Any], path: str | Path) -> None:
    """Serialise in memory, then write atomically (wavelander.atomic): an interrupted or failed write never leaves
    a broken file or a temporary one, and a full disk is the OSError it is (torch's own writer reports it as an
    opaque RuntimeError)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    buffer = io.BytesIO()
    torch.save(payload, buffer)
    atomic.write_bytes(path, buffer.getvalue())


def load_checkpoint(path: str | Path, map_location: str = "cpu") -> dict[str, Any]:
    """Load a checkpoint with weights_only=True; a missing, corrupt or foreign file is a one-line CheckpointError."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"checkpoint {path} does not exist", fix="give a run folder or a checkpoint file")
    try:
        payload = torch.load(path, map_location=map_location, weights_only=True)
    except Exception as error:
        raise CheckpointError(
            f"checkpoint {path} cannot be read ({type(error).__name__}); it is corrupt or not a wavelander checkpoint",
            fix="use another checkpoint of the run, e.g. an earlier model_<iteration>.pt",
        ) from None
    required = ("actor_state_dict", "critic_state_dict", "iter", "infos")
    if not isinstance(payload, dict) or any(key not in payload for key in required):
        raise CheckpointError(f"{path} is not a wavelander training checkpoint", fix="give a file written by train")
    return payload


def periodic_checkpoints(run_dir: Path) -> list[Path]:
    """model_<iteration>.pt files of a run, oldest first."""
    folder = run_dir / CHECKPOINT_DIR
    found = [(iteration, p) for p in folder.glob("model_*.pt") if (iteration := periodic_iteration(p)) is not None]
    return [p for _, p in sorted(found)]


def periodic_iteration(path: Path) -> int | None:
    """The iteration in a model_<iteration>.pt name; None for any other file."""
    match = _PERIODIC.search(path.name)
    return None if match is None else int(match.group(1))


def _run_dir_of(source: str, config: RootConfig) -> Path:
    """A run folder, given as a path or as the MLflow run id whose run_dir tag points at it."""
    path = Path(source)
    if path.is_dir():
        return path
    from mlflow.tracking import MlflowClient

    from wavelander.runtime.tracking import resolve_uri

    try:
        run = MlflowClient(tracking_uri=resolve_uri(config.tracking, config.output_dir)).get_run(source)
        return Path(run.data.tags["run_dir"])
    except Exception:
        raise CheckpointError(
            f"'{source}' is neither a run folder, a checkpoint file nor an MLflow run id of this store",
            fix="give the training run folder under outputs/train/, a .pt file, or its MLflow run id",
        ) from None


def resolve_checkpoint(source: str, config: RootConfig, prefer_best: bool) -> Path:
    """The checkpoint that source means: a file as given; for a run, best.pt (prefer_best) or the latest one."""
    path = Path(source)
    if path.suffix == ".pt" or path.is_file():
        if not path.is_file():
            raise CheckpointError(f"checkpoint {path} does not exist", fix="check the path")
        return path
    run_dir = _run_dir_of(source, config)
    best = run_dir / CHECKPOINT_DIR / BEST
    periodic = periodic_checkpoints(run_dir)
    if prefer_best and best.is_file():
        return best
    if periodic:
        return periodic[-1]
    if best.is_file():
        return best
    raise CheckpointError(f"run folder {run_dir} has no checkpoints", fix="train first, or give another run")


def network_sizes(state: dict[str, torch.Tensor]) -> tuple[list[int], int, int]:
    """The MLP hidden sizes, GRU hidden size and GRU layer count an actor's or critic's weights hold (read from the
    tensors, so checkpoints of any wavelander version answer)."""
    linears = sorted(int(name.split(".")[1]) for name in state if name.startswith("mlp.") and name.endswith(".weight"))
    hidden = [int(state[f"mlp.{index}.weight"].shape[0]) for index in linears[:-1]]
    layers = [name for name in state if name.startswith("rnn.rnn.weight_hh_l")]
    return hidden, int(state["rnn.rnn.weight_hh_l0"].shape[1]), len(layers)


def check_network(path: Path, config: RootConfig) -> None:
    """Refuse to resume from a checkpoint whose network sizes differ from the config's ppo ones (its weights would
    not load), naming the first key that differs, before any run folder or MLflow run exists."""
    payload = load_checkpoint(path)
    actor_hidden, rnn_hidden, rnn_layers = network_sizes(payload["actor_state_dict"])
    ppo = config.ppo
    sizes = {
        "ppo.actor_hidden_dims": (actor_hidden, list(ppo.actor_hidden_dims)),
        "ppo.critic_hidden_dims": (network_sizes(payload["critic_state_dict"])[0], list(ppo.critic_hidden_dims)),
        "ppo.rnn_hidden_dim": (rnn_hidden, ppo.rnn_hidden_dim),
        "ppo.rnn_num_layers": (rnn_layers, ppo.rnn_num_layers),
    }
    for key, (held, given) in sizes.items():
        if held != given:
            raise ConfigError(
                f"resume: {path} holds a network with {key}={held}, not the {given} given",
                fix=f"drop the {key} override (a resume trains the run's own network), or start a new run without "
                "resume= to train another size",
            )
