"""Usage errors of the command line (a bad option value, an unknown option or command) as one line, like every
other error of wavelander, instead of click's multi-line box."""

from __future__ import annotations

import sys
from typing import Any

import typer
from wavelander.cli.help import Group


def _click_errors() -> Any:
    """The exceptions module of the click that typer runs on (typer 0.2x vendors its own copy)."""
    import importlib

    try:
        return importlib.import_module("typer._click.exceptions")
    except ImportError:
        return importlib.import_module("click.exceptions")


class OneLineErrors(Group):
    """Usage errors (a bad option value, an unknown option) as one line like every other error, not a box."""

    def main(  # type: ignore[override]  # the same parameters, standalone_mode handled here
        self, args: list[str] | None = None, prog_name: str | None = None, standalone_mode: bool = True, **extra: Any
    ) -> Any:
        """Run the command; a usage error is `error: <problem>; fix: see `<command> --help`` and exit 2."""
        errors = _click_errors()
        try:
            code = super().main(args=args, prog_name=prog_name, standalone_mode=False, **extra)
        except errors.NoArgsIsHelpError as error:
            typer.echo(error.ctx.get_help() if error.ctx else "", err=True)
            code = error.exit_code
        except errors.UsageError as error:
            command = error.ctx.command_path if error.ctx else "wavelander"
            typer.echo(f"error: {error.format_message().rstrip('.')}; fix: see `{command} --help`", err=True)
            code = error.exit_code
        except errors.ClickException as error:
            typer.echo(f"error: {error.format_message().rstrip('.')}", err=True)
            code = error.exit_code
        except typer.Abort:
            typer.echo("aborted", err=True)
            code = 1
        if not standalone_mode:
            return code
        sys.exit(code if isinstance(code, int) else 0)
