"""A resumed eval goes on in its own MLflow run: one run per run folder in the store, FINISHED at the end, with the
parameters it started with, instead of a second run beside the first."""

from __future__ import annotations

import json
from pathlib import Path

from helpers.policies import write_policy
from mlflow.tracking import MlflowClient
from typer.testing import CliRunner
from wavelander.cli.main import app

from wavelander.runtime.tracking import RUN_FILE


def test_a_resumed_eval_continues_its_mlflow_run(tmp_path: Path) -> None:
    policy = write_policy(tmp_path / "train", bias=-0.4)
    store = f"sqlite:///{tmp_path}/mlflow.db"
    plan = [
        f"output_dir={tmp_path}",
        f"tracking.uri={store}",
        "eval.seeds=2",
        "eval.vehicles=[cf2]",
        "eval.waves=[60deg]",
        f"eval.policy={policy}",
        "eval.time_limit_s=3",
        "eval.threads=1",
        "run_name=once",
    ]
    first = CliRunner().invoke(app, ["eval", *plan])
    assert first.exit_code == 0, first.output
    (folder,) = (tmp_path / "evaluate").glob("*-once")
    recorded = json.loads((folder / RUN_FILE).read_text())["run_id"]
    other = [o for o in plan if o != "eval.threads=1"]
    again = CliRunner().invoke(app, ["eval", *other, "eval.threads=2", f"resume={folder}"])
    assert again.exit_code == 0, again.output
    client = MlflowClient(tracking_uri=store)
    runs = client.search_runs([e.experiment_id for e in client.search_experiments()])
    assert [r.info.run_id for r in runs] == [recorded]
    (run,) = runs
    assert run.info.status == "FINISHED"
    assert run.data.params["eval.threads"] == "1"  # MLflow keeps a parameter as first logged
    assert run.data.tags["resumed_from"] == str(folder.resolve())
    assert "cf2.60deg.wavelander.success_rate" in run.data.metrics
