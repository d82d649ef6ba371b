"""Shared fixtures: every test that runs a stage gets its own output folder and MLflow store."""

from __future__ import annotations

from pathlib import Path

import pytest


@pytest.fixture
def isolated(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """Overrides that send run folders and the SQLite MLflow store into a temporary folder."""
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    return [f"output_dir={tmp_path}", f"tracking.uri=sqlite:///{tmp_path}/mlflow.db"]
