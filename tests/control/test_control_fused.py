"""The compiled cascade step gives the same bits as the NumPy stages it fuses, row for row."""

from __future__ import annotations

import numpy as np
import pytest

from wavelander.config import compose
from wavelander.control.cascade import (
    CascadedController,
    Gains,
    attitude_torque,
    desired_acceleration,
    desired_rotation,
    lateral_velocity_reference,
    limit_tilt,
    mix,
    thrust_along_body_z,
    velocity_integral_step,
)
from wavelander.sim.rotation import quat_to_mat
from wavelander.sim.vehicle import load_vehicle


def _numpy_step(c: CascadedController, position, velocity, rotation, omega, target_xy, target_vxy, v_ref_z):
    """CascadedController.__call__ as the composition of the NumPy stages (the statement of the controller)."""
    g, dt = c.gains, c.dt
    c.hover.update((velocity[:, 2] - c.previous_velocity_z) / dt, c.previous_thrust_z, dt, c.started)
    error_xy = target_xy - position[:, :2]
    v_xy, limited = lateral_velocity_reference(
        error_xy, target_vxy - velocity[:, :2], c.lateral_integral, target_vxy, g
    )
    error_v = np.concatenate([v_xy, v_ref_z[:, None]], axis=1) - velocity
    error_rate = np.where(c.started[:, None], (error_v - c.previous_vel_error) / dt, 0.0)
    a_des = desired_acceleration(error_v, c.vel_integral, error_rate, g, c.gravity)
    a_limited = limit_tilt(a_des, g)
    z_des = a_limited / np.linalg.norm(a_limited, axis=-1, keepdims=True)
    along = (a_limited * rotation[:, :, 2]).sum(-1)
    thrust = c.mass_estimate * np.maximum(along, 0.0)
    torque = attitude_torque(rotation, omega, desired_rotation(z_des), c.vehicle.inertia, g)
    ctrl, high = mix(thrust, torque, c.vehicle)
    low = (a_des[:, 2] <= g.min_vertical_accel) | (along <= 0.0)
    step = velocity_integral_step(error_v, a_des, a_limited, high, low, g)
    c.vel_integral = np.clip(c.vel_integral + step * dt, -g.vel_integral_max, g.vel_integral_max)
    lateral = np.clip(c.lateral_integral + error_xy * dt, -g.lateral_integral_max, g.lateral_integral_max)
    c.lateral_integral = np.where(limited[:, None], c.lateral_integral, lateral)
    c.previous_vel_error = error_v
    c.previous_velocity_z = velocity[:, 2].copy()
    c.previous_thrust_z = thrust_along_body_z(ctrl, c.vehicle) * rotation[:, 2, 2]
    c.started[:] = True
    return ctrl


@pytest.mark.parametrize("name", ["cf2", "x2"])
def test_the_compiled_step_matches_the_numpy_stages_bit_for_bit(name: str) -> None:
    cfg = compose([f"vehicle={name}"]).vehicle
    vehicle = load_vehicle(cfg, 0.002)
    n, rng = 400, np.random.default_rng(7)
    fused, staged = (CascadedController(vehicle, Gains.from_config(cfg), n, 0.002) for _ in range(2))
    for _ in range(30):
        quat = rng.standard_normal((n, 4)) * [4, 1, 1, 1]
        args = (
            rng.standard_normal((n, 3)),
            rng.standard_normal((n, 3)) * rng.choice([0.01, 1.0, 30.0], (n, 1)),
            quat_to_mat(quat / np.linalg.norm(quat, axis=-1, keepdims=True)),
            rng.standard_normal((n, 3)) * rng.choice([0.1, 10.0], (n, 1)),
            rng.standard_normal((n, 2)),
            rng.standard_normal((n, 2)) * 0.1,
            rng.standard_normal(n) * rng.choice([0.3, 50.0], n),
        )
        np.testing.assert_array_equal(fused(*args), _numpy_step(staged, *args))
        for key in ("lateral_integral", "vel_integral", "previous_vel_error", "previous_thrust_z", "started"):
            np.testing.assert_array_equal(getattr(fused, key), getattr(staged, key), err_msg=key)
        for key in ("thrust", "var", "signed_ratio_lpf"):
            np.testing.assert_array_equal(getattr(fused.hover, key), getattr(staged.hover, key), err_msg=key)
