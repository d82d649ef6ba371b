"""Behaviour of the cascaded controller on the project's CF2 and X2 in MuJoCo."""

from __future__ import annotations

import numpy as np
import pytest

from wavelander.config import compose
from wavelander.control.cascade import mix
from wavelander.control.response import fly, time_constant, vertical_step
from wavelander.sim.vehicle import load_vehicle, max_collective_thrust

DT = 0.002
VEHICLES = ["cf2", "x2"]


def _setup(name: str):
    cfg = compose([f"vehicle={name}"])
    return cfg, load_vehicle(cfg.vehicle, DT)


def _still(n: int):
    return lambda t: (np.zeros((n, 2)), np.zeros((n, 2)))


@pytest.mark.parametrize("name", VEHICLES)
def test_hover_holds_position_and_altitude(name: str) -> None:
    cfg, vehicle = _setup(name)
    start = np.array([[0.0, 0.0, 2.0]])
    log = fly(vehicle, cfg.vehicle, 5.0, DT, lambda t: np.zeros(1), _still(1), start)
    drift = np.abs(log["position"][:, 0] - start[0]).max()
    assert drift < 0.005, f"{name} drifted {drift:.4f} m while hovering"
    assert np.abs(log["velocity"][-1]).max() < 1e-3


@pytest.mark.parametrize("name", VEHICLES)
def test_lateral_step_settles_with_bounded_overshoot(name: str) -> None:
    """A 0.3 m step of the pad position: overshoot below 10 % and within 2 cm after 5 s."""
    cfg, vehicle = _setup(name)
    target = lambda t: (np.array([[0.3, 0.0]]), np.zeros((1, 2)))  # noqa: E731
    log = fly(vehicle, cfg.vehicle, 6.0, DT, lambda t: np.zeros(1), target, np.array([[0.0, 0.0, 2.0]]))
    x = log["position"][:, 0, 0]
    assert x.max() < 0.3 * 1.10
    assert abs(x[round(5.0 / DT) :] - 0.3).max() < 0.02
    assert abs(log["position"][:, 0, 2] - 2.0).max() < 0.05, "altitude must hold during the lateral move"


@pytest.mark.parametrize("name", VEHICLES)
def test_vertical_velocity_step_has_bounded_overshoot(name: str) -> None:
    cfg, _ = _setup(name)
    times, vz = vertical_step(cfg.vehicle, DT, step=-0.3)
    assert vz.min() > -0.3 * 1.10, "overshoot beyond 10 %"
    assert abs(vz[times >= 2.0] + 0.3).max() < 0.015, "settles within 5 % of the reference"


@pytest.mark.parametrize("name", VEHICLES)
def test_vertical_time_constant_is_inside_the_training_range(name: str) -> None:
    """The training env's vertical loop is first order with tau = mass_scale / damping: each MuJoCo vehicle's
    measured closed-loop time constant must be one the policy saw in training."""
    cfg, _ = _setup(name)
    times, vz = vertical_step(cfg.vehicle, DT, step=-0.3)
    tau = time_constant(times, vz, -0.3)
    env = cfg.env
    lowest = (1 - env.mass_range) / env.damping_max
    highest = (1 + env.mass_range) / env.damping_min
    assert lowest <= tau <= highest, (
        f"{name}: tau = {tau:.3f} s outside the training range [{lowest:.3f}, {highest:.3f}]"
    )


@pytest.mark.parametrize("name", VEHICLES)
def test_vertical_time_constant_is_the_training_ranges_mean(name: str) -> None:
    """Both vehicles fly the vertical response the policy saw most of, not one at the range's slow tail (X2 at
    0.244 s lost 5-11 points against this, docs/experiments/README.md 08). With m_s and c uniform and independent,
    E[tau] = E[m_s] E[1/c] = ln(c_max / c_min) / (c_max - c_min)."""
    cfg, _ = _setup(name)
    times, vz = vertical_step(cfg.vehicle, DT, step=-0.3)
    tau = time_constant(times, vz, -0.3)
    env = cfg.env
    mean = np.log(env.damping_max / env.damping_min) / (env.damping_max - env.damping_min)
    assert tau == pytest.approx(mean, rel=0.05), f"{name}: tau = {tau:.3f} s, the training mean {mean:.3f} s"


@pytest.mark.parametrize("name", VEHICLES)
def test_tracks_a_laterally_drifting_pad(name: str) -> None:
    cfg, vehicle = _setup(name)
    velocity = np.array([[0.2, -0.1]])
    target = lambda t: (velocity * t, velocity)  # noqa: E731
    log = fly(vehicle, cfg.vehicle, 8.0, DT, lambda t: np.zeros(1), target, np.array([[0.0, 0.0, 2.0]]))
    late = slice(round(5.0 / DT), None)
    times = np.arange(log["position"].shape[0])[late] * DT
    error = np.linalg.norm(log["position"][late, 0, :2] - velocity * times[:, None], axis=-1)
    assert error.max() < 0.03, f"lags the drifting pad by {error.max():.3f} m"


def test_mixer_gives_up_yaw_before_thrust_and_roll_pitch() -> None:
    _, vehicle = _setup("cf2")
    hover = vehicle.mass * 9.81
    thrust = np.array([hover])
    roll = np.array([[2e-3, 0.0, 0.0]])
    ctrl, cut = mix(thrust, roll + np.array([[0.0, 0.0, 1.0]]), vehicle)
    assert not cut[0]
    wrench = vehicle.allocation @ ctrl[0]
    assert wrench[0] == pytest.approx(hover, rel=1e-9)
    assert wrench[1] == pytest.approx(2e-3, rel=1e-9)
    assert 0 < wrench[3] < 1.0, "yaw is scaled down, not dropped or kept"
    assert (ctrl >= vehicle.ctrl_min - 1e-12).all() and (ctrl <= vehicle.ctrl_max + 1e-12).all()


def test_mixer_scales_roll_pitch_before_cutting_thrust() -> None:
    _, vehicle = _setup("x2")
    hover = vehicle.mass * 9.81
    ctrl, _ = mix(np.array([hover]), np.array([[50.0, 0.0, 0.0]]), vehicle)
    wrench = vehicle.allocation @ ctrl[0]
    assert wrench[0] == pytest.approx(hover, rel=1e-9)
    assert 0 < wrench[1] < 50.0
    assert wrench[2] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("name", ["cf2", "x2"])
def test_at_full_thrust_the_vertical_loop_gives_way_to_roll_pitch(name: str) -> None:
    """Asked for all the thrust and a roll torque that fits only below it, the mixer delivers the torque whole
    and cuts the thrust as far as that needs (and says so, for the vertical integrator); it never raises the
    thrust for attitude at the bottom of the range."""
    _, vehicle = _setup(name)
    top = max_collective_thrust(vehicle)
    roll = 0.2 * top * 0.028 if name == "cf2" else 0.2 * top * 0.1
    ctrl, cut = mix(np.array([top]), np.array([[roll, 0.0, 0.0]]), vehicle)
    wrench = vehicle.allocation @ ctrl[0]
    assert wrench[1] == pytest.approx(roll, rel=1e-9)
    assert 0.5 * top < wrench[0] < top
    assert cut[0]
    assert (ctrl >= vehicle.ctrl_min - 1e-12).all() and (ctrl <= vehicle.ctrl_max + 1e-12).all()
    low, cut_low = mix(np.array([0.0]), np.array([[roll, 0.0, 0.0]]), vehicle)
    assert (vehicle.allocation @ low[0])[0] == pytest.approx(0.0, abs=1e-12)
    assert not cut_low[0]
