"""A sharded evaluation (`wavelander eval --shards K --launcher ...`): the paired seeds split into K jobs of a
Hydra launcher, every job writing into the one run folder (wavelander.evaluation.shards), and the episodes merged
once all have ended, so that the stage makes its summary, table and figures once, from the same rows a
one-process run holds."""

from __future__ import annotations

import os
import time
import traceback
from dataclasses import replace
from pathlib import Path

from wavelander import atomic
from wavelander.config import RootConfig
from wavelander.config.compose import compose, quote_value
from wavelander.config.presets import cell_configs
from wavelander.config.vehicle import VehicleConfig
from wavelander.config.wave import WaveConfig
from wavelander.errors import WavelanderError
from wavelander.evaluation import episodes, resume, shards
from wavelander.evaluation.grid import run_grid
from wavelander.evaluation.protocol import Trace
from wavelander.runtime import lock
from wavelander.runtime.launcher import multirun_command, run_children
from wavelander.runtime.run_context import RunContext, seed_everything

APP = "wavelander.stages.eval_shard_app"
"""The Hydra app each shard runs as."""
LOCAL = ("joblib", "submitit_local")
"""Launchers whose shards share this machine's cores."""


class ShardsUnfinished(WavelanderError):
    """Some shards ended without flying all their episodes; the others' episodes are kept."""

    exit_code = 1


def _job_overrides(config: RootConfig, overrides: list[str]) -> list[str]:
    """What every shard composes: the run's overrides less where it logs and what it resumes, and the policy file
    the run flies (a plan's policy is its file, so the shards fly the one the plan hashed)."""
    kept = [o for o in overrides if not o.lstrip("+~").startswith(("resume=", "tracking."))]
    if config.eval.policy:
        kept.append(f"eval.policy={quote_value(str(Path(config.eval.policy).resolve()))}")
    return kept


def run_sharded(
    config: RootConfig, out: Path, ctx: RunContext, done: list[dict], plan: dict, expected: set[tuple]
) -> tuple[list[dict], list[Trace], float]:
    """Fly the expected episodes not in `done` in config.eval.shards jobs writing into `out`, then merge them into
    out/episodes.csv; returns the rows (sorted), the traces and the wall time, as run_grid does. Episodes a shard
    did not fly are a ShardsUnfinished error, after the others are merged."""
    launcher = config.eval.launcher
    finished = {episodes.key(row) for row in done}
    seeds = sorted({key[3] for key in expected if key not in finished})
    episodes.write_sorted(out / episodes.FILE, done)  # what the shards skip
    blocks = shards.split_seeds(seeds, config.eval.shards)
    shards.write_jobs(out, _job_overrides(config, list(ctx.overrides)), blocks, launcher)
    started = time.perf_counter()
    if blocks:
        ctx.console.print(f"launching {len(blocks)} shard(s) over {len(seeds)} seed(s) with the {launcher} launcher")
        where = out.resolve()
        sweep = [f"index={','.join(str(k) for k in range(len(blocks)))}", f"run_dir={quote_value(str(where))}"]
        command = multirun_command(APP, sweep, launcher, len(blocks), str(where / shards.FOLDER / "hydra"))
        run_children(command, jobs_in_workers=launcher == "joblib")
    wall = time.perf_counter() - started
    rows, _ = resume.finished_rows(out, plan, expected)
    rows.sort(key=episodes.key)
    episodes.write_sorted(out / episodes.FILE, rows)
    traces = shards.read_traces(out)
    missing = len(expected) - len(rows)
    if missing:
        failed = shards.errors(out)
        why = f"see {failed[0]}" if failed else "see the launcher's messages above (a shard never ended its work)"
        raise ShardsUnfinished(f"{missing} of {len(expected)} episodes were not flown by the shards ({why})")
    return rows, traces, wall


def _expected_seeds(
    config: RootConfig, vehicles: list[VehicleConfig], waves: list[WaveConfig], seeds: set[int]
) -> set[tuple]:
    return {key for key in resume.expected_episodes(config, vehicles, waves) if key[3] in seeds}


def run_shard(run_dir: Path, index: int) -> None:
    """One shard's job: fly the episodes of its seeds not yet in run_dir/episodes.csv into its own folder, under
    that folder's lock; a failure is written to its error.txt (the evaluation that launched it names it), never
    raised, so that the other shards go on."""
    jobs = shards.read_jobs(run_dir)
    folder = shards.shard_dir(run_dir, index)
    folder.mkdir(parents=True, exist_ok=True)
    held = lock.acquire(folder)
    try:
        (folder / shards.ERROR).unlink(missing_ok=True)
        config = compose(jobs["overrides"])
        if jobs["launcher"] in LOCAL and config.eval.threads == 0:
            share = max(1, (os.cpu_count() or 1) // len(jobs["seeds"]))
            config = replace(config, eval=replace(config.eval, threads=share))
        vehicles, waves = cell_configs(config, jobs["overrides"])
        resume.check_same_plan(run_dir, resume.eval_plan(config, vehicles, waves))
        seed_everything(config.seed)
        finished = {episodes.key(episodes.parse_row(line)) for _, line in episodes.read_lines(run_dir / episodes.FILE)}
        only = _expected_seeds(config, vehicles, waves, set(jobs["seeds"][index])) - finished
        _, traces, _ = run_grid(config, vehicles, waves, folder, only=only)
        if traces:
            shards.write_traces(folder, traces)
    except Exception:
        atomic.write_text(folder / shards.ERROR, traceback.format_exc())
    finally:
        held.release()
