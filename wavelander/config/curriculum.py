"""Schema of the tilt curriculum (paper, "Training Setup": small pad tilt first, then larger)."""

from __future__ import annotations

from dataclasses import dataclass

from wavelander.config.fields import bounded


@dataclass
class CurriculumConfig:
    """Scales the training wave's tilt bound from start_scale up to 1 as training proceeds."""

    name: str = "linear"
    """Preset label."""
    start_scale: float = bounded(0.25, ge=0.0, le=1.0)
    """Fraction of the training tilt bound used at the first iteration."""
    ramp_fraction: float = bounded(0.2, ge=0.0, le=1.0)
    """Fraction of max_iterations over which the scale rises linearly to 1 (0 disables the curriculum)."""
