"""`wavelander eval --grid tilt_sweep`: the tilt bound from 10 to 70 deg in 10 deg steps, and success against it
drawn as a curve per strategy and vehicle."""

from __future__ import annotations

import json
from pathlib import Path

from typer.testing import CliRunner
from wavelander.cli.main import app

from wavelander.config import compose


def test_the_tilt_sweep_presets_step_the_bound_and_change_nothing_else() -> None:
    config = compose(["eval=tilt_sweep"])
    assert config.eval.waves == [f"{d}deg" for d in range(10, 80, 10)]
    reference = compose(["wave=30deg"]).wave
    for name in config.eval.waves:
        wave = compose([f"wave={name}"]).wave
        assert wave.tilt_bound_deg == float(name.removesuffix("deg"))
        assert {**vars(wave), "name": "", "tilt_bound_deg": 0} == {**vars(reference), "name": "", "tilt_bound_deg": 0}


def test_the_tilt_sweep_flies_every_bound_and_draws_success_against_it(tmp_path: Path, isolated: list[str]) -> None:
    arguments = ["eval", "--grid", "tilt_sweep", *isolated, "--seeds", "1", "eval.strategies=[constant]"]
    result = CliRunner().invoke(app, [*arguments, "eval.vehicles=[cf2]"])
    assert result.exit_code == 0, result.output
    run = next((tmp_path / "evaluate").iterdir())
    summary = json.loads((run / "summary.json").read_text())
    assert len(summary["cells"]) == 7 and summary["waves"][-1] == "70deg"
    assert (run / "tilt_sweep.png").stat().st_size > 10_000
    header = (run / "episodes.csv").read_text().splitlines()[0].split(",")
    assert {"touchdown_normal_speed", "touchdown_tangential_speed", "lateral_offset", "tipped_over"} <= set(header)
    table = (run / "table.md").read_text()
    assert "| Time to land (s) | Normal speed (m/s) | Tangential speed (m/s) | Lateral offset (m) |" in table
    assert "| Constant descent (CF2) | 70deg | 1/1 |" in table
