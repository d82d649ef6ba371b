"""`wavelander ui`: --dry-run, a busy port in one line, and its MLflow server ends with it on SIGTERM."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest
from typer.testing import CliRunner
from wavelander.cli.main import app

from wavelander.runtime.ui_server import check_port

runner = CliRunner()


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def test_ui_dry_run_names_the_store_and_starts_nothing(tmp_path: Path) -> None:
    result = runner.invoke(app, ["ui", f"output_dir={tmp_path}", "--port", "5999", "--dry-run"])
    assert result.exit_code == 0, result.output
    assert "http://127.0.0.1:5999" in result.output and "mlflow ui" in result.output


def test_a_busy_port_is_one_line(tmp_path: Path) -> None:
    with socket.socket() as holder:
        holder.bind(("127.0.0.1", 0))
        holder.listen()
        port = holder.getsockname()[1]
        result = runner.invoke(app, ["ui", f"output_dir={tmp_path}", "--port", str(port)])
    assert result.exit_code == 2
    assert result.stderr.strip() == (
        f"error: port {port} on 127.0.0.1 is in use (another `wavelander ui` or server holds it); fix: stop that "
        "server, or pass --port with a free port"
    )


def test_a_port_whose_server_just_stopped_is_free_again() -> None:
    """Restarting `wavelander ui` at once: the stopped server's closed connections (TIME_WAIT) are no listener."""
    with socket.socket() as server:
        server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # as MLflow's server (uvicorn) binds
        server.bind(("127.0.0.1", 0))
        server.listen()
        port = server.getsockname()[1]
        with socket.create_connection(("127.0.0.1", port)) as client:
            accepted, _ = server.accept()
            accepted.close()  # the server's side closes first, so its end of the connection waits in TIME_WAIT
            assert client.recv(1) == b""
    check_port(port)


@pytest.mark.slow
def test_sigterm_to_ui_ends_its_server_and_frees_the_port(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    port = _free_port()
    command = [sys.executable, "-m", "wavelander", "ui", f"output_dir={tmp_path}", "--port", str(port)]
    ui = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        while True:
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/health", timeout=2):
                    break
            except OSError:
                assert ui.poll() is None and time.monotonic() < deadline
                time.sleep(0.5)
        os.kill(ui.pid, signal.SIGTERM)  # the ui process alone, as a service manager or `kill <pid>` sends it
        assert ui.wait(timeout=30) == 143
        check_port(port)  # nothing is left listening (the health checks' TIME_WAIT is no listener)
    finally:
        if ui.poll() is None:
            ui.kill()
