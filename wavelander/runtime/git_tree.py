"""The commit and dirty flag of a git work tree, with the standard library alone: the run-time provenance reads
the package's own checkout with it, and the build hook (build_hooks.py, which cannot import the package) records
the commit a wheel is built from with it."""

from __future__ import annotations

import subprocess
from pathlib import Path


def work_tree_state(top: Path) -> tuple[str, bool] | None:
    """(HEAD commit, uncommitted changes?) when `top` is the top of a git work tree, else None: a folder that merely
    sits inside another repository (an install in a repository's venv) is not one."""
    try:
        found = git(top, "rev-parse", "--show-toplevel")
        if not found or Path(found).resolve() != top.resolve():
            return None
        return git(top, "rev-parse", "HEAD"), bool(git(top, "status", "--porcelain"))
    except (OSError, subprocess.SubprocessError):
        return None


def git(folder: Path, *args: str) -> str:
    """stdout of a git command run in folder ('' when git fails there)."""
    result = subprocess.run(["git", "-C", str(folder), *args], capture_output=True, text=True, timeout=10)
    return result.stdout.strip() if result.returncode == 0 else ""
