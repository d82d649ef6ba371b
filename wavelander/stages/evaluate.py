"""Stage `evaluate` (`wavelander eval`): the paired-seed grid (wavelander.evaluation.grid), its summary, table,
figures and MLflow logs."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from wavelander import atomic
from wavelander.config import RootConfig
from wavelander.evaluation import figures
from wavelander.evaluation.grid import cell_configs, run_grid, summarise, table_markdown, write_traces
from wavelander.evaluation.strategies import STRATEGIES
from wavelander.landing.policy import choose_policy, load_policy
from wavelander.runtime.run_context import RunContext
from wavelander.runtime.terminal import print_markdown


def run(config: RootConfig, ctx: RunContext) -> None:
    """The `evaluate` stage: run the grid into ctx.run_dir, then log the summary and the folder to MLflow."""
    policy = None
    if any(STRATEGIES[s].needs_policy for s in config.eval.strategies if s in STRATEGIES):
        choice = choose_policy(config.eval.policy, config.output_dir)
        load_policy(str(choice.path), config.output_dir)  # a broken policy is its one-line error, before anything
        ctx.console.print(choice.line())
        policy = str(choice.path)
        config = dataclasses.replace(config, eval=dataclasses.replace(config.eval, policy=policy))
    vehicles, waves = cell_configs(config, list(getattr(ctx, "overrides", [])))
    out = Path(ctx.run_dir)
    rows, traces, wall = run_grid(config, vehicles, waves, out, ctx.console)
    wave_names = [w.name for w in waves]
    vehicle_names = [v.name for v in vehicles]
    cells = summarise(rows, config)
    simulated = sum(r["time_to_touchdown"] if r["landed"] else config.eval.time_limit_s for r in rows)
    broken = sum(r["contact"] == "nonfinite_command" for r in rows)
    if broken:
        ctx.console.print(
            f"[bold red]{broken} episode(s) ended on a non-finite command[/] (contact=nonfinite_command in "
            "episodes.csv, counted as failures; the other episodes of their batches are unaffected)"
        )
    speed = simulated / wall if wall > 0 else None
    summary = {
        "nonfinite_episodes": broken,
        "seeds": config.eval.seeds,
        "master_seed": config.seed,
        "vehicles": vehicle_names,
        "waves": wave_names,
        "strategies": list(config.eval.strategies),
        "policy": policy,
        "success_threshold": config.eval.success_threshold,
        "episodes": len(rows),
        "wall_s": wall,
        "simulated_s": simulated,
        "sim_s_per_wall_s": speed,
        "cells": cells,
    }
    atomic.write_json(out / "summary.json", summary)
    atomic.write_text(out / "table.md", table_markdown(cells, wave_names, vehicle_names, config.eval.success_threshold))
    figures.stacked_bins(cells, wave_names, out / "theta_td_bins.png")
    figures.cdf(rows, wave_names, config.eval.success_threshold, out / "theta_td_cdf.png")
    if traces:
        write_traces(traces, out / "traces.csv")
        shown = [t for t in traces if t.spec.strategy == "wavelander"] or traces
        figures.policy_behaviour(
            shown[: max(1, min(3, len(shown)))], config.eval.success_threshold, out / "policy_behaviour.png"
        )
    ctx.console.print(f"[bold]eval[/] {len(rows)} episodes in {wall:.1f} s ({simulated / max(wall, 1e-9):.0f} sim-s/s)")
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
        "episodes.csv",
        "summary.json",
        "table.md",
        "theta_td_bins.png",
        "theta_td_cdf.png",
        "traces.csv",
        "policy_behaviour.png",
    ):
        if (out / name).exists():
            ctx.log_artifact(out / name)
