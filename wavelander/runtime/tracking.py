"""MLflow tracking through one client object, so every stage logs the same way and failures are contained.

The embedded default is a SQLite store under the output folder (no server to start); it is created and migrated
under a file lock, so that commands started together in a new folder do not race on the schema. A store that
cannot be reached never aborts a stage: every call is queued, the queue is written in order whenever the store
answers again (retried at most every RETRY_S seconds, and always when the run ends), and whatever is still queued
when the run ends is listed in the run folder (PENDING_FILE) for the run context to report.
"""

from __future__ import annotations

import json
import logging
import os
import time
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from wavelander import atomic
from wavelander.config.tracking import TrackingConfig
from wavelander.errors import TrackingError
from wavelander.runtime.redact import has_userinfo, redact, strip_userinfo

PARAM_VALUE_LIMIT = 6000
"""MLflow's limit on the length of a parameter value."""
BATCH_LIMIT = 100
"""MLflow's limit on parameters per log_batch call."""
RETRY_S = 30.0
"""Seconds between attempts to reach a store that failed (the run's end always tries once more)."""
PENDING_FILE = "tracking_pending.json"
"""File in the run folder listing what could not be logged when the run ended."""
RUN_FILE = "mlflow_run.json"
"""File in the run folder naming its MLflow run (store and run id), so that a resume of the folder goes on in it."""
REJECTED_CODES = ("INVALID_PARAMETER_VALUE", "RESOURCE_ALREADY_EXISTS", "BAD_REQUEST")
"""MLflow error codes that mean the store refused this one call (retrying it cannot help)."""


def resolve_uri(tracking: TrackingConfig, output_dir: str | Path) -> str:
    """Tracking URI: the config key, else MLFLOW_TRACKING_URI, else SQLite under the output folder."""
    if tracking.uri:
        return tracking.uri
    if os.environ.get("MLFLOW_TRACKING_URI"):
        return os.environ["MLFLOW_TRACKING_URI"]
    return f"sqlite:///{Path(output_dir).resolve() / 'mlflow.db'}"


def _fail_fast() -> None:
    """Bound MLflow's HTTP retries so an unreachable server is reported in seconds, not minutes, and keep
    MLflow's, alembic's and SQLAlchemy's own error logs off the terminal (the run context reports the cause in one
    line). MLflow sets its loggers' levels when it is first imported, so it is imported before they are set."""
    import mlflow  # noqa: F401

    os.environ.setdefault("MLFLOW_HTTP_REQUEST_MAX_RETRIES", "0")
    os.environ.setdefault("MLFLOW_HTTP_REQUEST_TIMEOUT", "10")
    for name in ("mlflow", "alembic", "sqlalchemy", "sqlalchemy.engine", "huey"):
        logging.getLogger(name).setLevel(logging.CRITICAL)


READ_ONLY_CAUSE = "SQLite: attempt to write a readonly database"
READ_ONLY = f"the store is read-only ({READ_ONLY_CAUSE})"
"""Tracker.error when the store refused to be written: retrying cannot help, the user must change the store."""


def _one_line(error: BaseException) -> str:
    text = str(error).strip()
    if "readonly database" in text or "read-only" in text:
        return READ_ONLY
    return redact(f"{type(error).__name__}: {text.splitlines()[0] if text else ''}")[:300]


def sqlite_path(uri: str) -> Path | None:
    """The database file of a SQLite tracking URI (sqlite:///path, or SQLite's URI form sqlite:///file:path?...),
    None for any other store."""
    if not uri.startswith("sqlite:///"):
        return None
    return Path(uri.removeprefix("sqlite:///").removeprefix("file:").split("?", 1)[0])


def recorded_run(run_dir: Path, uri: str) -> str | None:
    """The MLflow run id a run folder recorded for this store (None: none, or another store's)."""
    try:
        recorded = json.loads((run_dir / RUN_FILE).read_text())
    except (OSError, ValueError):
        return None
    same = strip_userinfo(str(recorded.get("uri"))) == strip_userinfo(uri)  # with or without its credentials
    return recorded.get("run_id") if same else None


def failure(tracker: Tracker, run_dir: Path) -> TrackingError:
    """The one-line error of a run whose results are on disk but whose store failed."""
    listed = f"; what was not logged is listed in {run_dir / PENDING_FILE}" if tracker.pending()["queued"] else ""
    if tracker.error == READ_ONLY:
        store = sqlite_path(tracker.uri) or redact(tracker.uri)
        return TrackingError(
            f"results are in {run_dir}, but the MLflow store {store} is not writable ({READ_ONLY_CAUSE}){listed}",
            fix=f"make {store} and its folder writable by this user, or point tracking.uri / MLFLOW_TRACKING_URI "
            "at a store you can write, then re-run",
        )
    return TrackingError(
        f"results are in {run_dir}, but the MLflow store at {redact(tracker.uri)} failed ({tracker.error}){listed}",
        fix="make the store at tracking.uri / MLFLOW_TRACKING_URI reachable and writable, then re-run",
    )


@contextmanager
def store_lock(uri: str) -> Iterator[None]:
    """Hold an exclusive file lock beside a SQLite store while it is created and migrated (no-op otherwise)."""
    database = sqlite_path(uri)
    if database is None:
        yield
        return
    import fcntl

    database.parent.mkdir(parents=True, exist_ok=True)
    with open(database.with_name(f".{database.name}.lock"), "a") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


class Tracker:
    """One MLflow run: start, batched logging, artifacts and the terminal status, surviving store outages."""

    def __init__(self, uri: str, output_dir: str | Path, run_dir: str | Path | None = None) -> None:
        self.uri = uri
        self.output_dir = Path(output_dir)
        self.run_dir = Path(run_dir) if run_dir is not None else None
        self.run_id: str | None = None
        self.error: str | None = None
        self._client: Any = None
        self._opening: tuple[str, str, dict[str, str]] | None = None
        self._queue: list[tuple[str, tuple, dict]] = []
        self._rejected: list[tuple[str, tuple, dict, str]] = []
        self._failed_at: float | None = None
        self._reopen: str | None = None
        self._kept_params: set[str] = set()

    def start(
        self,
        experiment: str,
        run_name: str,
        tags: Mapping[str, str],
        parent_run_id: str | None,
        reopen: str | None = None,
    ) -> None:
        """Open the run (creating the experiment on first use), or reopen run `reopen` where the store still has
        it (a resumed run folder goes on in its own MLflow run); an unreachable store is retried later."""
        _fail_fast()
        if has_userinfo(self.uri):  # MLflow's own "View run at" line would print the URI with its credentials
            os.environ["MLFLOW_SUPPRESS_PRINTING_URL_TO_STDOUT"] = "true"
        self._reopen = reopen
        all_tags = dict(tags)
        if parent_run_id:
            all_tags["mlflow.parentRunId"] = parent_run_id
        self._opening = (experiment, run_name, all_tags)
        self._flush(force=True)

    def _open(self) -> None:
        from mlflow.tracking import MlflowClient

        assert self._opening is not None, "_open follows start()"
        experiment, run_name, tags = self._opening
        with store_lock(self.uri):
            self._client = MlflowClient(tracking_uri=self.uri)
            found = self._client.get_experiment_by_name(experiment)
            if found is not None:
                experiment_id = found.experiment_id
            else:
                location = None
                if self.uri.startswith("sqlite:"):
                    location = (self.output_dir.resolve() / "mlartifacts").as_uri()
                experiment_id = self._create_experiment(experiment, location)
        previous = self._existing(self._reopen, experiment_id)
        if previous is not None:
            self._client.update_run(previous.info.run_id, status="RUNNING")
            self._kept_params = set(previous.data.params)
            self.run_id = previous.info.run_id
        else:
            self.run_id = self._client.create_run(experiment_id, run_name=run_name, tags=tags).info.run_id
        if self.run_dir is not None:
            atomic.write_json(self.run_dir / RUN_FILE, {"uri": redact(self.uri), "run_id": self.run_id})

    def _existing(self, run_id: str | None, experiment_id: str) -> Any:
        """The run to reopen, if the store has it in this experiment (None: open a new one)."""
        if run_id is None:
            return None
        try:
            run = self._client.get_run(run_id)
        except Exception:  # deleted or from another store: a new run
            return None
        return run if run.info.experiment_id == experiment_id else None

    def _create_experiment(self, experiment: str, location: str | None) -> str:
        """Create the experiment; a concurrent creator winning the race is fine."""
        try:
            return self._client.create_experiment(experiment, artifact_location=location)
        except Exception:
            found = self._client.get_experiment_by_name(experiment)
            if found is None:
                raise
            return found.experiment_id

    def _flush(self, force: bool = False) -> None:
        """Write the queue in order; stop at the first failure and remember it."""
        if self._opening is None:
            return
        if not force and self._failed_at is not None and time.monotonic() - self._failed_at < RETRY_S:
            return
        try:
            if self.run_id is None:
                self._open()
            while self._queue:
                method, args, kwargs = self._queue[0]
                if method == "log_batch" and self._kept_params and kwargs.get("params"):
                    # a reopened run keeps the parameters it was started with (MLflow never changes one)
                    kwargs = {**kwargs, "params": [p for p in kwargs["params"] if p.key not in self._kept_params]}
                try:
                    getattr(self._client, method)(self.run_id, *args, **kwargs)
                except Exception as error:
                    if getattr(error, "error_code", None) not in REJECTED_CODES:
                        raise
                    self._rejected.append((method, args, kwargs, _one_line(error)))
                self._queue.pop(0)
        except Exception as error:
            self.error = _one_line(error)
            self._failed_at = time.monotonic()
            return
        self._failed_at = None
        self.error = self._rejected[-1][3] if self._rejected else None

    def _call(self, method: str, *args: Any, **kwargs: Any) -> None:
        if self._opening is None:
            return
        self._queue.append((method, args, kwargs))
        self._flush()

    def log_metrics(self, metrics: Mapping[str, float], step: int | None) -> None:
        """All metrics of one step in one call."""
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
        """Mark the run FINISHED, FAILED or KILLED, after writing everything still queued; list what could not be
        written in the run folder."""
        if self._opening is None:
            return
        self._queue.append(("set_terminated", (), {"status": status}))
        self._flush(force=True)
        if (self._queue or self._rejected) and self.run_dir is not None:
            atomic.write_json(self.run_dir / PENDING_FILE, self.pending())

    def pending(self) -> dict[str, Any]:
        """What was not logged: calls still queued (the store was unreachable) and calls the store refused."""
        return {
            "uri": redact(self.uri),
            "run_id": self.run_id,
            "error": self.error,
            "queued": [_describe(m, a, k) for m, a, k in self._queue],
            "rejected": [{**_describe(m, a, k), "error": why} for m, a, k, why in self._rejected],
        }


def _describe(method: str, args: tuple, kwargs: dict) -> dict[str, Any]:
    """A queued call as plain JSON: metrics with step and timestamp, params and tags as key/value pairs."""
    entry: dict[str, Any] = {"call": method, "args": [str(a) for a in args]}
    for name in ("metrics", "params", "tags"):
        if name in kwargs:
            entry[name] = [
                {k: v for k, v in json.loads(json.dumps(dict(item), default=str)).items() if v is not None}
                for item in kwargs[name]
            ]
    if "status" in kwargs:
        entry["status"] = kwargs["status"]
    return entry
