"""`train resume=` continues the run: in its own folder and MLflow run, with every generator, the env, the GRU
states and the validation history restored, so that an interrupted-then-resumed run equals an uninterrupted one
(checkpoints, validation rows, exported policy); a finished run resumes to itself."""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any

import onnx
import onnx.numpy_helper
import pytest
import torch
from helpers.training import TINY as TRAINING_TINY
from helpers.training import with_settings
from mlflow.tracking import MlflowClient
from typer.testing import CliRunner
from wavelander.cli.main import app

from wavelander.training.checkpoint import load_checkpoint, periodic_checkpoints
from wavelander.training.trainer import Trainer

TINY = with_settings(TRAINING_TINY, "ppo.save_interval=2", "ppo.max_iterations=5")
"""Seconds of training; episodes of 5 steps in rollouts of 8, so episodes straddle every iteration's end, and a
checkpoint every second iteration, so that an interrupt leaves iterations to train again."""


def _same(a: Any, b: Any, where: str = "") -> None:
    """a and b are equal down to every tensor's bits."""
    if isinstance(a, torch.Tensor):
        assert isinstance(b, torch.Tensor) and a.dtype == b.dtype and torch.equal(a, b), where
    elif isinstance(a, dict):
        assert isinstance(b, dict) and list(a) == list(b), where
        for key in a:
            _same(a[key], b[key], f"{where}.{key}")
    elif isinstance(a, list | tuple):
        assert type(a) is type(b) and len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _same(x, y, f"{where}[{i}]")
    else:
        assert a == b, f"{where}: {a!r} != {b!r}"


def _validation_rows(run: Path) -> list[dict[str, str]]:
    with (run / "validation.csv").open() as handle:
        return [{k: v for k, v in row.items() if k != "wall_time_s"} for row in csv.DictReader(handle)]


def _train(isolated: list[str], *overrides: str) -> Any:
    return CliRunner().invoke(app, ["train", *isolated, *TINY, *overrides])


FORESIGHT_LOSS = ["env.critic_foresight_s=0.3", "ppo.foresight_loss_coef=1.0"]
"""A run whose PPO ends each update with the foresight phase (its head and optimiser are checkpointed too)."""


@pytest.mark.parametrize("algorithm", [[], FORESIGHT_LOSS], ids=["ppo", "foresight_loss"])
def test_an_interrupted_then_resumed_run_equals_an_uninterrupted_one_in_one_folder_and_mlflow_run(
    tmp_path: Path, isolated: list[str], monkeypatch: pytest.MonkeyPatch, algorithm: list[str]
) -> None:
    assert _train(isolated, "run_name=whole", *algorithm).exit_code == 0
    original = Trainer.on_iteration

    def interrupt_after_third_update(self: Trainer, summary: dict) -> None:
        original(self, summary)
        if summary["iteration"] == 2:  # before model_2.pt is written: iterations 1 and 2 are trained again
            raise KeyboardInterrupt

    monkeypatch.setattr(Trainer, "on_iteration", interrupt_after_third_update)
    cut = _train(isolated, "run_name=cut", *algorithm)
    monkeypatch.undo()
    assert cut.exit_code == 130
    assert "goes on from model_0.pt, training the 2 iteration(s) done after it again" in cut.stderr
    whole, folder = (next((tmp_path / "train").glob(f"*-{name}")) for name in ("whole", "cut"))
    assert len(json.loads((folder / "validation.json").read_text())) == 3

    resumed = _train([], f"resume={folder}")
    assert resumed.exit_code == 0, resumed.output
    assert sorted(p.name for p in (tmp_path / "train").iterdir()) == sorted([whole.name, folder.name])
    names = [p.name for p in periodic_checkpoints(whole)]
    assert names == [p.name for p in periodic_checkpoints(folder)] == ["model_0.pt", "model_2.pt", "model_4.pt"]
    for name in [*names, "best.pt"]:
        _same(load_checkpoint(whole / "checkpoints" / name), load_checkpoint(folder / "checkpoints" / name), name)
    assert _validation_rows(folder) == _validation_rows(whole)
    assert [row["iteration"] for row in _validation_rows(folder)] == ["0", "1", "2", "3", "4"]
    graphs = [onnx.load(str(run / "exported" / "policy.onnx")).graph for run in (whole, folder)]
    assert [onnx.numpy_helper.to_array(t).tobytes() for t in graphs[0].initializer] == [
        onnx.numpy_helper.to_array(t).tobytes() for t in graphs[1].initializer
    ]
    scripted = [torch.jit.load(str(run / "exported" / "policy.pt")).state_dict() for run in (whole, folder)]
    _same(scripted[0], scripted[1], "policy.pt")
    summaries = [json.loads((run / "training_summary.json").read_text()) for run in (whole, folder)]
    for summary in summaries:
        summary.pop("wall_time_s"), summary.pop("exported_from")
    assert summaries[0] == summaries[1]

    client = MlflowClient(f"sqlite:///{tmp_path}/mlflow.db")
    experiment = client.get_experiment_by_name("wavelander").experiment_id
    runs = client.search_runs([experiment], f"tags.run_dir = '{folder.resolve()}'")
    assert len(runs) == 1 and runs[0].info.status == "FINISHED"
    assert json.loads((folder / "mlflow_run.json").read_text())["run_id"] == runs[0].info.run_id
    steps = [m.step for m in client.get_metric_history(runs[0].info.run_id, "Validation/success")]
    assert sorted(set(steps)) == [0, 1, 2, 3, 4]


def test_a_finished_run_resumes_to_itself(tmp_path: Path, isolated: list[str]) -> None:
    assert _train(isolated, "run_name=done").exit_code == 0
    folder = next((tmp_path / "train").iterdir())
    exported = folder / "exported" / "policy.pt"
    before = (exported.stat().st_mtime_ns, (folder / "status.json").read_text())
    client = MlflowClient(f"sqlite:///{tmp_path}/mlflow.db")
    experiment = client.get_experiment_by_name("wavelander").experiment_id
    run_before = client.search_runs([experiment])[0]

    again = _train([], f"resume={folder}")
    assert again.exit_code == 0, again.output
    assert "finished its 5 iterations before: nothing to train or export" in again.stderr
    assert again.stdout.strip() == f"run folder: {folder}"
    assert list((tmp_path / "train").iterdir()) == [folder]
    assert (exported.stat().st_mtime_ns, (folder / "status.json").read_text()) == before
    runs = client.search_runs([experiment])
    assert len(runs) == 1 and runs[0].info.end_time == run_before.info.end_time


def test_a_resume_with_another_network_size_is_refused_before_any_folder_or_mlflow_run(
    tmp_path: Path, isolated: list[str]
) -> None:
    one_iteration = with_settings(TINY, "ppo.max_iterations=1")
    assert CliRunner().invoke(app, ["train", *isolated, *one_iteration, "run_name=small"]).exit_code == 0
    folder = next((tmp_path / "train").iterdir())
    recorded = (folder / "overrides.txt").read_text()
    client = MlflowClient(f"sqlite:///{tmp_path}/mlflow.db")
    experiment = client.get_experiment_by_name("wavelander").experiment_id

    for override in ("ppo.rnn_hidden_dim=128", "ppo.actor_hidden_dims=[64,64]"):
        refused = CliRunner().invoke(app, ["train", f"resume={folder}", "ppo.max_iterations=2", override])
        errors = [line for line in refused.output.splitlines() if line.startswith("error:")]
        key = override.split("=")[0]
        assert refused.exit_code == 2 and len(errors) == 1, refused.output
        assert key in errors[0] and f"drop the {key} override" in errors[0] and "start a new run" in errors[0]
        assert list((tmp_path / "train").iterdir()) == [folder]
        assert (folder / "overrides.txt").read_text() == recorded
        runs = client.search_runs([experiment])
        assert len(runs) == 1 and runs[0].info.status == "FINISHED"
