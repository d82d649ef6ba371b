"""The training env's vertical model (wavelander.training.vertical) is the MuJoCo vehicle's closed vertical loop:
with the same velocity gain, thrust-to-weight and rotor lag, the 1-D response to a velocity step follows the
cascade flying the MJCF vehicle, through saturation; and it misses it without the thrust bound and the lag."""

from __future__ import annotations

import numpy as np
import pytest

from wavelander.config import compose
from wavelander.control.response import vertical_step
from wavelander.sim.vehicle import load_vehicle, thrust_to_weight
from wavelander.training.vertical import GRAVITY, vertical_response

CONTROL_DT = 0.02
STEPS = 75


def _responses(name: str, step: float, limited: bool = True) -> tuple[np.ndarray, np.ndarray]:
    cfg = compose([f"vehicle={name}"]).vehicle
    ratio = thrust_to_weight(load_vehicle(cfg, 0.002))
    times, mujoco_v = vertical_step(cfg, step=step)
    bounds = {"accel_min": -GRAVITY, "accel_max": GRAVITY * (ratio - 1), "rotor_tau": cfg.rotor_tau_s or None}
    one_d = vertical_response(np.full(STEPS, step), 1 / cfg.vel_kp[2], CONTROL_DT, **(bounds if limited else {}))
    at = [int(np.argmin(np.abs(times - (k + 1) * CONTROL_DT))) for k in range(STEPS)]
    return mujoco_v[at], one_d["v"]


@pytest.mark.parametrize("name", ["cf2", "cf2_realistic", "x2_realistic"])
@pytest.mark.parametrize("step", [1.0, 0.45, -0.45])
def test_the_1d_vertical_model_follows_the_mujoco_vehicle(name: str, step: float) -> None:
    mujoco_v, one_d = _responses(name, step)
    assert np.abs(mujoco_v - one_d).max() < 0.05 * abs(step)


def test_without_the_thrust_bound_and_the_rotor_lag_the_model_misses_a_saturating_climb() -> None:
    mujoco_v, one_d = _responses("cf2_realistic", 1.0, limited=False)
    assert np.abs(mujoco_v - one_d).max() > 0.10
