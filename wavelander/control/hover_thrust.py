"""Hover-thrust estimation in flight, vectorised over episodes: the thrust (N) that holds the true vehicle's
weight, so that the collective thrust is right whatever the payload.

It follows PX4's mc_hover_thrust_estimator (PX4-Autopilot, src/modules/mc_hover_thrust_estimator/
zero_order_hover_thrust_ekf.{hpp,cpp}, M. Bresciani, 2020; parameters HTE_HT_NOISE, HTE_ACC_GATE,
HTE_HT_ERR_INIT, HTE_THR_RANGE): a one-state Kalman filter whose state, the hover thrust Th, is a random walk,
and whose measurement is the vertical acceleration with the vertical thrust actually given, T, as input:

    a_z = g T / Th - g,    H = d a_z / d Th = -g T / Th^2.

Per step: the variance grows by (q dt)^2 (PX4's predict); the innovation passes a gate of `gate` standard
deviations before it is fused; the estimate stays inside [low, high]; and, as PX4's recovery logic, a low-passed
(1 s) signed test ratio above 0.2, i.e. measurements rejected one way for a while, bumps the variance so that a
sudden change of the hover thrust is learnt again. Unlike PX4 the acceleration noise is a fixed parameter (PX4
learns it from the residuals): the simulator's velocity carries no vibration.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wavelander.config.vehicle import VehicleConfig

RECOVERY_TIME_CONSTANT_S = 1.0
"""Low-pass time constant of the signed innovation test ratio (PX4 _lpf_time_constant)."""
RECOVERY_RATIO = 0.2
"""Low-passed signed test ratio beyond which the variance is bumped (PX4 isLargeOffsetDetected)."""
RECOVERY_BUMP = 1e3
"""Variance bump, in process-noise variances per second (PX4 bumpStateVariance)."""


@dataclass(frozen=True)
class HoverThrustSettings:
    """The estimator's parameters of one vehicle; thrusts as fractions of the nominal mass's weight."""

    enabled: bool
    err_init: float
    """1-sigma initial uncertainty."""
    noise: float
    """Process noise, per second."""
    accel_noise: float
    """Measurement noise, m/s^2."""
    gate: float
    """Innovation gate, standard deviations."""
    low: float
    high: float

    @classmethod
    def from_config(cls, cfg: VehicleConfig) -> HoverThrustSettings:
        """The estimator settings of a vehicle preset (vehicle.hover_thrust_*)."""
        low, high = cfg.hover_thrust_range
        return cls(
            enabled=cfg.hover_thrust_estimation,
            err_init=cfg.hover_thrust_err_init,
            noise=cfg.hover_thrust_noise,
            accel_noise=cfg.hover_accel_noise,
            gate=cfg.hover_accel_gate,
            low=low,
            high=high,
        )


class HoverThrustEstimator:
    """Hover thrust [B] (N) and its variance [B] of B episodes, updated once per physics step.

    It starts at the nominal weight `nominal` (N) and never exceeds `max_thrust` (N), what the actuators give.
    """

    def __init__(
        self, settings: HoverThrustSettings, n: int, nominal: float, max_thrust: float, gravity: float
    ) -> None:
        self.enabled = settings.enabled
        self.gravity = gravity
        self.initial_var = (settings.err_init * nominal) ** 2
        self.process_var = (settings.noise * nominal) ** 2
        self.accel_var = settings.accel_noise**2
        self.gate = settings.gate
        self.low = settings.low * nominal
        self.high = min(settings.high * nominal, max_thrust)
        self.thrust = np.full(n, nominal)
        self.var = np.full(n, self.initial_var)
        self.signed_ratio_lpf = np.zeros(n)

    def keep(self, mask: np.ndarray) -> None:
        """Drop the episodes where mask is False (batch compaction)."""
        self.thrust, self.var, self.signed_ratio_lpf = self.thrust[mask], self.var[mask], self.signed_ratio_lpf[mask]

    def update(self, accel_z: np.ndarray, thrust_z: np.ndarray, dt: float, active: np.ndarray) -> None:
        """Predict over dt, then fuse the measured vertical acceleration accel_z [B] (m/s^2, up) that the
        vertical thrust thrust_z [B] (N, up, as given by the actuators) produced over that step; only the
        episodes where active [B] is True (those that have flown a step) change. The controller runs this update
        fused into its compiled step (wavelander.control.fused), checked against this one bit for bit."""
        g = self.gravity
        if not self.enabled or not active.any():
            return
        var = self.var + self.process_var * dt * dt
        h = -g * thrust_z / self.thrust**2
        innov_var = np.maximum(h * var * h + self.accel_var, self.accel_var)
        innov = accel_z - (g * thrust_z / self.thrust - g)
        gain = var * h / innov_var
        ratio = innov * innov / (self.gate * self.gate * innov_var)
        passing = ratio < 1.0
        fused_var = np.clip((1.0 - gain * h) * var, 1e-10 * self.initial_var, self.initial_var)
        stuck = ~passing & (np.abs(self.signed_ratio_lpf) > RECOVERY_RATIO)
        thrust = np.where(passing, np.clip(self.thrust + gain * innov, self.low, self.high), self.thrust)
        var = np.where(passing, fused_var, var + stuck * RECOVERY_BUMP * self.process_var * dt)
        alpha = dt / (RECOVERY_TIME_CONSTANT_S + dt)
        signed = np.clip(np.sign(innov) * ratio, -1.0, 1.0)
        lpf = (1.0 - alpha) * self.signed_ratio_lpf + alpha * signed
        self.thrust = np.where(active, thrust, self.thrust)
        self.var = np.where(active, var, self.var)
        self.signed_ratio_lpf = np.where(active, lpf, self.signed_ratio_lpf)
