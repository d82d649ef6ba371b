"""The 1-D vehicle's closed vertical loop: first order, optionally thrust-limited and with a rotor lag.

The controller computes the collective thrust for the nominal mass m while the true mass is m_s m:
T_cmd = m_s m g + m c (v_ref - v) (the weight is compensated, as a learnt hover thrust does; the feedback gain c
acts at nominal mass), so the acceleration it asks for is a_cmd = T_cmd / (m_s m) - g = (v_ref - v) / tau with
tau = m_s / c. The mixer clips T_cmd to [idle T_max, T_max], with T_max = r m g for the thrust-to-weight ratio r of
the nominal vehicle and idle the idle thrust as a fraction of T_max; in acceleration that is
a_cmd in [g (idle r / m_s - 1), g (r / m_s - 1)] (accel_bounds). The rotors deliver the clipped command through a
first-order lag of time constant rotor_tau: da/dt = (a_cmd - a) / rotor_tau, so the delivered acceleration a
never leaves the bounds either. Without bounds and lag (the paper's setup) the loop is integrated exactly over a
control step; with either, in substeps of dt / substeps, the controller's command held over each (as a flight
controller running at the physics rate holds it), the rotor lag integrated exactly for that held command
(exponential discretisation, MuJoCo's filterexact) and z, v exactly for the resulting a(t). The controller's gain
over a substep h is (1 - exp(-h / tau)) / h (1 / tau as h -> 0), so that an unbounded, lag-free substep is the
exact first-order step.
"""

from __future__ import annotations

import numpy as np
import torch

GRAVITY = 9.81
"""m/s^2, as in the MuJoCo scenes."""


def accel_bounds(
    thrust_to_weight: np.ndarray, idle_fraction: float, mass_scale: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The lowest and highest acceleration (m/s^2) the mixer lets the controller ask for: thrust in
    [idle_fraction T_max, T_max], T_max = thrust_to_weight x the nominal weight, the true mass mass_scale x nominal."""
    ratio = thrust_to_weight / mass_scale
    return GRAVITY * (idle_fraction * ratio - 1.0), GRAVITY * (ratio - 1.0)


def vertical_step(
    z: torch.Tensor,
    v: torch.Tensor,
    accel: torch.Tensor,
    v_ref: torch.Tensor,
    tau: torch.Tensor,
    dt: float,
    accel_min: torch.Tensor | None = None,
    accel_max: torch.Tensor | None = None,
    rotor_tau: torch.Tensor | None = None,
    substeps: int = 10,
) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """Advance altitude z, speed v and delivered acceleration accel [B] by dt under the velocity reference v_ref
    [B] held over it, for velocity-loop time constants tau [B] (s), acceleration bounds accel_min, accel_max [B]
    (m/s^2) and rotor lag time constants rotor_tau [B] (s, 0: none). With no bounds and no lag (all None) the step
    is the exact first-order one, in closed form; accel is then the loop's acceleration at the step's end."""
    if accel_min is None and accel_max is None and rotor_tau is None:
        decay = torch.exp(-dt / tau)
        z = z + v_ref * dt + (v - v_ref) * tau * (1.0 - decay)
        v = v_ref + (v - v_ref) * decay
        return z, v, (v_ref - v) / tau
    h = dt / substeps
    gain = -torch.expm1(-h / tau) / h
    lag = torch.zeros_like(v) if rotor_tau is None else rotor_tau
    alpha = -torch.expm1(-h / lag)
    settle = lag * alpha
    drift = lag * (h - settle)
    bounded = accel_min is not None or accel_max is not None
    for _ in range(substeps):
        command = (v_ref - v) * gain
        if bounded:
            command = command.clamp(accel_min, accel_max)
        gap = accel - command
        z = z + v * h + 0.5 * command * h * h + gap * drift
        v = v + command * h + gap * settle
        accel = accel - gap * alpha
    return z, v, accel


def vertical_response(
    v_ref: np.ndarray,
    tau: float,
    dt: float,
    delay_steps: int = 0,
    accel_min: float | None = None,
    accel_max: float | None = None,
    rotor_tau: float | None = None,
    substeps: int = 10,
    v0: float = 0.0,
) -> dict[str, np.ndarray]:
    """One vehicle's response to the velocity commands v_ref [T] issued one per control step dt, applied after
    delay_steps steps (hover, 0 m/s, before), from hover at speed v0: the applied reference, z, v and delivered
    acceleration at the end of each step [T], as LandingEnv steps its vehicles."""
    one = torch.ones(1, dtype=torch.float64)
    applied = np.concatenate([np.zeros(delay_steps), np.asarray(v_ref, dtype=float)])[: len(v_ref)]
    low, high, lag = (None if value is None else value * one for value in (accel_min, accel_max, rotor_tau))
    z, v, accel = 0.0 * one, v0 * one, 0.0 * one
    log: dict[str, list[float]] = {"z": [], "v": [], "accel": []}
    for command in applied:
        z, v, accel = vertical_step(z, v, accel, command * one, tau * one, dt, low, high, lag, substeps)
        for key, value in (("z", z), ("v", v), ("accel", accel)):
            log[key].append(float(value[0]))
    return {"v_ref": applied, **{key: np.array(values) for key, values in log.items()}}
