"""Schema of the MuJoCo evaluation protocol (paper, "MuJoCo Evaluation and Baseline Comparison")."""

from __future__ import annotations

from dataclasses import dataclass, field

from wavelander.config.fields import bounded


@dataclass
class EvalConfig:
    """Which cells to run, how many paired seeds, and the episode protocol."""

    name: str = "default"
    """Preset label."""
    seeds: int = bounded(100, ge=1)
    """Paired seeds per cell: seed i gives every strategy and vehicle the same pad motion and initial state."""
    strategies: list[str] = field(default_factory=lambda: ["wavelander", "constant"])
    """Vertical strategies to compare."""
    vehicles: list[str] | None = None
    """Vehicle presets to evaluate, each composed from conf/vehicle/; None: the composed `vehicle` only."""
    waves: list[str] | None = None
    """Wave presets to evaluate, each composed from conf/wave/; None: the composed `wave` only."""
    policy: str | None = None
    """Exported TorchScript policy; None picks the newest exported policy under outputs/."""
    success_threshold: float = bounded(0.10, gt=0.0)
    """Touchdown attitude mismatch (rad) at or below which a landing counts as a success."""
    time_limit_s: float = bounded(30.0, gt=0.0)
    """Episode time limit; no touchdown by then is a failure."""
    physics_dt: float = bounded(0.002, gt=0.0)
    """MuJoCo time step in seconds."""
    traces: int = bounded(0, ge=0)
    """Write per-step traces of the first K seeds."""
    threads: int = bounded(0, ge=0)
    """Worker threads for MuJoCo stepping (0 = all cores)."""
