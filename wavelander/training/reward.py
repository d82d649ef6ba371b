"""The paper's reward R = R_prog + R_td + R_rate + R_time ("Reward Design", Table I), one pure function per term.

Every function maps tensors to tensors and holds no state, so that each term can be tested against the paper's
formulas by hand and logged on its own.
"""

from __future__ import annotations

import torch

from wavelander.config.reward import RewardConfig

TERMS = ("progress", "touchdown", "action_rate", "time")
"""Names of the reward terms, in the order of the paper's Eq. total reward."""


def height_gate(h: torch.Tensor, sigma_h: float) -> torch.Tensor:
    """g_h = exp(-h / sigma_h); h is clamped at 0 so that the gate stays at most 1 after contact."""
    return torch.exp(-h.clamp(min=0.0) / sigma_h)


def attitude_gate(tilt: torch.Tensor, theta_safe: float, sigma_theta: float) -> torch.Tensor:
    """g_theta = exp(-max(0, tilt - theta_safe) / sigma_theta): 1 on a calm pad, towards 0 on a tilted one."""
    return torch.exp(-(tilt - theta_safe).clamp(min=0.0) / sigma_theta)


def descent_coefficient(g_h: torch.Tensor, g_theta: torch.Tensor) -> torch.Tensor:
    """alpha = 1 - 2 g_h (1 - g_theta): +1 far away or over a calm pad, -1 close to a tilted pad."""
    return 1.0 - 2.0 * g_h * (1.0 - g_theta)


def progress(hdot: torch.Tensor, alpha: torch.Tensor, w_prog: float) -> torch.Tensor:
    """R_prog = -w_prog hdot alpha: descent (hdot < 0) rewarded where alpha > 0, retreat where alpha < 0."""
    return -w_prog * hdot * alpha


def touchdown(
    contact: torch.Tensor, tilt: torch.Tensor, hdot: torch.Tensor, w_td: float, sigma_theta: float, sigma_hdot: float
) -> torch.Tensor:
    """R_td = C w_td exp(-tilt^2 / (2 sigma_theta^2)) exp(-hdot^2 / (2 sigma_hdot^2)) at the contact step."""
    quality = torch.exp(-(tilt**2) / (2 * sigma_theta**2)) * torch.exp(-(hdot**2) / (2 * sigma_hdot**2))
    return contact.float() * w_td * quality


def action_rate(action: torch.Tensor, previous_action: torch.Tensor, w_a: float) -> torch.Tensor:
    """R_rate = -w_a (a_t - a_{t-1})^2."""
    return -w_a * (action - previous_action) ** 2


def time_penalty(contact: torch.Tensor, w_time: float) -> torch.Tensor:
    """R_time = -w_time (1 - C): paid on every step before touchdown."""
    return -w_time * (1.0 - contact.float())


def reward_terms(
    cfg: RewardConfig,
    h: torch.Tensor,
    hdot: torch.Tensor,
    tilt: torch.Tensor,
    contact: torch.Tensor,
    action: torch.Tensor,
    previous_action: torch.Tensor,
) -> dict[str, torch.Tensor]:
    """All four terms [B] of one control step, keyed by TERMS."""
    alpha = descent_coefficient(height_gate(h, cfg.sigma_h), attitude_gate(tilt, cfg.theta_safe, cfg.sigma_theta))
    return {
        "progress": progress(hdot, alpha, cfg.w_prog),
        "touchdown": touchdown(contact, tilt, hdot, cfg.w_td, cfg.sigma_td_theta, cfg.sigma_td_hdot),
        "action_rate": action_rate(action, previous_action, cfg.w_a),
        "time": time_penalty(contact, cfg.w_time),
    }
