"""A hostile new user's bad input: one line on stderr naming the problem and the fix, a non-zero exit, no
traceback, and no earlier result file touched. And a tracking store that goes away mid-run and comes back:
nothing is lost and the run ends FINISHED."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import torch
from helpers.policies import write_policy
from mlflow.tracking import MlflowClient
from typer.testing import CliRunner
from wavelander.cli.main import app

from wavelander.config import compose
from wavelander.errors import TrackingError
from wavelander.runtime.run_context import run_context
from wavelander.runtime.tracking import PENDING_FILE


def _files(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def _inputs(tmp: Path) -> dict[str, str]:
    """Bad files a user might hand over."""
    (tmp / "a_file").write_text("not a folder")
    (tmp / "binary.csv").write_bytes(bytes(range(256)) * 8)
    (tmp / "nan.csv").write_text("time,roll,pitch,heave\n0,0,0,0\n0.1,nan,0,0\n0.2,0.01,0,0\n0.3,0,0,0\n")
    (tmp / "huge.csv").write_text("time,roll,pitch,heave\n0,0,0,0\n0.1,1e308,0,0\n0.2,0.01,0,0\n0.3,0,0,0\n")
    torch.save(torch.zeros(3), tmp / "bare.pt")
    non_numeric = write_policy(tmp / "non_numeric")
    meta = json.loads(non_numeric.with_name("policy.json").read_text())
    non_numeric.with_name("policy.json").write_text(json.dumps({**meta, "obs_size": "four"}))
    not_object = write_policy(tmp / "not_object")
    not_object.with_name("policy.json").write_text("[1, 2]")
    return {"non_numeric": str(non_numeric), "not_object": str(not_object)}


CASES = [  # (command, what the error names, caught by --dry-run too)
    (["waves", "output_dir={tmp}/a_file", "--seeds", "1"], "output_dir", False),
    (["train", "ppo.num_envs=4", "ppo.num_mini_batches=8"], "num_mini_batches", True),
    (["eval", "wave=replay", "wave.replay.path={tmp}/binary.csv"], "not a text CSV", True),
    (["eval", "wave=replay", "wave.replay.path={tmp}/nan.csv"], "row 3 has a non-finite roll", True),
    (["eval", "wave=replay", "wave.replay.path={tmp}/huge.csv"], "more than a deck can move", True),
    (["export", "{tmp}/bare.pt"], "not a wavelander training checkpoint", False),
    (["eval", "--policy", "{non_numeric}", "--seeds", "1"], "is not a number", False),
    (["eval", "--policy", "{not_object}", "--seeds", "1"], "not a JSON object", False),
    (["train", "=5"], "cannot use the overrides", True),
    (["ablate", "reward.w_a=range(1,2,0)"], "cannot parse sweep", True),
    (["ablate", "reward.w_a=0.1,0.2", "ablation.waves=[nope]"], "unknown wave option 'nope'", True),
    (["eval", "wave=[30deg,40deg]"], "eval.waves", True),
    (["eval", "eval.strategies=[nope]"], "unknown strategy 'nope'", True),
    (["eval", "eval.waves=[nope]"], "unknown wave option 'nope'", True),
    (["eval", "--policy", "{tmp}/it's/policy.pt", "--seeds", "1"], "policy file not found", False),
    (["fly", "--failsafe", "dive"], "deploy.failsafe", True),
    (["fly", "--autopilot", "nope"], "deploy.autopilot", True),
    (["sim-mavlink", "--autopilot", "nope"], "deploy.sim.autopilot", True),
    (["eval", "--seeds", "1", "resume={tmp}/a_file"], "is not a folder", True),
    (["eval", "--seeds", "1", "resume={tmp}/evaluate/earlier"], "has no readable eval_plan.json", True),
]


PARAMS = [
    pytest.param(arguments, message, dry_run, id=f"{' '.join(arguments)[:50]}{' --dry-run' if dry_run else ''}")
    for arguments, message, at_compose in CASES
    for dry_run in ((False, True) if at_compose else (False,))
]


@pytest.mark.parametrize(("arguments", "message", "dry_run"), PARAMS)
def test_bad_input_is_one_line_a_non_zero_exit_and_touches_nothing(
    tmp_path: Path, isolated: list[str], arguments: list[str], message: str, dry_run: bool
) -> None:
    names = {"tmp": str(tmp_path), **_inputs(tmp_path)}
    earlier = tmp_path / "evaluate" / "earlier"
    earlier.mkdir(parents=True)
    (earlier / "episodes.csv").write_text("vehicle,wave\ncf2,30deg\n")
    before = _files(tmp_path)
    given = [a.format(**names) for a in arguments]
    placement = [] if any(a.startswith("output_dir=") for a in given) else isolated
    result = CliRunner().invoke(app, [*given, *placement, *(["--dry-run"] if dry_run else [])])
    assert result.exit_code not in (0, None), result.output
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and "; fix: " in lines[0], result.stderr
    assert message in lines[0]
    assert "Traceback" not in result.output
    assert not isinstance(result.exception, Exception) or isinstance(result.exception, SystemExit)
    after = _files(tmp_path)
    assert {name: after.get(name) for name in before} == before


class Outage:
    """The MLflow client while the store is away: every call raises as a dead server would."""

    def __init__(self, client: object) -> None:
        self.client = client
        self.down = True

    def __getattr__(self, name: str):
        def call(*args, **kwargs):
            if self.down:
                raise ConnectionError("store unreachable")
            return getattr(self.client, name)(*args, **kwargs)

        return call


def test_a_store_that_goes_away_mid_run_and_comes_back_loses_nothing(tmp_path: Path, isolated: list[str]) -> None:
    with run_context(compose(isolated), "demo", isolated) as ctx:
        ctx.log_metrics({"success": 0.1}, step=0)
        outage = Outage(ctx.tracker._client)
        ctx.tracker._client = outage
        ctx.log_metrics({"success": 0.2}, step=1)
        ctx.set_tags({"during": "outage"})
        assert ctx.tracker.error is not None
        outage.down = False
        ctx.log_metrics({"success": 0.3}, step=2)
    client = MlflowClient(tracking_uri=f"sqlite:///{tmp_path}/mlflow.db")
    run = client.get_run(ctx.mlflow_run_id)
    assert run.info.status == "FINISHED"
    assert [m.value for m in client.get_metric_history(run.info.run_id, "success")] == [0.1, 0.2, 0.3]
    assert run.data.tags["during"] == "outage"
    assert json.loads((ctx.run_dir / "status.json").read_text())["status"] == "FINISHED"
    assert not (ctx.run_dir / PENDING_FILE).exists()


def test_a_store_that_never_comes_back_lists_what_was_not_logged(tmp_path: Path, isolated: list[str]) -> None:
    with pytest.raises(TrackingError, match=PENDING_FILE), run_context(compose(isolated), "demo", isolated) as ctx:
        ctx.tracker._client = Outage(ctx.tracker._client)
        ctx.log_metrics({"success": 0.7}, step=4)
    pending = json.loads((ctx.run_dir / PENDING_FILE).read_text())
    metrics = [m for call in pending["queued"] for m in call.get("metrics", [])]
    assert metrics == [{"key": "success", "value": 0.7, "timestamp": metrics[0]["timestamp"], "step": 4}]
    assert pending["queued"][-1]["status"] == "FINISHED"
    assert json.loads((ctx.run_dir / "status.json").read_text())["status"] == "FINISHED"


def test_a_read_only_store_is_one_line_naming_it_and_the_fix(tmp_path: Path, isolated: list[str]) -> None:
    """Root ignores file modes, so a chmod 444 mlflow.db cannot be made here; instead the same store is opened
    read-only through SQLite's URI form (sqlite:///file:PATH?mode=ro&uri=true). Every write then fails inside
    MLflow's real SQLAlchemy store with SQLite's own "attempt to write a readonly database", as a read-only file
    gives any other user. A subprocess, because MLflow logs to the stderr it found when it was imported."""
    with run_context(compose(isolated), "demo", isolated):
        pass  # creates and migrates the store
    database = tmp_path / "mlflow.db"
    environment = {
        **os.environ,
        "MLFLOW_TRACKING_URI": f"sqlite:///file:{database}?mode=ro&uri=true",
    }
    command = ["waves", "--seeds", "1", "--duration", "1", f"output_dir={tmp_path}", "run_name=ro"]
    result = subprocess.run(
        [sys.executable, "-m", "wavelander", *command], env=environment, cwd=tmp_path, capture_output=True, text=True
    )
    assert result.returncode == 3, result.stderr
    lines = result.stderr.strip().splitlines()  # the stage's own report, then the error
    assert [n for n, text in enumerate(lines) if text.startswith("error: ")] == [len(lines) - 1], result.stderr
    assert not [text for text in lines if "mlflow" in text.lower() and "error: " not in text], result.stderr
    assert "Traceback" not in result.stderr and "OperationalError" not in result.stderr
    line = lines[-1]
    assert line.startswith("error: results are in ") and f"the MLflow store {database} is not writable" in line
    assert f"; fix: make {database} and its folder writable" in line
    (run_dir,) = (tmp_path / "waves").glob("*-ro")
    assert (run_dir / "waves.json").is_file() and (run_dir / PENDING_FILE).is_file()
    assert json.loads((run_dir / "status.json").read_text())["status"] == "FINISHED"
