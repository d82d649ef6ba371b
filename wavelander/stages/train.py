"""Stage `train`: rsl-rl PPO on the batched landing env (wavelander.training.trainer), then export the best
checkpoint. `resume=<run>` goes on in that run's folder and MLflow run from its latest checkpoint, as the
uninterrupted run would (wavelander.training.resume); a run that finished resumes to itself. Under torchrun
(`torchrun --nproc_per_node=N -m wavelander train`) N processes train the one policy; rank 0 writes the run."""

from __future__ import annotations

import json
import time
from pathlib import Path

import torch

from wavelander import atomic
from wavelander.config.presets import wave_presets
from wavelander.config.rerun import OVERRIDES_FILE
from wavelander.config.root import RootConfig
from wavelander.errors import ConfigError
from wavelander.runtime.run_context import RunContext
from wavelander.training import writer
from wavelander.training.checkpoint import (
    BEST,
    CHECKPOINT_DIR,
    load_checkpoint,
    periodic_checkpoints,
    periodic_iteration,
    resolve_checkpoint,
)
from wavelander.training.export import export_checkpoint
from wavelander.training.learning_curve import FIGURE, plot_learning_curve
from wavelander.training.selection import SELECTION_FILE, select_on_bounds
from wavelander.training.trainer import Trainer, bounds_at, bounds_of, progress_bar


def resume_dir(config: RootConfig) -> Path | None:
    """The run folder `resume=` goes on in: the training run folder of the checkpoint it names (None for a
    checkpoint file outside one, which starts a new run from it)."""
    checkpoint = resolve_checkpoint(str(config.resume), config, prefer_best=False)
    folder = checkpoint.parent.parent
    return folder if checkpoint.parent.name == CHECKPOINT_DIR and (folder / OVERRIDES_FILE).is_file() else None


def finished_before(config: RootConfig, folder: Path) -> str | None:
    """The line to print when `resume=folder` has nothing left to do (its run finished, trained every iteration
    asked for and exported), else None."""
    try:
        status = json.loads((folder / "status.json").read_text()).get("status")
    except (OSError, ValueError, AttributeError):
        return None
    policy = folder / "exported" / "policy.pt"
    latest = periodic_checkpoints(folder)
    if status != "FINISHED" or not policy.is_file() or not latest:
        return None
    if resolve_checkpoint(str(config.resume), config, prefer_best=False).resolve() != latest[-1].resolve():
        return None  # an earlier checkpoint named on purpose: train on from it
    trained = int(periodic_iteration(latest[-1]) or 0) + 1
    if trained < config.ppo.max_iterations:
        return None
    return f"{folder} finished its {trained} iterations before: nothing to train or export (its policy: {policy})"


def run(config: RootConfig, ctx: RunContext) -> None:
    """Train, validate every ppo.validation_interval iterations, export the best checkpoint."""
    if config.wave.kind != "multisine":
        raise ConfigError(
            f"wave={config.wave.name} (kind {config.wave.kind}) is an evaluation-only motion: the training env "
            "implements the paper's multisine model",
            fix="train on wave=train or a multisine preset and evaluate on this one",
        )
    if config.ppo.torch_threads > 0:
        torch.set_num_threads(config.ppo.torch_threads)
    validation_waves = wave_presets(config.ppo.validation_waves)
    with writer.bound(ctx), progress_bar(ctx) as progress:
        trainer = Trainer(config, ctx, progress, validation_waves)
        lead = ctx.ranks.lead  # under torchrun rank 0 alone flies the baselines, selects, exports and reports
        baseline = trainer.baseline() if lead else 0.0  # before a resume restores the generators: draws stay in step
        start = trainer.resume(config.resume) if config.resume else 0
        if config.init_from:
            trainer.start_from(config.init_from)
        progress.update(trainer.task, completed=start)
        remaining = config.ppo.max_iterations - start
        try:
            if remaining > 0:
                trainer.runner.learn(remaining)
        except KeyboardInterrupt as error:
            error.detail = trainer.redo_note()  # type: ignore[attr-defined]  # read by the CLI's interrupt message
            raise
    if not lead:
        return
    best = ctx.run_dir / CHECKPOINT_DIR / BEST
    final = best if best.is_file() else resolve_checkpoint(str(ctx.run_dir), config, prefer_best=False)
    selection: dict[str, float] = {}
    if config.ppo.select_checkpoint == "bounds":
        final, rows = select_on_bounds(ctx.run_dir, config, validation_waves, ctx.device)
        selection = next(row for row in rows if row["chosen"])
        ctx.log_artifact(ctx.run_dir / SELECTION_FILE)
    exported = export_checkpoint(config, final, ctx.run_dir / "exported", ctx.mlflow_run_id)
    ctx.log_artifact(exported, "exported")
    wall = time.monotonic() - trainer.started
    exported_iteration = int(load_checkpoint(final)["iter"])
    if selection:
        bounds = bounds_of(trainer, {**trainer.baselines, **selection})
    else:
        bounds = bounds_at(trainer, exported_iteration)
    summary = {
        "best_success": trainer.best_success,
        "best_iteration": trainer.best_iteration,
        "constant_descent_success": baseline,
        "iterations": config.ppo.max_iterations,
        "wall_time_s": wall,
        "exported_from": str(final),
        "exported_iteration": exported_iteration,
        "bounds": bounds,
        "selected_on_bounds": selection,
    }
    atomic.write_json(ctx.run_dir / "training_summary.json", summary)
    if trainer.history:
        samples = config.ppo.num_envs * config.ppo.num_steps_per_env
        plot_learning_curve(trainer.history, samples, list(trainer.bounds), ctx.run_dir / FIGURE)
    for name in ("validation.csv", "training_summary.json", FIGURE):
        if (ctx.run_dir / name).is_file():
            ctx.log_artifact(ctx.run_dir / name)
    ctx.log_metrics({"Summary/best_success": trainer.best_success, "Summary/wall_time_s": wall})
    ctx.console.print(
        f"best validation success {trainer.best_success:.3f} at iteration {trainer.best_iteration} "
        f"(constant descent {baseline:.3f}); exported to {exported}"
    )
    if selection:
        ctx.console.print(
            f"exported {final.name} (iteration {exported_iteration}), the best mean success on "
            f"{', '.join(config.ppo.validation_waves)} over {config.ppo.select_episodes} episodes each: "
            f"{selection['mean']:.3f} ({SELECTION_FILE})"
        )
    for name, row in bounds.items():
        ctx.console.print(
            f"  {name}: policy {row['policy']:.3f}, wait_calm {row['wait_calm']:.3f}, constant {row['constant']:.3f}"
        )
