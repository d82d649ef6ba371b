"""`wavelander eval --shards K --launcher ...`: the paired seeds flown in K launched jobs that write into one run
folder end where a one-process run ends; a run whose shard was killed is finished by resume=; bad sharding is
one line naming the fix."""

from __future__ import annotations

import csv
import json
import shlex
import shutil
from pathlib import Path

import pytest
from helpers.eval_plans import small_grid
from typer.testing import CliRunner
from wavelander.cli.main import app

import wavelander.stages.eval_shards as eval_shards
from wavelander.evaluation import shards

TIMING = ("wall_s", "wall_s_this_run", "sim_s_per_wall_s")
"""summary.json keys that measure the machine, not the grid."""


def _run(plan: list[str], name: str, tmp_path: Path, *flags: str) -> Path:
    result = CliRunner().invoke(app, ["eval", *plan, f"run_name={name}", *flags])
    assert result.exit_code == 0, result.output
    (folder,) = (tmp_path / "evaluate").glob(f"*-{name}")
    return folder


def _outputs(folder: Path) -> dict[str, object]:
    summary = json.loads((folder / "summary.json").read_text())
    return {
        "episodes.csv": (folder / "episodes.csv").read_text(),
        "table.md": (folder / "table.md").read_text(),
        "summary": {k: v for k, v in summary.items() if k not in TIMING},
    }


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> tuple[list[str], Path, Path]:
    """The small grid once in one process and once in 2 submitit_local shards; (its overrides, one, sharded)."""
    tmp_path = tmp_path_factory.mktemp("shards")
    plan = small_grid(tmp_path)
    one = _run(plan, "one", tmp_path)
    sharded = _run(plan, "sharded", tmp_path, "--shards", "2", "--launcher", "submitit_local")
    return plan, one, sharded


@pytest.mark.slow
def test_two_submitit_local_shards_write_what_one_process_writes(runs: tuple[list[str], Path, Path]) -> None:
    _, one, sharded = runs
    assert _outputs(sharded) == _outputs(one)
    assert (sharded / "theta_td_cdf.png").is_file() and (sharded / "theta_td_bins.png").is_file()
    assert not list((sharded / "shards").glob("shard-*"))  # merged into the one episodes.csv
    jobs = json.loads((sharded / "shards" / "jobs.json").read_text())
    assert jobs["seeds"] == [[0], [1, 2]] and jobs["launcher"] == "submitit_local"


@pytest.mark.slow
def test_a_killed_shards_episodes_and_the_rest_are_finished_by_resume(
    runs: tuple[list[str], Path, Path], tmp_path: Path
) -> None:
    """The state a killed sharded run leaves: some rows merged, one shard's rows in its own file, others never
    flown. resume= keeps both and flies the rest (here in this process: eval.shards=1 beside resume=)."""
    _, one, finished = runs
    sharded = shutil.copytree(finished, tmp_path / "killed")
    header, *rows = (sharded / "episodes.csv").read_text().splitlines(keepends=True)
    (sharded / "episodes.csv").write_text(header + "".join(rows[:2]))
    shard = sharded / "shards" / "shard-1"
    shard.mkdir()
    (shard / "episodes.csv").write_text(header + "".join(rows[1:4]))  # row 1 in both: a merge cut short
    (sharded / "summary.json").unlink()
    result = CliRunner().invoke(app, ["eval", f"resume={sharded}", "eval.shards=1"])
    assert result.exit_code == 0, result.output
    assert "4 of 6 episodes kept" in result.output
    assert _outputs(sharded) == _outputs(one)


@pytest.mark.slow
def test_a_shard_row_that_differs_from_episodes_csv_is_refused(
    runs: tuple[list[str], Path, Path], tmp_path: Path
) -> None:
    sharded = shutil.copytree(runs[2], tmp_path / "differs")
    with open(sharded / "episodes.csv", newline="") as handle:
        first = next(csv.DictReader(handle))
    shard = sharded / "shards" / "shard-0"
    shard.mkdir()
    with open(shard / "episodes.csv", "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(first))
        writer.writeheader()
        writer.writerow({**first, "retreats": str(int(first["retreats"]) + 1)})
    result = CliRunner().invoke(app, ["eval", f"resume={sharded}"])
    assert result.exit_code != 0
    (line,) = result.stderr.strip().splitlines()
    assert "line 2 of episodes.csv and line 2 of shards/shard-0/episodes.csv are both episode" in line
    assert "; fix: delete the line that is not the result" in line


@pytest.mark.slow
def test_a_failed_shard_ends_the_run_with_the_resume_line_and_resume_finishes_it(
    runs: tuple[list[str], Path, Path], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Shard 0 flies (in this process), shard 1 fails before flying anything, as a killed job would."""
    plan, one, _ = runs

    def shard_1_fails(command: list[str], **_: object) -> int:
        run_dir = Path(next(a for a in command if a.startswith("run_dir=")).split("=", 1)[1].strip("'"))
        eval_shards.run_shard(run_dir, 0)
        failed = shards.shard_dir(run_dir, 1)
        failed.mkdir()
        (failed / shards.ERROR).write_text("killed\n")
        return 1

    with monkeypatch.context() as patch:
        patch.setattr(eval_shards, "run_children", shard_1_fails)
        here = [o for o in plan if not o.startswith("output_dir=")] + [f"output_dir={tmp_path}"]
        result = CliRunner().invoke(app, ["eval", *here, "run_name=failed", "--shards", "2"])
    assert result.exit_code == 1, result.output
    assert "launching 2 shard(s) over 3 seed(s) with the joblib launcher" in result.stderr
    line = result.stderr.strip().splitlines()[-1]
    assert line.startswith("error: ")
    (folder,) = (tmp_path / "evaluate").glob("*-failed")
    assert f"4 of 6 episodes were not flown by the shards (see {folder}/shards/shard-1/error.txt)" in line
    command = shlex.split(line.split("fly only the others with: ", 1)[1])
    assert command[:3] == ["wavelander", "eval", f"resume={folder}"]
    resumed = CliRunner().invoke(app, [*command[1:], "eval.shards=1"])
    assert resumed.exit_code == 0, resumed.output
    assert "2 of 6 episodes kept" in resumed.output
    assert _outputs(folder) == _outputs(one)


@pytest.mark.parametrize(
    ("flags", "expected"),
    [
        (["--shards", "0"], "eval.shards=0 is out of range: it must be >= 1; fix: set eval.shards to a value >= 1"),
        (["--shards", "4"], "4 shards for 3 paired seeds leave a shard with none; fix: adjust eval.shards or "),
        (["--shards", "2", "--launcher", "nope"], "'nope' is not one of joblib, submitit_local, submitit_slurm; fix"),
    ],
)
def test_bad_sharding_is_one_line_naming_the_fix(tmp_path: Path, flags: list[str], expected: str) -> None:
    result = CliRunner().invoke(app, ["eval", *small_grid(tmp_path), *flags, "--dry-run"])
    assert result.exit_code != 0
    (line,) = result.stderr.strip().splitlines()
    assert line.startswith("error: ") and expected in line, line
