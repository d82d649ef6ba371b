"""The paired-seed MuJoCo evaluation grid of vertical strategies (stage `evaluate`) and its table.

Cells are vehicle x wave x strategy; `eval=paper` (or `--grid paper`) is the paper's grid. The episodes of one
vehicle run in lock-step batches of at most eval.batch_size, each with the pad motion of its own seeds only (so
memory does not grow with eval.seeds), the batches in worker processes (wavelander.evaluation.workers); each
finished episode is appended to episodes.csv at once (wavelander.evaluation.episodes), so an interrupted grid keeps
what it finished and a resumed one (wavelander.evaluation.resume) flies only the rest. At the end the file is
rewritten sorted, and summary.json, table.md and the figures are written before anything is logged to MLflow.
"""

from __future__ import annotations

import csv
import os
import time
from collections.abc import Callable, Collection
from pathlib import Path
from typing import Any

import torch
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from wavelander import atomic
from wavelander.config import RootConfig
from wavelander.config.vehicle import VehicleConfig
from wavelander.config.wave import WaveConfig
from wavelander.evaluation import episodes
from wavelander.evaluation.metrics import paired_test, summarise_cell
from wavelander.evaluation.protocol import EpisodeSpec, Trace, simulate
from wavelander.evaluation.strategies import DISPLAY_NAMES, STRATEGIES, check_strategies
from wavelander.evaluation.strategies.oracle import add_oracle_fraction
from wavelander.evaluation.workers import run_in_processes
from wavelander.landing.episode import check_rates, initial_conditions
from wavelander.landing.policy import ExportedPolicy, load_policy
from wavelander.motion.platform import episode_motion
from wavelander.runtime.progress_lines import ProgressLines, plain
from wavelander.sim.vehicle import load_vehicle


def run_grid(
    config: RootConfig,
    vehicles: list[VehicleConfig],
    waves: list[WaveConfig],
    out_dir: Path,
    console: Any = None,
    done: list[dict] | None = None,
    policy: ExportedPolicy | None = None,
    only: Collection[tuple[str, str, str, int]] | None = None,
) -> tuple[list[dict], list[Trace], float]:
    """Run every episode of the grid but those in `done` (rows of a resumed run), or only the episodes `only`
    names (vehicle, wave, strategy, seed: a shard's), appending rows to out_dir/episodes.csv as they finish; the
    strategies that need a policy fly `policy` (loaded from eval.policy when not given).

    Returns the rows (sorted, as episodes.csv holds them), the traces of the first eval.traces seeds, and the wall
    time in seconds.
    """
    e = config.eval
    check_strategies(e.strategies)
    for wave in waves:
        check_rates(config, wave.dt)
    if policy is None and any(STRATEGIES[s].needs_policy for s in e.strategies):
        policy = load_policy(e.policy, config.output_dir, control_dt=config.control_dt)
    torch.set_num_threads(1)
    loaded = {v.name: load_vehicle(v, e.physics_dt) for v in vehicles}
    starts = initial_conditions(config, e.seeds)
    rows: list[dict] = list(done or [])
    skipped = {episodes.key(row) for row in rows}
    units = []
    for vehicle_cfg in vehicles:
        specs = [
            EpisodeSpec(vehicle_cfg.name, w.name, s, i)
            for w in waves
            for s in e.strategies
            for i in range(e.seeds)
            if (vehicle_cfg.name, w.name, s, i) not in skipped
            and (only is None or (vehicle_cfg.name, w.name, s, i) in only)
        ]
        size = e.batch_size or max(len(specs), 1)
        units += [(vehicle_cfg, specs[k : k + size]) for k in range(0, len(specs), size)]
    traces: list[Trace] = []
    path = out_dir / episodes.FILE
    episodes.write_sorted(path, rows)
    started = time.perf_counter()
    with (
        episodes.appending(path) as log,
        Progress(
            TextColumn("[bold]eval[/] episodes"),
            BarColumn(),
            MofNCompleteColumn(),
            TimeElapsedColumn(),
            console=console,
            transient=False,
            disable=console is None or plain(console),
        ) as progress,
    ):
        total = sum(len(chunk) for _, chunk in units)
        task = progress.add_task("episodes", total=total)
        lines = ProgressLines(console, "eval", "episodes", total)

        def finish(finished: list[dict]) -> None:
            rows.extend(log.append(finished))
            progress.advance(task, len(finished))
            lines.advance(len(finished))

        def run(index: int, on_finish: Callable[[list[dict]], None], stop: Any) -> list[Trace]:
            vehicle_cfg, chunk = units[index]
            seeds = sorted({spec.seed for spec in chunk})  # pad motion of this batch only: memory flat in eval.seeds
            flown = {spec.wave for spec in chunk}
            tracks = {w.name: episode_motion(config.seed, w, seeds, e.time_limit_s) for w in waves if w.name in flown}
            shared = {s: policy.fresh() for s in e.strategies if policy is not None and STRATEGIES[s].needs_policy}
            chunk_traces = {j: Trace(spec) for j, spec in enumerate(chunk) if spec.seed < e.traces}
            simulate(
                chunk, config, loaded[vehicle_cfg.name], vehicle_cfg, tracks, starts, shared, on_finish, chunk_traces,
                stop,
            )  # fmt: skip
            return list(chunk_traces.values())

        workers = min(e.threads or os.cpu_count() or 1, len(units))
        if workers <= 1:
            for index in range(len(units)):
                traces += run(index, finish, None)
        else:
            for unit_traces in run_in_processes(run, len(units), workers, finish, e.worker_timeout_s):
                traces += unit_traces
    wall = time.perf_counter() - started
    rows.sort(key=episodes.key)
    episodes.write_sorted(path, rows)
    return rows, traces, wall


def summarise(rows: list[dict], config: RootConfig) -> list[dict[str, Any]]:
    """One summary per (vehicle, wave, strategy) cell, with the paired test against `constant` where it ran and
    the success as a fraction of the oracle's where the oracle ran."""
    cells = []
    keys = sorted({(r["vehicle"], r["wave"], r["strategy"]) for r in rows})
    for vehicle, wave, strategy in keys:
        mine = [r for r in rows if (r["vehicle"], r["wave"], r["strategy"]) == (vehicle, wave, strategy)]
        cell = {"vehicle": vehicle, "wave": wave, "strategy": strategy, **summarise_cell(mine)}
        reference = [r for r in rows if (r["vehicle"], r["wave"], r["strategy"]) == (vehicle, wave, "constant")]
        if strategy != "constant" and reference:
            cell["mcnemar_vs_constant"] = paired_test(mine, reference)
        cells.append(cell)
    return add_oracle_fraction(cells)


def table_markdown(
    cells: list[dict], waves: list[str], vehicles: list[str], threshold: float, policy: str | None
) -> str:
    """The paper's Table: success (theta_td <= threshold) per method x bound, both vehicles, with intervals; it
    names `policy`, the file WaveLander flew, when given (a table of another policy must not read as the shipped
    one's)."""
    strategies = sorted({c["strategy"] for c in cells}, key=lambda s: (s != "constant", s))
    lines = [
        f"Percentage of landings with touchdown attitude mismatch <= {threshold:.2f} rad (Wilson 95 % interval); "
        "upright: of those, the ones that neither tipped over nor bounced in the second after first contact.",
        *([f"WaveLander flew `{policy}`, not the shipped policy."] if policy else []),
        "",
        "| Method | " + " | ".join(waves) + " |",
        "|---|" + "---|" * len(waves),
    ]
    p_lines = []
    for strategy in strategies:
        for vehicle in vehicles:
            entries, p_values = [], []
            for wave in waves:
                cell = next(
                    (c for c in cells if (c["strategy"], c["vehicle"], c["wave"]) == (strategy, vehicle, wave)), None
                )
                if cell is None:
                    entries.append("-")
                    p_values.append("-")
                    continue
                low, high = cell["success_ci95"]
                entries.append(
                    f"{100 * cell['success_rate']:.0f}% [{100 * low:.0f}, {100 * high:.0f}] "
                    f"upright {100 * cell['upright_rate']:.0f}%"
                )
                test = cell.get("mcnemar_vs_constant")
                p_values.append(
                    f"{test['p_value']:.3g} ({test['only_this']}:{test['only_reference']})" if test else "-"
                )
            name = f"{DISPLAY_NAMES.get(strategy, strategy)} ({vehicle.upper()})"
            lines.append(f"| {name} | " + " | ".join(entries) + " |")
            if strategy != "constant" and any(p != "-" for p in p_values):
                p_lines.append(f"| {name} | " + " | ".join(p_values) + " |")
    lines += ["", *landing_metrics_markdown(cells, waves, vehicles, strategies)]
    if p_lines:
        lines += [
            "",
            "Exact paired McNemar test against constant descent: p (seeds only this method landed well : only "
            "constant did).",
            "",
            "| Method | " + " | ".join(waves) + " |",
            "|---|" + "---|" * len(waves),
            *p_lines,
        ]
    return "\n".join(lines) + "\n"


def landing_metrics_markdown(
    cells: list[dict], waves: list[str], vehicles: list[str], strategies: list[str]
) -> list[str]:
    """The field's landing metrics per cell, over its landings: time to land, touchdown velocity relative to
    the pad (normal: closing, tangential: sliding), lateral offset of the gear from the pad centre (medians)."""

    def number(value: float | None, digits: int) -> str:
        return "-" if value is None else f"{value:.{digits}f}"

    lines = [
        "Landing metrics over each cell's landings: time from the episode start to touchdown (median / 90th "
        "percentile), the gear's velocity relative to the pad at touchdown normal and tangential to the pad, and the "
        "gear's lateral offset from the pad centre (medians).",
        "",
        "| Method | Wave | Landed | Time to land (s) | Normal speed (m/s) | Tangential speed (m/s) "
        "| Lateral offset (m) |",
        "|---|---|---|---|---|---|---|",
    ]
    for strategy in strategies:
        for vehicle in vehicles:
            for wave in waves:
                cell = next(
                    (c for c in cells if (c["strategy"], c["vehicle"], c["wave"]) == (strategy, vehicle, wave)), None
                )
                if cell is None:
                    continue
                name = f"{DISPLAY_NAMES.get(strategy, strategy)} ({vehicle.upper()})"
                timing = f"{number(cell['time_to_land_median'], 1)} / {number(cell['time_to_land_p90'], 1)}"
                lines.append(
                    f"| {name} | {wave} | {cell['landed']}/{cell['episodes']} | {timing} | "
                    f"{number(cell['median_touchdown_normal_speed'], 2)} | "
                    f"{number(cell['median_touchdown_tangential_speed'], 2)} | "
                    f"{number(cell['median_lateral_offset'], 3)} |"
                )
    return lines


def write_traces(traces: list[Trace], path: Path) -> None:
    """traces.csv: one row per control step of every traced episode."""
    with atomic.atomic_open(path, newline="") as handle:
        writer = csv.writer(handle)
        columns = ["t", "h", "hdot", "v_ref", "tilt", "engaged", "contact"]
        writer.writerow(["vehicle", "wave", "strategy", "seed", *columns])
        for trace in sorted(traces, key=lambda tr: episodes.key(vars(tr.spec))):
            s = trace.spec
            for values in zip(*(trace.columns[c] for c in columns), strict=True):
                writer.writerow([s.vehicle, s.wave, s.strategy, s.seed, *(f"{v:.6g}" for v in values)])
