"""A sim-mavlink endpoint serving a calm pad for 2 s on a free local UDP port, and a pymavlink client that has seen
its first HEARTBEAT: what the endpoint's refusal tests start from."""

from __future__ import annotations

import socket
import threading
from pathlib import Path
from typing import Any

from wavelander.config import compose
from wavelander.config.deploy import DeployConfig
from wavelander.deploy.mavlink import open_connection
from wavelander.deploy.sim_session import build_endpoint


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def serving_endpoint(tmp_path: Path) -> tuple[Any, threading.Thread, dict[str, Any]]:
    """(client, the serving thread, a dict that gets the endpoint's report under 'report' when it ends)."""
    config = compose(["wave.tilt_bound_deg=2", "wave.heave_bound_m=0.02", f"output_dir={tmp_path}"])
    config.deploy = DeployConfig()
    port = _free_port()
    config.deploy.sim.connect = f"udpout:127.0.0.1:{port}"
    config.deploy.sim.duration_s = 2.0
    endpoint = build_endpoint(config)
    holder: dict[str, Any] = {}
    thread = threading.Thread(target=lambda: holder.update(report=endpoint.serve()), daemon=True)
    client = open_connection(f"udpin:127.0.0.1:{port}", 1, 191)
    thread.start()
    assert client.recv_match(type="HEARTBEAT", blocking=True, timeout=3.0) is not None
    return client, thread, holder
