"""The episode row: what episodes.csv holds, how one row is written and read back, and the file's three writes.

One owner for the evaluation's record (as rsl_rl's env/vec_env.py defines its contract): the protocol produces
rows with these columns, the grid appends them as they finish and rewrites the file sorted at the end, and a
resume reads them back. Every summary is computed from parsed rows, so a resumed run's summary equals an
uninterrupted one's.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Iterable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Any

from wavelander import atomic

EPISODE_FIELDS = (
    "vehicle",
    "wave",
    "strategy",
    "seed",
    "landed",
    "success",
    "theta_td",
    "pad_tilt_td",
    "impact_speed",
    "touchdown_normal_speed",
    "touchdown_tangential_speed",
    "tipped_over",
    "peak_rebound",
    "lateral_offset",
    "h_td",
    "contact",
    "time_to_touchdown",
    "align_time",
    "max_pad_tilt",
    "max_body_tilt",
    "retreats",
    "command_change",
)
"""Columns of episodes.csv, in order."""
TEXT_FIELDS = ("vehicle", "wave", "strategy", "contact")
"""Columns read back as text."""
INT_FIELDS = ("seed", "retreats")
"""Columns read back as integers."""
BOOL_FIELDS = ("landed", "success", "tipped_over")
"""Columns written 0/1 and read back as booleans; every other column is a float."""
FILE = "episodes.csv"
"""The file in an eval run folder."""


def key(row: Mapping[str, Any]) -> tuple[str, str, str, int]:
    """An episode's identity, and the file's sort order: (vehicle, wave, strategy, seed)."""
    return row["vehicle"], row["wave"], row["strategy"], row["seed"]


def format_row(row: Mapping[str, Any]) -> dict[str, str]:
    """One episode as episodes.csv writes it: floats to 6 significant digits (NaN empty), booleans as 0/1."""
    text = {}
    for name, value in row.items():
        if isinstance(value, float):
            text[name] = "" if math.isnan(value) else f"{value:.6g}"
        else:
            text[name] = str(int(value)) if isinstance(value, bool) else str(value)
    return text


def parse_row(text: Mapping[str, str]) -> dict[str, Any]:
    """One episodes.csv row as typed values (KeyError, TypeError or ValueError for a row that is not one)."""
    row: dict[str, Any] = {}
    for name in EPISODE_FIELDS:
        value = text[name]
        if name in TEXT_FIELDS:
            row[name] = value
        elif name in INT_FIELDS:
            row[name] = int(value)
        elif name in BOOL_FIELDS:
            row[name] = value in ("1", "True")
        else:
            row[name] = float(value) if value else float("nan")
    return row


def write_sorted(path: Path, rows: Iterable[Mapping[str, Any]]) -> None:
    """Replace the file atomically with these rows, sorted by key."""
    with atomic.atomic_open(path, newline="") as out:
        writer = csv.DictWriter(out, fieldnames=EPISODE_FIELDS)
        writer.writeheader()
        writer.writerows(format_row(row) for row in sorted(rows, key=key))


class Appender:
    """Whole rows appended and flushed as they finish, so that an interrupt keeps every finished episode."""

    def __init__(self, handle: IO[str]) -> None:
        self._handle = handle
        self._writer = csv.DictWriter(handle, fieldnames=EPISODE_FIELDS)

    def append(self, rows: list[dict]) -> list[dict[str, Any]]:
        """Write the rows; returns them as they read back from the file (rounded as written)."""
        text = [format_row(row) for row in rows]
        self._writer.writerows(text)
        self._handle.flush()
        return [parse_row(line) for line in text]


@contextmanager
def appending(path: Path) -> Iterator[Appender]:
    """An Appender on the file (which write_sorted has started)."""
    with open(path, "a", newline="") as handle:
        yield Appender(handle)


def read_lines(path: Path) -> Iterator[tuple[int, dict[str, str]]]:
    """(line number, raw row) of every whole line of the file; a last line an interrupt cut short is left out."""
    text = path.read_text()
    if not text.endswith("\n"):
        text = text[: text.rfind("\n") + 1]
    yield from enumerate(csv.DictReader(text.splitlines()), start=2)
