"""Pure statistics of the evaluation: Wilson intervals, the exact paired McNemar test, theta_td bins and the
per-cell summary."""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
from scipy.stats import binomtest

BIN_EDGES = (0.10, 0.15, 0.25)
"""Upper edges (rad) of the stacked theta_td bins of the paper's figure: <= 0.10, 0.10-0.15, 0.15-0.25, > 0.25."""
BIN_LABELS = ("<= 0.10", "0.10-0.15", "0.15-0.25", "> 0.25", "no landing")
"""Labels of the bins, the last one for episodes that timed out."""


def wilson_interval(successes: int, trials: int, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (scipy's binomtest); (0, 1) when there are no trials."""
    if trials == 0:
        return 0.0, 1.0
    interval = binomtest(successes, trials).proportion_ci(confidence_level=confidence, method="wilson")
    return float(interval.low), float(interval.high)


def mcnemar_exact(only_first: int, only_second: int) -> float:
    """Two-sided exact McNemar p-value from the discordant pair counts: the binomial test of b of b + c at 1/2."""
    n = only_first + only_second
    if n == 0:
        return 1.0
    return float(binomtest(only_first, n, 0.5).pvalue)


def theta_bins(theta: Iterable[float], landed: Iterable[bool]) -> list[int]:
    """Counts of episodes per BIN_LABELS bin (a landing's theta_td bin, or 'no landing')."""
    counts = [0] * len(BIN_LABELS)
    for value, ok in zip(theta, landed, strict=True):
        if not ok:
            counts[-1] += 1
        else:
            counts[int(np.searchsorted(BIN_EDGES, value, side="left"))] += 1
    return counts


def summarise_cell(rows: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """Success rate with its Wilson interval, theta_td percentiles and bins, means of one cell's episodes, and the
    field's landing metrics over its landings: time to land (median, 90th percentile), the median touchdown speed
    normal and tangential to the pad, and the median lateral offset."""
    n = len(rows)
    wins = sum(bool(r["success"]) for r in rows)
    upright = sum(bool(r["success"]) and not r.get("tipped_over", False) for r in rows)
    landed = [r for r in rows if r["landed"]]
    theta = np.array([r["theta_td"] for r in landed], dtype=float)
    low, high = wilson_interval(wins, n)

    def mean(key: str) -> float | None:
        values = [float(r[key]) for r in landed]
        return float(np.mean(values)) if values else None

    def percentile(key: str, q: float) -> float | None:
        values = [float(r[key]) for r in landed]
        return float(np.percentile(values, q)) if values else None

    return {
        "episodes": n,
        "successes": wins,
        "success_rate": wins / n if n else 0.0,
        "success_ci95": [low, high],
        "upright_rate": upright / n if n else 0.0,
        "tipped_over": sum(bool(r.get("tipped_over", False)) for r in rows),
        "landed": len(landed),
        "theta_td_percentiles": {
            str(q): float(np.percentile(theta, q)) if theta.size else None for q in (10, 25, 50, 75, 90)
        },
        "bins": dict(
            zip(BIN_LABELS, theta_bins([r["theta_td"] for r in rows], [r["landed"] for r in rows]), strict=True)
        ),
        "mean_impact_speed": mean("impact_speed"),
        "mean_lateral_offset": mean("lateral_offset"),
        "mean_time_to_touchdown": mean("time_to_touchdown"),
        "mean_max_pad_tilt": float(np.mean([r["max_pad_tilt"] for r in rows])) if rows else None,
        "mean_retreats": float(np.mean([r["retreats"] for r in rows])) if rows else None,
        "mean_command_change": float(np.mean([float(r["command_change"]) for r in rows])) if rows else None,
        "hull_contacts": sum(r["contact"] == "hull" for r in rows),
        "time_to_land_median": percentile("time_to_touchdown", 50),
        "time_to_land_p90": percentile("time_to_touchdown", 90),
        "median_touchdown_normal_speed": percentile("touchdown_normal_speed", 50),
        "median_touchdown_tangential_speed": percentile("touchdown_tangential_speed", 50),
        "median_lateral_offset": percentile("lateral_offset", 50),
    }


def paired_test(rows: Sequence[Mapping[str, Any]], reference: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """Exact McNemar test of a strategy against the reference on the seeds both ran."""
    ours = {r["seed"]: bool(r["success"]) for r in rows}
    theirs = {r["seed"]: bool(r["success"]) for r in reference}
    seeds = sorted(set(ours) & set(theirs))
    only_ours = sum(ours[s] and not theirs[s] for s in seeds)
    only_theirs = sum(theirs[s] and not ours[s] for s in seeds)
    return {
        "pairs": len(seeds),
        "only_this": only_ours,
        "only_reference": only_theirs,
        "p_value": mcnemar_exact(only_ours, only_theirs),
    }
