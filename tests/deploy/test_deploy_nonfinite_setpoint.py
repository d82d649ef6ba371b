"""`sim-mavlink` refuses a non-finite velocity setpoint as an autopilot does, counts it, and keeps flying the last
valid one: the simulation never resets into a fake touchdown."""

from __future__ import annotations

import math
import time
from pathlib import Path

import pytest

pytest.importorskip("pymavlink")

from helpers.endpoint import serving_endpoint

from wavelander.deploy.mavlink import VELOCITY_ONLY_MASK


def test_a_nan_velocity_setpoint_is_refused_counted_and_listed(tmp_path: Path) -> None:
    client, thread, holder = serving_endpoint(tmp_path)
    client.mav.command_long_send(1, 1, 176, 0, 1, 4, 0, 0, 0, 0, 0)  # GUIDED
    assert client.recv_match(type="COMMAND_ACK", blocking=True, timeout=2.0).result == 0
    start = time.monotonic()
    sent_nan = 0
    while time.monotonic() - start < 1.0:
        vz = math.nan if sent_nan < 5 and int((time.monotonic() - start) * 20) % 2 else 0.1
        sent_nan += math.isnan(vz)
        client.mav.set_position_target_local_ned_send(0, 1, 1, 1, VELOCITY_ONLY_MASK, 0, 0, 0, 0, 0, vz, 0, 0, 0, 0, 0)
        time.sleep(0.05)
    thread.join(timeout=6.0)
    client.close()
    report = holder["report"]
    assert sent_nan == 5
    assert report.setpoints_nonfinite == 5 and report.setpoints_rejected == 5
    assert "SET_POSITION_TARGET_LOCAL_NED velocity not finite" in report.problems
    assert all(math.isfinite(v) and math.isfinite(h) for _, h, v in report.track)
    assert report.touchdown is None
