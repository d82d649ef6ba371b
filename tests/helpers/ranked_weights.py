"""`torchrun ... tests/helpers/ranked_weights.py train <overrides>`: the wavelander command, with two probes a test
sets in the environment. WEIGHTS_DIR: after every PPO update each rank appends a digest of its actor's and critic's
weights (normalisers included) to WEIGHTS_DIR/rank<RANK>.txt. STOP_AFTER: every rank is interrupted after that
iteration's hook, before its checkpoint is written."""

from __future__ import annotations

import hashlib
import os
from pathlib import Path
from typing import Any

from rsl_rl.algorithms import PPO
from wavelander.cli.main import main

from wavelander.training.trainer import Trainer

update, on_iteration = PPO.update, Trainer.on_iteration


def recorded_update(self: PPO) -> Any:
    """rsl-rl's update, then this rank's weights' digest."""
    result = update(self)
    digest = hashlib.sha256()
    for model in (self.actor, self.critic):
        for tensor in model.state_dict().values():
            digest.update(tensor.detach().cpu().numpy().tobytes())
    with (Path(os.environ["WEIGHTS_DIR"]) / f"rank{os.environ['RANK']}.txt").open("a") as handle:
        handle.write(digest.hexdigest() + "\n")
    return result


def stopping_hook(self: Trainer, summary: dict[str, Any]) -> None:
    """The trainer's hook, interrupted after iteration STOP_AFTER."""
    on_iteration(self, summary)
    if summary["iteration"] == int(os.environ["STOP_AFTER"]):
        raise KeyboardInterrupt


if "WEIGHTS_DIR" in os.environ:
    PPO.update = recorded_update  # type: ignore[method-assign]
if "STOP_AFTER" in os.environ:
    Trainer.on_iteration = stopping_hook  # type: ignore[method-assign]
main()
