"""Resume keeps exactly the rows the plan expects: a finished folder resumes to the same summary and exit 0 (nothing
left to fly), a row outside the plan is dropped and said, an episode listed twice is refused."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from helpers.policies import write_policy
from typer.testing import CliRunner
from wavelander.cli.main import app

TIMING = ("wall_s", "wall_s_this_run", "sim_s_per_wall_s")


@pytest.fixture(scope="module")
def finished(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, list[str]]:
    """A finished two-vehicle eval (one process, so the second vehicle is a separate unit) and its overrides."""
    root = tmp_path_factory.mktemp("finished")
    policy = write_policy(root / "train", bias=-0.4)
    plan = [
        f"output_dir={root}",
        "tracking.enabled=false",
        "eval.seeds=2",
        "eval.vehicles=[cf2,x2]",
        "eval.waves=[60deg]",
        f"eval.policy={policy}",
        "eval.time_limit_s=4",
        "eval.threads=1",
    ]
    result = CliRunner().invoke(app, ["eval", *plan, "run_name=whole"])
    assert result.exit_code == 0, result.output
    (folder,) = (root / "evaluate").glob("*-whole")
    return folder, plan


def _copy(folder: Path, tmp_path: Path) -> Path:
    copy = tmp_path / folder.name
    shutil.copytree(folder, copy)
    return copy


def _summary(folder: Path) -> dict:
    return {k: v for k, v in json.loads((folder / "summary.json").read_text()).items() if k not in TIMING}


def test_resuming_a_finished_folder_recomputes_its_summary_and_exits_0(finished, tmp_path: Path) -> None:
    folder, plan = finished
    copy = _copy(folder, tmp_path)
    (copy / "summary.json").unlink()
    result = CliRunner().invoke(app, ["eval", *plan, f"resume={copy}"])
    assert result.exit_code == 0, result.output
    assert (copy / "episodes.csv").read_bytes() == (folder / "episodes.csv").read_bytes()
    assert _summary(copy) == _summary(folder)


def test_a_row_outside_the_plan_is_dropped_and_named(finished, tmp_path: Path) -> None:
    folder, plan = finished
    copy = _copy(folder, tmp_path)
    lines = (copy / "episodes.csv").read_text().splitlines()
    stranger = lines[1].split(",")
    stranger[3] = "99"
    (copy / "episodes.csv").write_text("\n".join([*lines, ",".join(stranger)]) + "\n")
    result = CliRunner().invoke(app, ["eval", *plan, f"resume={copy}"])
    assert result.exit_code == 0, result.output
    assert "dropped 1 row(s)" in result.stderr and f"line {len(lines) + 1} (" in result.stderr
    assert (copy / "episodes.csv").read_bytes() == (folder / "episodes.csv").read_bytes()
    assert _summary(copy) == _summary(folder)


def test_an_episode_listed_twice_is_refused_in_one_line(finished, tmp_path: Path) -> None:
    folder, plan = finished
    copy = _copy(folder, tmp_path)
    lines = (copy / "episodes.csv").read_text().splitlines()
    (copy / "episodes.csv").write_text("\n".join([*lines, lines[2]]) + "\n")
    before = {p.name: p.read_bytes() for p in copy.iterdir()}
    result = CliRunner().invoke(app, ["eval", *plan, f"resume={copy}"])
    assert result.exit_code == 2, result.output
    (line,) = result.stderr.strip().splitlines()
    assert f"lines 3 and {len(lines) + 1} of episodes.csv are both episode" in line and "; fix: " in line
    assert {p.name: p.read_bytes() for p in copy.iterdir() if p.name in before} == before
