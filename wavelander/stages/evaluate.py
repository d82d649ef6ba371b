"""Stage `evaluate` (`wavelander eval`): the paired-seed grid (wavelander.evaluation.grid), its summary, table,
figures and MLflow logs; `resume=<eval run folder>` keeps the episodes that folder finished under the same plan
(wavelander.evaluation.resume)."""

from __future__ import annotations

import dataclasses
import json
import shlex
from pathlib import Path

from wavelander import atomic
from wavelander.config import RootConfig
from wavelander.config.presets import cell_configs
from wavelander.evaluation import figures, resume, shards
from wavelander.evaluation.grid import run_grid, summarise, table_markdown, write_traces
from wavelander.evaluation.strategies import STRATEGIES
from wavelander.evaluation.workers import WorkerLost
from wavelander.landing.policy import ExportedPolicy, PolicyChoice, choose_policy, load_policy
from wavelander.policies import SHIPPED
from wavelander.runtime.run_context import RunContext
from wavelander.runtime.terminal import print_markdown
from wavelander.sim.kernels import first_compile
from wavelander.stages.eval_shards import ShardsUnfinished, run_sharded

COMPILING = "compiling the simulator's kernels (first run only, up to a minute)"
"""Said before the first episode when no kernel is cached yet, so that the wait does not read as a hang."""


def _flies_policy(config: RootConfig) -> bool:
    """Whether a strategy of the grid flies the policy file (eval.policy)."""
    return any(STRATEGIES[s].needs_policy for s in config.eval.strategies if s in STRATEGIES)


def _chosen(config: RootConfig, run_dir: Path) -> tuple[RootConfig, PolicyChoice | None]:
    """The config with eval.policy set to the policy file it flies (None when no strategy needs one). A training
    checkpoint is exported into run_dir/exported first (once: a resumed run flies the export it made)."""
    if not _flies_policy(config):
        return config, None
    choice = choose_policy(config.eval.policy, config.output_dir)
    if choice.checkpoint:
        exported = run_dir / "exported" / "policy.pt"
        if not exported.is_file():
            from wavelander.training.export import export_checkpoint

            export_checkpoint(config, choice.path, exported.parent)
        choice = PolicyChoice(exported, f"exported from {choice.path} into this run's folder")
    return dataclasses.replace(config, eval=dataclasses.replace(config.eval, policy=str(choice.path))), choice


def resume_dir(config: RootConfig, overrides: list[str]) -> Path:
    """The eval run folder that resume= names, once its recorded plan is checked to be this run's and its
    episodes.csv readable (before any file in it is touched): the resumed run writes into it."""
    folder = Path(str(config.resume))
    config, _ = _chosen(config, folder)
    vehicles, waves = cell_configs(config, overrides)
    plan = resume.eval_plan(config, vehicles, waves)
    resume.finished_rows(folder, plan, resume.expected_episodes(config, vehicles, waves))
    return folder


def _earlier_wall(out: Path) -> float:
    """The wall time the folder's earlier runs took (summary.json of a finished one), 0 when it has none: a resume
    adds its own to it rather than replacing it."""
    try:
        return float(json.loads((out / "summary.json").read_text())["wall_s"])
    except (OSError, ValueError, KeyError, TypeError):
        return 0.0


def _sim_seconds(rows: list[dict], config: RootConfig) -> float:
    return sum(r["time_to_touchdown"] if r["landed"] else config.eval.time_limit_s for r in rows)


def named_policy(policy_file: str | None) -> str | None:
    """The policy file a table names: the one flown, unless it is the shipped default (or none was flown)."""
    if policy_file is None or Path(policy_file).resolve().parent == SHIPPED / "default":
        return None
    return policy_file


def write_table_and_figures(
    out: Path, cells: list[dict], rows: list[dict], config: RootConfig, waves: list[str], vehicles: list[str]
) -> None:
    """A grid's table.md (naming the policy file it flew when that is not the shipped one) and its touchdown
    figures (theta_td_bins.png, theta_td_cdf.png) in `out`."""
    threshold = config.eval.success_threshold
    flown = named_policy(config.eval.policy) if _flies_policy(config) else None
    atomic.write_text(out / "table.md", table_markdown(cells, waves, vehicles, threshold, flown))
    figures.stacked_bins(cells, waves, out / "theta_td_bins.png")
    figures.cdf(rows, waves, threshold, out / "theta_td_cdf.png")


def run(config: RootConfig, ctx: RunContext, policy: ExportedPolicy | None = None, show_table: bool = True) -> None:
    """The `evaluate` stage: run the grid into ctx.run_dir, then log the summary and the folder to MLflow; it
    flies `policy` where the caller loaded it (the CLI, before the run folder exists), else loads it once here.
    `reproduce` passes show_table=False: it prints its own table of the same grid."""
    implicit = config.eval.policy is None
    config, choice = _chosen(config, Path(ctx.run_dir))
    loaded = policy
    policy_file = config.eval.policy if choice else None
    if choice:
        if loaded is None:
            loaded = load_policy(str(choice.path), config.output_dir, control_dt=config.control_dt)
        if implicit:  # the CLI names the policy it resolved before the run
            ctx.console.print(choice.line())
    vehicles, waves = cell_configs(config, list(getattr(ctx, "overrides", [])))
    out = Path(ctx.run_dir)
    plan = resume.eval_plan(config, vehicles, waves)
    expected = resume.expected_episodes(config, vehicles, waves)
    done: list[dict] = []
    if config.resume:
        # traced seeds fly again: their per-step traces were not kept
        kept, dropped = resume.finished_rows(Path(config.resume), plan, expected)
        if dropped:
            listed = ", ".join(dropped[:3]) + (f" and {len(dropped) - 3} more" if len(dropped) > 3 else "")
            ctx.console.print(
                f"[bold yellow]dropped {len(dropped)} row(s) of {config.resume}/episodes.csv outside this plan[/] "
                f"(vehicle/wave/strategy/seed): {listed}"
            )
        done = [row for row in kept if row["seed"] >= config.eval.traces]
        total = len(expected)
        ctx.console.print(f"resuming {config.resume}: {len(done)} of {total} episodes kept, flying the others")
        ctx.set_tags({"resumed_from": str(Path(config.resume).resolve())})
    resume.write_plan(out, plan)
    if first_compile():
        ctx.console.print(COMPILING)
    try:
        if config.eval.shards > 1:
            rows, traces, wall = run_sharded(config, out, ctx, done, plan, expected)
        else:
            rows, traces, wall = run_grid(config, vehicles, waves, out, ctx.console, done, loaded)
    except (WorkerLost, ShardsUnfinished) as error:
        flew = [f"eval.policy={policy_file}"] if policy_file else []
        error.fix = (
            f"the episodes finished so far are kept in {out}/episodes.csv; fly only the others with: "
            + shlex.join(["wavelander", "eval", f"resume={out}", *flew])
        )
        raise
    shards.clear(out)  # their rows are in episodes.csv now
    wave_names = [w.name for w in waves]
    vehicle_names = [v.name for v in vehicles]
    cells = summarise(rows, config)
    simulated = _sim_seconds(rows, config)
    flown = simulated - _sim_seconds(done, config)
    broken = sum(r["contact"] == "nonfinite_command" for r in rows)
    if broken:
        ctx.console.print(
            f"[bold red]{broken} episode(s) ended on a non-finite command[/] (contact=nonfinite_command in "
            "episodes.csv, counted as failures; the other episodes of their batches are unaffected)"
        )
    speed = flown / wall if wall > 0 else None
    summary = {
        "nonfinite_episodes": broken,
        "seeds": config.eval.seeds,
        "master_seed": config.seed,
        "vehicles": vehicle_names,
        "waves": wave_names,
        "strategies": list(config.eval.strategies),
        "policy": policy_file,
        "success_threshold": config.eval.success_threshold,
        "episodes": len(rows),
        "wall_s": _earlier_wall(out) + wall if config.resume else wall,
        "wall_s_this_run": wall,
        "simulated_s": simulated,
        "sim_s_per_wall_s": speed,
        "cells": cells,
    }
    atomic.write_json(out / "summary.json", summary)
    write_table_and_figures(out, cells, rows, config, wave_names, vehicle_names)
    if config.eval.name == "tilt_sweep":
        figures.tilt_sweep(cells, {w.name: w.tilt_bound_deg for w in waves}, out / "tilt_sweep.png")
    if traces:
        write_traces(traces, out / "traces.csv")
        shown = [t for t in traces if t.spec.strategy == "wavelander"] or traces
        figures.policy_behaviour(
            shown[: max(1, min(3, len(shown)))], config.eval.success_threshold, out / "policy_behaviour.png"
        )
    ctx.console.print(f"[bold]eval[/] {len(rows) - len(done)} episodes in {wall:.1f} s ({speed or 0.0:.0f} sim-s/s)")
    if show_table:
        print_markdown(ctx.console, (out / "table.md").read_text())
    metrics: dict[str, float] = {"wall_s": wall, "sim_s_per_wall_s": speed or 0.0}
    for cell in cells:
        prefix = f"{cell['vehicle']}.{cell['wave']}.{cell['strategy']}"
        metrics[f"{prefix}.success_rate"] = cell["success_rate"]
        median = cell["theta_td_percentiles"]["50"]
        if median is not None:
            metrics[f"{prefix}.theta_td_median"] = median
        if "mcnemar_vs_constant" in cell:
            metrics[f"{prefix}.mcnemar_p"] = cell["mcnemar_vs_constant"]["p_value"]
    ctx.log_metrics(metrics)
    for name in (
        resume.PLAN_FILE,
        "episodes.csv",
        "summary.json",
        "table.md",
        "theta_td_bins.png",
        "theta_td_cdf.png",
        "tilt_sweep.png",
        "traces.csv",
        "policy_behaviour.png",
    ):
        if (out / name).exists():
            ctx.log_artifact(out / name)
