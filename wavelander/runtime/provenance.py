"""What produced a run: command line, git commit and dirty flag, package versions."""

from __future__ import annotations

import getpass
import json
import platform
import sys
from importlib import metadata
from pathlib import Path

from wavelander.runtime.git_tree import work_tree_state
from wavelander.runtime.redact import redact

BUILD_RECORD = Path(__file__).resolve().parents[1] / "build_commit.json"
"""The commit an installed package was built from, written by the build hook (build_hooks.py at the repository's
top); a source checkout has none."""

PACKAGES = ("wavelander", "torch", "mujoco", "rsl-rl-lib", "mlflow", "hydra-core", "omegaconf", "numpy")
"""Distributions whose versions are recorded with every run."""


def git_state() -> tuple[str, bool | None]:
    """Commit of the source tree this package is imported from and whether it has uncommitted changes; for an
    installed package, the commit and flag its build recorded (BUILD_RECORD); else 'unknown' and None, never the
    commit of a git repository the install happens to sit in."""
    state = work_tree_state(Path(__file__).resolve().parents[2])
    if state is not None:
        return state
    try:
        record = json.loads(BUILD_RECORD.read_text())
        return str(record["git_commit"]), bool(record["git_dirty"])
    except (OSError, ValueError, KeyError, TypeError):
        return "unknown", None


def package_versions() -> dict[str, str]:
    """Installed version of each recorded distribution ('absent' where it is not installed)."""
    versions = {}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "absent"
    versions["python"] = platform.python_version()
    return versions


def user_name() -> str:
    """The login name of whoever started the run ('unknown' where the system cannot tell)."""
    try:
        return getpass.getuser()
    except (KeyError, OSError):
        return "unknown"


def provenance(argv: list[str] | None = None) -> dict[str, object]:
    """Everything needed to say what produced a run."""
    commit, dirty = git_state()
    argv = list(argv if argv is not None else sys.argv)
    return {
        "command": redact(" ".join(argv)),
        "source": redact(argv[0]) if argv else "wavelander",
        "user": user_name(),
        "git_commit": commit if dirty is not None else f"unknown (installed wavelander {_version()})",
        "git_dirty": dirty,
        "versions": package_versions(),
    }


def _version() -> str:
    try:
        return metadata.version("wavelander")
    except metadata.PackageNotFoundError:
        return "of unknown version"
