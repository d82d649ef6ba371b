"""The policy's command stage after the clip: an optional slew-rate limit, one function for training and flight.

A limit in m/s per control step bounds how fast v_ref may change, so that a policy cannot command clip-to-clip
switching however its raw action moves; the training env and the exported policy apply the same arithmetic, so the
controller receives in flight the command the policy was trained on.
"""

from __future__ import annotations

from typing import TypeVar

import numpy as np
import torch

Array = TypeVar("Array", torch.Tensor, np.ndarray)


def limit_command(target: Array, previous: Array, rate_max: float | None) -> Array:
    """The command that moves from `previous` toward `target` by at most rate_max (target itself when None)."""
    if rate_max is None:
        return target
    step = target - previous
    if isinstance(step, torch.Tensor):
        return previous + step.clamp(-rate_max, rate_max)
    return previous + np.clip(step, -rate_max, rate_max)
