"""Plain progress lines for a log that is not a terminal (nohup, SLURM, tee, CI): rich draws no bar there, so
without them a long run prints nothing until it ends."""

from __future__ import annotations

import time
from typing import Any

EVERY_S = 5.0
"""Seconds between two progress lines of a counted task (eval episodes)."""


def plain(console: Any) -> bool:
    """Whether the console is a log rather than a terminal (so that plain lines replace the progress bar)."""
    return console is not None and not console.is_terminal


def clock(seconds: float) -> str:
    """Seconds as H:MM:SS, the form of rich's own time columns."""
    minutes, second = divmod(max(round(seconds), 0), 60)
    hours, minute = divmod(minutes, 60)
    return f"{hours}:{minute:02d}:{second:02d}"


class Pace:
    """Time left of a loop of alike steps (training iterations), from the steps this process has timed: a resumed
    run's earlier steps, and whatever came before the first step here (building the env, the baselines), are not
    its pace."""

    def __init__(self) -> None:
        self.first: tuple[int, float] | None = None

    def remaining_s(self, done: int, total: int, step_s: float) -> float:
        """Seconds left after `done` of `total` steps; `step_s` (the step just finished) until two are timed."""
        now = time.monotonic()
        if self.first is None:
            self.first = (done, now)
            return step_s * (total - done)
        first_done, first_time = self.first
        return (now - first_time) / (done - first_done) * (total - done)


class ProgressLines:
    """Prints `<label>: done/total <unit> (p %), elapsed, rate` at most every EVERY_S seconds, and at the end."""

    def __init__(self, console: Any, label: str, unit: str, total: int, every_s: float = EVERY_S) -> None:
        self.console = console if plain(console) else None
        self.label, self.unit, self.total, self.every_s = label, unit, total, every_s
        self.started = self.last = time.monotonic()
        self.done = 0

    def advance(self, count: int) -> None:
        """Count finished items; print a line when the interval has passed or the task is complete."""
        self.done += count
        now = time.monotonic()
        if self.console is None or (now - self.last < self.every_s and self.done < self.total):
            return
        self.last = now
        elapsed = now - self.started
        share = 100.0 * self.done / self.total if self.total else 100.0
        rate = self.done / elapsed if elapsed > 0 else 0.0
        self.console.print(
            f"{self.label}: {self.done}/{self.total} {self.unit} ({share:.0f} %), {elapsed:.0f} s, "
            f"{rate:.1f} {self.unit}/s",
            markup=False,
            highlight=False,
        )
