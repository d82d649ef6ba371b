"""The one context every stage runs in: seeding, run folder, provenance, MLflow run, terminal status.

Files come first: the config, overrides, command line and provenance are written to the run folder before
anything is logged, and a stage writes its results there before logging them. A tracking failure therefore loses
nothing; it is reported (TrackingError, non-zero exit) after the stage's files are on disk. An exception or an
interrupt marks the run FAILED or KILLED, in MLflow and in the folder's status.json, and is re-raised.
"""

from __future__ import annotations

import errno
import hashlib
import random
import re
import signal
import threading
import time
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, cast

import numpy as np
from omegaconf import OmegaConf
from rich.console import Console

from wavelander import atomic
from wavelander.config.root import RootConfig
from wavelander.errors import ConfigError, WavelanderError
from wavelander.runtime import distributed, lock
from wavelander.runtime.provenance import provenance
from wavelander.runtime.redact import redact, redact_config
from wavelander.runtime.terminal import make_console
from wavelander.runtime.tracking import Tracker, failure, recorded_run, resolve_uri


def seed_everything(seed: int) -> None:
    """Seed Python, NumPy's legacy global generator and torch (explicit generators are derived from seed too)."""
    import torch

    random.seed(seed)
    np.random.seed(seed)
    torch.manual_seed(seed)


def resolve_device(device: str) -> str:
    """'auto' picks CUDA when present; asking for CUDA without it is a config error. Under torchrun, CUDA is this
    process's cuda:LOCAL_RANK (wavelander.runtime.distributed)."""
    import torch

    ranks = distributed.launched()
    if device == "auto":
        device = "cuda" if torch.cuda.is_available() else "cpu"
    if device.startswith("cuda") and not torch.cuda.is_available():
        fix = "use device=cpu or device=auto"
        if ranks.distributed:
            fix += " (torchrun's CPU processes train together over gloo)"
        raise ConfigError(f"device={device} but CUDA is not available here", fix=fix)
    return distributed.rank_device(device, ranks)


def flatten(config: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested mapping to dotted keys, the way overrides name them."""
    flat: dict[str, Any] = {}
    for key, value in config.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            flat.update(flatten(value, f"{name}."))
        else:
            flat[name] = value
    return flat


NO_SPACE = (errno.ENOSPC, errno.EDQUOT)
"""OSError numbers of a full disk or an exhausted quota."""


class DiskFull(WavelanderError):
    """The run folder's disk filled up; what was written before is kept."""

    exit_code = 1


PLACEMENT_KEYS = ("output_dir", "tracking.", "run_name")
"""Override keys that say where a run is logged, not what it is; left out of run names."""


def safe_name(text: str) -> str:
    """text as a folder name free of Hydra's special characters (so that it can be given back as an override
    value unquoted): '=' becomes '-', '/' and ',' become '_', anything else outside [A-Za-z0-9._-] is dropped."""
    return re.sub(r"[^A-Za-z0-9._-]+", "", text.replace("=", "-").replace("/", "_").replace(",", "_"))


LABEL_CHARS = 64
"""Characters of a run label at most: with its 16-character time stamp a run folder's name stays within 80."""


def run_label(stage: str, overrides: list[str] | tuple[str, ...], chars: int = LABEL_CHARS) -> str:
    """A run name that says what makes the run unique: the stage and its overrides, never cut mid-word. Within
    `chars`, each override is named whole, else by its key alone, else left out and counted (`_2_more`); the run
    folder's overrides.txt holds them all."""
    parts = [p for p in (safe_name(o) for o in overrides if not o.startswith(PLACEMENT_KEYS)) if p]
    whole = "_".join([stage, *parts])
    if len(whole) <= chars:
        return whole
    room = chars - len(f"_{len(parts)}_more")
    label, left_out = stage, 0
    for part in parts:
        fitting = [word for word in (part, part.split("-", 1)[0]) if len(label) + 1 + len(word) <= room]
        if fitting:
            label += f"_{fitting[0]}"
        else:
            left_out += 1
    return f"{label}_{left_out}_more" if left_out else label


def _new_run_dir(root: Path, label: str) -> Path:
    stamp = time.strftime("%Y%m%d-%H%M%S")
    for suffix in range(1000):
        candidate = root / f"{stamp}-{label}" if suffix == 0 else root / f"{stamp}-{label}-{suffix}"
        try:
            candidate.mkdir(parents=True, exist_ok=False)
            return candidate
        except FileExistsError:
            continue
    raise RuntimeError(f"cannot create a run folder under {root}")


@dataclass
class RunContext:
    """Handle a stage uses for its run folder and for everything it logs."""

    stage: str
    config: RootConfig
    run_dir: Path
    device: str
    console: Console
    tracker: Tracker
    overrides: list[str] = field(default_factory=list)
    ranks: distributed.Ranks = field(default_factory=distributed.Ranks)
    """This process's place under torchrun; only the lead (rank 0) writes run_dir and the MLflow run."""

    @property
    def mlflow_run_id(self) -> str | None:
        """The MLflow run id, None when the store could not be reached."""
        return self.tracker.run_id

    def log_metrics(self, metrics: Mapping[str, float], step: int | None = None) -> None:
        """Log one step's metrics in one call."""
        self.tracker.log_metrics(metrics, step)

    def log_params(self, params: Mapping[str, Any]) -> None:
        """Log parameters."""
        self.tracker.log_params(params)

    def set_tags(self, tags: Mapping[str, str]) -> None:
        """Set run tags."""
        self.tracker.set_tags(tags)

    def log_artifact(self, path: Path, artifact_path: str | None = None) -> None:
        """Log a file or folder that is already in the run folder."""
        self.tracker.log_artifact(Path(path), artifact_path)


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised as an interrupt so that the run ends KILLED with status.json and its MLflow run final."""


@contextmanager
def terminate_as_interrupt() -> Iterator[None]:
    """Turn SIGTERM into Terminated while the block runs (main thread only; the previous handler is restored)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum: int, frame: object) -> None:
        raise Terminated(f"signal {signum}")

    previous = signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def run_tags(stage: str, overrides: list[str] | tuple[str, ...], origin: Mapping[str, Any], run_dir: Path) -> dict:
    """The run's own tags and MLflow's system tags (source, commit, user, description) from its provenance."""
    command = str(origin["command"])
    return {
        "stage": stage,
        "overrides": " ".join(overrides),
        "command": command,
        "git_commit": str(origin["git_commit"]),
        "git_dirty": str(origin["git_dirty"]),
        "run_dir": str(run_dir.resolve()),
        "mlflow.source.git.commit": str(origin["git_commit"]),
        "mlflow.source.name": str(origin["source"]),
        "mlflow.source.type": "LOCAL",
        "mlflow.user": str(origin["user"]),
        "mlflow.note.content": (
            f"wavelander {stage}: `{command}`\n\noverrides: {' '.join(overrides) or '(none)'}\n\n"
            f"run folder: {run_dir.resolve()}\n\ncommit {origin['git_commit']}"
            f"{' (uncommitted changes)' if origin['git_dirty'] else ''}"
        ),
    }


def _write_status(run_dir: Path, status: str, error: str | None = None) -> None:
    """status.json; on a full disk it may not be written, which must not hide the error that ended the run."""
    payload = {"status": status, "error": error, "finished_at": time.strftime("%Y-%m-%dT%H:%M:%S")}
    try:
        atomic.write_json(run_dir / "status.json", payload)
    except OSError as failed:
        if failed.errno not in NO_SPACE:
            raise


@contextmanager
def run_context(
    config: RootConfig,
    stage: str,
    overrides: list[str] | tuple[str, ...] = (),
    *,
    argv: list[str] | None = None,
    parent_run_id: str | None = None,
    run_dir: Path | None = None,
    console: Console | None = None,
) -> Iterator[RunContext]:
    """Run a stage: seed, create the run folder, open the MLflow run, close it with the right status."""
    device = resolve_device(config.device)
    seed_everything(config.seed)
    label = safe_name(config.run_name) if config.run_name else run_label(stage, list(overrides))
    output_dir = Path(config.output_dir)
    given = run_dir
    try:
        if run_dir is None:
            run_dir = _new_run_dir(output_dir / stage, label)
        run_dir.mkdir(parents=True, exist_ok=True)
        held = lock.acquire(run_dir)
        shown = [redact(o) for o in overrides]
        recorded = "\n".join(shown) + ("\n" if shown else "")
        atomic.write_text(run_dir / "overrides.txt", recorded)
    except OSError as error:
        cause = f"{error.strerror or type(error).__name__}: {error.filename or given or output_dir}"
        if error.errno == errno.ENAMETOOLONG and config.run_name:
            raise ConfigError(
                f"run_name is too long for a folder name ({len(label)} characters once made safe)",
                fix="give a shorter run_name (at most about 200 characters)",
            ) from None
        if given is not None:  # the folder was named (--out, a sweep's cell), not made under output_dir
            raise ConfigError(
                f"cannot write the run folder {given} ({cause})",
                fix="give a folder you can write (it must not be a file)",
            ) from None
        raise ConfigError(
            f"cannot write a run folder under output_dir={output_dir} ({cause})",
            fix="set output_dir to a folder you can write (it must not be a file)",
        ) from None

    structured = OmegaConf.structured(redact_config(config))
    atomic.write_text(run_dir / "config.yaml", OmegaConf.to_yaml(structured))
    origin = {**provenance(argv), "overrides_sha256": hashlib.sha256(recorded.encode()).hexdigest()}
    atomic.write_json(run_dir / "provenance.json", origin)

    tracker = Tracker(resolve_uri(config.tracking, output_dir), output_dir, run_dir)
    if config.tracking.enabled:
        reopen = recorded_run(run_dir, tracker.uri)  # a resumed folder goes on in its own MLflow run
        tracker.start(config.tracking.experiment, label, run_tags(stage, shown, origin, run_dir), parent_run_id, reopen)
        tracker.log_params(flatten(cast(dict[str, Any], OmegaConf.to_container(structured, resolve=True))))
        versions = cast(dict[str, str], origin["versions"])
        tracker.set_tags({f"version.{k}": v for k, v in versions.items()})
        tracker.log_artifact(run_dir / "config.yaml", None)
        tracker.log_artifact(run_dir / "provenance.json", None)

    ctx = RunContext(
        stage=stage,
        config=config,
        run_dir=run_dir,
        device=device,
        console=console or make_console(stderr=True),
        tracker=tracker,
        overrides=list(overrides),
        ranks=distributed.launched(),
    )
    distributed.from_lead(run_dir)  # the other ranks' run_dir (nothing where no process group is joined)
    try:
        with terminate_as_interrupt():
            yield ctx
    except KeyboardInterrupt as error:
        _write_status(run_dir, "KILLED", "terminated" if isinstance(error, Terminated) else "interrupted")
        tracker.end("KILLED")
        error.run_dir = run_dir  # type: ignore[attr-defined]  # read by the CLI's interrupt message
        error.stage = stage  # type: ignore[attr-defined]
        error.overrides = list(overrides)  # type: ignore[attr-defined]
        raise
    except BaseException as error:
        _write_status(run_dir, "FAILED", f"{type(error).__name__}: {error}")
        tracker.end("FAILED")
        if isinstance(error, OSError) and error.errno in NO_SPACE:
            raise DiskFull(
                f"no space left on the disk of {run_dir} (writing {error.filename or 'a results file'})",
                fix="free space on that disk (or set output_dir to another one), then run or resume again",
            ) from None
        raise
    else:
        _write_status(run_dir, "FINISHED")
        tracker.end("FINISHED")
    finally:
        held.release()
    if config.tracking.enabled and tracker.error is not None:
        raise failure(tracker, run_dir)


@contextmanager
def follower_context(
    config: RootConfig, stage: str, overrides: list[str] | tuple[str, ...] = ()
) -> Iterator[RunContext]:
    """The context of a torchrun rank other than 0: seeded config.seed + rank, on its own device, in the run folder
    rank 0 made (which it reads, never writes), with no MLflow run and a console that prints nothing."""
    ranks = distributed.launched()
    device = resolve_device(config.device)
    seed_everything(config.seed + ranks.rank)
    yield RunContext(
        stage=stage,
        config=config,
        run_dir=distributed.from_lead(None),
        device=device,
        console=Console(stderr=True, quiet=True),
        tracker=Tracker("", config.output_dir),  # never started: every call is dropped
        overrides=list(overrides),
        ranks=ranks,
    )
