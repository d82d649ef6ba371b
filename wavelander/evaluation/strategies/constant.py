"""Constant descent: the paper's baseline."""

from __future__ import annotations

import numpy as np

from wavelander.evaluation.strategies.registry import Strategy, register


@register
class ConstantDescent(Strategy):
    """The paper's baseline: descend at a fixed speed, whatever the pad does."""

    name = "constant"

    def command(self, rows: np.ndarray, obs: np.ndarray) -> np.ndarray:
        """-descent_speed for every row."""
        return np.full(len(rows), -self.config.eval.constant.descent_speed)
