"""What a stage adds to composing its config: its own defaults before the user's overrides, and the checks that
need the registries or the user's files right after composing (so that --dry-run catches them and no FAILED run is
left behind by a mistake a stage would only meet later)."""

from __future__ import annotations

from pathlib import Path

from wavelander.config.compose import available_options
from wavelander.config.root import RootConfig
from wavelander.errors import ConfigError

EVALUATING = ("evaluate", "reproduce", "render", "eval-perception", "ablate")
"""Stages that fly eval.strategies over eval.vehicles x eval.waves."""


def stage_overrides(name: str, overrides: list[str]) -> list[str]:
    """Stage-specific defaults placed before the user's overrides (which still win).

    train composes the training wave distribution unless a wave is given, and the CPU PPO preset on a machine
    without CUDA unless a ppo preset is given; reproduce composes the paper's grid with three traced seeds, and tune
    the paper's grid.
    """
    given = {o.split("=", 1)[0] for o in overrides if "=" in o}
    defaults: list[str] = []
    if name == "reproduce" and "eval" not in given:
        defaults += ["eval=paper", "eval.traces=3"]
    if name == "tune" and "eval" not in given:
        defaults.append("eval=paper")
    if name == "train":
        if "wave" not in given:
            defaults.append("wave=train")
        if "ppo" not in given:
            device = next((o.split("=", 1)[1] for o in overrides if o.startswith("device=")), "auto")
            defaults.append("ppo=paper" if _has_cuda(device) else "ppo=cpu")
    return defaults + list(overrides)


def _has_cuda(device: str) -> bool:
    if device.startswith("cuda"):
        return True
    if device != "auto":
        return False
    import torch

    return torch.cuda.is_available()


def _presets(group: str, names: list[str] | None, key: str) -> None:
    for name in names or []:
        if name not in available_options(group):
            raise ConfigError(
                f"{key}: unknown {group} option '{name}'",
                fix=f"choose from {group}: {', '.join(available_options(group))}",
            )


def _checkpoints(stage: str, config: RootConfig) -> None:
    """The checkpoints that resume=, init_from= and export's source name exist (a run folder, a checkpoint file or
    an MLflow run id), that the one resume= names holds the network the config gives, and that export's is a
    training checkpoint it can export, so that a typo fails in one line before any run folder or MLflow run
    exists."""
    from wavelander.runtime import lock
    from wavelander.runtime.distributed import launched
    from wavelander.training.checkpoint import check_network, resolve_checkpoint
    from wavelander.training.warm_start import exported_policy_file

    if stage == "train" and config.resume and Path(config.resume).is_dir() and launched().lead:
        lock.check_free(Path(config.resume))  # its latest checkpoint may still be being written (or rank 0 has it)
    if stage == "train" and config.resume:
        check_network(resolve_checkpoint(config.resume, config, prefer_best=False), config)
    if stage == "train" and config.init_from and exported_policy_file(config.init_from) is None:
        resolve_checkpoint(config.init_from, config, prefer_best=True)
    if stage == "export" and config.export.source:
        from wavelander.training.export import exportable_payload

        exportable_payload(resolve_checkpoint(config.export.source, config, prefer_best=True))


def _ranks(stage: str, config: RootConfig) -> None:
    """Under torchrun only train runs, and ppo.num_envs (the total over all processes) splits evenly over them,
    into shares that each fill ppo.num_mini_batches."""
    from wavelander.runtime.distributed import launched

    world = launched().world_size
    if world == 1:
        return
    if stage != "train":
        raise ConfigError(
            f"torchrun started {world} processes of `{stage}`, which runs in one process",
            fix="run it without torchrun (torchrun trains: `torchrun --nproc_per_node=N -m wavelander train`)",
        )
    envs, mini_batches = config.ppo.num_envs, config.ppo.num_mini_batches
    if envs % world:
        raise ConfigError(
            f"ppo.num_envs={envs} (the total over all processes) does not split evenly over torchrun's {world} "
            "processes",
            fix=f"set ppo.num_envs to a multiple of {world} (e.g. {max(world, envs - envs % world)})",
        )
    if mini_batches > envs // world:
        raise ConfigError(
            f"ppo.num_mini_batches={mini_batches} is more than the {envs // world} environments of each of "
            f"torchrun's {world} processes (the recurrent PPO splits each process's environments)",
            fix=f"set ppo.num_mini_batches to at most {envs // world}, or raise ppo.num_envs",
        )


def _start(stage: str, config: RootConfig) -> None:
    """The device exists here (run_context refuses it at the run's start otherwise), and a fine-tuning preset has
    the weights it fine-tunes."""
    from wavelander.runtime.run_context import resolve_device

    resolve_device(config.device)
    if stage == "train" and config.init_from_required and not (config.init_from or config.resume):
        raise ConfigError(
            "this experiment fine-tunes a trained run (init_from_required) but no init_from is given",
            fix="add init_from=outputs/train/<run>/checkpoints/<checkpoint>.pt, or pick experiment=recommended",
        )


def preflight(stage: str, config: RootConfig) -> None:
    """Raise ConfigError for a device, strategy, preset, replay record or checkpoint the stage would refuse later."""
    _start(stage, config)
    _ranks(stage, config)
    _checkpoints(stage, config)
    if stage in EVALUATING:
        from wavelander.evaluation.strategies import check_strategies

        check_strategies(list(config.eval.strategies))
        _presets("vehicle", config.eval.vehicles, "eval.vehicles")
        _presets("wave", config.eval.waves, "eval.waves")
    if config.wave.kind == "replay":
        from wavelander.motion.platform import episode_steps
        from wavelander.motion.replay import check_covers, load_record

        load_record(config.wave.replay)
        if stage in EVALUATING:
            check_covers(config.wave.replay, config.wave.dt, episode_steps(config.wave, config.eval.time_limit_s))
