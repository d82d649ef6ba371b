"""The policy observation (paper, Eq. observation), one builder for both sides.

Training builds it from the 1-D environment's state and evaluation and deployment from MuJoCo's or the tag's;
all call this function with the same units and the same rate estimate, so the policy sees the same quantities in
each. Two kinds: "paper", o = [h, hdot, tilt, tilt_rate] as the paper defines it, and "attitude", the same four
followed by the pad's roll and pitch and their rates (issue 32's option: the scalar tilt hides each axis's phase,
which a policy timing its touchdown could predict from). The paper's four come first in both, so the rule-based
strategies read the same columns whichever kind is built.
"""

from __future__ import annotations

from typing import Any

from wavelander.landing.attitude import roll_pitch_from_quat, tilt_rate
from wavelander.motion.multisine import _backend

OBSERVATIONS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "paper": (("h", "hdot", "tilt", "tilt_rate"), ("m", "m/s", "rad", "rad/s")),
    "attitude": (
        ("h", "hdot", "tilt", "tilt_rate", "roll", "pitch", "roll_rate", "pitch_rate"),
        ("m", "m/s", "rad", "rad/s", "rad", "rad", "rad/s", "rad/s"),
    ),
}
"""Entry names and units of each observation kind, in order."""
OBSERVATION_NAMES = OBSERVATIONS["paper"][0]
"""Order of the paper's observation entries."""
OBSERVATION_UNITS = OBSERVATIONS["paper"][1]
"""Units of the paper's observation entries."""
OBSERVATION_SIZE = len(OBSERVATION_NAMES)
"""Entries of the paper's observation."""


def observation_size(kind: str) -> int:
    """Number of entries of an observation kind."""
    return len(OBSERVATIONS[kind][0])


def observation_kind(names: list[str] | tuple[str, ...]) -> str | None:
    """The kind whose entries are these names in this order, or None."""
    return next((kind for kind, (known, _) in OBSERVATIONS.items() if list(known) == list(names)), None)


def pad_angles(pad_quat: Any) -> Any:
    """Tilt, roll and pitch [B, 3] of pad orientations [B, 4]: what one control period later's rates start from."""
    xp = _backend(pad_quat)
    roll, pitch = roll_pitch_from_quat(pad_quat)
    return xp.stack([(roll * roll + pitch * pitch) ** 0.5, roll, pitch], -1)


def build_observation(
    h: Any, hdot: Any, pad_quat: Any, previous: Any, dt: float, kind: str = "paper"
) -> tuple[Any, Any]:
    """Observation [B, observation_size(kind)] and the pad's angles [B, 3] (to pass as previous one control period
    later).

    h: gear-to-pad height [B] (h = -e_z^T P_gear->pad, 0 at nominal contact); hdot: its rate [B];
    pad_quat: pad orientation [B, 4] (w, x, y, z); previous: pad_angles one control period earlier [B, 3]
    (the current ones at an episode's first step, giving zero rates); dt: the control period.
    """
    xp = _backend(h)
    angles = pad_angles(pad_quat)
    rates = tilt_rate(angles, previous, dt)
    entries = [h, hdot, angles[..., 0], rates[..., 0]]
    if kind == "attitude":
        entries += [angles[..., 1], angles[..., 2], rates[..., 1], rates[..., 2]]
    return xp.stack(entries, -1), angles
