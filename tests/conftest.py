"""Shared fixtures: every test that runs a stage gets its own output folder and MLflow store."""

from __future__ import annotations

import fcntl
import importlib.util
import os
import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest

# A child Python (`python -m wavelander`, `python -c ...`) started in the checkout would import the checkout's
# wavelander/ folder before the installed package; after a non-editable install (as CI's) that folder has no cli/
# beside it. Safe-path children import the wavelander this test session imports.
os.environ["PYTHONSAFEPATH"] = "1"

if importlib.util.find_spec("wavelander.cli") is None:
    pytest.exit(
        "wavelander.cli is not importable: the checkout's wavelander/ folder shadows the installed package; "
        "fix: run `pytest` rather than `python -m pytest`, or install editable with `pip install -e '.[test]'`",
        returncode=4,
    )


@pytest.fixture(scope="session")
def empty_store(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """An MLflow SQLite store that MLflow itself created and migrated, with no runs: creating one takes MLflow about
    3 s of schema migrations, so each worker makes it once and `isolated` starts every test from a copy (a store a
    user has used before, as any second run meets). Tests of a store's creation make their own."""
    from mlflow.tracking import MlflowClient

    path = tmp_path_factory.mktemp("empty-store") / "mlflow.db"
    MlflowClient(tracking_uri=f"sqlite:///{path}").search_experiments()
    return path


@pytest.fixture
def isolated(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, empty_store: Path) -> list[str]:
    """Overrides that send run folders and the SQLite MLflow store (a copy of `empty_store`) into a temporary
    folder."""
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    shutil.copyfile(empty_store, tmp_path / "mlflow.db")
    return [f"output_dir={tmp_path}", f"tracking.uri=sqlite:///{tmp_path}/mlflow.db"]


@pytest.fixture(autouse=True)
def machine_share(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    """Real-time tests (marker `realtime`: a MAVLink endpoint and its client stepping in wall-clock time) get the
    machine to themselves under pytest-xdist: every test holds a shared lock on a file the workers share, a
    real-time one the exclusive lock, taken behind a turnstile so the other worker's next tests cannot starve it.
    Without xdist (one process) the locks are uncontended."""
    root = tmp_path_factory.getbasetemp().parent  # the workers' basetemps sit side by side in one folder
    realtime = request.node.get_closest_marker("realtime") is not None
    with open(root / "machine.lock", "a") as machine, open(root / "turnstile.lock", "a") as turnstile:
        fcntl.flock(turnstile, fcntl.LOCK_EX)
        if realtime:
            fcntl.flock(machine, fcntl.LOCK_EX)
            fcntl.flock(turnstile, fcntl.LOCK_UN)
        else:
            fcntl.flock(turnstile, fcntl.LOCK_UN)
            fcntl.flock(machine, fcntl.LOCK_SH)
        try:
            yield
        finally:
            fcntl.flock(machine, fcntl.LOCK_UN)
