"""MLflow tracking through one client object, so every stage logs the same way and failures are contained.

The embedded default is a SQLite store under the output folder (no server to start). A store that cannot be
reached never aborts a stage: the first failure is remembered, later calls are skipped, and the run context
reports it once the stage's files are on disk.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from wavelander.config.tracking import TrackingConfig

PARAM_VALUE_LIMIT = 6000
"""MLflow's limit on the length of a parameter value."""
BATCH_LIMIT = 100
"""MLflow's limit on parameters per log_batch call."""


def resolve_uri(tracking: TrackingConfig, output_dir: str | Path) -> str:
    """Tracking URI: the config key, else MLFLOW_TRACKING_URI, else SQLite under the output folder."""
    if tracking.uri:
        return tracking.uri
    if os.environ.get("MLFLOW_TRACKING_URI"):
        return os.environ["MLFLOW_TRACKING_URI"]
    return f"sqlite:///{Path(output_dir).resolve() / 'mlflow.db'}"


def _fail_fast() -> None:
    """Bound MLflow's HTTP retries so an unreachable server is reported in seconds, not minutes."""
    os.environ.setdefault("MLFLOW_HTTP_REQUEST_MAX_RETRIES", "0")
    os.environ.setdefault("MLFLOW_HTTP_REQUEST_TIMEOUT", "10")


class Tracker:
    """One MLflow run: start, batched logging, artifacts, and the terminal status."""

    def __init__(self, uri: str, output_dir: str | Path) -> None:
        self.uri = uri
        self.output_dir = Path(output_dir)
        self.run_id: str | None = None
        self.error: str | None = None
        self._client: Any = None

    def start(self, experiment: str, run_name: str, tags: Mapping[str, str], parent_run_id: str | None) -> None:
        """Open the run (creating the experiment on first use); remember the error if the store is unreachable."""
        _fail_fast()
        try:
            from mlflow.tracking import MlflowClient

            self._client = MlflowClient(tracking_uri=self.uri)
            found = self._client.get_experiment_by_name(experiment)
            if found is not None:
                experiment_id = found.experiment_id
            else:
                location = None
                if self.uri.startswith("sqlite:"):
                    location = (self.output_dir.resolve() / "mlartifacts").as_uri()
                experiment_id = self._create_experiment(experiment, location)
            all_tags = dict(tags)
            if parent_run_id:
                all_tags["mlflow.parentRunId"] = parent_run_id
            run = self._client.create_run(experiment_id, run_name=run_name, tags=all_tags)
            self.run_id = run.info.run_id
        except Exception as error:
            self.error = f"{type(error).__name__}: {str(error).splitlines()[0] if str(error) else ''}"

    def _create_experiment(self, experiment: str, location: str | None) -> str:
        """Create the experiment; a concurrent creator winning the race is fine."""
        try:
            return self._client.create_experiment(experiment, artifact_location=location)
        except Exception:
            found = self._client.get_experiment_by_name(experiment)
            if found is None:
                raise
            return found.experiment_id

    def _call(self, method: str, *args: Any, **kwargs: Any) -> None:
        if self.run_id is None or self.error is not None:
            return
        try:
            getattr(self._client, method)(self.run_id, *args, **kwargs)
        except Exception as error:
            self.error = f"{type(error).__name__}: {str(error).splitlines()[0] if str(error) else ''}"

    def log_metrics(self, metrics: Mapping[str, float], step: int | None) -> None:
        """All metrics of one step in one call."""
        import time

        from mlflow.entities import Metric

        stamp = int(time.time() * 1000)
        batch = [Metric(key=k.lstrip("/"), value=float(v), timestamp=stamp, step=step or 0) for k, v in metrics.items()]
        for start in range(0, len(batch), 1000):
            self._call("log_batch", metrics=batch[start : start + 1000])

    def log_params(self, params: Mapping[str, Any]) -> None:
        """Parameters in batches of MLflow's size limit; long values are truncated."""
        from mlflow.entities import Param

        items = [Param(k, str(v)[:PARAM_VALUE_LIMIT]) for k, v in params.items()]
        for start in range(0, len(items), BATCH_LIMIT):
            self._call("log_batch", params=items[start : start + BATCH_LIMIT])

    def set_tags(self, tags: Mapping[str, str]) -> None:
        """Tags in one call."""
        from mlflow.entities import RunTag

        self._call("log_batch", tags=[RunTag(k, str(v)) for k, v in tags.items()])

    def log_artifact(self, path: Path, artifact_path: str | None) -> None:
        """A file or a whole folder."""
        if Path(path).is_dir():
            self._call("log_artifacts", str(path), artifact_path)
        else:
            self._call("log_artifact", str(path), artifact_path)

    def end(self, status: str) -> None:
        """Mark the run FINISHED, FAILED or KILLED."""
        self._call("set_terminated", status=status)
