"""The node's decision core flown in-process on simulated time, without MAVLink: deterministic, and able to take
the tag estimate from rendered onboard images (perception='apriltag') instead of the simulator's state.

This is what `wavelander render` records; the MAVLink path itself is exercised by sim-mavlink in real time.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from wavelander.deploy.commander import Commander, guard_setpoint
from wavelander.deploy.frames import ned_to_enu
from wavelander.deploy.plant import Plant
from wavelander.deploy.telemetry import Telemetry


def true_tag(plant: Plant) -> tuple[np.ndarray, np.ndarray]:
    """(R_body_pad, P_body->tag) from the simulator's state: what a perfect tag estimator would report."""
    position, _, rotation, _ = plant.vehicle()
    pad_position, pad_rotation = plant.pad()
    return rotation.T @ pad_rotation, rotation.T @ (pad_position - position)


@dataclass
class LoopResult:
    """Touchdown metrics and what the decision core did, per episode."""

    touchdown: dict | None
    policy_ticks: int = 0
    failsafe_ticks: int = 0
    tag_misses: int = 0
    """Tag measurements in which the detector did not find the tag (perception='apriltag')."""
    tag_errors: list[float] = field(default_factory=list)
    """|h estimated - h true| at every control tick with a filtered estimate, in metres."""


def fly_in_process(
    plant: Plant,
    commander: Commander,
    tag_period_s: float,
    max_duration_s: float,
    measure: Callable[[Plant], tuple[np.ndarray, np.ndarray] | None] = true_tag,
    on_step: Callable[[Plant, int], None] | None = None,
) -> LoopResult:
    """Run the commander at its control period against the plant until touchdown or the time limit.

    measure(plant) gives the tag in the body frame or None (not seen), every tag period; on_step(plant, step)
    is called before every physics step (for video frames).
    """
    per_control = max(1, round(commander.dt / plant.dt))
    per_tag = max(1, round(tag_period_s / plant.dt))
    gear = commander.gear_offset
    tel = Telemetry(autopilot=0, armed=True)
    result = LoopResult(touchdown=None)
    v_enu = np.zeros(3)
    step = 0
    while plant.touchdown is None and plant.time < max_duration_s:
        t = plant.time
        position, velocity, rotation, _ = plant.vehicle()
        tel.last_message = tel.heartbeat_time = tel.position_time = tel.attitude_time = t
        tel.position, tel.velocity, tel.rotation = position, velocity, rotation
        if step % per_tag == 0:
            seen = measure(plant)
            if seen is None:
                result.tag_misses += 1
            else:
                tel.tag_time = tel.tag_stamp = t
                tel.tag_rotation, tel.tag_position = seen
        if step % per_control == 0:
            decision = commander.tick(tel, t)
            v_enu = ned_to_enu(guard_setpoint(decision.v_ned, decision.mode != "failsafe"))
            result.policy_ticks += decision.mode == "policy"
            result.failsafe_ticks += decision.mode == "failsafe"
            state = commander.filter.state
            if state is not None:
                pad_position, _ = plant.pad()
                result.tag_errors.append(abs(state.h - ((position + rotation @ gear)[2] - pad_position[2])))
        if on_step is not None:
            on_step(plant, step)
        plant.step(v_enu)
        step += 1
    result.touchdown = plant.touchdown
    return result
