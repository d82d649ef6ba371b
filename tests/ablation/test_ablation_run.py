"""A sweep end to end with tiny budgets: parent and child runs, the summary, a failed cell, resume (an interrupted
evaluation included), joblib."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from helpers.sweep import TINY
from mlflow.tracking import MlflowClient
from typer.testing import CliRunner
from wavelander.cli.main import app


def _sweep(tmp_path: Path, *extra: str) -> tuple[int, str]:
    arguments = ["ablate", "ppo.activation=elu,nope", *TINY, f"output_dir={tmp_path}", "--seeds", "2", *extra]
    result = CliRunner().invoke(app, arguments)
    return result.exit_code, result.output


def _exported_at(sweep: Path, slug_start: str) -> int:
    """When the cell's training run exported its policy (changes only if it trains again)."""
    cell = next(p for p in (sweep / "cells").iterdir() if p.name.startswith(slug_start))
    return (cell / "train" / "seed-0" / "exported" / "policy.pt").stat().st_mtime_ns


@pytest.mark.slow
def test_sweep_runs_cells_in_parallel_survives_a_failed_cell_and_resumes(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    code, output = _sweep(tmp_path, "--launcher", "joblib", "--n-jobs", "2")
    assert code == 1, output
    assert "1 of 2 cell(s) did not finish" in output
    sweep = next((tmp_path / "ablate").iterdir())
    rows = json.loads((sweep / "ablation.json").read_text())
    assert [r["status"] for r in rows] == ["FINISHED", "FAILED"]
    assert 0.0 <= rows[0]["cf2/30deg success"] <= 1.0
    assert "ppo.activation=elu" in (sweep / "ablation.md").read_text()
    assert (sweep / "ablation.csv").exists() and (sweep / "ablation.png").exists()

    client = MlflowClient(tracking_uri=f"sqlite:///{tmp_path}/mlflow.db")
    runs = client.search_runs(client.get_experiment_by_name("wavelander").experiment_id)
    by_id = {r.info.run_id: r for r in runs}
    parents = [r for r in runs if r.data.tags["stage"] == "ablate"]
    cells = [r for r in runs if r.data.tags["stage"] == "ablate-cell"]
    assert len(parents) == 1 and len(cells) == 2
    assert all(r.data.tags["mlflow.parentRunId"] == parents[0].info.run_id for r in cells)
    assert {r.data.tags["cell.ppo.activation"] for r in cells} == {"elu", "nope"}
    children = [r for r in runs if r.data.tags["stage"] in ("train", "evaluate")]
    assert children and all(
        by_id[r.data.tags["mlflow.parentRunId"]].data.tags["stage"] == "ablate-cell" for r in children
    )
    assert all(r.info.status == "FINISHED" for r in children if r.data.tags["stage"] == "evaluate")

    exported = _exported_at(sweep, "ppo.activation-elu")
    code, output = _sweep(tmp_path)
    assert code == 1, output
    assert "finished before: skipped" in output

    # An interrupt leaves the cell FAILED and its evaluation KILLED part-way, with a last line cut short: the re-run
    # trains nothing, keeps the episodes already flown (a kept one is marked) and flies only the rest, to the same rows.
    cell = next(p for p in (sweep / "cells").iterdir() if p.name.startswith("ppo.activation-elu"))
    episodes = cell / "evaluate" / "seed-0" / "episodes.csv"
    header, kept, cut, *rest = episodes.read_text().splitlines(keepends=True)
    marked = kept.replace(kept.rsplit(",", 1)[1], "0.123456\n")
    episodes.write_text(header + marked + cut[: len(cut) // 2])
    (cell / "evaluate" / "seed-0" / "status.json").write_text(json.dumps({"status": "KILLED"}))
    (cell / "result.json").write_text(json.dumps({"status": "FAILED"}))
    code, output = _sweep(tmp_path)
    assert code == 1, output
    assert _exported_at(sweep, "ppo.activation-elu") == exported
    assert episodes.read_text().splitlines(keepends=True) == [header, marked, cut, *rest]
    assert [r["status"] for r in json.loads((sweep / "ablation.json").read_text())] == ["FINISHED", "FAILED"]

    # A cell that failed after its evaluation finished reuses it.
    evaluated = episodes.stat().st_mtime_ns
    (cell / "result.json").unlink()
    code, output = _sweep(tmp_path)
    assert code == 1, output
    assert episodes.stat().st_mtime_ns == evaluated
    assert json.loads((cell / "result.json").read_text())["status"] == "FINISHED"
