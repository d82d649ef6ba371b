"""One way to write a results file: into a temporary file beside it, then a rename, so that an interrupt or a
full disk never leaves a truncated file where a complete one was (or would have been)."""

from __future__ import annotations

import json
import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Any


@contextmanager
def atomic_open(path: str | Path, mode: str = "w", newline: str | None = None) -> Iterator[IO[Any]]:
    """A handle on a temporary file that replaces `path` only when the block completes without an exception."""
    path = Path(path)
    temporary = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        with open(temporary, mode, newline=newline) as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(temporary, path)
    finally:
        temporary.unlink(missing_ok=True)


def write_text(path: str | Path, text: str) -> None:
    """Replace the file at path with text, atomically."""
    with atomic_open(path) as handle:
        handle.write(text)


def write_bytes(path: str | Path, data: bytes) -> None:
    """Replace the file at path with data, atomically."""
    with atomic_open(path, "wb") as handle:
        handle.write(data)


def write_json(path: str | Path, payload: Any) -> None:
    """Replace the file at path with payload as indented JSON, atomically."""
    write_text(path, json.dumps(payload, indent=2))
