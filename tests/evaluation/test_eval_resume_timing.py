"""A resume of a finished eval folder keeps the run's timing in summary.json and adds its own, instead of replacing
the wall time with the near-zero of flying nothing."""

from __future__ import annotations

import json
from pathlib import Path

from typer.testing import CliRunner
from wavelander.cli.main import app

EVAL = ["--seeds", "1", "eval.vehicles=[cf2]", "eval.waves=[30deg]", "eval.strategies=[constant]", "eval.threads=1"]


def test_resuming_a_finished_eval_keeps_its_wall_time_and_adds_the_resumes(isolated: list[str], tmp_path: Path) -> None:
    assert CliRunner().invoke(app, ["eval", *EVAL, *isolated]).exit_code == 0
    (folder,) = (tmp_path / "evaluate").iterdir()
    before = json.loads((folder / "summary.json").read_text())
    again = CliRunner().invoke(app, ["eval", f"resume={folder}"])
    assert again.exit_code == 0, again.output
    after = json.loads((folder / "summary.json").read_text())
    assert after["wall_s"] == before["wall_s"] + after["wall_s_this_run"]
    assert after["cells"] == before["cells"]
