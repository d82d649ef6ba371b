"""Stage `reproduce`: the paper's grid with the shipped policy, side by side with the paper's Table II
(wavelander.evaluation.reproduction)."""

from __future__ import annotations

import dataclasses
import json
from typing import Any

from wavelander import atomic
from wavelander.config.presets import cell_configs, disturbance_preset, tuned_strategy
from wavelander.config.root import RootConfig
from wavelander.evaluation import episodes
from wavelander.evaluation.grid import run_grid, summarise
from wavelander.evaluation.metrics import paired_test
from wavelander.evaluation.reproduction import (
    EXTENDED_DISTURBANCES,
    FORESIGHT_HORIZONS,
    MOVING_DECKS,
    PAPER_WAVES,
    REALISTIC_VEHICLES,
    beside_markdown,
    comparison,
    extended_markdown,
    foresight_markdown,
    reproduction_markdown,
    tuned_markdown,
)
from wavelander.policies import shipped_policy
from wavelander.runtime.run_context import RunContext
from wavelander.runtime.terminal import print_markdown
from wavelander.stages import evaluate


def grid_summary(config: RootConfig, ctx: RunContext, folder: str) -> dict[str, Any]:
    """Run the grid of `config` into ctx.run_dir/<folder>/ and summarise it."""
    return _grid(config, ctx, folder)[0]


def _grid(config: RootConfig, ctx: RunContext, folder: str) -> tuple[dict[str, Any], list[dict]]:
    """Run the grid of `config` into ctx.run_dir/<folder>/ with its own table.md and figures (as the main grid
    has): its summary and its episode rows."""
    out = ctx.run_dir / folder
    out.mkdir(exist_ok=True)
    vehicles, waves = cell_configs(config, list(getattr(ctx, "overrides", [])))
    rows, _, _ = run_grid(config, vehicles, waves, out, ctx.console)
    cells, wave_names, vehicle_names = summarise(rows, config), [w.name for w in waves], [v.name for v in vehicles]
    summary = {
        "seeds": config.eval.seeds,
        "vehicles": vehicle_names,
        "waves": wave_names,
        "strategies": list(config.eval.strategies),
        "cells": cells,
    }
    atomic.write_json(out / "summary.json", summary)
    evaluate.write_table_and_figures(out, cells, rows, config, wave_names, vehicle_names)
    return summary, rows


def disturbed_summary(config: RootConfig, ctx: RunContext, name: str) -> dict[str, Any]:
    """Run the grid under disturbance preset `name` into ctx.run_dir/disturbance_<name>/ and summarise it."""
    disturbance = disturbance_preset(name)
    disturbed = dataclasses.replace(config, eval=dataclasses.replace(config.eval, disturbance=disturbance))
    return grid_summary(disturbed, ctx, f"disturbance_{name}")


def foresight_summaries(config: RootConfig, ctx: RunContext) -> dict[float, dict[str, Any]]:
    """The oracle alone at each of FORESIGHT_HORIZONS on the grid's paper bounds, each into
    ctx.run_dir/oracle_horizon_<H>s/; none when the grid has no oracle or none of those bounds."""
    waves = [w for w in config.eval.waves or [] if w in PAPER_WAVES]
    if "oracle" not in config.eval.strategies or not waves:
        return {}
    found = {}
    for horizon in FORESIGHT_HORIZONS:
        oracle = dataclasses.replace(config.eval.oracle, horizon_s=horizon)
        short = dataclasses.replace(config.eval, oracle=oracle, strategies=["oracle"], waves=waves)
        found[horizon] = grid_summary(dataclasses.replace(config, eval=short), ctx, f"oracle_horizon_{horizon:g}s")
    return found


def tuned_summaries(
    config: RootConfig, ctx: RunContext, flown_in: str = ".", tuned_for: dict[str, str] | None = None
) -> dict[tuple[str, str], dict[str, Any]]:
    """Each strategy of the grid that ships tuned parameters for a vehicle of the grid (config.presets.tuned_strategy;
    for the vehicles of `tuned_for`, those of the vehicle it names), flown with them on that vehicle's cells into
    ctx.run_dir/<strategy>_tuned_<vehicle>/, by (strategy, vehicle); each cell carries its paired test against the
    policy on the same seeds (from the episodes.csv of the grid in ctx.run_dir/`flown_in`)."""
    flown = [episodes.parse_row(raw) for _, raw in episodes.read_lines(ctx.run_dir / flown_in / episodes.FILE)]
    found = {}
    for strategy in config.eval.strategies:
        for vehicle in config.eval.vehicles or [config.vehicle.name]:
            tuned = tuned_strategy(strategy, (tuned_for or {}).get(vehicle, vehicle))
            if tuned is None:
                continue
            one = dataclasses.replace(config.eval, strategies=[strategy], vehicles=[vehicle], **{strategy: tuned})
            summary, rows = _grid(dataclasses.replace(config, eval=one), ctx, f"{strategy}_tuned_{vehicle}")
            for cell in summary["cells"]:
                policy = [
                    r
                    for r in flown
                    if (r["strategy"], r["vehicle"], r["wave"]) == ("wavelander", vehicle, cell["wave"])
                ]
                ours = [r for r in rows if r["wave"] == cell["wave"]]
                if policy:
                    cell["mcnemar_policy_vs_tuned"] = paired_test(policy, ours)
            summary["parameters"] = dataclasses.asdict(tuned)
            atomic.write_json(ctx.run_dir / f"{strategy}_tuned_{vehicle}" / "summary.json", summary)
            found[(strategy, vehicle)] = summary
    return found


def realistic_sections(config: RootConfig, ctx: RunContext, summary: dict[str, Any]) -> list[str]:
    """The paper's bounds of the grid flown on the realistic variant of each of its vehicles (REALISTIC_VEHICLES)
    into ctx.run_dir/vehicles_realistic/, beside the ideal vehicles' success, then each tuned rule of the base
    vehicle flown on its variant; none when the grid has no such vehicle or bound."""
    pairs = {v: REALISTIC_VEHICLES[v] for v in config.eval.vehicles or [] if v in REALISTIC_VEHICLES}
    waves = [w for w in config.eval.waves or [] if w in PAPER_WAVES]
    if not pairs or not waves:
        return []
    grid = dataclasses.replace(config.eval, vehicles=list(pairs.values()), waves=waves)
    realistic = dataclasses.replace(config, eval=grid)
    found = grid_summary(realistic, ctx, "vehicles_realistic")
    note = (
        "Each strategy on the realistic vehicles (conf/vehicle/<name>_realistic.yaml: rotor lag and a thin thrust "
        "margin, each figure sourced in its file) beside the paper's ideal-motor vehicles on the same seeds."
    )
    sections = [beside_markdown("## Realistic vehicles", note, summary, found, pairs, "realistic")]
    tuned = tuned_summaries(realistic, ctx, "vehicles_realistic", {r: v for v, r in pairs.items()})
    if tuned:
        title = "## Realistic vehicles against the tuned rules of their base vehicle"
        sections.append(tuned_markdown(found, tuned, title))
    return sections


def deck_sections(config: RootConfig, ctx: RunContext, summary: dict[str, Any]) -> list[str]:
    """The paper's bounds of the grid under each moving deck of MOVING_DECKS, into ctx.run_dir/deck_<name>/, each
    beside the still deck's success on the same seeds."""
    waves = [w for w in config.eval.waves or [] if w in PAPER_WAVES]
    if not waves:
        return []
    vehicles = config.eval.vehicles or [config.vehicle.name]
    sections = []
    for name in MOVING_DECKS:
        grid = dataclasses.replace(config.eval, waves=waves, disturbance=disturbance_preset(name))
        found = grid_summary(dataclasses.replace(config, eval=grid), ctx, f"deck_{name}")
        note = f"The deck makes way as disturbance={name} says (conf/disturbance/{name}.yaml), beside a still deck."
        pairs = {v: v for v in vehicles}
        sections.append(beside_markdown(f"## Moving deck: {name}", note, summary, found, pairs, name))
    return sections


def run(config: RootConfig, ctx: RunContext) -> None:
    """Run the grid with the shipped policy (or --policy) and write reproduction.md (or extended.md) and json."""
    policy = config.eval.policy or str(shipped_policy())
    config = dataclasses.replace(config, eval=dataclasses.replace(config.eval, policy=policy))
    evaluate.run(config, ctx, show_table=False)
    summary = json.loads((ctx.run_dir / "summary.json").read_text())
    if config.eval.name == "extended":
        sections = [extended_markdown(summary)]
        horizons = foresight_summaries(config, ctx)
        if horizons:
            sections.append(foresight_markdown(summary, horizons))
        tuned = tuned_summaries(config, ctx)
        if tuned:
            sections.append(tuned_markdown(summary, tuned))
        for name in EXTENDED_DISTURBANCES:
            sections.append(extended_markdown(disturbed_summary(config, ctx, name), f"## disturbance={name}"))
        sections += realistic_sections(config, ctx, summary)
        sections += deck_sections(config, ctx, summary)
        atomic.write_text(ctx.run_dir / "extended.md", "\n".join(sections))
        print_markdown(ctx.console, (ctx.run_dir / "extended.md").read_text())
        ctx.log_artifact(ctx.run_dir / "extended.md")
        for grid in sorted(p for p in ctx.run_dir.iterdir() if (p / "summary.json").is_file()):
            ctx.log_artifact(grid, grid.name)
        return
    rows = comparison(summary)
    atomic.write_json(ctx.run_dir / "reproduction.json", rows)
    atomic.write_text(ctx.run_dir / "reproduction.md", reproduction_markdown(rows, summary, policy))
    print_markdown(ctx.console, (ctx.run_dir / "reproduction.md").read_text())
    ctx.log_metrics({f"{r['vehicle']}.{r['wave']}.margin": r["margin"] for r in rows})
    ctx.log_artifact(ctx.run_dir / "reproduction.md")
    ctx.log_artifact(ctx.run_dir / "reproduction.json")
