"""A sharded evaluation's files: which seeds each shard flies, and where each writes in the one run folder.

The paired seeds are split into contiguous blocks, one per shard (a job of a Hydra launcher). Every shard writes
its own episodes.csv under shards/shard-<k>/ (the episode-row module's appends, under that folder's run lock), so
that no two writers share a file, on one machine or across a cluster's nodes. The evaluation that launched them
merges the shards' rows into the run's episodes.csv once they have all ended, through the resume module's reading
of finished rows, which also reads the shard files a killed run left behind: `resume=` finishes either.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import shutil
from pathlib import Path

from wavelander import atomic
from wavelander.evaluation import episodes
from wavelander.evaluation.protocol import EpisodeSpec, Trace
from wavelander.runtime import lock

FOLDER = "shards"
"""Folder of a run folder that holds the shards' plan and one folder per shard."""
JOBS = "jobs.json"
"""The shards' plan in FOLDER: the overrides every shard composes and each shard's seeds."""
TRACES = "traces.json"
"""A shard's per-step traces of the traced seeds it flew."""
ERROR = "error.txt"
"""A shard's traceback when it failed."""


def split_seeds(seeds: list[int], count: int) -> list[list[int]]:
    """The seeds in at most `count` contiguous blocks whose sizes differ by at most one (none empty)."""
    parts = min(count, len(seeds))
    return [seeds[k * len(seeds) // parts : (k + 1) * len(seeds) // parts] for k in range(parts)]


def shard_dir(run_dir: Path, index: int) -> Path:
    """Shard `index`'s own folder in the run folder."""
    return run_dir / FOLDER / f"shard-{index}"


def shard_dirs(run_dir: Path) -> list[Path]:
    """Every shard folder of the run folder, in shard order."""
    found = [p for p in (run_dir / FOLDER).glob("shard-*") if p.is_dir() and p.name[6:].isdigit()]
    return sorted(found, key=lambda p: int(p.name[6:]))


def row_files(run_dir: Path) -> list[Path]:
    """The shards' episodes.csv files that exist, in shard order, once no shard still writes one."""
    folders = shard_dirs(run_dir)
    for folder in folders:
        lock.check_free(folder)
    return [folder / episodes.FILE for folder in folders if (folder / episodes.FILE).is_file()]


def write_jobs(run_dir: Path, overrides: list[str], blocks: list[list[int]], launcher: str) -> None:
    """Start the shards' plan afresh: earlier shard folders go (their rows are in episodes.csv by now)."""
    clear(run_dir)
    (run_dir / FOLDER).mkdir(exist_ok=True)
    atomic.write_json(run_dir / FOLDER / JOBS, {"overrides": overrides, "seeds": blocks, "launcher": launcher})


def read_jobs(run_dir: Path) -> dict:
    """The shards' plan the launching evaluation wrote."""
    return json.loads((run_dir / FOLDER / JOBS).read_text())


def clear(run_dir: Path) -> None:
    """Remove the shard folders (call it once their rows are merged into episodes.csv)."""
    for folder in shard_dirs(run_dir):
        shutil.rmtree(folder)


def write_traces(folder: Path, traces: list[Trace]) -> None:
    """A shard's traces, for the launching evaluation's traces.csv and figure."""
    atomic.write_json(folder / TRACES, [{"spec": dataclasses.asdict(t.spec), "columns": t.columns} for t in traces])


def read_traces(run_dir: Path) -> list[Trace]:
    """Every shard's traces."""
    traces = []
    for folder in shard_dirs(run_dir):
        with contextlib.suppress(FileNotFoundError):
            for item in json.loads((folder / TRACES).read_text()):
                traces.append(Trace(EpisodeSpec(**item["spec"]), item["columns"]))
    return traces


def errors(run_dir: Path) -> list[Path]:
    """The error files of the shards that failed."""
    return [folder / ERROR for folder in shard_dirs(run_dir) if (folder / ERROR).is_file()]
