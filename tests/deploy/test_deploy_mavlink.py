"""The offboard node against `sim-mavlink` over loopback UDP: a landing with touchdown metrics, and the faults.

The endpoint is MAVLink-in-the-loop against wavelander's own MuJoCo vehicle, not ArduPilot or PX4 SITL. Each
test runs both ends in real time (a few seconds) on 127.0.0.1 only, on a free port.
"""

from __future__ import annotations

import json
import socket
import threading
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pymavlink")
torch = pytest.importorskip("torch")

from helpers.policies import SlowingDescent, save_policy  # noqa: E402

from wavelander.config import compose  # noqa: E402
from wavelander.config.deploy import DeployConfig  # noqa: E402
from wavelander.deploy.node import build_node  # noqa: E402
from wavelander.deploy.sim_session import build_endpoint  # noqa: E402

pytestmark = pytest.mark.realtime  # a MAVLink endpoint in wall-clock time: the machine to itself (conftest)


@pytest.fixture(scope="module")
def policy_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("policy") / "exported"
    save_policy(folder, SlowingDescent())
    return folder


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def flight(policy_dir: Path, tmp_path: Path, node: dict | None = None, sim: dict | None = None):
    """Serve the endpoint in a thread, fly the node against it, and return (flight result, endpoint report)."""
    config = compose(["wave.tilt_bound_deg=2", "wave.heave_bound_m=0.02", f"output_dir={tmp_path}"])
    config.deploy = DeployConfig()
    port = free_port()
    config.deploy.connect = f"udpin:127.0.0.1:{port}"
    config.deploy.policy = str(policy_dir)
    config.deploy.max_duration_s = 12.0
    config.deploy.command_timeout_s = 1.0
    config.deploy.sim.connect = f"udpout:127.0.0.1:{port}"
    config.deploy.sim.init_height_m = 0.8
    config.deploy.sim.duration_s = 20.0
    for key, value in (node or {}).items():
        setattr(config.deploy, key, value)
    for key, value in (sim or {}).items():
        setattr(config.deploy.sim, key, value)
    endpoint = build_endpoint(config)
    holder = {}
    stop = threading.Event()
    thread = threading.Thread(target=lambda: holder.update(report=endpoint.serve(stop)), daemon=True)
    thread.start()
    node_ = build_node(config, log=lambda _: None)
    try:
        result = node_.fly()
    finally:
        node_.link.close()
        thread.join(timeout=2.0 if endpoint.plant.touchdown else 0.0)  # it lingers 1 s after touchdown for the disarm
        stop.set()
        thread.join(timeout=5.0)
    return result, holder["report"]


def stale_descents(result) -> int:
    return sum(1 for _, mode, v in result.setpoints if mode == "failsafe" and v[2] > 0)


@pytest.mark.parametrize("autopilot", ["ardupilot", "px4"])
def test_node_lands_through_the_socket_with_good_touchdown_metrics(policy_dir, tmp_path, autopilot):
    result, report = flight(policy_dir, tmp_path, sim={"autopilot": autopilot})
    assert result.outcome == "landed", result.events
    assert result.policy_ticks > 50
    assert report.setpoints_rejected == 0  # every setpoint had the velocity-only mask in LOCAL_NED
    assert report.descent_setpoints > 0
    td = report.touchdown
    assert td is not None and td["contact"] == "gear"
    assert td["success"] and td["theta_td"] <= 0.10
    assert td["lateral_offset"] < 0.04  # aligned from a 0.18 m start before descending
    assert 0.05 < td["impact_speed"] < 0.4  # the policy's slowing descent, v = -(0.5 h + 0.15) -> 0.15 m/s
    assert (400, 0) in report.commands  # disarmed after touchdown


def test_lost_tag_mid_descent_climbs_and_never_sends_a_descent(policy_dir, tmp_path):
    result, report = flight(policy_dir, tmp_path, node={"max_duration_s": 5.0}, sim={"tag_dropout_after_s": 3.0})
    assert result.outcome == "timeout"
    assert any("tag estimate stale" in e for e in result.events)
    assert result.failsafe_ticks > 20
    assert stale_descents(result) == 0
    assert report.touchdown is None
    after = [h for t, h, _ in report.track if t > 3.6]
    assert after[-1] > after[0]  # climbing away from the deck


def test_lost_link_is_reported_and_the_node_keeps_commanding_the_failsafe(policy_dir, tmp_path):
    result, _ = flight(policy_dir, tmp_path, node={"max_duration_s": 5.0}, sim={"link_dropout_after_s": 2.5})
    assert any("link lost" in e or "vehicle state stale" in e for e in result.events)
    assert result.failsafe_ticks > 50
    assert stale_descents(result) == 0


def test_refused_mode_is_reported_and_nothing_descends(policy_dir, tmp_path):
    result, report = flight(policy_dir, tmp_path, sim={"refuse_mode": True, "duration_s": 4.0})
    assert result.outcome == "mode_refused"
    assert "refused the GUIDED mode" in result.events[-1]
    assert report.descent_setpoints == 0
    assert report.touchdown is None


def test_refused_arming_is_reported_and_nothing_descends(policy_dir, tmp_path):
    result, report = flight(
        policy_dir, tmp_path, node={"arm": True}, sim={"start_armed": False, "refuse_arm": True, "duration_s": 4.0}
    )
    assert result.outcome == "arming_refused"
    assert "refused arming" in result.events[-1]
    assert report.descent_setpoints == 0


@pytest.mark.slow
def test_lands_through_latency_and_loss(policy_dir, tmp_path):
    result, report = flight(policy_dir, tmp_path, sim={"latency_s": 0.03, "loss": 0.05})
    assert result.outcome == "landed", result.events
    assert report.touchdown["success"]
    assert np.isfinite(report.touchdown["impact_speed"])


def test_endpoint_accepts_only_the_velocity_mask_and_holds_after_the_setpoint_timeout(tmp_path):
    """A raw MAVLink client (no node): a position setpoint is refused, a velocity stream is flown, and the
    vehicle holds once the stream stops for longer than the time-out."""
    import time

    from wavelander.deploy.mavlink import VELOCITY_ONLY_MASK, open_connection

    config = compose(["wave.tilt_bound_deg=2", "wave.heave_bound_m=0.02", f"output_dir={tmp_path}"])
    config.deploy = DeployConfig()
    port = free_port()
    config.deploy.sim.connect = f"udpout:127.0.0.1:{port}"
    config.deploy.sim.duration_s = 4.0
    endpoint = build_endpoint(config)
    holder = {}
    thread = threading.Thread(target=lambda: holder.update(report=endpoint.serve()), daemon=True)
    client = open_connection(f"udpin:127.0.0.1:{port}", 1, 191)
    thread.start()
    assert client.recv_match(type="HEARTBEAT", blocking=True, timeout=3.0) is not None
    client.mav.command_long_send(1, 1, 176, 0, 1, 4, 0, 0, 0, 0, 0)  # GUIDED
    assert client.recv_match(type="COMMAND_ACK", blocking=True, timeout=2.0).result == 0
    position_mask = 0b0000_1101_1111_1000  # position only
    client.mav.set_position_target_local_ned_send(0, 1, 1, 1, position_mask, 0, 0, 0.5, 0, 0, 0, 0, 0, 0, 0, 0)
    start = time.monotonic()
    while time.monotonic() - start < 1.0:  # 1 s of 0.3 m/s descent at 20 Hz
        client.mav.set_position_target_local_ned_send(0, 1, 1, 1, VELOCITY_ONLY_MASK, 0, 0, 0, 0, 0, 0.3, 0, 0, 0, 0, 0)
        time.sleep(0.05)
    stopped = endpoint.plant.time
    thread.join(timeout=6.0)
    client.close()
    report = holder["report"]
    assert report.setpoints_rejected == 1 and report.setpoints_accepted >= 15
    commanded = {round(t, 1): v for t, _, v in report.track}
    assert any(v == pytest.approx(-0.3) for v in commanded.values())  # NED +0.3 flown as ENU -0.3
    late = [v for t, v in commanded.items() if t > stopped + config.deploy.sim.setpoint_timeout_s + 0.1]
    assert late and all(v == 0.0 for v in late)


@pytest.mark.slow
def test_sim_mavlink_stage_with_node_writes_results_and_logs_to_mlflow(policy_dir, tmp_path, isolated):
    """The stage as the CLI runs it: a real run context, results on disk, metrics in the MLflow store."""
    from mlflow.tracking import MlflowClient

    from wavelander.deploy.sim_session import sim_mavlink
    from wavelander.runtime.run_context import run_context

    config = compose(["wave.tilt_bound_deg=2", "wave.heave_bound_m=0.02", *isolated])
    config.deploy = DeployConfig(policy=str(policy_dir))
    port = free_port()
    config.deploy.connect, config.deploy.sim.connect = f"udpin:127.0.0.1:{port}", f"udpout:127.0.0.1:{port}"
    config.deploy.sim.init_height_m = 0.8
    with run_context(config, "sim-mavlink") as ctx:
        sim_mavlink(config, ctx, with_node=True, autopilot="px4")
    flight = json.loads((ctx.run_dir / "flight.json").read_text())
    endpoint = json.loads((ctx.run_dir / "endpoint.json").read_text())
    assert flight["outcome"] == "landed" and flight["stale_descents"] == 0
    assert endpoint["touchdown"]["success"] and endpoint["setpoints_rejected"] == 0
    run = MlflowClient(tracking_uri=f"sqlite:///{tmp_path}/mlflow.db").get_run(ctx.mlflow_run_id)
    assert run.data.metrics["td_theta_td"] == pytest.approx(endpoint["touchdown"]["theta_td"])
    assert run.data.metrics["policy_ticks"] > 50
