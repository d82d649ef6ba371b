"""The perception comparison's columns and summary (stage `eval-perception`: wavelander.stages.eval_perception)."""

from __future__ import annotations

import numpy as np

FIELDS = (
    "seed",
    "perception",
    "landed",
    "success",
    "theta_td",
    "impact_speed",
    "lateral_offset",
    "time_to_touchdown",
    "tag_misses",
    "failsafe_ticks",
    "h_error_mean",
)
"""Columns of perception.csv."""


def summarise(rows: list[dict]) -> dict[str, float]:
    """Success and landing rates, and means over landed episodes (NaN when none landed)."""
    landed = [r for r in rows if r["landed"]]

    def mean(key: str) -> float:
        return float(np.mean([r[key] for r in landed])) if landed else float("nan")

    return {
        "success_rate": float(np.mean([r["success"] for r in rows])),
        "landed_rate": len(landed) / len(rows),
        "theta_td_mean": mean("theta_td"),
        "impact_speed_mean": mean("impact_speed"),
        "h_error_mean": float(np.nanmean([r["h_error_mean"] for r in rows])),
        "tag_misses_mean": float(np.mean([r["tag_misses"] for r in rows])),
    }
