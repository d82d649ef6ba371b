"""The exported WaveLander policy as a strategy."""

from __future__ import annotations

from typing import Any

import numpy as np

from wavelander.config import RootConfig
from wavelander.evaluation.strategies.registry import Strategy, register


@register
class PolicyStrategy(Strategy):
    """The exported WaveLander policy: one GRU hidden state per episode, zeroed when the episode engages."""

    name = "wavelander"
    needs_policy = True

    def __init__(self, config: RootConfig, n: int, shared: Any = None) -> None:
        super().__init__(config, n)
        self.policy = shared
        self.policy.reset(n)

    def engage(self, rows: np.ndarray) -> None:
        """Zero the GRU state of the rows that engage."""
        self.policy.reset_rows(rows)

    def keep(self, mask: np.ndarray) -> None:
        """Drop the rows where mask is False, with their GRU state."""
        super().keep(mask)
        self.policy.keep(mask)

    def command(self, rows: np.ndarray, obs: np.ndarray) -> np.ndarray:
        """The exported policy's command for the rows."""
        return self.policy.act(obs, rows)
