"""Help that tells the truth: a flag shows no value type (typer prints `<bool>` beside `--dry-run`, as if it took
one), and the commands list the config groups with their presets, read from the preset files without importing
Hydra, so that --help stays fast."""

from __future__ import annotations

import importlib
from pathlib import Path
from typing import Any

from typer.core import TyperCommand, TyperGroup


def presets(group: str) -> list[str]:
    """The presets of a config group: the names of conf/<group>/*.yaml."""
    conf = Path(str(importlib.import_module("wavelander.conf").__file__)).parent
    return sorted(path.stem for path in (conf / group).glob("*.yaml"))


def groups_help() -> str:
    """The epilog that lists every config group (conf/<group>/, nested ones as eval/wait_calm) and its presets."""
    conf = Path(str(importlib.import_module("wavelander.conf").__file__)).parent
    groups = sorted(folder.relative_to(conf).as_posix() for folder in conf.rglob("*") if folder.is_dir())
    lines = [f"  {group}: {', '.join(presets(group))}" for group in groups if presets(group)]
    return "\n".join(["Config groups and their presets (group=preset, e.g. wave=60deg):", *lines])


def _untyped_flags(command: Any, ctx: Any) -> None:
    """Leave the type column of every flag empty: a flag takes no value."""
    for param in command.get_params(ctx):
        if getattr(param, "is_flag", False) and param.metavar is None:
            param.metavar = ""


class Command(TyperCommand):
    """A command whose help shows no value type beside its flags."""

    def format_help(self, ctx: Any, formatter: Any) -> None:
        """Typer's help, flags untyped."""
        _untyped_flags(self, ctx)
        super().format_help(ctx, formatter)


class Group(TyperGroup):
    """The command group whose help shows no value type beside its flags (--version, --install-completion)."""

    def format_help(self, ctx: Any, formatter: Any) -> None:
        """Typer's help, flags untyped."""
        _untyped_flags(self, ctx)
        super().format_help(ctx, formatter)
