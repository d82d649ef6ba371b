"""The sweep's plan: every cell composed and validated before any training, each with an identity.

A cell's identity is a hash of its whole resolved training config and of the evaluation it gets (paired seeds,
training seeds, vehicles, waves), with a readable label beside it: any change of what a cell computes gives a new
cell folder, so a re-run never reports old results under new settings. Keys that only say where or how a cell
runs (output folder, tracking, threads, launcher) are left out of it.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from omegaconf import OmegaConf

from wavelander.ablation.sweep import NOT_SWEEPABLE, Sweep
from wavelander.config.compose import available_options, compose, quote_value
from wavelander.config.presets import cell_configs
from wavelander.config.root import RootConfig
from wavelander.errors import ConfigError
from wavelander.motion.platform import episode_steps
from wavelander.motion.replay import check_covers
from wavelander.runtime.run_context import run_label, safe_name
from wavelander.stages.composition import stage_overrides

PAPER_BOUNDS = ["30deg", "40deg", "60deg"]
"""Evaluation waves of a cell when neither ablation.waves nor a wave is given."""
PLACEMENT = ("output_dir", "tracking", "run_name", "resume", "ablation", "tune")
"""Top-level config keys left out of a cell's identity (the evaluation plan stands for ablation.*)."""
HOW = (("ppo", "torch_threads"), ("eval", "threads"), ("eval", "batch_size"))
"""Nested keys left out of a cell's identity: they change how fast a cell runs, not its results."""


SWEEP_PLACEMENT = ("output_dir", "tracking", "run_name", "ablation.launcher", "ablation.n_jobs", "ablation.max_cells")
"""Override keys left out of the sweep folder's identity: where and how the sweep runs."""


def eval_waves(config: RootConfig, sweep: Sweep) -> list[str]:
    """Waves each cell is evaluated on: ablation.waves, else the wave the command gave, else 30/40/60 deg."""
    given_wave = next((o.split("=", 1)[1] for o in sweep.fixed if o.startswith("wave=")), None)
    return list(config.ablation.waves or ([given_wave] if given_wave else PAPER_BOUNDS))


def eval_overrides(plan: dict[str, Any], policy: str | Path) -> list[str]:
    """Overrides of a cell's evaluation run (after the sweep's fixed and the cell's own overrides)."""
    return [
        f"seed={plan['eval_seed']}",
        f"eval.seeds={plan['seeds']}",
        f"eval.vehicles=[{','.join(plan['vehicles'])}]",
        f"eval.waves=[{','.join(plan['waves'])}]",
        "eval.strategies=[wavelander]",
        f"eval.policy={quote_value(str(policy))}",
    ]


def identity(train_config: RootConfig, evaluation: dict[str, Any]) -> str:
    """12 hex digits of a hash of the resolved training config and the evaluation plan."""
    resolved: Any = OmegaConf.to_container(OmegaConf.structured(train_config), resolve=True)
    for key in PLACEMENT:
        resolved.pop(key, None)
    for group, key in HOW:
        resolved[group].pop(key, None)
    text = json.dumps({"config": resolved, "evaluation": evaluation}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def _check_presets(group: str, names: list[str], key: str) -> None:
    unknown = [n for n in names if n not in available_options(group)]
    if unknown:
        raise ConfigError(
            f"{key}: unknown {group} option '{unknown[0]}'",
            fix=f"choose from {group}: {', '.join(available_options(group))}",
        )


MOTION_KEYS = ("wave", "eval", "control_dt")
"""Top-level keys whose overrides can change a cell's evaluation pad motion (and so whether a replay covers it)."""


def _check_replays(config: RootConfig, overrides: list[str]) -> None:
    """A replayed record too short for an evaluation episode, found before any cell trains."""
    for wave in cell_configs(config, overrides)[1]:
        if wave.kind == "replay":
            check_covers(wave.replay, wave.dt, episode_steps(wave, config.eval.time_limit_s))


def build_plan(config: RootConfig, sweep: Sweep) -> dict[str, Any]:
    """The plan of every cell, each training and evaluation config composed and checked (ConfigError otherwise)."""
    waves = eval_waves(config, sweep)
    _check_presets("vehicle", list(config.ablation.vehicles), "ablation.vehicles")
    _check_presets("wave", waves, "ablation.waves")
    evaluation = {
        "seeds": config.ablation.seeds,
        "train_seeds": config.ablation.train_seeds,
        "eval_seed": config.seed,
        "vehicles": list(config.ablation.vehicles),
        "waves": waves,
    }
    cells = []
    replays_checked: set[tuple[str, ...]] = set()
    for cell in sweep.cells:
        where = f"cell {' '.join(cell.overrides)}"
        try:
            train = compose(stage_overrides("train", [*sweep.fixed, *cell.overrides]))
            evaluated = [*sweep.fixed, *cell.overrides, *eval_overrides(evaluation, "policy.pt")]
            motion = tuple(o for o in cell.overrides if o.lstrip("+~").split(".")[0].split("=")[0] in MOTION_KEYS)
            if motion not in replays_checked:  # cells that differ in other keys evaluate on the same pad motion
                _check_replays(compose(evaluated), evaluated)
                replays_checked.add(motion)
        except ConfigError as error:
            raise ConfigError(f"{where}: {error.problem}", fix=error.fix) from None
        if train.wave.kind != "multisine":
            raise ConfigError(
                f"{where}: trains on wave={train.wave.name}, an evaluation-only motion",
                fix="train on a multisine wave (wave=train, 30deg, ...) and evaluate on others with ablation.waves",
            )
        digest = identity(train, evaluation)
        label = safe_name("_".join(cell.overrides))[:60]
        cells.append({"index": cell.index, "overrides": list(cell.overrides), "identity": digest,
                      "slug": f"{label}-{digest}"})  # fmt: skip
    return {"fixed": list(sweep.fixed), "swept_keys": list(sweep.swept_keys), "cells": cells, **evaluation}


def sweep_dir(config: RootConfig, sweep: Sweep) -> Path:
    """The sweep's folder: a readable label and a hash of every override that is not placement, so that the same
    command gives the same folder (which is what makes a re-run resume) and any other command another; within 80
    characters, the label's 71 and the hash's 9."""
    identity_overrides = [o for o in sweep.fixed if not o.startswith(SWEEP_PLACEMENT)]
    swept = [
        "=".join([key, "+".join(sorted({c.overrides[i].split("=", 1)[1] for c in sweep.cells}))])
        for i, key in enumerate(sweep.swept_keys)
    ]
    shown = [  # values apart in the label (safe_name turns ',' into '_'); the digest keeps its old form
        "=".join([key, ",".join(sorted({c.overrides[i].split("=", 1)[1] for c in sweep.cells}))])
        for i, key in enumerate(sweep.swept_keys)
    ]
    label = [o for o in identity_overrides if not o.startswith(NOT_SWEEPABLE)]
    digest = hashlib.sha256(json.dumps([swept, sorted(identity_overrides)]).encode()).hexdigest()[:8]
    return Path(config.output_dir) / "ablate" / f"{run_label('sweep', [*shown, *label], chars=71)}-{digest}"
