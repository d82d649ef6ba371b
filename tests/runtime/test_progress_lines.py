"""A run whose output goes to a log (nohup, SLURM, tee) still shows progress: one plain line per training
iteration with its elapsed time and ETA, eval lines every few seconds, and no progress-bar frame after them; no
`reward nan`; iterations are counted as the checkpoints and the summary count them; the training run folder has its
learning curve."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from helpers.training import TINY as TRAINING_TINY
from helpers.training import with_settings
from PIL import Image
from rich.console import Console

from wavelander.config import compose
from wavelander.runtime import progress_lines
from wavelander.runtime.progress_lines import Pace, ProgressLines, clock
from wavelander.runtime.registry import run_stage
from wavelander.stages.composition import stage_overrides
from wavelander.training.trainer import NO_REWARD, reward_text

TINY = with_settings(TRAINING_TINY, "ppo.validation_waves=[30deg]", "ppo.validation_interval=2", "ppo.max_iterations=3")


def _logged(arguments: list[str], tmp_path: Path) -> str:
    """Run the command with stdout and stderr into one file, as `nohup wavelander ... > log 2>&1` does."""
    log = tmp_path / "log.txt"
    environment = {**os.environ, "COLUMNS": "200"}
    environment.pop("MLFLOW_TRACKING_URI", None)
    with open(log, "w") as handle:
        command = [sys.executable, "-m", "wavelander", *arguments, f"output_dir={tmp_path}"]
        command.append(f"tracking.uri=sqlite:///{tmp_path}/mlflow.db")
        code = subprocess.call(command, stdout=handle, stderr=subprocess.STDOUT, env=environment, timeout=600)
    text = log.read_text()
    assert code == 0, text
    return text


@pytest.mark.slow
def test_a_redirected_train_prints_a_line_per_iteration_and_draws_its_learning_curve(tmp_path: Path) -> None:
    text = _logged(["train", *TINY, "run_name=tiny"], tmp_path)
    lines = [line for line in text.splitlines() if line.startswith("train iteration ")]
    assert [line.split(":")[0] for line in lines] == [f"train iteration {i} ({i + 1}/3 done)" for i in (0, 1, 2)]
    assert all("samples/s" in line and "mean reward" in line for line in lines)
    assert all(re.search(r"; \d+:\d\d:\d\d elapsed, ETA \d+:\d\d:\d\d$", line) for line in lines), text
    assert "validation success" in lines[1] and "validation success" in lines[2]
    assert "nan" not in text.lower() and "━" not in text and "steps/s" not in text
    (summary,) = [line for line in text.splitlines() if line.startswith("best validation success")]
    (folder,) = (tmp_path / "train").glob("*-tiny")
    best = json.loads((folder / "training_summary.json").read_text())["best_iteration"]
    assert f"at iteration {best} " in summary and best in (1, 2)
    assert Image.open(folder / "learning_curve.png").size[0] > 300


@pytest.mark.slow
def test_a_redirected_eval_prints_progress_lines(tmp_path: Path) -> None:
    text = _logged(["eval", "--seeds", "2"], tmp_path)
    assert "eval: 4/4 episodes (100 %)" in text, text
    assert "━" not in text


@pytest.mark.slow
def test_in_a_log_train_prints_each_iteration_and_the_folder_has_its_curve(
    isolated: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    long_episodes = with_settings(TINY, "env.episode_length_s=5", "ppo.validation_waves=[]")
    full = stage_overrides("train", [*isolated, *long_episodes])
    run_dir = run_stage("train", compose(full), full)
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.startswith("train iteration ")]
    assert len(lines) == 3 and "nan" not in err.lower()
    assert "mean reward - (no episode has ended yet)" in lines[0]  # 8 steps of a 5 s episode: none has ended
    assert (run_dir / "learning_curve.png").is_file()


def test_progress_lines_come_every_few_seconds_and_at_the_end(tmp_path: Path) -> None:
    log = tmp_path / "log"
    with open(log, "w") as handle:
        lines = ProgressLines(Console(file=handle), "eval", "episodes", 10, every_s=3600.0)
        for _ in range(10):
            lines.advance(1)
    assert log.read_text().splitlines() == [log.read_text().splitlines()[0]]
    assert log.read_text().startswith("eval: 10/10 episodes (100 %)")


def test_the_eta_comes_from_the_steps_timed_here(monkeypatch: pytest.MonkeyPatch) -> None:
    now = iter([100.0, 130.0, 160.0])
    monkeypatch.setattr(progress_lines.time, "monotonic", lambda: next(now))
    pace = Pace()
    assert pace.remaining_s(5, 10, step_s=20.0) == 100.0  # one step timed: that step's own time
    assert pace.remaining_s(6, 10, step_s=1.0) == 120.0  # then the wall time between steps (validation included)
    assert pace.remaining_s(7, 10, step_s=1.0) == 90.0


def test_clock_reads_like_rich_time_columns() -> None:
    assert [clock(s) for s in (0.4, 61, 3723)] == ["0:00:00", "0:01:01", "1:02:03"]


def test_the_mean_reward_never_prints_as_minus_zero() -> None:
    assert [reward_text(value) for value in (-0.0, -0.04, 0.04, -0.06, 12.345)] == ["0.0", "0.0", "0.0", "-0.1", "12.3"]
    assert reward_text(float("nan")) == NO_REWARD
