"""A short CPU training run learns touchdown timing: best validation success above constant descent's.

Measured with the CPU preset (2-core CPU): the 250-iteration run that produced the shipped policy validated at
0.64 by iteration 139 and 0.70 at its best, against constant descent's 0.46 on the same 256 seeded episodes. A
run that learns only to retreat from tilted pads ends below constant descent and fails this test.
"""

from __future__ import annotations

import json

import pytest

from wavelander.config import compose
from wavelander.runtime.registry import run_stage, stage_overrides


@pytest.mark.slow
def test_short_cpu_run_beats_constant_descent(isolated: list[str]) -> None:
    overrides = stage_overrides("train", [*isolated, "ppo=cpu", "ppo.max_iterations=150"])
    run_dir = run_stage("train", compose(overrides), overrides)
    summary = json.loads((run_dir / "training_summary.json").read_text())
    assert summary["best_success"] >= summary["constant_descent_success"] + 0.08, summary
