"""Plan an ablation sweep's cells and launch those not yet finished through Hydra (stage `ablate`).

Re-running the same command reuses its sweep folder (named after the command's overrides): cells whose
result.json says FINISHED for the same overrides are skipped, failed or interrupted ones are run again.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from wavelander.ablation.sweep import NOT_SWEEPABLE, Sweep
from wavelander.config.root import RootConfig
from wavelander.errors import ConfigError
from wavelander.runtime.run_context import RunContext, run_label

PAPER_BOUNDS = ["30deg", "40deg", "60deg"]
"""Evaluation waves of a cell when neither ablation.waves nor a wave is given."""


def sweep_dir(config: RootConfig, sweep: Sweep) -> Path:
    """The sweep's folder: the same command gives the same folder, which is what makes a re-run resume."""
    identity = [o for o in sweep.fixed if not any(o.startswith(k) for k in NOT_SWEEPABLE)]
    swept = [
        "=".join([key, "+".join(sorted({c.overrides[i].split("=", 1)[1] for c in sweep.cells}))])
        for i, key in enumerate(sweep.swept_keys)
    ]
    return Path(config.output_dir) / "ablate" / run_label("sweep", [*swept, *identity])


def check_size(config: RootConfig, sweep: Sweep, yes: bool) -> None:
    """Refuse a sweep larger than ablation.max_cells unless the user confirmed it."""
    if len(sweep.cells) > config.ablation.max_cells and not yes:
        raise ConfigError(
            f"the sweep has {len(sweep.cells)} cells, more than ablation.max_cells={config.ablation.max_cells}",
            fix="pass --yes to run it anyway, or raise ablation.max_cells",
        )


def eval_waves(config: RootConfig, sweep: Sweep) -> list[str]:
    """Waves each cell is evaluated on: ablation.waves, else the wave the command gave, else 30/40/60 deg."""
    given_wave = next((o.split("=", 1)[1] for o in sweep.fixed if o.startswith("wave=")), None)
    return list(config.ablation.waves or ([given_wave] if given_wave else PAPER_BOUNDS))


def describe(config: RootConfig, sweep: Sweep) -> None:
    """Print the cells and what each will run (for --dry-run)."""
    from wavelander.config.compose import compose
    from wavelander.runtime.registry import stage_overrides
    from wavelander.runtime.terminal import make_console

    console = make_console()
    waves = eval_waves(config, sweep)
    console.print(f"{len(sweep.cells)} cell(s); fixed: {' '.join(sweep.fixed) or '(none)'}")
    for cell in sweep.cells:
        train = compose(stage_overrides("train", [*sweep.fixed, *cell.overrides]))
        console.print(
            f"  cell {cell.index}: {' '.join(cell.overrides)} -> train wave={train.wave.name} ppo={train.ppo.name} "
            f"({train.ppo.num_envs} envs x {train.ppo.max_iterations} iterations) x {config.ablation.train_seeds} "
            f"seed(s), export, evaluate on {'/'.join(config.ablation.vehicles)} x {'/'.join(waves)} "
            f"x {config.ablation.seeds} paired seeds"
        )


def sweep_plan(config: RootConfig, ctx: RunContext, sweep: Sweep) -> dict:
    waves = eval_waves(config, sweep)
    return {
        "fixed": list(sweep.fixed),
        "swept_keys": list(sweep.swept_keys),
        "cells": [{"index": c.index, "overrides": list(c.overrides), "slug": c.slug} for c in sweep.cells],
        "seeds": config.ablation.seeds,
        "train_seeds": config.ablation.train_seeds,
        "eval_seed": config.seed,
        "vehicles": list(config.ablation.vehicles),
        "waves": list(waves),
        "tracking_uri": ctx.tracker.uri,
    }


def launch(config: RootConfig, ctx: RunContext, indices: list[int]) -> None:
    settings = config.ablation
    command = [
        sys.executable,
        "-m",
        "wavelander.ablation.hydra_app",
        "--multirun",
        f"ablation.cell={','.join(str(i) for i in indices)}",
        f"ablation.sweep_dir='{ctx.run_dir.resolve()}'",
        f"ablation.parent_run_id={ctx.mlflow_run_id or 'null'}",
        f"ablation.launcher={settings.launcher}",
        f"ablation.n_jobs={settings.n_jobs}",
        f"hydra.sweep.dir='{ctx.run_dir.resolve() / 'hydra'}'",
    ]
    if settings.launcher != "basic":
        command.append(f"hydra/launcher={settings.launcher}")
    if settings.launcher == "joblib":
        command.append(f"hydra.launcher.n_jobs={settings.n_jobs}")
    ctx.console.print(f"launching {len(indices)} cell(s) with the {settings.launcher} launcher")
    subprocess.run(command, check=False)
