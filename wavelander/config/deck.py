"""Schema of the generalisation deck motions: ship-like spectral motion and recorded-motion replay."""

from __future__ import annotations

from dataclasses import dataclass

from wavelander.config.fields import bounded


@dataclass
class SeaStateConfig:
    """Ship-like deck motion from a wave spectrum through vessel response filters (wave.kind=spectrum)."""

    sea_state: int = bounded(4, ge=3, le=6)
    """Douglas / WMO sea state."""


@dataclass
class ReplayConfig:
    """Recorded deck motion replayed from a CSV time series (wave.kind=replay)."""

    path: str | None = None
    """CSV file with a time column (or a sample rate) and any of heave, roll, pitch."""
