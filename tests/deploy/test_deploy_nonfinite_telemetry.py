"""Non-finite telemetry is dropped at the door and counted: a NaN ATTITUDE, position or tag message never reaches
the tag filter or the lateral integral, and the flight report says how many were dropped."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("pymavlink")

from wavelander.deploy.mavlink import encode_landing_target, open_connection
from wavelander.deploy.node import FlightResult, write_flight
from wavelander.deploy.telemetry import Telemetry


def test_nan_state_messages_are_dropped_and_counted() -> None:
    mav = open_connection("udpout:127.0.0.1:9", 1, 1).mav  # encoding only: nothing is sent
    tel = Telemetry()
    tel.absorb(mav.attitude_encode(0, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0), 1.0)
    tel.absorb(mav.local_position_ned_encode(0, 1.0, 2.0, -3.0, 0.0, 0.0, 0.0), 1.0)
    rotation, position = tel.rotation.copy(), tel.position.copy()
    tel.absorb(mav.attitude_encode(0, math.nan, 0.0, 0.0, 0.0, 0.0, 0.0), 2.0)
    tel.absorb(mav.local_position_ned_encode(0, 1.0, math.inf, -3.0, 0.0, 0.0, 0.0), 2.0)
    tag = encode_landing_target(mav, 5_000_000, np.eye(3), np.array([0.1, math.nan, -1.0]))
    tel.absorb(tag, 2.0)
    assert tel.nonfinite == 3
    assert np.array_equal(tel.rotation, rotation) and np.array_equal(tel.position, position)
    assert tel.attitude_time == 1.0 and tel.position_time == 1.0 and tel.tag_time is None
    assert tel.last_message == 2.0  # the link itself is alive


def test_a_landing_target_with_a_zero_quaternion_is_dropped_and_counted() -> None:
    mav = open_connection("udpout:127.0.0.1:9", 1, 1).mav  # encoding only: nothing is sent
    tel = Telemetry()
    tag = encode_landing_target(mav, 5_000_000, np.eye(3), np.array([0.1, 0.0, -1.0]))
    tag.q = [0.0, 0.0, 0.0, 0.0]
    tel.absorb(tag, 2.0)
    assert tel.nonfinite == 1 and tel.tag_time is None and np.array_equal(tel.tag_rotation, np.eye(3))
    tag.q = [1.0, 0.0, 0.0, 0.0]
    tel.absorb(tag, 3.0)
    assert tel.nonfinite == 1 and tel.tag_time == 3.0 and np.isfinite(tel.tag_rotation).all()


class _Run:
    def __init__(self, tmp_path) -> None:
        self.run_dir = tmp_path

    def log_metrics(self, metrics) -> None:
        self.metrics = metrics

    def log_artifact(self, path) -> None:
        pass


def test_the_flight_report_counts_dropped_telemetry(tmp_path) -> None:
    summary = write_flight(FlightResult("timeout", [], nonfinite_telemetry=4), _Run(tmp_path))
    assert summary["nonfinite_telemetry"] == 4
