"""Stage `sim-mavlink`: our MuJoCo vehicle behind a MAVLink endpoint (wavelander.deploy.sim_endpoint).

MAVLink-in-the-loop against wavelander's own model, not ArduPilot or PX4 SITL.
"""

from __future__ import annotations

from wavelander.config import RootConfig
from wavelander.deploy.sim_endpoint import sim_mavlink
from wavelander.runtime.run_context import RunContext


def run(
    config: RootConfig,
    ctx: RunContext,
    with_node: bool = False,
    connect: str | None = None,
    autopilot: str | None = None,
    latency_s: float | None = None,
    loss: float | None = None,
    perception: str | None = None,
) -> None:
    """Serve the endpoint (and with with_node the node against it); see sim_endpoint.sim_mavlink."""
    sim_mavlink(config, ctx, with_node, connect, autopilot, latency_s, loss, perception)
