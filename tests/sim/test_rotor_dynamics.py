"""Rotor lag and thrust margin of the vehicle presets: what a user sets in vehicle.rotor_tau_s and
vehicle.rotor_thrust_max_n is what the simulated vehicle does, and each realistic preset is the vehicle its file
describes."""

from __future__ import annotations

import re
from pathlib import Path

import mujoco
import numpy as np
import pytest
import wavelander.conf
from helpers.menagerie import MENAGERIE, needs_menagerie

from wavelander.config import compose
from wavelander.control.response import time_constant
from wavelander.errors import ConfigError
from wavelander.sim.scene import BatchScene
from wavelander.sim.vehicle import load_vehicle, thrust_to_weight, vehicle_spec

DT = 0.002


@pytest.mark.parametrize("name", ["cf2_realistic", "x2_realistic"])
def test_a_rotor_command_step_shows_the_configured_time_constant(name: str) -> None:
    """Step every rotor command from hover to its limit: MuJoCo's actuator output and the batched scene's
    delivered thrust both rise with the preset's time constant (within 10 %)."""
    cfg = compose([f"vehicle={name}"]).vehicle
    assert cfg.rotor_tau_s > 0
    vehicle = load_vehicle(cfg, DT)
    model = vehicle_spec(cfg, DT).compile()
    data = mujoco.MjData(model)
    hover = vehicle.mass * 9.81 / 4
    data.act[:] = hover
    scene = BatchScene(vehicle, 1, 0.5, 0.05, DT)
    scene.set_state(np.r_[0, 0, 5, 1, 0, 0, 0][None], np.zeros((1, 6)), np.full((1, 4), hover))
    top = vehicle.ctrl_max
    steps = round(6 * cfg.rotor_tau_s / DT)
    mujoco_force, scene_force = np.empty(steps), np.empty(steps)
    for k in range(steps):
        data.ctrl[:] = top
        mujoco.mj_step(model, data)
        mujoco_force[k] = data.act[0]
        scene.apply(np.array([top]), np.eye(3)[None])
        scene_force[k] = scene.rotor[0, 0]
    times = (np.arange(steps) + 1) * DT
    for force in (mujoco_force, scene_force):
        rise = (force - hover) / (top[0] - hover)
        assert time_constant(times, rise, 1.0) == pytest.approx(cfg.rotor_tau_s, rel=0.10)
    np.testing.assert_allclose(scene_force, mujoco_force, rtol=1e-12)


@pytest.mark.parametrize("name", ["cf2_realistic", "x2_realistic"])
def test_thrust_to_weight_is_the_figure_the_preset_file_states(name: str) -> None:
    text = (Path(wavelander.conf.__file__).parent / "vehicle" / f"{name}.yaml").read_text()
    stated = re.search(r"thrust-to-weight (\d+\.\d+) at the MJCF", text)
    assert stated, f"{name}.yaml states its thrust-to-weight"
    assert thrust_to_weight(load_vehicle(compose([f"vehicle={name}"]).vehicle, DT)) == pytest.approx(
        float(stated.group(1)), abs=0.01
    )


def test_the_thrust_limit_sets_thrust_to_weight_and_the_paper_vehicles_keep_theirs() -> None:
    ideal = load_vehicle(compose(["vehicle=cf2"]).vehicle, DT)
    halved = load_vehicle(compose(["vehicle=cf2", "vehicle.rotor_thrust_max_n=0.0744"]).vehicle, DT)
    assert thrust_to_weight(ideal) == pytest.approx(2.247, abs=1e-3)
    assert thrust_to_weight(halved) == pytest.approx(thrust_to_weight(ideal) / 2, rel=1e-9)
    assert ideal.rotor_tau == 0.0 and not vehicle_spec(compose(["vehicle=x2"]).vehicle, DT).compile().na


@needs_menagerie
def test_a_thrust_limit_on_a_menagerie_model_is_refused_in_one_line() -> None:
    cfg = compose(["vehicle=cf2", "vehicle.source=menagerie", "vehicle.rotor_thrust_max_n=0.1"]).vehicle
    cfg.menagerie_path = str(MENAGERIE)
    with pytest.raises(ConfigError, match="rotor_thrust_max_n applies to the builtin"):
        vehicle_spec(cfg, DT)
