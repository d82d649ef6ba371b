"""Range-checked dataclass fields and the validator that walks a composed config.

OmegaConf checks types on merge but not ranges; a value that parses but means nothing physically
(a negative scale, a bound above 90 degrees) is refused here, with the full key and the valid range.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import field
from typing import Any

from wavelander.errors import ConfigError


def bounded(
    default: Any,
    *,
    gt: float | None = None,
    ge: float | None = None,
    lt: float | None = None,
    le: float | None = None,
) -> Any:
    """A dataclass field whose numeric value (or every element of a list value) must lie in a range."""
    metadata = {"gt": gt, "ge": ge, "lt": lt, "le": le}
    if isinstance(default, list):
        return field(default_factory=lambda: list(default), metadata=metadata)
    return field(default=default, metadata=metadata)


def describe_range(meta: Mapping[str, Any]) -> str:
    """Human-readable range of a bounded field, e.g. 'in (0, 90)' or '>= 0'."""
    lo = f"({meta['gt']}" if meta.get("gt") is not None else f"[{meta['ge']}" if meta.get("ge") is not None else None
    hi = f"{meta['lt']})" if meta.get("lt") is not None else f"{meta['le']}]" if meta.get("le") is not None else None
    if lo and hi:
        return f"in {lo}, {hi}"
    if lo:
        return ("> " if lo[0] == "(" else ">= ") + lo[1:]
    if hi:
        return ("< " if hi[-1] == ")" else "<= ") + hi[:-1]
    return "any value"


def _in_range(value: float, meta: Mapping[str, Any]) -> bool:
    if not math.isfinite(value):
        return False
    checks = (
        (meta.get("gt"), lambda b: value > b),
        (meta.get("ge"), lambda b: value >= b),
        (meta.get("lt"), lambda b: value < b),
        (meta.get("le"), lambda b: value <= b),
    )
    return all(bound is None or ok(bound) for bound, ok in checks)


def validate(config: Any, prefix: str = "") -> None:
    """Raise ConfigError for the first field out of its range or the first failed cross-field check."""
    for f in dataclasses.fields(config):
        key = f"{prefix}{f.name}"
        value = getattr(config, f.name)
        if dataclasses.is_dataclass(value):
            validate(value, prefix=f"{key}.")
            continue
        if not any(f.metadata.get(k) is not None for k in ("gt", "ge", "lt", "le")):
            continue
        values = value if isinstance(value, (list, tuple)) else [value]
        for v in values:
            if isinstance(v, (int, float)) and not isinstance(v, bool) and not _in_range(float(v), f.metadata):
                raise ConfigError(
                    f"{key}={value} is out of range: it must be {describe_range(f.metadata)}",
                    fix=f"set {key} to a value {describe_range(f.metadata)}",
                )
    check = getattr(config, "check", None)
    if check is not None:
        problem = check()
        if problem is not None:
            keys, message = problem
            raise ConfigError(
                f"{', '.join(prefix + k for k in keys)}: {message}",
                fix=f"adjust {' or '.join(prefix + k for k in keys)}",
            )
