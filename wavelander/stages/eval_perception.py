"""Stage `eval-perception`: the same paired episodes flown by the deploy decision core twice, once on the
simulator's tag pose and once on the AprilTag estimate from rendered onboard frames, side by side.

Both columns use the in-process loop (wavelander.deploy.loop), so the difference between them is the perception
alone; episode i takes the evaluation's initial state and pad motion of seed i (paired with `wavelander eval`).
"""

from __future__ import annotations

import csv

import numpy as np

from wavelander import atomic
from wavelander.config import RootConfig
from wavelander.deploy.commander import build_commander
from wavelander.deploy.compare import FIELDS, summarise
from wavelander.deploy.loop import fly_in_process, true_tag
from wavelander.deploy.plant import CascadePlant
from wavelander.deploy.sim_session import RenderedTag
from wavelander.landing.episode import initial_conditions
from wavelander.runtime.run_context import RunContext
from wavelander.runtime.terminal import markdown_table, print_markdown


def run(config: RootConfig, ctx: RunContext) -> None:
    """Fly seeds 0..deploy.perception_seeds-1 with perception=state and perception=apriltag; write perception.csv
    and a summary."""
    seeds = config.deploy.perception_seeds
    commander = build_commander(config, ctx.console.print)
    starts = initial_conditions(config, seeds)
    rendered = RenderedTag(config)
    rows = []
    try:
        for perception, measure in (("state", true_tag), ("apriltag", rendered)):
            for seed in range(seeds):
                h0, x0, y0 = starts[seed]
                plant = CascadePlant(config, h0, (x0, y0), seed, config.eval.time_limit_s)
                commander.reset()
                result = fly_in_process(plant, commander, config.deploy.tag_period_s, config.eval.time_limit_s, measure)
                td = result.touchdown or {}
                rows.append(
                    {
                        "seed": seed,
                        "perception": perception,
                        "landed": bool(td),
                        "success": bool(td.get("success")),
                        "theta_td": td.get("theta_td", np.nan),
                        "impact_speed": td.get("impact_speed", np.nan),
                        "lateral_offset": td.get("lateral_offset", np.nan),
                        "time_to_touchdown": td.get("time_to_touchdown", np.nan),
                        "tag_misses": result.tag_misses,
                        "failsafe_ticks": result.failsafe_ticks,
                        "h_error_mean": float(np.mean(result.tag_errors)) if result.tag_errors else np.nan,
                    }
                )
    finally:
        rendered.close()
    path = ctx.run_dir / "perception.csv"
    with atomic.atomic_open(path, newline="") as f:
        writer = csv.DictWriter(f, fieldnames=FIELDS)
        writer.writeheader()
        writer.writerows(rows)
    summary = {p: summarise([r for r in rows if r["perception"] == p]) for p in ("state", "apriltag")}
    atomic.write_json(ctx.run_dir / "perception.json", summary)
    title = f"{config.vehicle.name}, wave={config.wave.name}, {seeds} paired seeds: tag pose source"
    header = ("perception", *next(iter(summary.values())).keys())
    cells = [(perception, *(f"{v:.3f}" for v in values.values())) for perception, values in summary.items()]
    print_markdown(ctx.console, markdown_table(header, cells, title))
    ctx.log_metrics({f"{p}_{k}": v for p, values in summary.items() for k, v in values.items()})
    ctx.log_artifact(path)
    ctx.log_artifact(ctx.run_dir / "perception.json")
