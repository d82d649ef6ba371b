r"""A tracking store's credentials stay secret against a real MLflow server: no run file, MLflow tag or parameter,
printed line (MLflow's own "View run at" included) holds them, whether the URI is given as Hydra writes it back
(`http\://user\:password@host`) or with a raw '@' in the password; a resume, whose files hold the URI without
them, takes them from the environment and says so."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
import urllib.request
from collections.abc import Iterator
from pathlib import Path

import pytest
from mlflow.tracking import MlflowClient
from typer.testing import CliRunner
from wavelander.cli.main import app

from wavelander.runtime.redact import redact, strip_userinfo

SECRETS = ("wl-user", "s3cr@t-token", "t-token")
"""Parts of the credentials, a raw '@' in the password; none may appear anywhere."""
EVAL = ["--seeds", "1", "eval.vehicles=[cf2]", "eval.waves=[30deg]", "eval.strategies=[constant]", "eval.threads=1"]
"""An evaluation of seconds."""


def _leaks(text: str) -> list[str]:
    return [secret for secret in SECRETS if secret in text]


def _files_leaking(root: Path) -> list[str]:
    return [str(p) for p in root.rglob("*") if p.is_file() and _leaks(p.read_bytes().decode(errors="replace"))]


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """An MLflow server on loopback (no authentication: it ignores the credentials the client sends); its URL."""
    folder = tmp_path_factory.mktemp("server")
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    command = [sys.executable, "-m", "mlflow", "server", "--host", "127.0.0.1", "--port", str(port), "--workers", "1"]
    environment = {
        **os.environ,
        "MLFLOW_BACKEND_STORE_URI": f"sqlite:///{folder}/mlflow.db",
        "MLFLOW_SERVER_ENABLE_JOB_EXECUTION": "false",
    }
    process = subprocess.Popen(
        [*command, "--default-artifact-root", str(folder / "artifacts")],
        env=environment,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 120
        while True:
            try:
                with urllib.request.urlopen(f"{url}/health", timeout=2):
                    break
            except OSError:
                assert process.poll() is None and time.monotonic() < deadline, "the MLflow server did not start"
                time.sleep(0.5)
        yield url
    finally:
        os.killpg(process.pid, 15)
        process.wait(timeout=30)


def _credentialed(url: str) -> str:
    return url.replace("http://", "http://wl-user:s3cr@t-token@") + "/"


def _stored_values(url: str) -> list[str]:
    client = MlflowClient(url)
    experiment = client.get_experiment_by_name("wavelander")
    runs = client.search_runs([experiment.experiment_id]) if experiment else []
    return [str(v) for r in runs for v in (*r.data.tags.values(), *r.data.params.values())]


def test_redaction_covers_hydras_escapes_and_a_raw_at_in_the_password() -> None:
    assert redact(r"tracking.uri=http\://wl-user\:s3cr@t-token@h\:5000/x") == r"tracking.uri=http\://***@h\:5000/x"
    assert redact("see http://wl-user:s3cr@t-token@h:5000/x now") == "see http://***@h:5000/x now"
    assert strip_userinfo("http://wl-user:s3cr@t-token@h:5000/") == "http://h:5000/"
    assert redact("sqlite:////data/runs@2/mlflow.db") == "sqlite:////data/runs@2/mlflow.db"


def test_eval_against_a_credentialed_server_leaves_no_secret_in_files_tags_or_printed_lines(
    server: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    monkeypatch.delenv("MLFLOW_SUPPRESS_PRINTING_URL_TO_STDOUT", raising=False)
    where = [f"tracking.uri={_credentialed(server)}", f"output_dir={tmp_path}"]
    evaluated = CliRunner().invoke(app, ["eval", *EVAL, *where])
    assert evaluated.exit_code == 0, evaluated.output
    dry = CliRunner().invoke(app, ["eval", *EVAL, *where, "--dry-run"])
    ui = CliRunner().invoke(app, ["ui", *where, "--dry-run"])
    for result in (evaluated, dry, ui):
        assert _leaks(result.output) == [], result.output
    assert "http://***@127.0.0.1" in dry.output and "http://***@127.0.0.1" in ui.output
    assert _files_leaking(tmp_path) == []
    values = _stored_values(server)
    assert any("tracking.uri=http://***@127.0.0.1" in v for v in values), "the overrides are in the tags"
    assert [v for v in values if _leaks(v)] == []


UNREACHABLE = "http://wl-user:s3cr@t-token@127.0.0.1:9/"
"""A credentialed store that refuses at once (nothing listens on port 9): runs write their files, then exit 3."""


def test_tune_keeps_hydras_escaped_credentials_out_of_every_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    tune = ["tune", "eval.wait_calm.tilt_max=interval(0.03,0.12)", *EVAL, "eval.strategies=[wait_calm]"]
    tuned = CliRunner().invoke(
        app, [*tune, "eval.time_limit_s=5", "--trials", "1", f"tracking.uri={UNREACHABLE}", f"output_dir={tmp_path}"]
    )
    assert tuned.exit_code == 3, tuned.output
    assert _leaks(tuned.output) == [] and "http://***@127.0.0.1:9/" in tuned.output
    assert list(tmp_path.rglob("overrides.txt")) and list(tmp_path.rglob("tracking_pending.json"))
    assert _files_leaking(tmp_path) == []


def test_a_resume_takes_the_credentials_from_the_environment_and_says_so(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    first = CliRunner().invoke(app, ["eval", *EVAL, f"tracking.uri={UNREACHABLE}", f"output_dir={tmp_path}"])
    assert first.exit_code == 3, first.output
    folder = next((tmp_path / "evaluate").iterdir())
    assert "tracking.uri=http://***@127.0.0.1:9/" in (folder / "overrides.txt").read_text()

    monkeypatch.setenv("MLFLOW_TRACKING_URI", UNREACHABLE)
    again = CliRunner().invoke(app, ["eval", f"resume={folder}"])
    assert "recorded without its credentials (http://***@127.0.0.1:9/)" in again.stderr
    assert "logging there with the credentials of MLFLOW_TRACKING_URI" in again.stderr
    assert "the MLflow store at http://***@127.0.0.1:9/ failed" in again.stderr, "it used the credentials"
    monkeypatch.delenv("MLFLOW_TRACKING_URI")
    monkeypatch.setenv("MLFLOW_TRACKING_USERNAME", "wl-user")
    monkeypatch.setenv("MLFLOW_TRACKING_PASSWORD", "s3cr@t-token")
    third = CliRunner().invoke(app, ["eval", f"resume={folder}"])
    assert "logging to http://127.0.0.1:9/ with MLFLOW_TRACKING_USERNAME and MLFLOW_TRACKING_PASSWORD" in third.stderr
    for result in (again, third):
        assert result.exit_code == 3 and _leaks(result.output) == [], result.output
    assert _files_leaking(tmp_path) == []
