"""The stage registry: every command of the CLI is one module, run inside one run context.

Entries are module names imported on use, so that `wavelander --help` loads neither torch nor MuJoCo. Every
stage module has `run(config: RootConfig, ctx: RunContext, **options) -> None`. The stages are in
wavelander.stages, but `ablate`, which runs the train and evaluate stages of every cell and so sits above them, is
wavelander.ablation.stage. A `run_stage("name")` is an import of that module: tests/test_layering.py counts it.
"""

from __future__ import annotations

import importlib
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

from wavelander.config.root import RootConfig
from wavelander.errors import WavelanderError

STAGES: dict[str, str] = {
    "train": "wavelander.stages.train",
    "evaluate": "wavelander.stages.evaluate",
    "export": "wavelander.stages.export",
    "ablate": "wavelander.ablation.stage",
    "reproduce": "wavelander.stages.reproduce",
    "waves": "wavelander.stages.waves",
    "fly": "wavelander.stages.fly",
    "sim-mavlink": "wavelander.stages.sim_mavlink",
    "render": "wavelander.stages.render",
    "eval-perception": "wavelander.stages.eval_perception",
    "fly-ros2": "wavelander.stages.fly_ros2",
    "tune": "wavelander.tuning.stage",
}
"""Stage name -> the module whose `run` it is."""
OFFSCREEN_GL = ("render", "eval-perception", "sim-mavlink")
"""Stages that render offscreen: MuJoCo binds its GL backend when it is first imported, so MUJOCO_GL defaults to
egl (headless, no display needed) before their modules load."""


def prefer_offscreen_gl(name: str) -> None:
    """Default MUJOCO_GL to egl for a stage that renders; call it before anything imports MuJoCo (composing the
    stage's config may: its checks load the strategies)."""
    if name in OFFSCREEN_GL:
        os.environ.setdefault("MUJOCO_GL", "egl")


def resolve(name: str) -> Callable[..., Any]:
    """The stage's `run`; a stage whose module is not built yet is a clear error, not a stub."""
    if name not in STAGES:
        raise WavelanderError(f"unknown stage '{name}'", fix=f"use one of: {', '.join(STAGES)}")
    module_name = STAGES[name]
    prefer_offscreen_gl(name)
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as error:
        if error.name and module_name.startswith(error.name):
            raise WavelanderError(
                f"the '{name}' stage is not built yet in this version of wavelander",
                fix="see the README for the stages available now",
            ) from None
        raise
    return module.run


def run_stage(
    name: str,
    config: RootConfig,
    overrides: list[str] | tuple[str, ...] = (),
    *,
    argv: list[str] | None = None,
    parent_run_id: str | None = None,
    run_dir: Path | None = None,
    **options: Any,
) -> Path:
    """Run one stage in a fresh run context and return its run folder. Under torchrun every process joins the
    process group first; rank 0 runs in the run context, the other ranks in a follower's."""
    from wavelander.runtime import distributed
    from wavelander.runtime.run_context import follower_context, resolve_device, run_context

    function = resolve(name)
    ranks = distributed.launched()
    with distributed.process_group(resolve_device(config.device), ranks):
        if ranks.lead:
            context = run_context(config, name, overrides, argv=argv, parent_run_id=parent_run_id, run_dir=run_dir)
        else:
            context = follower_context(config, name, overrides)
        with context as ctx:
            function(config, ctx, **options)
    return ctx.run_dir
