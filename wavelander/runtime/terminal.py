"""Terminal output that reads well on a terminal and survives a pipe: rich on a terminal; off one (a pipe, a
file, a CI log) plain text, never wrapped or cut at a guessed width of 80 columns."""

from __future__ import annotations

from collections.abc import Sequence

from rich.console import Console
from rich.markdown import Markdown


def make_console(stderr: bool = False) -> Console:
    """A console on stdout (or stderr) that soft-wraps, i.e. leaves long lines whole, when it is not a terminal."""
    console = Console(stderr=stderr)
    return console if console.is_terminal else Console(stderr=stderr, soft_wrap=True)


def print_markdown(console: Console, text: str) -> None:
    """Markdown rendered (tables as tables) on a terminal; the Markdown source itself off one."""
    if console.is_terminal:
        console.print(Markdown(text))
    else:
        console.print(text.rstrip("\n"), markup=False, highlight=False, soft_wrap=True)


def markdown_table(header: Sequence[str], rows: Sequence[Sequence[object]], title: str | None = None) -> str:
    """A GitHub-flavoured Markdown table (with a title line above it)."""
    lines = [f"**{title}**", ""] if title else []
    lines.append("| " + " | ".join(header) + " |")
    lines.append("|" + "---|" * len(header))
    lines += ["| " + " | ".join(str(cell) for cell in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"
