"""Lateral deck motion: a deck that makes way at a set speed and heading, with an optional slow sway across it.

The wave model moves the pad in heave, roll and pitch only; a USV drifts, a ship steams, and the WaveLander
authors' own MuJoCo pad translates at 0.2 m/s in x and y. This adds that translation as a pure function of time,
read by the evaluation, its settle model and the deploy plant alike, so every consumer sees one deck.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wavelander.config.disturbance import DisturbanceConfig


@dataclass(frozen=True)
class DeckDrift:
    """x(t) = v t + A sin(w t) s: constant velocity v [2] along the heading plus a sway of amplitude A across it
    (unit vector s [2], angular frequency w); the pad starts at the origin."""

    velocity: np.ndarray
    """[2] m/s, world frame."""
    sway_axis: np.ndarray
    """[2] unit vector across the heading (the heading turned +90 deg)."""
    sway_amplitude: float
    """m."""
    sway_omega: float
    """rad/s."""

    @property
    def moves(self) -> bool:
        """Whether the deck translates at all."""
        return bool(self.velocity.any()) or self.sway_amplitude > 0

    def position(self, t: np.ndarray | float) -> np.ndarray:
        """Pad centre offset [..., 2] at times t (s)."""
        t = np.asarray(t, dtype=float)[..., None]
        return self.velocity * t + self.sway_amplitude * np.sin(self.sway_omega * t) * self.sway_axis

    def velocity_at(self, t: np.ndarray | float) -> np.ndarray:
        """Pad horizontal velocity [..., 2] at times t (s)."""
        t = np.asarray(t, dtype=float)[..., None]
        sway = self.sway_amplitude * self.sway_omega * np.cos(self.sway_omega * t) * self.sway_axis
        return self.velocity + sway


def deck_drift(cfg: DisturbanceConfig) -> DeckDrift:
    """The deck motion of a disturbance preset (still for every preset but the moving-deck ones)."""
    heading = np.radians(cfg.pad_heading_deg)
    along = np.array([np.cos(heading), np.sin(heading)])
    return DeckDrift(
        velocity=cfg.pad_speed_mps * along,
        sway_axis=np.array([-along[1], along[0]]),
        sway_amplitude=cfg.pad_sway_amplitude_m,
        sway_omega=2 * np.pi / cfg.pad_sway_period_s,
    )
