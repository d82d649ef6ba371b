"""The cascaded controller flies a vehicle whose true mass is off its nominal model: it learns the hover thrust
in flight, keeps the velocity loop the policy was trained on, does not wind up when the actuators saturate, and
an evaluation refuses a vehicle that cannot hover."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers.policies import write_policy
from typer.testing import CliRunner
from wavelander.cli.main import app

from wavelander.config import compose
from wavelander.control.response import fly, time_constant, vertical_step
from wavelander.evaluation.reproduction import EXTENDED_DISTURBANCES
from wavelander.sim.vehicle import load_vehicle

DT = 0.002
VEHICLES = ["cf2", "x2"]
MASS_SCALES = [0.5, 0.7, 1.3, 1.6]


def _still(t: float) -> tuple[np.ndarray, np.ndarray]:
    return np.zeros((1, 2)), np.zeros((1, 2))


@pytest.mark.parametrize("mass_scale", MASS_SCALES)
@pytest.mark.parametrize("name", VEHICLES)
def test_vertical_time_constant_stays_in_the_training_range_off_nominal_mass(name: str, mass_scale: float) -> None:
    """The policy was trained on a first-order vertical loop with tau in [(1 - mass_range) / damping_max,
    (1 + mass_range) / damping_min]; a lighter or heavier vehicle must still give it such a loop."""
    cfg = compose([f"vehicle={name}"])
    times, vz = vertical_step(cfg.vehicle, DT, step=-0.3, mass_scale=mass_scale)
    tau = time_constant(times, vz, -0.3)
    env = cfg.env
    lowest = (1 - env.mass_range) / env.damping_max
    highest = (1 + env.mass_range) / env.damping_min
    assert lowest <= tau <= highest, f"{name} x{mass_scale}: tau = {tau:.3f} s outside [{lowest:.3f}, {highest:.3f}]"
    assert abs(vz[times >= 2.0] + 0.3).max() < 0.015, "settles within 5 % of the reference"


@pytest.mark.parametrize("mass_scale", [0.5, 1.6])
@pytest.mark.parametrize("name", VEHICLES)
def test_hover_thrust_estimate_converges_within_the_alignment_phase(name: str, mass_scale: float) -> None:
    """Released at rest, the estimate reaches the true mass within 2 % in 0.1 s and 0.5 % in 0.5 s (alignment
    takes at least align_hold_s = 0.2 s plus the lateral move), and the altitude holds within 2 cm meanwhile."""
    cfg = compose([f"vehicle={name}"])
    vehicle = load_vehicle(cfg.vehicle, DT)
    start = np.array([[0.0, 0.0, 2.0]])
    log = fly(vehicle, cfg.vehicle, 1.0, DT, lambda t: np.zeros(1), _still, start, mass_scale)
    ratio = log["mass_estimate"][:, 0] / (vehicle.mass * mass_scale)
    assert abs(ratio[round(0.1 / DT)] - 1) < 0.02
    assert abs(ratio[round(0.5 / DT) :] - 1).max() < 0.005
    assert abs(log["position"][:, 0, 2] - 2.0).max() < 0.02


@pytest.mark.parametrize("name", VEHICLES)
def test_hover_thrust_estimate_stays_nominal_at_nominal_mass(name: str) -> None:
    cfg = compose([f"vehicle={name}"])
    vehicle = load_vehicle(cfg.vehicle, DT)
    target = lambda t: (np.array([[0.3, 0.0]]), np.zeros((1, 2)))  # noqa: E731
    log = fly(vehicle, cfg.vehicle, 3.0, DT, lambda t: np.full(1, -0.3 if t > 1 else 0.0), target, np.ones((1, 3)))
    assert np.allclose(log["mass_estimate"], vehicle.mass, rtol=1e-9)


@pytest.mark.parametrize("name", VEHICLES)
def test_vertical_integral_does_not_wind_up_at_full_thrust(name: str) -> None:
    """A climb the heavy vehicle cannot follow (20 m/s for 0.5 s) keeps the thrust at its limit: the integral
    must hold meanwhile, so that once the climb ends the vehicle comes back to rest instead of flying on."""
    cfg = compose([f"vehicle={name}"])
    vehicle = load_vehicle(cfg.vehicle, DT)
    climb = lambda t: np.full(1, 20.0 if 1.0 <= t < 1.5 else 0.0)  # noqa: E731
    log = fly(vehicle, cfg.vehicle, 5.0, DT, climb, _still, np.array([[0.0, 0.0, 2.0]]), 1.6)
    integral = log["vel_integral_z"][:, 0]
    saturated = slice(round(1.1 / DT), round(1.5 / DT))
    assert np.ptp(integral[saturated]) < 1e-9, "the vertical integral moved while the thrust was saturated"
    assert abs(log["velocity"][round(3.5 / DT) :, 0, 2]).max() < 0.1


def test_evaluation_refuses_a_vehicle_that_cannot_hover(isolated: list[str]) -> None:
    """CF2's rotors lift 2.25 x its nominal weight: at 2.2 x the mass it cannot hover."""
    arguments = ["eval", *isolated, "vehicle=cf2", "eval.strategies=[constant]", "eval.disturbance.mass_scale=2.2"]
    result = CliRunner().invoke(app, [*arguments, "--seeds", "1"])
    assert result.exit_code == 2
    line = result.output.strip().splitlines()[-1]
    assert line.startswith("error: vehicle cf2 cannot hover at eval.disturbance.mass_scale=2.2")
    assert "thrust-to-weight ratio is 1.02" in line and "fix: use eval.disturbance.mass_scale <= 2.04" in line


@pytest.mark.parametrize(("preset", "mass_scale"), [("mass_light", 0.6), ("mass_heavy", 1.45)])
def test_mass_presets_compose(preset: str, mass_scale: float) -> None:
    disturbance = compose([f"disturbance={preset}"]).eval.disturbance
    assert disturbance.name == preset and disturbance.mass_scale == mass_scale


@pytest.mark.slow
def test_reproduce_extended_runs_the_mass_presets(tmp_path: Path, isolated: list[str]) -> None:
    assert EXTENDED_DISTURBANCES == ("mass_light", "mass_heavy")
    policy = write_policy(tmp_path / "policy")
    grid = ["eval.vehicles=[cf2]", "eval.waves=[30deg]", "eval.strategies=[constant]"]
    arguments = ["reproduce", "--extended", *isolated, *grid, "--seeds", "2", "--policy", str(policy)]
    result = CliRunner().invoke(app, arguments)
    assert result.exit_code == 0, result.output
    run = next((tmp_path / "reproduce").iterdir())
    table = (run / "extended.md").read_text()
    for name in EXTENDED_DISTURBANCES:
        assert f"## disturbance={name}" in table
        assert (run / f"disturbance_{name}" / "episodes.csv").is_file()
