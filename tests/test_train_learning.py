"""A short CPU training run learns touchdown timing: validation success clearly above constant descent."""

from __future__ import annotations

import json

import pytest

from wavelander.config import compose
from wavelander.stages import run_stage, stage_overrides


@pytest.mark.slow
def test_short_cpu_run_beats_constant_descent(isolated: list[str]) -> None:
    overrides = stage_overrides("train", [*isolated, "ppo=cpu", "ppo.max_iterations=150", "ppo.validation_interval=25"])
    run_dir = run_stage("train", compose(overrides), overrides)
    summary = json.loads((run_dir / "training_summary.json").read_text())
    assert summary["best_success"] >= summary["constant_descent_success"] + 0.10, summary
