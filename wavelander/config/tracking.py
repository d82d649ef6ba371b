"""Schema of experiment tracking (MLflow)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class TrackingConfig:
    """Where runs are logged; the embedded default needs no server."""

    uri: str | None = None
    """MLflow tracking URI; None uses MLFLOW_TRACKING_URI if set, else sqlite:///<output_dir>/mlflow.db."""
    experiment: str = "wavelander"
    """MLflow experiment; every stage logs to it and tags its runs with the stage name."""
    enabled: bool = True
    """Log to MLflow at all (results are written to the run folder either way)."""
