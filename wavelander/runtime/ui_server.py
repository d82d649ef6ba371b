"""The MLflow UI as a child of `wavelander ui`: refused in one line on a busy port, and ended with its parent.

The server runs in its own process group (MLflow starts worker processes of its own); SIGINT or SIGTERM to `ui`
ends that whole group, so that no server is left holding the port.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
from collections.abc import Mapping

from wavelander.errors import ConfigError

HOST = "127.0.0.1"
"""The UI listens on loopback only."""
STORE_VARIABLE = "MLFLOW_BACKEND_STORE_URI"
"""The environment variable `mlflow ui` reads its store from (its --backend-store-uri would be in the argv)."""
STOP_GRACE_S = 10.0
"""Seconds the server gets to stop after SIGTERM before its group is killed."""


def check_port(port: int) -> None:
    """Refuse a port something already listens on, before MLflow prints its own long log about it. The probe
    reuses the address as the server does, so that connections of a UI just stopped (TIME_WAIT) do not count."""
    with socket.socket() as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            probe.bind((HOST, port))
        except OSError:
            raise ConfigError(
                f"port {port} on {HOST} is in use (another `wavelander ui` or server holds it)",
                fix="stop that server, or pass --port with a free port",
            ) from None


def ui_command(port: int) -> list[str]:
    """The MLflow UI command line: one worker, loopback only; the store comes through the environment
    (ui_environment), so that no credential in its URI is readable in the process list."""
    return [sys.executable, "-m", "mlflow", "ui", "--host", HOST, "--port", str(port)]


def ui_environment(uri: str, environment: Mapping[str, str]) -> dict[str, str]:
    """The server's environment: environment with the store's URI in STORE_VARIABLE and MLflow's job runner off."""
    return {**environment, "MLFLOW_SERVER_ENABLE_JOB_EXECUTION": "false", STORE_VARIABLE: uri}


def serve(command: list[str], environment: Mapping[str, str]) -> int:
    """Run the server until it exits (its exit code) or `ui` gets SIGINT or SIGTERM (then its process group ends,
    and the code is 130 or 143)."""
    server = subprocess.Popen([*command, "--workers", "1"], env=dict(environment), start_new_session=True)
    code = {"signal": 130}

    def stop(signum: int, frame: object) -> None:
        code["signal"] = 128 + signum
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, stop)
    try:
        return server.wait()
    except KeyboardInterrupt:
        _end_group(server)
        return code["signal"]
    finally:
        signal.signal(signal.SIGTERM, previous)


def _end_group(server: subprocess.Popen) -> None:
    for sig, wait in ((signal.SIGTERM, STOP_GRACE_S), (signal.SIGKILL, None)):
        try:
            os.killpg(server.pid, sig)
        except ProcessLookupError:
            return
        try:
            server.wait(timeout=wait)
            return
        except subprocess.TimeoutExpired:
            continue
