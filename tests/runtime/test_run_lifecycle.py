"""Every way a run ends short of SIGKILL leaves status.json and its MLflow run final, with MLflow's system tags;
commands started together on a fresh store each get their run."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
from helpers.sweep import TINY
from mlflow.tracking import MlflowClient

from wavelander.config import compose
from wavelander.runtime.run_context import run_context


def _client(tmp_path: Path) -> MlflowClient:
    return MlflowClient(tracking_uri=f"sqlite:///{tmp_path}/mlflow.db")


def _python(code: str, *args: str) -> subprocess.Popen:
    environment = dict(os.environ)
    environment.pop("MLFLOW_TRACKING_URI", None)
    return subprocess.Popen([sys.executable, "-c", textwrap.dedent(code), *args], env=environment)


def _wait_for(path: Path, timeout: float = 240.0) -> None:
    deadline = time.monotonic() + timeout
    while not path.exists():
        assert time.monotonic() < deadline, f"{path} never appeared"
        time.sleep(0.2)


def test_runs_carry_mlflow_system_tags_and_a_description(tmp_path: Path, isolated: list[str]) -> None:
    with run_context(compose(isolated), "demo", isolated, argv=["wavelander", "demo", "seed=3"]) as ctx:
        pass
    origin = json.loads((ctx.run_dir / "provenance.json").read_text())
    tags = _client(tmp_path).get_run(ctx.mlflow_run_id).data.tags
    assert tags["mlflow.source.git.commit"] == origin["git_commit"]
    assert tags["mlflow.source.name"] == "wavelander"
    assert tags["mlflow.source.type"] == "LOCAL"
    assert tags["mlflow.user"] == origin["user"] != ""
    assert "wavelander demo seed=3" in tags["mlflow.note.content"]
    assert str(ctx.run_dir.resolve()) in tags["mlflow.note.content"]


SLEEPER = """
    import sys, time
    from pathlib import Path
    from wavelander.config import compose
    from wavelander.runtime.run_context import run_context

    out = Path(sys.argv[1])
    overrides = [f"output_dir={out}", f"tracking.uri=sqlite:///{out}/mlflow.db"]
    with run_context(compose(overrides), "demo", overrides) as ctx:
        (out / "ready").write_text(str(ctx.run_dir))
        time.sleep(600)
"""


@pytest.mark.slow
def test_sigterm_ends_the_run_killed_in_the_folder_and_in_mlflow(tmp_path: Path) -> None:
    process = _python(SLEEPER, str(tmp_path))
    _wait_for(tmp_path / "ready")
    process.send_signal(signal.SIGTERM)
    assert process.wait(timeout=120) != 0
    run_dir = Path((tmp_path / "ready").read_text())
    status = json.loads((run_dir / "status.json").read_text())
    assert status["status"] == "KILLED"
    (run,) = _client(tmp_path).search_runs([_client(tmp_path).get_experiment_by_name("wavelander").experiment_id])
    assert run.info.status == "KILLED"


STARTER = """
    import sys
    from pathlib import Path
    from wavelander.config import compose
    from wavelander.runtime.run_context import run_context

    out = Path(sys.argv[1])
    overrides = [f"output_dir={out}", f"tracking.uri=sqlite:///{out}/mlflow.db", f"run_name=demo{sys.argv[2]}"]
    with run_context(compose(overrides), "demo", overrides):
        pass
"""


@pytest.mark.slow
def test_commands_started_together_on_a_fresh_store_each_get_their_run(tmp_path: Path) -> None:
    processes = [_python(STARTER, str(tmp_path), str(i)) for i in range(3)]
    assert [p.wait(timeout=300) for p in processes] == [0, 0, 0]
    client = _client(tmp_path)
    runs = client.search_runs([client.get_experiment_by_name("wavelander").experiment_id])
    assert sorted(r.info.run_name for r in runs) == ["demo0", "demo1", "demo2"]
    assert all(r.info.status == "FINISHED" for r in runs)


def test_an_interrupted_train_names_its_folder_and_the_resume_command_that_works(
    tmp_path: Path, isolated: list[str], monkeypatch
) -> None:
    from typer.testing import CliRunner
    from wavelander.cli.main import app

    import wavelander.stages.train as train

    def interrupted(config, ctx, **options) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(train, "run", interrupted)
    result = CliRunner().invoke(app, ["train", "wave=40deg", "reward.sigma_theta=0.02", *isolated])
    assert result.exit_code == 130
    (line,) = result.stderr.strip().splitlines()
    command = line.split("resume with: ", 1)[1]
    run_dir = Path(command.split("resume=", 1)[1])
    assert run_dir.parent == tmp_path / "train"
    assert not set(run_dir.name) & set("=,'\"[]{}()~+ ")
    assert json.loads((run_dir / "status.json").read_text())["status"] == "KILLED"
    assert compose([f"resume={run_dir}"]).resume == str(run_dir)
    assert compose(["resume=outputs/train/20250101-000000-train_wave=40deg"]).resume.endswith("wave=40deg")


@pytest.mark.slow
@pytest.mark.parametrize("launcher", ["basic", "joblib"])
def test_sigint_to_the_ablate_parent_alone_ends_its_cell_and_training_runs_killed(tmp_path: Path, launcher) -> None:
    """Ctrl-C reaches the whole foreground group, but `kill -INT <ablate pid>` (or a scheduler) reaches the parent
    only: it must pass the interrupt on to the launched cells, whose runs would otherwise stay RUNNING. The runs
    end on the interrupt itself, not on the SIGTERM that follows STOP_GRACE_S (joblib's workers ignore SIGINT)."""
    environment = dict(os.environ)
    environment.pop("MLFLOW_TRACKING_URI", None)
    sweep = ["ablate", "ppo.activation=elu,tanh", *TINY, "ppo.max_iterations=100000", "ppo.save_interval=1"]
    parallel = ["--launcher", "joblib", "--n-jobs", "2"] if launcher == "joblib" else []
    parent = subprocess.Popen(
        [sys.executable, "-m", "wavelander", *sweep, f"output_dir={tmp_path}", "--seeds", "1", *parallel],
        env=environment,
    )
    started = 2 if launcher == "joblib" else 1
    try:
        deadline = time.monotonic() + 600
        while len({p.parents[3] for p in tmp_path.glob("ablate/*/cells/*/train/*/checkpoints/model_*.pt")}) < started:
            assert parent.poll() is None and time.monotonic() < deadline, "training never checkpointed"
            time.sleep(0.5)
        parent.send_signal(signal.SIGINT)
        assert parent.wait(timeout=300) == 130
    finally:
        parent.kill()
    (sweep_dir,) = (tmp_path / "ablate").iterdir()
    cells = list((sweep_dir / "cells").iterdir())
    assert len(cells) == started
    assert json.loads((sweep_dir / "status.json").read_text())["status"] == "KILLED"
    for folder in [folder for cell in cells for folder in (cell, cell / "train" / "seed-0")]:
        assert json.loads((folder / "status.json").read_text()) | {"finished_at": None} == {
            "status": "KILLED",
            "error": "interrupted",
            "finished_at": None,
        }, folder
    client = _client(tmp_path)
    runs = client.search_runs([client.get_experiment_by_name("wavelander").experiment_id])
    assert sorted(r.data.tags["stage"] for r in runs) == sorted(["ablate", *["ablate-cell", "train"] * started])
    assert {r.info.status for r in runs} == {"KILLED"}
