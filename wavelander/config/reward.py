"""Schema of the reward (paper, "Reward Design" and its Table I); defaults are the paper's values."""

from __future__ import annotations

from dataclasses import dataclass

from wavelander.config.fields import bounded


@dataclass
class RewardConfig:
    """Parameters of R = R_prog + R_td + R_rate + R_time."""

    name: str = "paper"
    """Preset label."""

    sigma_h: float = bounded(1.1, gt=0.0)
    """Height scale of the height gate g_h = exp(-h / sigma_h), in metres."""
    theta_safe: float = bounded(0.08, ge=0.0)
    """Soft safe tilt of the attitude gate, in radians (shaping only; not the success threshold)."""
    sigma_theta: float = bounded(0.012, gt=0.0)
    """Tilt sensitivity of the attitude gate g_theta = exp(-max(0, tilt - theta_safe) / sigma_theta), in rad."""
    sigma_td_theta: float = bounded(0.10, gt=0.0)
    """Tilt shaping scale of the touchdown term, in radians."""
    sigma_td_hdot: float = bounded(0.45, gt=0.0)
    """Vertical-speed shaping scale of the touchdown term, in m/s."""
    w_prog: float = bounded(10.0, ge=0.0)
    """Weight of the progress term -w_prog * hdot * alpha."""
    w_td: float = bounded(1000.0, ge=0.0)
    """Weight of the touchdown quality term."""
    w_a: float = bounded(0.1, ge=0.0)
    """Weight of the action-rate penalty -w_a (a_t - a_{t-1})^2."""
    w_time: float = bounded(0.01, ge=0.0)
    """Weight of the time penalty -w_time (1 - C_t)."""
