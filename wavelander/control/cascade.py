"""Cascaded quadrotor controller, vectorised over episodes: pure stages plus one state object for the integrals.

Lateral SE(2) PID on the pad position error -> horizontal velocity reference; velocity PID with gravity
compensation -> desired acceleration; thrust direction z_des = a_des / |a_des| under a tilt limit; SE(3) geometric
attitude control (Lee et al., 2010) -> body torques and collective thrust; a mixer to actuator commands that
keeps roll/pitch ahead of thrust and both ahead of yaw when the actuators saturate. Everything runs every physics
step; the vertical velocity reference comes from the strategy at the control rate.

The collective thrust is the desired acceleration times the estimated mass, Th / g, where Th is the hover thrust
learnt in flight (wavelander.control.hover_thrust), so the loop behaves the same at any payload. (PX4 hands the
velocity integral over to a new estimate, PositionControl::updateHoverThrust; here the estimate runs from the
first step of flight, before the integral holds anything, so the thrust takes it as it is.) The integrators
do not wind up under saturation, as in PX4's PositionControl::_velocityControl: the vertical velocity integral
stops while the thrust is at a limit and the error pushes further into it (conditional integration); the
horizontal one is fed back the part of the acceleration the tilt limit cut (back-calculation, gain 2 / kp,
Rundqwist 1990); the lateral position integral stops while the lateral speed limit is active.

The stages below state the controller; CascadedController runs them fused into one compiled pass over the rows
(wavelander.control.fused), which tests/control/test_control_fused.py checks against them bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wavelander.config.vehicle import VehicleConfig
from wavelander.control.fused import Constants, cascade_step
from wavelander.control.hover_thrust import (
    RECOVERY_BUMP,
    RECOVERY_TIME_CONSTANT_S,
    HoverThrustEstimator,
    HoverThrustSettings,
)
from wavelander.sim.kernels import floats
from wavelander.sim.rotation import cross, mat_vec
from wavelander.sim.vehicle import Vehicle, max_collective_thrust


@dataclass(frozen=True)
class Gains:
    """Controller gains of one vehicle as arrays, from its VehicleConfig."""

    lateral: np.ndarray
    """[3] kp, ki, kd of the SE(2) position PID."""
    lateral_feedforward: float
    lateral_integral_max: float
    lateral_speed_max: float
    vel_kp: np.ndarray
    vel_ki: np.ndarray
    vel_kd: np.ndarray
    vel_integral_max: float
    att_kr: np.ndarray
    att_kw: np.ndarray
    tan_tilt_limit: float
    min_vertical_accel: float
    hover: HoverThrustSettings

    @classmethod
    def from_config(cls, cfg: VehicleConfig) -> Gains:
        return cls(
            lateral=np.array([cfg.lateral_kp, cfg.lateral_ki, cfg.lateral_kd]),
            lateral_feedforward=cfg.lateral_feedforward,
            lateral_integral_max=cfg.lateral_integral_max,
            lateral_speed_max=cfg.lateral_speed_max,
            vel_kp=np.array(cfg.vel_kp, dtype=float),
            vel_ki=np.array(cfg.vel_ki, dtype=float),
            vel_kd=np.array(cfg.vel_kd, dtype=float),
            vel_integral_max=cfg.vel_integral_max,
            att_kr=np.array(cfg.att_kr, dtype=float),
            att_kw=np.array(cfg.att_kw, dtype=float),
            tan_tilt_limit=float(np.tan(np.radians(cfg.tilt_limit_deg))),
            min_vertical_accel=cfg.min_vertical_accel,
            hover=HoverThrustSettings.from_config(cfg),
        )


def lateral_velocity_reference(
    error: np.ndarray, error_rate: np.ndarray, integral: np.ndarray, target_velocity: np.ndarray, gains: Gains
) -> tuple[np.ndarray, np.ndarray]:
    """SE(2) PID v_ref_xy = Kp e + Ki int(e) + Kd de/dt, its norm limited to lateral_speed_max (the approach
    relative to the pad), plus the pad's own velocity scaled by lateral_feedforward [B, 2]; and where the limit is
    active [B]. The limit leaves the feed-forward whole, so a vehicle keeps up with a deck faster than it."""
    kp, ki, kd = gains.lateral
    v = kp * error + ki * integral + kd * error_rate
    norm = np.sqrt(v[:, 0] ** 2 + v[:, 1] ** 2)
    scale = np.minimum(1.0, gains.lateral_speed_max / np.maximum(norm, 1e-12))
    return v * scale[:, None] + gains.lateral_feedforward * target_velocity, scale < 1.0


def desired_acceleration(
    error: np.ndarray, integral: np.ndarray, error_rate: np.ndarray, gains: Gains, gravity: float
) -> np.ndarray:
    """Velocity PID with gravity compensation: a_des = Kp e_v + Ki int(e_v) + Kd de_v/dt + [0, 0, g0], [B, 3]."""
    a = gains.vel_kp * error + integral + gains.vel_kd * error_rate
    a[:, 2] += gravity
    return a


def limit_tilt(a: np.ndarray, gains: Gains) -> np.ndarray:
    """Desired acceleration with a vertical floor and its horizontal part cut to the tilt limit."""
    az = np.maximum(a[:, 2], gains.min_vertical_accel)
    horizontal = np.sqrt(a[:, 0] ** 2 + a[:, 1] ** 2)
    scale = np.minimum(1.0, az * gains.tan_tilt_limit / np.maximum(horizontal, 1e-12))
    return np.stack([a[:, 0] * scale, a[:, 1] * scale, az], -1)


def desired_rotation(z_des: np.ndarray) -> np.ndarray:
    """R_des [B, 3, 3] with third column z_des and zero heading (the body x axis in the world x-z plane)."""
    x_c = np.zeros_like(z_des)
    x_c[:, 0] = 1.0
    y = cross(z_des, x_c)
    y /= np.linalg.norm(y, axis=-1, keepdims=True)
    x = cross(y, z_des)
    return np.stack([x, y, z_des], -1)


def attitude_torque(
    rotation: np.ndarray, omega: np.ndarray, rotation_des: np.ndarray, inertia: np.ndarray, gains: Gains
) -> np.ndarray:
    """SE(3) geometric attitude law: tau = J (-kR e_R - kW e_W) + w x J w in the body frame, [B, 3].

    e_R = vee(R_des^T R - R^T R_des) / 2 and e_W = w (hover: zero desired rate).
    """
    m = np.einsum("bji,bjk->bik", rotation_des, rotation)
    skew = m - np.swapaxes(m, 1, 2)
    e_r = 0.5 * np.stack([skew[:, 2, 1], skew[:, 0, 2], skew[:, 1, 0]], -1)
    alpha = -gains.att_kr * e_r - gains.att_kw * omega
    j = inertia[None]
    return mat_vec(j, alpha) + cross(omega, mat_vec(j, omega))


def velocity_integral_step(
    error: np.ndarray,
    a_des: np.ndarray,
    a_limited: np.ndarray,
    thrust_high: np.ndarray,
    thrust_low: np.ndarray,
    gains: Gains,
) -> np.ndarray:
    """ki * e_v, the rate of the velocity integral [B, 3], with PX4's anti-windup: the vertical part is zero
    while the thrust sits at its upper (thrust_high [B]) or lower (thrust_low [B]) limit and the error asks for
    more of it; the horizontal error is reduced by 2 / kp times the acceleration the tilt limit cut off."""
    e = error.copy()
    e[:, :2] -= (2.0 / np.maximum(gains.vel_kp[:2], 1e-12)) * (a_des[:, :2] - a_limited[:, :2])
    e[:, 2] = np.where((thrust_high & (e[:, 2] > 0)) | (thrust_low & (e[:, 2] < 0)), 0.0, e[:, 2])
    return gains.vel_ki * e


def thrust_along_body_z(ctrl: np.ndarray, vehicle: Vehicle) -> np.ndarray:
    """Collective thrust [B] (N) that actuator commands [B, nu] give, summed actuator by actuator (as the scene
    does) so that each row depends on its own commands only."""
    out = np.zeros(ctrl.shape[0])
    for j in range(ctrl.shape[1]):
        out += ctrl[:, j] * vehicle.allocation[0, j]
    return out


def _largest_step(base: np.ndarray, direction: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Largest s in [0, 1] with lo <= base + s * direction <= hi for every actuator, per row [B]."""
    with np.errstate(divide="ignore", invalid="ignore"):
        up = np.where(direction > 0, (hi - base) / direction, np.inf)
        down = np.where(direction < 0, (lo - base) / direction, np.inf)
    return np.clip(np.minimum(up, down).min(axis=1), 0.0, 1.0)


def _thrust_give_way(base: np.ndarray, roll_pitch: np.ndarray, per_thrust: np.ndarray, vehicle: Vehicle) -> np.ndarray:
    """The collective-thrust change k <= 0 [B] (commands base + k * per_thrust) that lets the roll/pitch commands
    fit under the actuators' upper limits: as far as that takes and no lower than their lower limits allow (PX4's
    sequential desaturation with air mode off: thrust is only ever reduced for attitude, never raised)."""
    lo, hi = vehicle.ctrl_min, vehicle.ctrl_max
    rotor = per_thrust > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        up = np.where(rotor, (hi - base - roll_pitch) / per_thrust, np.inf).min(axis=1)
        down = np.where(rotor, (lo - base - roll_pitch) / per_thrust, -np.inf).max(axis=1)
    return np.maximum(np.minimum(0.0, up), np.minimum(0.0, down))


def mix(thrust: np.ndarray, torque: np.ndarray, vehicle: Vehicle) -> tuple[np.ndarray, np.ndarray]:
    """Actuator commands [B, nu] for collective thrust [B] and body torque [B, 3], roll/pitch first, and [B]
    whether the thrust was cut (at its limit, or given way to roll/pitch: the vertical loop's anti-windup).

    The thrust is cut to what the actuators can give with no torque; then it gives way (downwards only) as far as
    the roll/pitch torque needs to fit; what still does not fit of the roll/pitch torque is scaled down; then the
    yaw torque is scaled to fit beside both. Attitude is kept before the vertical loop, yaw given up first.
    """
    inv = vehicle.allocation_inverse
    lo, hi = vehicle.ctrl_min, vehicle.ctrl_max
    per_thrust = inv[:, 0]
    top = max_collective_thrust(vehicle)
    base = np.clip(thrust, 0.0, top)[:, None] * per_thrust
    roll_pitch = torque[:, 0, None] * inv[:, 1] + torque[:, 1, None] * inv[:, 2]
    give = _thrust_give_way(base, roll_pitch, per_thrust, vehicle)
    base = base + give[:, None] * per_thrust
    base = base + _largest_step(base, roll_pitch, lo, hi)[:, None] * roll_pitch
    yaw = torque[:, 2, None] * inv[:, 3]
    base = base + _largest_step(base, yaw, lo, hi)[:, None] * yaw
    return np.clip(base, lo, hi), (thrust >= top) | (give < 0)


def constants(vehicle: Vehicle, gains: Gains, dt: float, gravity: float, hover: HoverThrustEstimator) -> Constants:
    """The compiled step's Constants: these gains, limits and estimator parameters as floats and arrays."""
    return Constants(
        dt=dt,
        gravity=gravity,
        lateral_kp=float(gains.lateral[0]),
        lateral_ki=float(gains.lateral[1]),
        lateral_kd=float(gains.lateral[2]),
        lateral_feedforward=float(gains.lateral_feedforward),
        lateral_integral_max=float(gains.lateral_integral_max),
        lateral_speed_max=float(gains.lateral_speed_max),
        vel_kp=gains.vel_kp,
        vel_ki=gains.vel_ki,
        vel_kd=gains.vel_kd,
        back_calculation=2.0 / np.maximum(gains.vel_kp[:2], 1e-12),
        vel_integral_max=float(gains.vel_integral_max),
        att_kr=gains.att_kr,
        att_kw=gains.att_kw,
        tan_tilt_limit=gains.tan_tilt_limit,
        min_vertical_accel=float(gains.min_vertical_accel),
        max_thrust=max_collective_thrust(vehicle),
        inertia=floats(vehicle.inertia),
        allocation_thrust=floats(vehicle.allocation[0]),
        allocation_inverse=floats(vehicle.allocation_inverse),
        ctrl_min=floats(vehicle.ctrl_min),
        ctrl_max=floats(vehicle.ctrl_max),
        hover_enabled=bool(hover.enabled),
        hover_gravity=float(hover.gravity),
        hover_process_var=float(hover.process_var),
        hover_accel_var=float(hover.accel_var),
        hover_gate=float(hover.gate),
        hover_initial_var=float(hover.initial_var),
        hover_low=float(hover.low),
        hover_high=float(hover.high),
        hover_alpha=dt / (RECOVERY_TIME_CONSTANT_S + dt),
        hover_bump=RECOVERY_BUMP * hover.process_var * dt,
    )


class CascadedController:
    """Integrator and estimator state of B episodes and the full cascade (compiled, wavelander.control.fused) from
    vehicle and pad state to actuator commands. `vehicle` is the nominal vehicle; the true one may be lighter or
    heavier (the hover-thrust estimate learns by how much)."""

    def __init__(self, vehicle: Vehicle, gains: Gains, n: int, dt: float, gravity: float = 9.81) -> None:
        self.vehicle = vehicle
        self.gains = gains
        self.dt = dt
        self.gravity = gravity
        self.max_thrust = max_collective_thrust(vehicle)
        self.hover = HoverThrustEstimator(gains.hover, n, vehicle.mass * gravity, self.max_thrust, gravity)
        self.lateral_integral = np.zeros((n, 2))
        self.vel_integral = np.zeros((n, 3))
        self.previous_vel_error = np.zeros((n, 3))
        self.previous_velocity_z = np.zeros(n)
        self.previous_thrust_z = np.zeros(n)
        self.started = np.zeros(n, dtype=bool)
        self.constants = constants(vehicle, gains, dt, gravity, self.hover)

    def keep(self, mask: np.ndarray) -> None:
        """Drop the episodes where mask is False (batch compaction)."""
        self.hover.keep(mask)
        for name in (
            "lateral_integral", "vel_integral", "previous_vel_error", "previous_velocity_z", "previous_thrust_z",
            "started",
        ):  # fmt: skip
            setattr(self, name, getattr(self, name)[mask])

    @property
    def mass_estimate(self) -> np.ndarray:
        """The mass [B] (kg) the collective thrust is scaled by: estimated hover thrust / g."""
        return self.hover.thrust / self.gravity

    def __call__(
        self,
        position: np.ndarray,
        velocity: np.ndarray,
        rotation: np.ndarray,
        omega: np.ndarray,
        target_xy: np.ndarray,
        target_vxy: np.ndarray,
        v_ref_z: np.ndarray,
    ) -> np.ndarray:
        """Actuator commands [B, nu] for one physics step.

        position, velocity: world [B, 3] of the body origin; rotation: body-to-world [B, 3, 3]; omega: body-frame
        angular velocity [B, 3]; target_xy, target_vxy: pad centre and its velocity [B, 2]; v_ref_z: [B]. The
        vertical acceleration since the previous call, against the vertical thrust given then, updates the
        hover-thrust estimate first.
        """
        ctrl = np.empty((position.shape[0], self.vehicle.ctrl_min.shape[0]))
        h = self.hover
        cascade_step(
            self.constants, floats(position), floats(velocity), floats(rotation), floats(omega), floats(target_xy),
            floats(target_vxy), floats(v_ref_z),
            self.lateral_integral, self.vel_integral, self.previous_vel_error, self.previous_velocity_z,
            self.previous_thrust_z, self.started, h.thrust, h.var, h.signed_ratio_lpf, ctrl,
        )  # fmt: skip
        return ctrl
