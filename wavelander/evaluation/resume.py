"""Resuming an interrupted evaluation: the plan's identity, and the rows of episodes.csv a resume keeps.

An eval run folder records its plan in eval_plan.json: every resolved setting that can change an episode's result
(the config less where and how it runs, each listed vehicle and wave preset as resolved, the policy file's hash).
`wavelander eval <same overrides> resume=<run folder>` keeps the episodes already in that folder's episodes.csv
and flies only the others. An episode's result depends on its seed alone, never on the batch or thread it ran in,
so the resumed episodes.csv equals an uninterrupted run's. A different plan is refused, naming what differs: its
rows are results of other settings, and the folder is left as it was.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import shlex
from collections.abc import Collection, Iterator, Mapping
from pathlib import Path
from typing import Any, cast

from omegaconf import OmegaConf

from wavelander import atomic
from wavelander.config import RootConfig
from wavelander.config.vehicle import VehicleConfig
from wavelander.config.wave import WaveConfig
from wavelander.errors import ConfigError
from wavelander.evaluation import episodes, shards
from wavelander.runtime.run_context import flatten

PLAN_FILE = "eval_plan.json"
"""File in an eval run folder that records the identity of its plan."""
PLACEMENT = ("output_dir", "tracking", "run_name", "resume", "ablation", "tune")
"""Top-level keys left out of the plan: where a run is written and logged, and how a sweep or study that runs it is
run."""
HOW = ("threads", "batch_size", "compact_fraction", "traces", "worker_timeout_s", "shards", "launcher")
"""eval.* keys left out of the plan: how fast episodes run and what is recorded beside them, not their results
(the batch-size, compaction, thread and shard invariance is tested)."""
TRAINING_HOW = ("torch_threads",)
"""ppo.* keys left out of the plan: how fast a policy trains (an ablation cell sets them per launcher)."""


def eval_plan(config: RootConfig, vehicles: list[VehicleConfig], waves: list[WaveConfig]) -> dict[str, Any]:
    """The plan of an evaluation as flat dotted keys; config.eval.policy must be the chosen policy file."""
    resolved = cast(dict[str, Any], OmegaConf.to_container(OmegaConf.structured(config), resolve=True))
    for key in PLACEMENT:
        resolved.pop(key, None)
    for key in HOW:
        resolved["eval"].pop(key, None)
    for key in TRAINING_HOW:
        resolved["ppo"].pop(key, None)
    if config.eval.policy:
        resolved["eval"]["policy"] = f"sha256 {hashlib.sha256(Path(config.eval.policy).read_bytes()).hexdigest()[:16]}"
    resolved["cells"] = {
        "vehicles": {v.name: dataclasses.asdict(v) for v in vehicles},
        "waves": {w.name: dataclasses.asdict(w) for w in waves},
    }
    return json.loads(json.dumps(flatten(resolved), default=str))


def expected_episodes(config: RootConfig, vehicles: list[VehicleConfig], waves: list[WaveConfig]) -> set[tuple]:
    """Every episode the plan flies, as (vehicle, wave, strategy, seed)."""
    e = config.eval
    return {(v.name, w.name, s, i) for v in vehicles for w in waves for s in e.strategies for i in range(e.seeds)}


def identity(plan: Mapping[str, Any]) -> str:
    """16 hex digits of a hash of the plan."""
    return hashlib.sha256(json.dumps(plan, sort_keys=True).encode()).hexdigest()[:16]


def write_plan(run_dir: Path, plan: Mapping[str, Any]) -> None:
    """Record the plan in the run folder before any episode runs."""
    atomic.write_json(run_dir / PLAN_FILE, {"identity": identity(plan), "plan": dict(plan)})


def _recorded_plan(folder: Path) -> dict[str, Any]:
    fix = "give resume= the folder an interrupted `wavelander eval` printed, or drop resume= to start a new run"
    if not folder.is_dir():
        raise ConfigError(f"resume={folder} is not a folder", fix=fix)
    try:
        recorded = json.loads((folder / PLAN_FILE).read_text())
    except (OSError, ValueError):
        raise ConfigError(
            f"resume={folder} has no readable {PLAN_FILE}: it is not an eval run folder, or an older wavelander "
            "wrote it", fix=fix
        ) from None  # fmt: skip
    if not isinstance(recorded, dict) or not isinstance(recorded.get("plan"), dict):
        raise ConfigError(f"resume={folder}: {PLAN_FILE} is not a plan record", fix=fix)
    return recorded


def check_same_plan(folder: Path, plan: Mapping[str, Any]) -> None:
    """Refuse to resume folder with another plan than the one it was run with, naming what differs."""
    recorded = _recorded_plan(folder)
    if recorded.get("identity") == identity(plan):
        return
    before = recorded["plan"]
    differ = sorted(k for k in {*before, *plan} if before.get(k, "(absent)") != plan.get(k, "(absent)"))
    presets = [k for k in differ if k.endswith(".name") and not k.startswith("cells.")]  # a preset explains the rest
    first = presets or differ[:3]
    shown = ", ".join(
        f"{k.removesuffix('.name') + ' preset' if k in presets else k}: {before.get(k, '(absent)')} there, "
        f"{plan.get(k, '(absent)')} here"
        for k in first
    )
    more = f" and {len(differ) - len(first)} more setting(s)" if len(differ) > len(first) else ""
    command = shlex.join(["wavelander", "eval", f"resume={folder}"])
    raise ConfigError(
        f"resume={folder} was evaluated with another plan ({shown or 'a different identity'}{more}); its episodes "
        "are not results of this one",
        fix=f"resume it with its own overrides ({command}, which restores them), or drop resume= to start a new run",
    )


def _read_rows(folder: Path, path: Path) -> Iterator[tuple[str, int, dict[str, str], dict[str, Any]]]:
    """(file name in folder, line number, raw row, row) of every whole line of an episodes file."""
    name = str(path.relative_to(folder))
    for number, line in episodes.read_lines(path):
        missing = [name for name in episodes.EPISODE_FIELDS if name not in line]
        if missing:
            raise ConfigError(
                f"resume={folder}: episodes.csv has no column {', '.join(missing[:3])}: an older wavelander wrote it",
                fix="drop resume= to start a new run (the folder is left as it is)",
            )
        try:
            row = episodes.parse_row(line)
        except (KeyError, TypeError, ValueError):
            raise ConfigError(
                f"resume={folder}: line {number} of {name} is not an episode row",
                fix="drop resume= to start a new run (the folder is left as it is)",
            ) from None
        yield name, number, line, row


def finished_rows(
    folder: Path, plan: Mapping[str, Any], expected: Collection[tuple[str, str, str, int]]
) -> tuple[list[dict[str, Any]], list[str]]:
    """The episodes in folder/episodes.csv, and in the files of shards that have ended (wavelander.evaluation.shards),
    that the plan expects (keys vehicle, wave, strategy, seed), once its plan is checked to be this one, and a
    description of each row dropped for lying outside it; a last line an interrupt cut short is dropped too (that
    episode runs again). An episode listed twice with different results is an error: which of the two is the result
    cannot be told (the same row in a shard's file and in episodes.csv is a merge an interrupt cut short)."""
    check_same_plan(folder, plan)
    rows: dict[tuple[str, str, str, int], dict[str, Any]] = {}
    seen: dict[tuple[str, str, str, int], tuple[str, int, dict[str, str]]] = {}
    dropped = []
    files = [path for path in [folder / episodes.FILE, *shards.row_files(folder)] if path.is_file()]
    for name, number, line, row in (item for path in files for item in _read_rows(folder, path)):
        key = episodes.key(row)
        episode = "/".join(map(str, key))
        if key in seen:
            where, first, text = seen[key]
            if where == name or text != line:
                lines = (
                    f"lines {first} and {number} of {name}"
                    if where == name
                    else f"line {first} of {where} and line {number} of {name}"
                )
                raise ConfigError(
                    f"resume={folder}: {lines} are both episode {episode}",
                    fix="delete the line that is not the result, or drop resume= to start a new run",
                )
            continue
        seen[key] = (name, number, line)
        if key in expected:
            rows[key] = row
        else:
            dropped.append(
                f"line {number} ({episode})" if name == episodes.FILE else f"line {number} of {name} ({episode})"
            )
    return list(rows.values()), dropped
