"""The policy observation o = [h, hdot, tilt, tilt_rate] (paper, Eq. observation), one builder for both sides.

Training builds it from the 1-D environment's state and evaluation from MuJoCo's; both call this function with
the same units and the same tilt-rate estimate, so the policy sees the same quantities in either.
"""

from __future__ import annotations

from typing import Any

from wavelander.landing.attitude import tilt_from_quat, tilt_rate
from wavelander.motion.multisine import _backend

OBSERVATION_NAMES = ("h", "hdot", "tilt", "tilt_rate")
"""Order of the observation entries."""
OBSERVATION_UNITS = ("m", "m/s", "rad", "rad/s")
"""Units of the observation entries."""
OBSERVATION_SIZE = len(OBSERVATION_NAMES)


def build_observation(h: Any, hdot: Any, pad_quat: Any, previous_tilt: Any, dt: float) -> tuple[Any, Any]:
    """Observation [B, 4] and the pad tilt [B] (to pass as previous_tilt one control period later).

    h: gear-to-pad height [B] (h = -e_z^T P_gear->pad, 0 at nominal contact); hdot: its rate [B];
    pad_quat: pad orientation [B, 4] (w, x, y, z); previous_tilt: tilt one control period earlier [B]
    (the current tilt at an episode's first step, giving a zero rate); dt: the control period.
    """
    xp = _backend(h)
    tilt = tilt_from_quat(pad_quat)
    obs = xp.stack([h, hdot, tilt, tilt_rate(tilt, previous_tilt, dt)], -1)
    return obs, tilt
