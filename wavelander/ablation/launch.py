"""Plan an ablation sweep's cells and launch those not yet finished through Hydra (stage `ablate`).

Re-running the same command reuses its sweep folder (wavelander.ablation.plan.sweep_dir): cells whose result.json
says FINISHED for the same identity are skipped, failed or interrupted ones are run again.
"""

from __future__ import annotations

import os

from wavelander.ablation.sweep import Sweep
from wavelander.config.compose import quote_value
from wavelander.config.root import RootConfig
from wavelander.errors import ConfigError
from wavelander.runtime.launcher import multirun_command, run_children
from wavelander.runtime.run_context import RunContext

STOPPED = "stopped"
"""Marker file in the sweep folder: an interrupted joblib worker writes it, so that the cells still queued behind it
return at once instead of starting; each launch removes it."""


def check_size(config: RootConfig, sweep: Sweep, yes: bool) -> None:
    """Refuse a sweep larger than ablation.max_cells unless the user confirmed it."""
    if len(sweep.cells) > config.ablation.max_cells and not yes:
        raise ConfigError(
            f"the sweep has {len(sweep.cells)} cells, more than ablation.max_cells={config.ablation.max_cells}",
            fix="pass --yes to run it anyway, or raise ablation.max_cells",
        )


def describe(config: RootConfig, sweep: Sweep, plan: dict) -> None:
    """Print the cells and what each will run (for --dry-run)."""
    from wavelander.config.compose import compose
    from wavelander.runtime.terminal import make_console
    from wavelander.stages.composition import stage_overrides

    console = make_console()
    waves = plan["waves"]
    console.print(f"{len(sweep.cells)} cell(s); fixed: {' '.join(sweep.fixed) or '(none)'}")
    for cell, planned in zip(sweep.cells, plan["cells"], strict=True):
        train = compose(stage_overrides("train", [*sweep.fixed, *cell.overrides]))
        console.print(
            f"  cell {cell.index}: {' '.join(cell.overrides)} -> train wave={train.wave.name} ppo={train.ppo.name} "
            f"({train.ppo.num_envs} envs x {train.ppo.max_iterations} iterations) x {config.ablation.train_seeds} "
            f"seed(s), export, evaluate on {'/'.join(config.ablation.vehicles)} x {'/'.join(waves)} "
            f"x {config.ablation.seeds} paired seeds [cells/{planned['slug']}]"
        )


def launch(config: RootConfig, ctx: RunContext, indices: list[int]) -> None:
    """Run the cells `indices` through the Hydra app with the configured launcher, in a child process."""
    settings = config.ablation
    sweep = [
        f"ablation.cell={','.join(str(i) for i in indices)}",
        f"ablation.sweep_dir={quote_value(str(ctx.run_dir.resolve()))}",
        f"ablation.parent_run_id={ctx.mlflow_run_id or 'null'}",
        f"ablation.launcher={settings.launcher}",
        f"ablation.n_jobs={settings.n_jobs}",
    ]
    hydra_dir = str(ctx.run_dir.resolve() / "hydra")
    command = multirun_command("wavelander.ablation.hydra_app", sweep, settings.launcher, settings.n_jobs, hydra_dir)
    ctx.console.print(f"launching {len(indices)} cell(s) with the {settings.launcher} launcher")
    (ctx.run_dir / STOPPED).unlink(missing_ok=True)
    env = {**os.environ, "MLFLOW_TRACKING_URI": ctx.tracker.uri}  # the sweep's store, credentials included
    run_children(command, jobs_in_workers=settings.launcher == "joblib", env=env)
