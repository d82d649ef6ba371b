"""Schema of `wavelander tune`: how many trials, on which tuning seeds, towards which metric."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from wavelander.config.fields import bounded

METRICS: dict[str, Literal["maximize", "minimize"]] = {
    "success_rate": "maximize",
    "mean_impact_speed": "minimize",
    "mean_time_to_touchdown": "minimize",
    "mean_command_change": "minimize",
}
"""Objectives a study can use (per-cell values of summary.json, averaged over the cells) and their direction."""


@dataclass
class TuneConfig:
    """An Optuna study over the command's interval()/choice()/range() overrides; every trial flies the composed
    evaluation grid (eval.vehicles x eval.waves x eval.strategies) on tuning seeds, training first when a tuned key
    is not an eval.* key."""

    trials: int = bounded(20, ge=1)
    """Trials the study holds once done (a re-run of the same command with more trials extends it)."""
    seeds: int = bounded(20, ge=1)
    """Paired tuning seeds per cell."""
    master_seed: int = bounded(1000, ge=0)
    """Master seed of the tuning episodes; reports fly master seed `seed` (0, 1, 7 in the docs), so the episodes a
    study tunes on are never those a report shows. It must differ from `seed`."""
    metric: str = "success_rate"
    """Objective, averaged over the grid's cells: one of METRICS (its direction is METRICS')."""
    sampler_seed: int = bounded(0, ge=0)
    """Seed of Optuna's TPE sampler."""
    max_failures: int = bounded(10, ge=1)
    """Failed trials (no metric value, or a sampled setting the config refuses) after which the study stops, in one
    line: a metric no trial can give would otherwise keep it sampling for ever."""

    def check(self) -> tuple[list[str], str] | None:
        """The metric must be one the evaluation summary has."""
        if self.metric not in METRICS:
            return ["metric"], f"'{self.metric}' is not one of {', '.join(METRICS)}"
        return None
