"""An rsl-rl LogWriter that sends training metrics and files to MLflow through the run context.

rsl-rl builds its writer from a class name and deep-copies the constructor kwargs, so the run context cannot be
passed as one; the stage binds it here for the duration of training instead (`bound(ctx)`).
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from rsl_rl.utils.log_writer import LogWriter

from wavelander import atomic
from wavelander.runtime.run_context import RunContext

_BOUND: list[RunContext] = []
WALL_TIME_INDEXED = frozenset({"Train/mean_reward/time", "Train/mean_episode_length/time"})
"""Tags rsl-rl logs with elapsed seconds as the step; MLflow's step is the iteration, so they are not sent."""


@contextmanager
def bound(ctx: RunContext) -> Iterator[None]:
    """Make ctx the run context of every MlflowLogWriter created inside the block."""
    _BOUND.append(ctx)
    try:
        yield
    finally:
        _BOUND.remove(ctx)


def metric_name(tag: str) -> str:
    """rsl-rl's tag as an MLflow metric name: no leading "/", only characters MLflow accepts."""
    return re.sub(r"[^A-Za-z0-9_\-. /]", "_", tag.lstrip("/"))


class MlflowLogWriter(LogWriter):
    """Buffers one iteration's scalars and logs them in one call (flush), as MLflow wants batched metrics."""

    def __init__(self, log_dir: str | None = None, **_: Any) -> None:
        if not _BOUND:
            raise RuntimeError("MlflowLogWriter needs a run context: create it inside writer.bound(ctx)")
        self.ctx = _BOUND[-1]
        self.log_dir = log_dir
        self.pending: dict[str, float] = {}
        self.step: int | None = None

    def add_scalar(self, tag: str, scalar_value: float, global_step: int) -> None:
        """Buffer a scalar; rsl-rl's wall-time-indexed duplicates of the train curves are dropped."""
        if tag in WALL_TIME_INDEXED:
            return
        if self.step is not None and global_step != self.step:
            self.flush()
        self.step = global_step
        self.pending[metric_name(tag)] = float(scalar_value)

    def flush(self) -> None:
        """Log the buffered scalars of the current iteration in one batch."""
        if self.pending:
            self.ctx.log_metrics(self.pending, step=self.step)
            self.pending = {}

    def store_config(self, env_cfg: dict | object, train_cfg: dict) -> None:
        """Write rsl-rl's resolved runner config beside the run config and log it once."""
        path = self.ctx.run_dir / "rsl_rl.json"
        atomic.write_text(path, json.dumps({"runner": train_cfg, "env": env_cfg}, indent=2, default=str))
        self.ctx.log_artifact(path)

    def save_model(self, model_path: str, it: int) -> None:
        """Log a checkpoint as an artifact under checkpoints/."""
        self.ctx.log_artifact(Path(model_path), "checkpoints")

    def save_file(self, path: str) -> None:
        """Log a file rsl-rl asks to keep (its git diffs)."""
        self.ctx.log_artifact(Path(path), "rsl_rl")

    def stop(self) -> None:
        """Flush what is left; the run context closes the MLflow run."""
        self.flush()
