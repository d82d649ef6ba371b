"""Schema of a vehicle: physical parameters, landing gear, and the gains of its cascaded controller."""

from __future__ import annotations

from dataclasses import dataclass

from wavelander.config.fields import bounded


@dataclass
class VehicleConfig:
    """A quadrotor for the MuJoCo evaluation; sources of each number are in the preset YAML."""

    name: str = "cf2"
    """Preset label (cf2 or x2)."""
    source: str = "builtin"
    """'builtin' (the project's MJCF, written from published parameters) or 'menagerie' (Menagerie's model)."""
    menagerie_path: str | None = None
    """Folder of the Menagerie model when source=menagerie (None: the mujoco-menagerie package)."""
    mass_kg: float = bounded(0.027, gt=0.0)
    """Total mass."""
    inertia: list[float] = bounded([2.3951e-5, 2.3951e-5, 3.2347e-5], gt=0.0)
    """Principal moments of inertia Ixx, Iyy, Izz in kg m^2."""
    arm_length_m: float = bounded(0.0397, gt=0.0)
    """Distance from the centre to each rotor axis."""
    max_rotor_thrust_n: float = bounded(0.1491, gt=0.0)
    """Per-rotor thrust limit."""
    yaw_moment_coeff_m: float = bounded(0.0251, gt=0.0)
    """Rotor drag torque per unit thrust (km / kf)."""
    gear_depth_m: float = bounded(0.015, gt=0.0)
    """Depth of the lowest landing-gear point below the body origin."""
    gear_half_span_m: float = bounded(0.03, gt=0.0)
    """Half distance between the landing-gear feet."""
    lateral_kp: float = bounded(1.0, ge=0.0)
    """SE(2) position PID proportional gain (1/s)."""
    lateral_ki: float = bounded(0.0, ge=0.0)
    """SE(2) position PID integral gain."""
    lateral_kd: float = bounded(0.0, ge=0.0)
    """SE(2) position PID derivative gain."""
    lateral_speed_max: float = bounded(1.0, gt=0.0)
    """Limit of the lateral velocity reference, in m/s."""
    vel_kp: list[float] = bounded([4.0, 4.0, 6.0], ge=0.0)
    """Velocity PID proportional gains x, y, z (1/s)."""
    vel_ki: list[float] = bounded([0.5, 0.5, 1.0], ge=0.0)
    """Velocity PID integral gains."""
    vel_kd: list[float] = bounded([0.0, 0.0, 0.0], ge=0.0)
    """Velocity PID derivative gains."""
    att_kr: list[float] = bounded([1.0, 1.0, 0.3], ge=0.0)
    """SE(3) attitude gain on the rotation error, per body axis, in units of inertia (1/s^2)."""
    att_kw: list[float] = bounded([0.1, 0.1, 0.05], ge=0.0)
    """SE(3) attitude gain on the angular-velocity error, in units of inertia (1/s)."""
    tilt_limit_deg: float = bounded(30.0, gt=0.0, lt=90.0)
    """Largest tilt of the desired thrust direction from vertical."""
