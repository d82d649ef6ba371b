"""The sweep's answer: success per vehicle x bound with Wilson intervals and a paired test against cell 0.

With several training seeds per cell the episodes are not independent (those of one trained policy share its
quality), so the pooled Wilson interval is too narrow: beside it the report gives a cluster bootstrap over the
training seeds and each seed's own success range. The McNemar p-values are also given adjusted across every
comparison of the sweep (Benjamini-Hochberg), since a sweep makes many comparisons at once."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import numpy as np
from scipy.stats import bootstrap, false_discovery_control

from wavelander import atomic
from wavelander.ablation.cell import read_result
from wavelander.evaluation.metrics import mcnemar_exact, wilson_interval
from wavelander.runtime.run_context import RunContext
from wavelander.runtime.terminal import markdown_table, print_markdown

BOOTSTRAP_RESAMPLES = 9999
"""Resamples of the cluster bootstrap (seeded, so a report is reproducible)."""


def seed_bootstrap(rates: list[float], confidence: float = 0.95) -> tuple[float, float]:
    """Percentile cluster-bootstrap interval of the mean success over training seeds, each seed's success rate
    one cluster (equal episodes per seed, so their mean is the pooled rate)."""
    if len(set(rates)) < 2:
        return float(np.mean(rates)), float(np.mean(rates))
    result = bootstrap(
        (np.asarray(rates, dtype=float),),
        np.mean,
        n_resamples=BOOTSTRAP_RESAMPLES,
        confidence_level=confidence,
        method="percentile",
        rng=np.random.default_rng(0),
    )
    return float(result.confidence_interval.low), float(result.confidence_interval.high)


def _episodes(result: dict[str, Any]) -> dict[tuple[str, str, int, int], tuple[bool, float]]:
    """(vehicle, wave, train seed, eval seed) -> (success, theta_td) over a finished cell's evaluations."""
    rows = {}
    for run in result.get("runs", []):
        with open(Path(run["eval_dir"]) / "episodes.csv", newline="") as handle:
            for row in csv.DictReader(handle):
                if row["strategy"] != "wavelander":
                    continue
                key = (row["vehicle"], row["wave"], int(run["train_seed"]), int(row["seed"]))
                theta = float(row["theta_td"]) if row["theta_td"] not in ("", "nan") else float("nan")
                rows[key] = (row["success"] in ("1", "True", "true"), theta)
    return rows


def cell_rows(plan: dict[str, Any], sweep_dir: Path) -> list[dict[str, Any]]:
    """One row per cell: status and, per vehicle x wave, success with interval, mean theta_td and McNemar p."""
    results = [read_result(sweep_dir / "cells" / c["slug"]) for c in plan["cells"]]
    episodes = [_episodes(r) if r and r.get("status") == "FINISHED" else {} for r in results]
    reference = episodes[0] if episodes else {}
    rows = []
    for cell, result, eps in zip(plan["cells"], results, episodes, strict=True):
        row: dict[str, Any] = {
            "cell": cell["index"],
            "overrides": " ".join(cell["overrides"]),
            "status": (result or {}).get("status", "NOT RUN"),
        }
        for vehicle in plan["vehicles"]:
            for wave in plan["waves"]:
                keys = [k for k in eps if k[0] == vehicle and k[1] == wave]
                if not keys:
                    continue
                wins = sum(eps[k][0] for k in keys)
                low, high = wilson_interval(wins, len(keys))
                landed = [eps[k][1] for k in keys if eps[k][1] == eps[k][1]]
                paired = [k for k in keys if k in reference]
                only_this = sum(eps[k][0] and not reference[k][0] for k in paired)
                only_reference = sum(reference[k][0] and not eps[k][0] for k in paired)
                prefix = f"{vehicle}/{wave}"
                row[f"{prefix} success"] = wins / len(keys)
                row[f"{prefix} ci_low"] = low
                row[f"{prefix} ci_high"] = high
                row[f"{prefix} mean_theta_td"] = sum(landed) / len(landed) if landed else float("nan")
                row[f"{prefix} mcnemar_p"] = mcnemar_exact(only_this, only_reference) if paired else float("nan")
                train_seeds = sorted({k[2] for k in keys})
                if len(train_seeds) > 1:
                    rates = [float(np.mean([eps[k][0] for k in keys if k[2] == s])) for s in train_seeds]
                    row[f"{prefix} boot_low"], row[f"{prefix} boot_high"] = seed_bootstrap(rates)
                    row[f"{prefix} seed_min"], row[f"{prefix} seed_max"] = min(rates), max(rates)
        rows.append(row)
    _adjust_p_values(rows)
    return rows


def _adjust_p_values(rows: list[dict[str, Any]]) -> None:
    """`<vehicle>/<wave> mcnemar_q`: the p-values of every comparison with cell 0 adjusted together
    (Benjamini-Hochberg false discovery rate)."""
    tested = [(row, key) for row in rows[1:] for key in row if key.endswith(" mcnemar_p") and row[key] == row[key]]
    if not tested:
        return
    adjusted = false_discovery_control([row[key] for row, key in tested], method="bh")
    for (row, key), q in zip(tested, adjusted, strict=True):
        row[key.removesuffix("_p") + "_q"] = float(q)


def _plot(rows: list[dict[str, Any]], plan: dict[str, Any], path: Path) -> None:
    from matplotlib.figure import Figure

    cells = [f"{r['cell']}: {r['overrides']}" for r in rows]
    columns = [f"{v}/{w}" for v in plan["vehicles"] for w in plan["waves"]]
    figure = Figure(figsize=(max(6, 1.6 * len(columns) * max(1, len(rows)) / 2), 4))
    axis = figure.add_subplot()
    width = 0.8 / max(1, len(rows))
    for i, (row, label) in enumerate(zip(rows, cells, strict=True)):
        xs: list[float] = []
        ys: list[float] = []
        errors: list[list[float]] = [[], []]
        for j, column in enumerate(columns):
            if f"{column} success" in row:
                xs.append(j + i * width)
                ys.append(100 * row[f"{column} success"])
                errors[0].append(100 * (row[f"{column} success"] - row[f"{column} ci_low"]))
                errors[1].append(100 * (row[f"{column} ci_high"] - row[f"{column} success"]))
        axis.bar(xs, ys, width=width, yerr=errors, capsize=3, label=label)
    axis.set_xticks([j + 0.4 - width / 2 for j in range(len(columns))], columns)
    axis.set_ylabel("success (%), Wilson 95 % interval")
    axis.set_ylim(0, 100)
    axis.legend(fontsize=7)
    axis.grid(axis="y", alpha=0.3)
    figure.tight_layout()
    figure.savefig(path, dpi=110)


def _entry(row: dict[str, Any], cell: str) -> str:
    """One table entry: success [Wilson], the cluster bootstrap and seed range if any, p and q."""

    def pct(key: str) -> str:
        return f"{100 * row[f'{cell} {key}']:.0f}"

    text = f"{pct('success')}% [{pct('ci_low')}, {pct('ci_high')}]"
    if f"{cell} boot_low" in row:
        text += f" boot [{pct('boot_low')}, {pct('boot_high')}] seeds {pct('seed_min')}-{pct('seed_max')}"
    text += f" p={row[f'{cell} mcnemar_p']:.2g}"
    if f"{cell} mcnemar_q" in row:
        text += f" q={row[f'{cell} mcnemar_q']:.2g}"
    return text


def write_report(ctx: RunContext, plan: dict[str, Any]) -> list[dict[str, Any]]:
    """Write ablation.csv, ablation.md and ablation.png to the sweep folder, log them, print the table."""
    rows = cell_rows(plan, ctx.run_dir)
    columns = list(dict.fromkeys(k for row in rows for k in row))
    with atomic.atomic_open(ctx.run_dir / "ablation.csv", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=columns)
        writer.writeheader()
        writer.writerows(rows)

    cells = [f"{v}/{w}" for v in plan["vehicles"] for w in plan["waves"]]
    lines = [
        f"# Ablation over {', '.join(plan['swept_keys'])}",
        "",
        f"Fixed: {' '.join(plan['fixed']) or '(none)'}; {plan['seeds']} paired seeds x {plan['train_seeds']} "
        "training seed(s) per cell; success = touchdown with theta_td <= 0.10 rad; [Wilson 95 %]; p = exact "
        "McNemar vs cell 0, q = p adjusted across the sweep (Benjamini-Hochberg); with several training seeds, "
        "boot = cluster bootstrap 95 % over training seeds and seeds = the range of the seeds' own rates.",
        "",
    ]
    body = [
        [
            row["cell"],
            row["overrides"],
            row["status"],
            *(_entry(row, c) if f"{c} success" in row else "-" for c in cells),
        ]
        for row in rows
    ]
    text = "\n".join(lines) + "\n" + markdown_table(["cell", "overrides", "status", *cells], body)
    atomic.write_text(ctx.run_dir / "ablation.md", text)
    _plot(rows, plan, ctx.run_dir / "ablation.png")
    atomic.write_json(ctx.run_dir / "ablation.json", rows)
    print_markdown(ctx.console, text)
    failed = [r for r in rows if r["status"] != "FINISHED"]
    if failed:
        ctx.console.print(f"{len(failed)} cell(s) did not finish; re-run the same command to redo them")
    for name in ("ablation.csv", "ablation.md", "ablation.png", "ablation.json", "cells.json"):
        ctx.log_artifact(ctx.run_dir / name)
    ctx.log_metrics(
        {f"cells_{s.lower().replace(' ', '_')}": sum(r["status"] == s for r in rows) for s in ("FINISHED", "FAILED")}
    )
    return rows
