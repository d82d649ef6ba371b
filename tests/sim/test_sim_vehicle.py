"""The project's MJCF vehicles and the Menagerie originals, as the evaluation extracts them."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest
from helpers.menagerie import MENAGERIE, needs_menagerie

from wavelander.config import compose
from wavelander.control.response import fly
from wavelander.errors import ConfigError
from wavelander.sim.vehicle import load_vehicle


def _vehicle(*overrides: str):
    cfg = compose(list(overrides))
    return cfg, load_vehicle(cfg.vehicle, 0.002)


def test_builtin_vehicles_carry_their_published_parameters() -> None:
    _, cf2 = _vehicle("vehicle=cf2")
    assert cf2.mass == pytest.approx(0.027)
    assert np.diag(cf2.inertia) == pytest.approx([2.3951e-5, 2.3951e-5, 3.2347e-5])
    assert cf2.ctrl_max == pytest.approx([0.1488] * 4)
    assert cf2.ctrl_max.sum() / (cf2.mass * 9.81) == pytest.approx(2.25, abs=0.01), "CF2 thrust-to-weight 2.25"
    _, x2 = _vehicle("vehicle=x2")
    assert x2.mass == pytest.approx(1.325)
    assert x2.inertia[0, 2] == pytest.approx(-0.0021)
    assert x2.ctrl_max.sum() / (x2.mass * 9.81) == pytest.approx(4.0, abs=0.01)


@pytest.mark.parametrize("name, depth", [("cf2", 0.015), ("x2", 0.09)])
def test_landing_gear_is_explicit_and_h_starts_at_its_lowest_point(name: str, depth: float) -> None:
    _, vehicle = _vehicle(f"vehicle={name}")
    assert vehicle.is_gear.sum() == 4
    assert vehicle.gear_point == pytest.approx([0.0, 0.0, -depth])
    lowest = vehicle.sphere_pos[:, 2] - vehicle.sphere_radius
    assert lowest.min() == pytest.approx(-depth), "no hull point hangs below the gear"


@pytest.mark.parametrize("name", ["cf2", "x2"])
def test_allocation_has_full_rank_with_alternating_yaw(name: str) -> None:
    _, vehicle = _vehicle(f"vehicle={name}")
    assert np.linalg.matrix_rank(vehicle.allocation) == 4
    yaw = np.sign(vehicle.allocation[3])
    assert yaw.sum() == 0 and (yaw[0] == yaw[2]) and (yaw[1] == yaw[3])


def test_unknown_vehicle_is_a_config_error() -> None:
    with pytest.raises(ConfigError, match="unknown vehicle"):
        compose(["vehicle=hexacopter"])
    cfg = compose([])
    cfg.vehicle.name = "hexacopter"
    with pytest.raises(ConfigError, match="unknown vehicle 'hexacopter'"):
        load_vehicle(cfg.vehicle, 0.002)


@needs_menagerie
def test_menagerie_cf2_gets_gear_and_a_moment_range_that_can_fly() -> None:
    cfg, vehicle = _vehicle("vehicle=cf2", "vehicle.source=menagerie", f"vehicle.menagerie_path={MENAGERIE}")
    assert vehicle.mass == pytest.approx(0.027)
    moment = np.abs(vehicle.allocation[1:, 1:] @ vehicle.ctrl_max[1:])
    assert moment == pytest.approx(cfg.vehicle.menagerie_moment_limit_nm), "1e-5 N m widened to the rotors' range"
    assert vehicle.is_gear.sum() == 4


@needs_menagerie
def test_menagerie_x2_yaw_signs_are_repaired() -> None:
    _, vehicle = _vehicle("vehicle=x2", "vehicle.source=menagerie", f"vehicle.menagerie_path={MENAGERIE}")
    assert np.linalg.matrix_rank(vehicle.allocation) == 4, "upstream issue #219 leaves rank 3"
    assert vehicle.com[2] == pytest.approx(0.054, abs=1e-3)


@needs_menagerie
@pytest.mark.parametrize("name", ["cf2", "x2"])
def test_menagerie_models_hover_under_the_same_controller(name: str) -> None:
    cfg, vehicle = _vehicle(f"vehicle={name}", "vehicle.source=menagerie", f"vehicle.menagerie_path={MENAGERIE}")
    start = np.array([[0.0, 0.0, 2.0]])
    still = lambda t: (np.zeros((1, 2)), np.zeros((1, 2)))  # noqa: E731
    log = fly(vehicle, cfg.vehicle, 3.0, 0.002, lambda t: np.zeros(1), still, start)
    assert np.abs(log["position"][:, 0] - start[0]).max() < 0.01


def test_missing_menagerie_folder_is_a_config_error(tmp_path: Path) -> None:
    cfg = compose(["vehicle.source=menagerie", f"vehicle.menagerie_path={tmp_path}"])
    with pytest.raises(ConfigError, match="Menagerie model not found"):
        load_vehicle(cfg.vehicle, 0.002)


@pytest.mark.skipif(importlib.util.find_spec("mujoco_menagerie") is not None, reason="the package is installed")
def test_menagerie_without_path_or_package_is_a_config_error() -> None:
    cfg = compose(["vehicle.source=menagerie"])
    with pytest.raises(ConfigError, match="mujoco-menagerie package"):
        load_vehicle(cfg.vehicle, 0.002)
