"""A deploy commander over a level pad with a policy that always descends: the node tests and the non-finite tests
fly it."""

from __future__ import annotations

import numpy as np

from wavelander.config.deploy import DeployConfig
from wavelander.config.vehicle import VehicleConfig
from wavelander.deploy.commander import Commander
from wavelander.deploy.telemetry import Telemetry

DT = 0.02
GEAR = np.array([0.0, 0.0, -0.05])


class DescendPolicy:
    """Always asks to descend at 0.4 m/s: any descent that reaches a setpoint came from here."""

    observation = "paper"

    def __init__(self) -> None:
        self.resets = 0

    def reset(self, n: int) -> None:
        self.resets += 1

    def act(self, obs: np.ndarray) -> np.ndarray:
        assert obs.shape == (1, 4)
        return np.array([-0.4])


def make_commander(**changes) -> tuple[Commander, DescendPolicy]:
    cfg = DeployConfig(**changes)
    policy = DescendPolicy()
    return Commander(cfg, policy, VehicleConfig(), GEAR, DT, 0.05, 0.1, 0.0), policy


def telemetry_over_pad(now: float, height: float = 1.0, stamp: float = 0.0) -> Telemetry:
    """Fresh telemetry of a level vehicle right above a level pad, gear `height` above it."""
    tel = Telemetry(last_message=now, heartbeat_time=now, position_time=now, attitude_time=now, tag_time=now)
    tel.tag_stamp = stamp
    tel.tag_position = np.array([0.0, 0.0, -(height + 0.05)])
    return tel


def fly_fresh(commander: Commander, ticks: int, start: float = 0.0, height: float = 1.0):
    decisions = []
    for k in range(ticks):
        now = start + k * DT
        decisions.append(commander.tick(telemetry_over_pad(now, height, stamp=now), now))
    return decisions
