"""Schema of a vehicle: which MJCF to fly and the gains of its cascaded controller.

The physical parameters (mass, inertia, rotor layout, thrust limits, landing gear) live in the vehicle's MJCF
(wavelander/sim/assets/<name>.xml, each number with its source) and are read from the compiled model, so there is
one source of truth; this schema holds the controller gains and the adaptations a Menagerie model needs.
"""

from __future__ import annotations

from dataclasses import dataclass

from wavelander.config.fields import bounded


@dataclass
class VehicleConfig:
    """A quadrotor for the MuJoCo evaluation and the gains of its controller (paper, "Platform-Relative ...")."""

    name: str = "cf2"
    """Preset label (tables, run names); also the model flown unless `model` names another."""
    model: str | None = None
    """Builtin MJCF (wavelander/sim/assets/<model>.xml) or Menagerie model flown (cf2 or x2); None: `name`. A
    variant preset such as cf2_realistic flies model cf2 with its own rotor settings."""
    rotor_tau_s: float = bounded(0.0, ge=0.0, le=1.0)
    """First-order lag of each rotor's thrust behind its command, in seconds (MuJoCo actuator dynamics
    dyntype=filterexact, integrated exactly); 0: ideal motors, thrust follows the command at once (the paper's
    MuJoCo vehicles)."""
    rotor_thrust_max_n: float | None = bounded(None, gt=0.0)
    """Largest thrust of each rotor, in newtons (the rotor actuators' control range), which sets the
    thrust-to-weight ratio; None: the MJCF's own limit (CF2 0.1488 N, X2 13 N)."""
    source: str = "builtin"
    """'builtin' (the project's MJCF, written from published parameters) or 'menagerie' (Menagerie's model)."""
    menagerie_path: str | None = None
    """Menagerie model folder (e.g. .../bitcraze_crazyflie_2) when source=menagerie; None: the mujoco-menagerie
    package's copy."""
    menagerie_moment_limit_nm: list[float] = bounded([0.0083, 0.0083, 0.0075], gt=0.0)
    """Body-moment range |tau_x|, |tau_y|, |tau_z| given to a Menagerie model actuated by body moments (CF2),
    whose own range (1e-5 N m) cannot fly it; defaults: the builtin CF2's rotor capability."""
    menagerie_gear: list[float] = bounded([0.028, 0.028, 0.015, 0.003], gt=0.0)
    """Landing-gear feet added to a Menagerie model (it has none): half span x, half span y, depth of the lowest
    point below the body origin, foot radius, in metres."""
    lateral_kp: float = bounded(1.5, ge=0.0)
    """SE(2) position PID proportional gain on the pad position error (1/s)."""
    lateral_ki: float = bounded(0.1, ge=0.0)
    """SE(2) position PID integral gain (1/s^2)."""
    lateral_kd: float = bounded(0.0, ge=0.0)
    """SE(2) position PID derivative gain on the error rate (dimensionless)."""
    lateral_feedforward: float = bounded(1.0, ge=0.0)
    """Fraction of the pad's horizontal velocity added to v_ref_xy (0: the paper's pure PID). The paper's pads do
    not move laterally, so it only matters for drifting pads, which a PID alone tracks with a lag."""
    lateral_integral_max: float = bounded(0.5, ge=0.0)
    """Anti-windup bound of each lateral position-error integral, in m s."""
    lateral_speed_max: float = bounded(0.5, gt=0.0)
    """Limit of the SE(2) PID's velocity reference (the approach relative to the pad), in m/s; the feed-forward of
    the pad's velocity comes on top, so a moving deck needs no higher limit."""
    vel_kp: list[float] = bounded([4.0, 4.0, 6.5], ge=0.0)
    """Velocity PID proportional gains x, y, z (1/s); kp_z sets the vertical time constant, about 1/kp_z."""
    vel_ki: list[float] = bounded([1.0, 1.0, 0.5], ge=0.0)
    """Velocity PID integral gains x, y, z (1/s^2)."""
    vel_kd: list[float] = bounded([0.0, 0.0, 0.0], ge=0.0)
    """Velocity PID derivative gains x, y, z (dimensionless), on the backward-differenced error."""
    vel_integral_max: float = bounded(2.0, ge=0.0)
    """Anti-windup bound of each velocity-error integral term ki * int(e_v), in m/s^2."""
    att_kr: list[float] = bounded([400.0, 400.0, 100.0], ge=0.0)
    """SE(3) attitude gain on the rotation error per body axis, as angular acceleration per unit error (1/s^2);
    multiplied by the inertia to give torque."""
    att_kw: list[float] = bounded([32.0, 32.0, 16.0], ge=0.0)
    """SE(3) attitude gain on the angular-velocity error per body axis (1/s), multiplied by the inertia."""
    tilt_limit_deg: float = bounded(30.0, gt=0.0, lt=90.0)
    """Largest tilt of the desired thrust direction z_des from vertical."""
    min_vertical_accel: float = bounded(2.0, gt=0.0)
    """Floor of the desired vertical acceleration (m/s^2, thrust above free fall) so z_des never points down."""
    hover_thrust_estimation: bool = True
    """Estimate the hover thrust in flight (a one-state Kalman filter in the manner of PX4's
    mc_hover_thrust_estimator) and scale the collective thrust by it; False: the nominal mass's hover thrust."""
    hover_thrust_err_init: float = bounded(0.5, gt=0.0)
    """1-sigma initial uncertainty of the hover thrust, as a fraction of the nominal one (PX4 HTE_HT_ERR_INIT is
    0.1 of full thrust, about 0.2 of a hover thrust of 0.5; wider here to cover payloads of -50 % to +60 %)."""
    hover_thrust_noise: float = bounded(0.0072, gt=0.0)
    """Process noise of the hover thrust, as a fraction of the nominal one per second (PX4 HTE_HT_NOISE, 0.0036
    of full thrust per second, at a hover thrust of 0.5)."""
    hover_accel_noise: float = bounded(1.0, gt=0.0)
    """1-sigma noise of the measured vertical acceleration, in m/s^2 (PX4 learns it online within 1-20 m/s^2;
    fixed at its floor here, where the velocity comes from the simulator without vibration)."""
    hover_accel_gate: float = bounded(3.0, gt=0.0)
    """Innovation gate of the acceleration fusion, in standard deviations (PX4 HTE_ACC_GATE)."""
    hover_thrust_range: list[float] = bounded([0.3, 3.0], gt=0.0)
    """Smallest and largest hover thrust the estimate may take, as multiples of the nominal mass's (PX4
    HTE_THR_RANGE); the largest is also capped at what the actuators can give."""
    min_thrust_to_weight: float = bounded(1.1, gt=0.0)
    """An evaluation refuses a vehicle whose actuators give less than this multiple of its true weight (it could
    not hover and manoeuvre, only sink or sit)."""

    @property
    def model_name(self) -> str:
        """The MJCF or Menagerie model this preset flies."""
        return self.model or self.name

    def check(self) -> tuple[list[str], str] | None:
        """The hover-thrust range is a [low, high] pair."""
        low_high = self.hover_thrust_range
        if len(low_high) != 2 or low_high[0] >= low_high[1]:
            return ["hover_thrust_range"], "hover_thrust_range must be [low, high] with low < high"
        return None
