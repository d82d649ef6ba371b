"""Schema of the wave-disturbed platform model (paper, "Wave-Disturbed Platform Model")."""

from __future__ import annotations

from dataclasses import dataclass, field

from wavelander.config.deck import ReplayConfig, SeaStateConfig
from wavelander.config.fields import bounded


@dataclass
class WaveConfig:
    """One platform-motion distribution: an evaluation preset (fixed bound) or the training distribution."""

    name: str = "30deg"
    """Preset label, used in tables and run names."""
    kind: str = "multisine"
    """Motion generator: 'multisine' (the paper's model, below), 'spectrum' (ship-like, `sea`), 'replay' (`replay`)."""
    tilt_bound_deg: float = bounded(30.0, gt=0.0, lt=90.0)
    """Per-axis bound A_max of roll and of pitch, in degrees: the deterministic multisine of each axis never
    exceeds it; OU noise may, and the resultant tilt sqrt(roll^2 + pitch^2) can exceed it (paper, Sec. IV-C)."""
    heave_bound_m: float = bounded(0.2, ge=0.0)
    """Bound A_max of the heave multisine, in metres."""
    components_min: int = bounded(6, ge=1)
    """Fewest sinusoidal components K per axis; K is drawn per episode in [components_min, components_max]."""
    components_max: int = bounded(6, ge=1)
    """Most sinusoidal components K per axis."""
    freq_min_hz: float = bounded(0.05, gt=0.0)
    """Lower edge of the frequency band, in Hz; frequencies are uniform in the band and shared across axes."""
    freq_max_hz: float = bounded(1.0, gt=0.0)
    """Upper edge of the frequency band, in Hz."""
    band_jitter: float = bounded(0.0, ge=0.0, le=1.0)
    """Per-episode randomisation of the band: each edge moves inwards by a uniform draw of up to
    band_jitter x half the band width (0 keeps the band fixed, as in the evaluation presets)."""
    ou_rho: float = bounded(0.99, ge=0.0, lt=1.0)
    """OU temporal correlation rho per wave step."""
    ou_sigma_min: float = bounded(0.02, ge=0.0)
    """Lowest OU intensity sigma (fraction of A_max per wave step); drawn per episode up to ou_sigma_max."""
    ou_sigma_max: float = bounded(0.02, ge=0.0)
    """Highest OU intensity sigma."""
    smoothing_alpha: float = bounded(0.05, gt=0.0, le=1.0)
    """Exponential smoothing coefficient alpha per wave step (1 = no smoothing)."""
    dt: float = bounded(0.01, gt=0.0)
    """Wave model step in seconds: the OU recursion and the smoothing are defined per step of this length."""
    amplitude_scale_min: float = bounded(1.0, ge=0.0, le=1.0)
    """Per-episode scale of both bounds, drawn uniformly in [amplitude_scale_min, 1]; below 1 it gives the
    randomised tilt magnitudes of training and validation."""

    sea: SeaStateConfig = field(default_factory=SeaStateConfig)
    """Settings of the ship-like spectral motion (kind=spectrum)."""
    replay: ReplayConfig = field(default_factory=ReplayConfig)
    """Settings of recorded-motion replay (kind=replay)."""

    def check(self) -> tuple[list[str], str] | None:
        """Cross-field consistency: ranges must not be inverted; the generator must exist."""
        if self.kind not in ("multisine", "spectrum", "replay"):
            return ["kind"], f"'{self.kind}' is not one of multisine, spectrum, replay"
        if self.freq_min_hz >= self.freq_max_hz:
            return ["freq_min_hz", "freq_max_hz"], (
                f"frequency min {self.freq_min_hz} Hz must be below max {self.freq_max_hz} Hz"
            )
        if self.components_min > self.components_max:
            return ["components_min", "components_max"], "components_min must not exceed components_max"
        if self.ou_sigma_min > self.ou_sigma_max:
            return ["ou_sigma_min", "ou_sigma_max"], "ou_sigma_min must not exceed ou_sigma_max"
        return None
