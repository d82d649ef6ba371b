"""`wavelander eval resume=<run folder>`: an interrupted evaluation finishes into its own folder, flying only the
episodes it lacks, and ends byte for byte where an uninterrupted run ends; another plan is refused untouched."""

from __future__ import annotations

import json
import shlex
from pathlib import Path

import pytest
from helpers.eval_plans import small_grid
from typer.testing import CliRunner
from wavelander.cli.main import app

import wavelander.evaluation.grid as grid

TIMING = ("wall_s", "wall_s_this_run", "sim_s_per_wall_s")
"""summary.json keys that measure the machine, not the grid."""


def _plan(tmp_path: Path) -> list[str]:
    """A small grid of two strategies whose batches (of 2) split cells, so that an interrupt falls mid-cell."""
    return small_grid(tmp_path)


def _interrupted_run(tmp_path: Path, plan: list[str], monkeypatch: pytest.MonkeyPatch) -> tuple[Path, str]:
    """Run the plan until 3 episodes are on disk, then interrupt it as Ctrl-C would; the folder and the message."""
    real = grid.simulate
    written: list[dict] = []

    def interrupted(specs, config, vehicle, vehicle_cfg, tracks, starts, shared, on_finish, *rest):
        def finish(rows: list[dict]) -> None:
            on_finish(rows)
            written.extend(rows)
            if len(written) >= 3:
                raise KeyboardInterrupt

        real(specs, config, vehicle, vehicle_cfg, tracks, starts, shared, finish, *rest)

    with monkeypatch.context() as patch:
        patch.setattr(grid, "simulate", interrupted)
        result = CliRunner().invoke(app, ["eval", *plan, "run_name=cut"])
    assert result.exit_code == 130, result.output
    (folder,) = (tmp_path / "evaluate").glob("*-cut")
    return folder, result.stderr.strip()


def _outputs(folder: Path) -> dict[str, object]:
    summary = json.loads((folder / "summary.json").read_text())
    return {
        "episodes.csv": (folder / "episodes.csv").read_bytes(),
        "table.md": (folder / "table.md").read_bytes(),
        "summary": {k: v for k, v in summary.items() if k not in TIMING},
    }


def test_a_resumed_eval_flies_only_the_missing_episodes_and_equals_an_uninterrupted_run(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    plan = _plan(tmp_path)
    whole = CliRunner().invoke(app, ["eval", *plan, "run_name=whole"])
    assert whole.exit_code == 0, whole.output
    (uninterrupted,) = (tmp_path / "evaluate").glob("*-whole")

    folder, message = _interrupted_run(tmp_path, plan, monkeypatch)
    kept = (folder / "episodes.csv").read_text().splitlines()[1:]
    assert 3 <= len(kept) < 6
    with open(folder / "episodes.csv", "a") as handle:
        handle.write("cf2,60deg,wavelander,2,1,0.0")  # a line an interrupt cut short: that episode flies again
    assert "fly only the others with: wavelander eval " in message
    command = shlex.split(message.split("fly only the others with: ", 1)[1])

    flown: list[str] = []
    real = grid.simulate

    def counted(specs, *rest):
        flown.extend(f"{s.strategy}/{s.seed}" for s in specs)
        real(specs, *rest)

    monkeypatch.setattr(grid, "simulate", counted)
    resumed = CliRunner().invoke(app, command[1:])
    assert resumed.exit_code == 0, resumed.output
    assert f"run folder: {folder}" in resumed.stdout
    assert len(flown) == 6 - len(kept)
    assert _outputs(folder) == _outputs(uninterrupted)
    assert json.loads((folder / "status.json").read_text())["status"] == "FINISHED"


def test_resuming_with_another_plan_is_refused_and_leaves_the_folder_as_it_was(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    plan = _plan(tmp_path)
    folder, _ = _interrupted_run(tmp_path, plan, monkeypatch)
    before = {p.name: p.read_bytes() for p in folder.iterdir()}
    other = small_grid(tmp_path, {"eval.seeds": 4})
    result = CliRunner().invoke(app, ["eval", *other, f"resume={folder}"])
    assert result.exit_code == 2, result.output
    (line,) = result.stderr.strip().splitlines()
    assert line.startswith(f"error: resume={folder} was evaluated with another plan (eval.seeds: 3 there, 4 here)")
    assert "; fix: resume it with its own overrides (wavelander eval " in line and "drop resume=" in line
    assert "Traceback" not in result.output
    assert {p.name: p.read_bytes() for p in folder.iterdir()} == before
    assert len(list((tmp_path / "evaluate").iterdir())) == 1


def test_a_folder_an_older_wavelander_wrote_is_refused_in_one_line_naming_the_missing_column(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    plan = _plan(tmp_path)
    folder, _ = _interrupted_run(tmp_path, plan, monkeypatch)
    path = folder / "episodes.csv"
    header, *lines = path.read_text().splitlines()
    names = header.split(",")
    dropped = names.index("touchdown_tangential_speed")
    older = [",".join(v for k, v in enumerate(line.split(",")) if k != dropped) for line in [header, *lines]]
    path.write_text("\n".join(older) + "\n")
    before = path.read_bytes()
    result = CliRunner().invoke(app, ["eval", *plan, f"resume={folder}"])
    assert result.exit_code != 0
    message = result.stderr.strip()
    assert len(message.splitlines()) == 1 and "no column touchdown_tangential_speed" in message, message
    assert path.read_bytes() == before
