"""Schema of the sensing and actuation disturbances of the generalisation suite (issue 7): never used in training.

One dataclass, meant as eval.disturbance; all defaults leave the evaluation untouched. What each field does to an
episode is in wavelander.evaluation.disturbances.
"""

from __future__ import annotations

from dataclasses import dataclass

from wavelander.config.fields import bounded


@dataclass
class DisturbanceConfig:
    """Observation latency, extra noise and drop-outs; a horizontal wind gust; a vehicle mass off its nominal; a
    deck that moves sideways."""

    name: str = "none"
    """Preset label, used in tables and run names."""
    obs_latency_s: float = bounded(0.0, ge=0.0, le=0.5)
    """The strategy sees each observation this late (rounded to whole control periods: 20-100 ms is 1-5 ticks at
    50 Hz); before the first delayed one arrives it sees the first observation."""
    obs_noise_height: float = bounded(0.0, ge=0.0)
    """Extra Gaussian noise std on h (m) and hdot (m/s), on top of eval.obs_noise's training noise."""
    obs_noise_attitude: float = bounded(0.0, ge=0.0)
    """Extra Gaussian noise std on tilt (rad) and tilt rate (rad/s)."""
    dropout_prob: float = bounded(0.0, ge=0.0, lt=1.0)
    """Probability that a control tick's observation is lost; the strategy then sees the last one delivered."""
    gust_accel: float = bounded(0.0, ge=0.0)
    """Peak horizontal acceleration of the gust on the vehicle, in m/s^2 (force = true mass x this; 0: no gust)."""
    gust_duration_s: float = bounded(1.5, gt=0.0)
    """Length of the 1-cosine gust, in seconds."""
    gust_start_min_s: float = bounded(2.0, ge=0.0)
    """Earliest gust onset after the episode start, in seconds (drawn per episode, uniform)."""
    gust_start_max_s: float = bounded(8.0, ge=0.0)
    """Latest gust onset, in seconds."""
    pad_speed_mps: float = bounded(0.0, ge=0.0, le=15.0)
    """Speed at which the deck makes way (a drifting USV, a steaming ship), in m/s; the pad translates at it along
    pad_heading_deg on top of its wave motion (wavelander.motion.drift). 0: a deck that never moves sideways (the
    paper). The vehicle starts moving with the deck, as one that has been holding station over it."""
    pad_heading_deg: float = bounded(45.0, ge=-360.0, le=360.0)
    """Direction of the deck's travel in the world frame, from +x towards +y, in degrees (45: equal x and y, as
    the WaveLander authors' pad)."""
    pad_sway_amplitude_m: float = bounded(0.0, ge=0.0, le=5.0)
    """Amplitude of a slow sinusoidal sway across the heading, in metres (0: none)."""
    pad_sway_period_s: float = bounded(10.0, gt=0.0)
    """Period of the sway, in seconds."""
    mass_scale: float = bounded(1.0, gt=0.0, le=3.0)
    """True vehicle mass and inertia x this; the controller starts from the nominal values and learns the hover
    thrust in flight (training covers 0.7-1.3; below vehicle.min_thrust_to_weight the evaluation refuses)."""

    def check(self) -> tuple[list[str], str] | None:
        """The gust onset range must not be inverted."""
        if self.gust_start_min_s > self.gust_start_max_s:
            return ["gust_start_min_s", "gust_start_max_s"], "gust_start_min_s must not exceed gust_start_max_s"
        return None
