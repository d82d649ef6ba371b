"""Schema of the batched 1-D training environment and its domain randomisation (paper, "Training Setup")."""

from __future__ import annotations

from dataclasses import dataclass

from wavelander.config.fields import bounded


@dataclass
class EnvConfig:
    """The vertical landing environment: a prismatic UAV above a wave-driven pad."""

    episode_length_s: float = bounded(20.0, gt=0.0)
    """Time limit of an episode, reported to PPO as a time-out."""
    init_height_min: float = bounded(0.5, gt=0.0)
    """Lowest initial gear-to-pad height, in metres."""
    init_height_max: float = bounded(2.0, gt=0.0)
    """Highest initial gear-to-pad height, in metres."""
    action_clip: float = bounded(0.45, gt=0.0)
    """Vertical velocity command limit |v_ref| in m/s (paper, Eq. action clip)."""
    delay_steps_max: int = bounded(3, ge=0)
    """Action delay drawn per episode in [0, delay_steps_max] control steps."""
    mass_range: float = bounded(0.3, ge=0.0, lt=1.0)
    """Relative mass perturbation: mass scale drawn in [1 - mass_range, 1 + mass_range]."""
    damping_min: float = bounded(4.0, gt=0.0)
    """Lowest velocity-loop damping gain (1/s at nominal mass) of the low-level vertical loop."""
    damping_max: float = bounded(12.0, gt=0.0)
    """Highest velocity-loop damping gain."""
    obs_noise_height: float = bounded(0.02, ge=0.0)
    """Std of the Gaussian noise on the actor's h and hdot."""
    obs_noise_attitude: float = bounded(0.01, ge=0.0)
    """Std of the Gaussian noise on the actor's tilt and tilt rate."""
    physics_substeps: int = bounded(4, ge=1)
    """Integration substeps of the vertical dynamics per control step."""

    def check(self) -> tuple[list[str], str] | None:
        """Cross-field consistency: ranges must not be inverted."""
        if self.init_height_min > self.init_height_max:
            return ["init_height_min", "init_height_max"], "init_height_min must not exceed init_height_max"
        if self.damping_min > self.damping_max:
            return ["damping_min", "damping_max"], "damping_min must not exceed damping_max"
        return None
