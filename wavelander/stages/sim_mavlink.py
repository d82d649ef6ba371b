"""Stage `sim-mavlink`: our MuJoCo vehicle behind a MAVLink endpoint (wavelander.deploy.sim_endpoint).

MAVLink-in-the-loop against wavelander's own model, not ArduPilot or PX4 SITL.
"""

from __future__ import annotations

from wavelander.config import RootConfig
from wavelander.deploy.sim_session import sim_mavlink
from wavelander.runtime.run_context import RunContext


def run(config: RootConfig, ctx: RunContext) -> None:
    """Serve the endpoint of config.deploy.sim (and with deploy.sim.with_node the node against it)."""
    sim_mavlink(config, ctx, with_node=config.deploy.sim.with_node)
