"""Stage `ablate`: run every unfinished cell of a sweep through Hydra's launcher, then write the comparison."""

from __future__ import annotations

from wavelander import atomic
from wavelander.ablation.cell import PLAN, read_result
from wavelander.ablation.launch import launch, sweep_plan
from wavelander.ablation.report import write_report
from wavelander.ablation.sweep import Sweep
from wavelander.config.root import RootConfig
from wavelander.runtime.run_context import RunContext


def run(config: RootConfig, ctx: RunContext, sweep: Sweep) -> None:
    """Run every unfinished cell of the sweep and write ablation.md, ablation.csv and ablation.png."""
    plan = sweep_plan(config, ctx, sweep)
    atomic.write_json(ctx.run_dir / PLAN, plan)
    todo = []
    for cell in plan["cells"]:
        done = read_result(ctx.run_dir / "cells" / cell["slug"])
        if done and done.get("status") == "FINISHED" and done.get("overrides") == cell["overrides"]:
            ctx.console.print(f"cell {cell['index']} ({' '.join(cell['overrides'])}) finished before: skipped")
        else:
            todo.append(cell["index"])
    if todo:
        launch(config, ctx, todo)
    write_report(ctx, plan)
