"""`wavelander ui` serves the MLflow UI on 127.0.0.1 over the same store the runs log to, passing its URI (which
may hold credentials) through the environment, never in a process's arguments."""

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


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def _tree(root: int) -> list[tuple[bytes, bytes]]:
    """(argv, environment) of a process and all its live descendants (MLflow's server runs in its own group)."""
    parents: dict[int, int] = {}
    for entry in Path("/proc").iterdir():
        try:
            if entry.name.isdigit():
                parents[int(entry.name)] = int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1])
        except (FileNotFoundError, ProcessLookupError):  # it ended meanwhile
            continue
    tree, grown = {root}, True
    while grown:
        children = {pid for pid, parent in parents.items() if parent in tree} - tree
        tree |= children
        grown = bool(children)
    found = []
    for pid in tree:
        try:
            found.append((Path(f"/proc/{pid}/cmdline").read_bytes(), Path(f"/proc/{pid}/environ").read_bytes()))
        except FileNotFoundError:
            continue
    return found


@pytest.mark.slow
def test_ui_serves_the_runs_store(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)  # the store output_dir gives, not one set elsewhere
    port = _free_port()
    command = [sys.executable, "-c", "from wavelander.cli.main import main; main()", "ui", f"output_dir={tmp_path}"]
    server = subprocess.Popen(
        [*command, "--port", str(port)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True
    )
    try:
        deadline = time.monotonic() + 90
        while True:
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/health", timeout=2) as response:
                    assert response.status == 200
                    break
            except OSError:
                assert server.poll() is None, server.stdout.read().decode()
                assert time.monotonic() < deadline, "the MLflow UI did not come up within 90 s"
                time.sleep(0.5)
        assert (tmp_path / "mlflow.db").exists()
        group = _tree(server.pid)
        assert len(group) >= 2, "wavelander ui and its MLflow server"
        assert not [argv for argv, _ in group if b"mlflow.db" in argv], "the store's URI is in no process argument"
        store = f"MLFLOW_BACKEND_STORE_URI=sqlite:///{tmp_path.resolve()}/mlflow.db".encode()
        assert any(store in environment for argv, environment in group if b"mlflow" in argv)
    finally:
        os.killpg(server.pid, signal.SIGTERM)
        server.wait(timeout=30)
