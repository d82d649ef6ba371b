"""The cascade of wavelander.control.cascade as one compiled pass over the rows per physics step (numba).

cascade.py states the controller as NumPy stages; run stage by stage they make some 40 array passes a step, and
at the evaluation's batch sizes almost all of that time is interpreter overhead. `cascade_step` does each row's
arithmetic of those stages in the same order (sums over a last axis left to right, as NumPy's reduction does; no
fused multiply-add; NaN-propagating min/max/clip as NumPy's), so it gives the same bits;
tests/control/test_control_fused.py checks it against the stages.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from wavelander.control.hover_thrust import RECOVERY_RATIO
from wavelander.sim.kernels import jit


class Constants(NamedTuple):
    """The gains and limits one step needs, as plain floats and arrays (what the compiled kernel takes)."""

    dt: float
    gravity: float
    lateral_kp: float
    lateral_ki: float
    lateral_kd: float
    lateral_feedforward: float
    lateral_integral_max: float
    lateral_speed_max: float
    vel_kp: np.ndarray
    vel_ki: np.ndarray
    vel_kd: np.ndarray
    back_calculation: np.ndarray
    """[2] 2 / kp of the horizontal velocity loop (anti-windup)."""
    vel_integral_max: float
    att_kr: np.ndarray
    att_kw: np.ndarray
    tan_tilt_limit: float
    min_vertical_accel: float
    max_thrust: float
    inertia: np.ndarray
    allocation_thrust: np.ndarray
    """[nu] first row of the allocation: collective thrust per unit command."""
    allocation_inverse: np.ndarray
    ctrl_min: np.ndarray
    ctrl_max: np.ndarray
    hover_enabled: bool
    hover_gravity: float
    hover_process_var: float
    hover_accel_var: float
    hover_gate: float
    hover_initial_var: float
    hover_low: float
    hover_high: float
    hover_alpha: float
    hover_bump: float


@jit
def _max(a: float, b: float) -> float:
    """np.maximum of two floats (NaN wins)."""
    return a if a >= b or a != a else b


@jit
def _min(a: float, b: float) -> float:
    """np.minimum of two floats (NaN wins)."""
    return a if a <= b or a != a else b


@jit
def _clip(x: float, lo: float, hi: float) -> float:
    """np.clip of a float."""
    return _min(_max(x, lo), hi)


@jit
def _hover_update(
    c: Constants, accel_z: float, thrust_z: float, b: int, estimate: np.ndarray, variance: np.ndarray,
    signed_lpf: np.ndarray,
) -> None:  # fmt: skip
    """HoverThrustEstimator.update of row b (its thrust, var and signed_ratio_lpf in place)."""
    g, dt = c.hover_gravity, c.dt
    thrust, lpf = estimate[b], signed_lpf[b]
    var = variance[b] + c.hover_process_var * dt * dt
    h = -g * thrust_z / (thrust * thrust)
    innov_var = _max(h * var * h + c.hover_accel_var, c.hover_accel_var)
    innov = accel_z - (g * thrust_z / thrust - g)
    gain = var * h / innov_var
    ratio = innov * innov / (c.hover_gate * c.hover_gate * innov_var)
    passing = ratio < 1.0
    if passing:
        estimate[b] = _clip(thrust + gain * innov, c.hover_low, c.hover_high)
        variance[b] = _clip((1.0 - gain * h) * var, 1e-10 * c.hover_initial_var, c.hover_initial_var)
    else:
        variance[b] = var + (c.hover_bump if abs(lpf) > RECOVERY_RATIO else 0.0)
    sign = 1.0 if innov > 0 else -1.0 if innov < 0 else 0.0 if innov == 0 else innov
    signed_lpf[b] = (1.0 - c.hover_alpha) * lpf + c.hover_alpha * _clip(sign * ratio, -1.0, 1.0)


@jit
def _largest_step(base: np.ndarray, direction: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> float:
    """cascade._largest_step of one row."""
    step = np.inf
    for j in range(base.shape[0]):
        up = (hi[j] - base[j]) / direction[j] if direction[j] > 0 else np.inf
        down = (lo[j] - base[j]) / direction[j] if direction[j] < 0 else np.inf
        step = _min(up, down) if j == 0 else _min(step, _min(up, down))
    return _clip(step, 0.0, 1.0)


@jit
def _mix(c: Constants, thrust: float, torque: np.ndarray, ctrl: np.ndarray, scratch: np.ndarray) -> bool:
    """cascade.mix of one row into ctrl [nu] (scratch [2, nu] holds the working commands); True where the thrust
    was cut."""
    inv = c.allocation_inverse
    nu = inv.shape[0]
    base, direction = scratch[0], scratch[1]
    collective = _clip(thrust, 0.0, c.max_thrust)
    for j in range(nu):
        base[j] = collective * inv[j, 0]
        direction[j] = torque[0] * inv[j, 1] + torque[1] * inv[j, 2]
    up, down = np.inf, -np.inf
    for j in range(nu):
        if inv[j, 0] > 0:
            up = _min(up, (c.ctrl_max[j] - base[j] - direction[j]) / inv[j, 0])
            down = _max(down, (c.ctrl_min[j] - base[j] - direction[j]) / inv[j, 0])
    give = _max(_min(0.0, up), _min(0.0, down))
    for j in range(nu):
        base[j] = base[j] + give * inv[j, 0]
    s = _largest_step(base, direction, c.ctrl_min, c.ctrl_max)
    for j in range(nu):
        base[j] = base[j] + s * direction[j]
        direction[j] = torque[2] * inv[j, 3]
    s = _largest_step(base, direction, c.ctrl_min, c.ctrl_max)
    for j in range(nu):
        ctrl[j] = _clip(base[j] + s * direction[j], c.ctrl_min[j], c.ctrl_max[j])
    return thrust >= c.max_thrust or give < 0


@jit
def _cross(a: np.ndarray, b: np.ndarray, out: np.ndarray) -> None:
    """out = a x b for [3] vectors."""
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]


@jit
def _normalise(v: np.ndarray) -> None:
    """v /= |v| in place."""
    norm = np.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    for i in range(3):
        v[i] = v[i] / norm


@jit
def _torque(
    c: Constants, rotation: np.ndarray, omega: np.ndarray, z_des: np.ndarray, tau: np.ndarray, scratch: np.ndarray
) -> None:
    """cascade.attitude_torque with cascade.desired_rotation(z_des) of one row into tau [3] (scratch [13, 3])."""
    x_c, x, y, e_r, alpha, jw, gyro = scratch[0], scratch[1], scratch[2], scratch[3], scratch[4], scratch[5], scratch[6]
    des, m = scratch[7:10], scratch[10:13]
    x_c[0], x_c[1], x_c[2] = 1.0, 0.0, 0.0
    _cross(z_des, x_c, y)
    _normalise(y)
    _cross(y, z_des, x)
    for i in range(3):
        des[i, 0] = x[i]
        des[i, 1] = y[i]
        des[i, 2] = z_des[i]
    for i in range(3):
        for k in range(3):
            m[i, k] = des[0, i] * rotation[0, k] + des[1, i] * rotation[1, k] + des[2, i] * rotation[2, k]
    e_r[0], e_r[1], e_r[2] = 0.5 * (m[2, 1] - m[1, 2]), 0.5 * (m[0, 2] - m[2, 0]), 0.5 * (m[1, 0] - m[0, 1])
    j = c.inertia
    for i in range(3):
        alpha[i] = -c.att_kr[i] * e_r[i] - c.att_kw[i] * omega[i]
    for i in range(3):
        jw[i] = j[i, 0] * omega[0] + j[i, 1] * omega[1] + j[i, 2] * omega[2]
    _cross(omega, jw, gyro)
    for i in range(3):
        tau[i] = j[i, 0] * alpha[0] + j[i, 1] * alpha[1] + j[i, 2] * alpha[2] + gyro[i]


@jit
def cascade_step(
    c: Constants, position: np.ndarray, velocity: np.ndarray, rotation: np.ndarray, omega: np.ndarray,
    target_xy: np.ndarray, target_vxy: np.ndarray, v_ref_z: np.ndarray, lateral_integral: np.ndarray,
    vel_integral: np.ndarray, previous_vel_error: np.ndarray, previous_velocity_z: np.ndarray,
    previous_thrust_z: np.ndarray, started: np.ndarray, estimate: np.ndarray, variance: np.ndarray,
    signed_lpf: np.ndarray, ctrl: np.ndarray,
) -> None:  # fmt: skip
    """CascadedController.__call__ over the rows: actuator commands into ctrl [B, nu]; the integrators, the
    step memory and the hover-thrust estimate (estimate, variance, signed_lpf [B]) updated in place."""
    dt = c.dt
    v_ref, error_v, a_des = np.empty(3), np.empty(3), np.empty(3)
    a_lim, z_des, tau = np.empty(3), np.empty(3), np.empty(3)
    torque_scratch, mix_scratch = np.empty((13, 3)), np.empty((2, ctrl.shape[1]))
    for b in range(position.shape[0]):
        if c.hover_enabled and started[b]:
            accel_z = (velocity[b, 2] - previous_velocity_z[b]) / dt
            _hover_update(c, accel_z, previous_thrust_z[b], b, estimate, variance, signed_lpf)
        ex, ey = target_xy[b, 0] - position[b, 0], target_xy[b, 1] - position[b, 1]
        rx, ry = target_vxy[b, 0] - velocity[b, 0], target_vxy[b, 1] - velocity[b, 1]
        vx = c.lateral_kp * ex + c.lateral_ki * lateral_integral[b, 0] + c.lateral_kd * rx
        vy = c.lateral_kp * ey + c.lateral_ki * lateral_integral[b, 1] + c.lateral_kd * ry
        scale = _min(1.0, c.lateral_speed_max / _max(np.sqrt(vx * vx + vy * vy), 1e-12))
        v_ref[0] = vx * scale + c.lateral_feedforward * target_vxy[b, 0]
        v_ref[1] = vy * scale + c.lateral_feedforward * target_vxy[b, 1]
        v_ref[2] = v_ref_z[b]
        for i in range(3):
            error_v[i] = v_ref[i] - velocity[b, i]
            rate = (error_v[i] - previous_vel_error[b, i]) / dt if started[b] else 0.0
            a_des[i] = c.vel_kp[i] * error_v[i] + vel_integral[b, i] + c.vel_kd[i] * rate
        a_des[2] += c.gravity
        az = _max(a_des[2], c.min_vertical_accel)
        horizontal = np.sqrt(a_des[0] * a_des[0] + a_des[1] * a_des[1])
        tilt_scale = _min(1.0, az * c.tan_tilt_limit / _max(horizontal, 1e-12))
        a_lim[0], a_lim[1], a_lim[2] = a_des[0] * tilt_scale, a_des[1] * tilt_scale, az
        norm = np.sqrt(a_lim[0] * a_lim[0] + a_lim[1] * a_lim[1] + a_lim[2] * a_lim[2])
        for i in range(3):
            z_des[i] = a_lim[i] / norm
        along = a_lim[0] * rotation[b, 0, 2] + a_lim[1] * rotation[b, 1, 2] + a_lim[2] * rotation[b, 2, 2]
        thrust = estimate[b] / c.gravity * _max(along, 0.0)
        _torque(c, rotation[b], omega[b], z_des, tau, torque_scratch)
        high = _mix(c, thrust, tau, ctrl[b], mix_scratch)
        low = a_des[2] <= c.min_vertical_accel or along <= 0.0
        for i in range(3):
            e = error_v[i]
            if i < 2:
                e = e - c.back_calculation[i] * (a_des[i] - a_lim[i])
            elif (high and e > 0) or (low and e < 0):
                e = 0.0
            step = c.vel_ki[i] * e
            vel_integral[b, i] = _clip(vel_integral[b, i] + step * dt, -c.vel_integral_max, c.vel_integral_max)
            previous_vel_error[b, i] = error_v[i]
        if not scale < 1.0:
            lim = c.lateral_integral_max
            lateral_integral[b, 0] = _clip(lateral_integral[b, 0] + ex * dt, -lim, lim)
            lateral_integral[b, 1] = _clip(lateral_integral[b, 1] + ey * dt, -lim, lim)
        thrust_z = 0.0
        for j in range(ctrl.shape[1]):
            thrust_z += ctrl[b, j] * c.allocation_thrust[j]
        previous_velocity_z[b] = velocity[b, 2]
        previous_thrust_z[b] = thrust_z * rotation[b, 2, 2]
        started[b] = True
