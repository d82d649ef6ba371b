"""One `sim-mavlink` session: build the endpoint from the config, serve it (with the node beside it when asked), and
write its report (wavelander.deploy.sim_endpoint holds the endpoint itself)."""

from __future__ import annotations

import threading
from functools import partial
from typing import Any

from wavelander import atomic
from wavelander.config import RootConfig
from wavelander.deploy.endpoint_report import EndpointReport
from wavelander.deploy.plant import CascadePlant, Plant
from wavelander.deploy.sim_endpoint import MavlinkEndpoint


class RenderedTag:
    """Tag measurements from the detector on the rendered onboard frame. Its GL context belongs to the thread
    that built it: build, call and close it in the rendering thread."""

    def __init__(self, config: RootConfig) -> None:
        from wavelander.deploy.perception import TagDetector, extrinsics
        from wavelander.deploy.render import RenderScene

        self.scene = RenderScene(config)
        self.detector = TagDetector(config.deploy.tags, self.scene.intrinsics, extrinsics(config.deploy))

    def __call__(self, plant: Plant) -> Any:
        """The detector's estimate on the frame the onboard camera sees now (None: no tag)."""
        position, _, rotation, _ = plant.vehicle()
        self.scene.show(position, rotation, *plant.pad())
        return self.detector.measure(self.scene.onboard_gray())

    def __enter__(self) -> RenderedTag:
        """Use as a context manager, so that the renderer is released on every path."""
        return self

    def __exit__(self, *exc: object) -> None:
        """Release the renderer."""
        self.close()

    def close(self) -> None:
        """Release the renderer and its GL context."""
        self.scene.close()


def build_endpoint(config: RootConfig) -> MavlinkEndpoint:
    """The endpoint of a composed config: the composed vehicle and wave, the episode of deploy.sim.wave_seed, and
    the tag from the simulator's state or (deploy.sim.perception=apriltag) from rendered onboard frames."""
    sim = config.deploy.sim
    plant = CascadePlant(config, sim.init_height_m, tuple(sim.init_offset_m), sim.wave_seed, sim.duration_s)
    perception = partial(RenderedTag, config) if sim.perception == "apriltag" else None
    return MavlinkEndpoint(plant, sim, plant.model.gear_point, seed=config.seed, perception=perception)


def write_report(report: EndpointReport, ctx: Any) -> dict:
    """endpoint.json in the run folder; touchdown metrics and counts to MLflow."""
    summary = {
        "touchdown": report.touchdown,
        "setpoints_accepted": report.setpoints_accepted,
        "setpoints_rejected": report.setpoints_rejected,
        "setpoints_nonfinite": report.setpoints_nonfinite,
        "commands_nonfinite": report.commands_nonfinite,
        "setpoints_ignored": report.setpoints_ignored,
        "descent_setpoints": report.descent_setpoints,
        "hold_steps": report.holds,
        "problems": report.problems,
        "client_at": report.client_at,
        "disarmed_by": report.disarmed_by,
        "commands": report.commands,
        "track": report.track,
    }
    path = ctx.run_dir / "endpoint.json"
    atomic.write_json(path, summary)
    metrics = {k: float(v) for k, v in summary.items() if isinstance(v, int | float)}
    if report.touchdown is not None:
        metrics.update({f"td_{k}": float(v) for k, v in report.touchdown.items() if not isinstance(v, str)})
    ctx.log_metrics(metrics)
    ctx.log_artifact(path)
    return summary


def sim_mavlink(
    config: RootConfig,
    ctx: Any,
    with_node: bool = False,
    connect: str | None = None,
    autopilot: str | None = None,
    latency_s: float | None = None,
    loss: float | None = None,
    perception: str | None = None,
) -> None:
    """Stage `sim-mavlink`: serve our MuJoCo vehicle over MAVLink; each option given (not None) overrides the
    field of config.deploy.sim of the same name. with_node also runs `fly` against it in this process, over
    loopback UDP (the node's deploy.connect must be the udpin side of deploy.sim.connect)."""
    options = {
        "connect": connect,
        "autopilot": autopilot,
        "latency_s": latency_s,
        "loss": loss,
        "perception": perception,
    }
    for key, value in options.items():
        if value is not None:
            setattr(config.deploy.sim, key, value)
    commander = None
    if with_node:
        from wavelander.deploy.commander import build_commander

        commander = build_commander(config, ctx.console.print)  # a bad policy fails before any socket, thread or GL
    endpoint = build_endpoint(config)
    ctx.console.print(
        f"MAVLink-in-the-loop against wavelander's own {config.vehicle.name} model (not ArduPilot/PX4 SITL), "
        f"posing as {config.deploy.sim.autopilot} on {config.deploy.sim.connect}"
    )
    if with_node:
        from wavelander.deploy.node import build_node, write_flight

        holder: dict[str, EndpointReport] = {}
        stop = threading.Event()
        thread = threading.Thread(target=lambda: holder.update(report=endpoint.serve(stop)), daemon=True)
        thread.start()
        # The serving thread is stopped and joined on every path: a thread still stepping MuJoCo or rendering
        # while the interpreter exits crashes it (EGL's atexit handler terminates the display under it).
        try:
            node = build_node(config, ctx.console.print, commander)
            try:
                write_flight(node.fly(), ctx)
            finally:
                node.link.close()
                thread.join(timeout=2.0 if endpoint.plant.touchdown else 0.0)  # it lingers 1 s after the disarm
        finally:
            stop.set()
            thread.join()  # the serving loop sees `stop` within one pass and frees its GL context itself
        report = holder["report"]
    else:
        report = endpoint.serve()
    summary = write_report(report, ctx)
    td = summary["touchdown"]
    if td is None:
        ctx.console.print("no touchdown")
    else:
        ctx.console.print(
            f"touchdown {td['time_to_touchdown']:.2f} s into the simulated episode: theta_td {td['theta_td']:.3f} rad "
            f"({'success' if td['success'] else 'failure'}), impact {td['impact_speed']:.2f} m/s, "
            f"lateral offset {td['lateral_offset'] * 100:.1f} cm"
        )
