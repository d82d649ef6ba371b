"""`sim-mavlink` refuses a COMMAND_LONG or COMMAND_INT with an infinite parameter with MAV_RESULT_DENIED, counts it,
and goes on serving: one such message used to end the endpoint (OverflowError rounding the parameter)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

pytest.importorskip("pymavlink")

from helpers.endpoint import serving_endpoint

SET_MESSAGE_INTERVAL, DO_SET_MODE, DENIED, ACCEPTED = 511, 176, 2, 0


def _ack(client, command: int) -> int:
    ack = client.recv_match(type="COMMAND_ACK", blocking=True, timeout=3.0)
    assert ack is not None and ack.command == command
    return ack.result


def test_an_infinite_command_parameter_is_refused_counted_and_the_endpoint_lives(tmp_path: Path) -> None:
    client, thread, holder = serving_endpoint(tmp_path)
    client.mav.command_long_send(1, 1, SET_MESSAGE_INTERVAL, 0, 33, math.inf, 0, 0, 0, 0, 0)
    assert _ack(client, SET_MESSAGE_INTERVAL) == DENIED
    client.mav.command_int_send(1, 1, 0, SET_MESSAGE_INTERVAL, 0, 0, -math.inf, 1e6, 0, 0, 0, 0, 0)
    assert _ack(client, SET_MESSAGE_INTERVAL) == DENIED
    client.mav.command_long_send(1, 1, DO_SET_MODE, 0, 1, 4, 0, 0, 0, 0, 0)  # GUIDED: still served
    assert _ack(client, DO_SET_MODE) == ACCEPTED
    thread.join(timeout=6.0)
    client.close()
    report = holder["report"]
    assert report.commands_nonfinite == 2
    assert "COMMAND_LONG parameter not finite" in report.problems
    assert "COMMAND_INT parameter not finite" in report.problems
    assert report.commands == [(SET_MESSAGE_INTERVAL, DENIED), (SET_MESSAGE_INTERVAL, DENIED), (DO_SET_MODE, ACCEPTED)]
