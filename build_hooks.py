"""setuptools build hooks (pyproject.toml's cmdclass): a wheel built from a git checkout, or from an sdist made in
one, records the commit it was built from in wavelander/build_commit.json, so that an installed package
(`pip install .` from a clone) traces its runs to their code (wavelander.runtime.provenance). Editable installs
read git at run time instead. MANIFEST.in ships this file in the sdist."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

from setuptools.command.build_py import build_py
from setuptools.command.sdist import sdist

ROOT = Path(__file__).resolve().parent
RECORD = "build_commit.json"
"""The record's name inside the wavelander package (provenance.BUILD_RECORD)."""


def work_tree_state(top: Path) -> tuple[str, bool] | None:
    """wavelander.runtime.git_tree.work_tree_state, loaded from its file: the package cannot be imported while it
    is being built (its dependencies need not be installed yet)."""
    spec = importlib.util.spec_from_file_location("git_tree", ROOT / "wavelander" / "runtime" / "git_tree.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.work_tree_state(top)


def write_record(package: Path, state: tuple[str, bool] | None) -> None:
    """The checkout's commit and dirty flag into package/RECORD; nothing outside a git checkout (an sdist's record,
    if it has one, then ships as package data)."""
    if state is not None:
        commit, dirty = state
        (package / RECORD).write_text(json.dumps({"git_commit": commit, "git_dirty": dirty}) + "\n")


class BuildPyWithCommit(build_py):
    """setuptools' build_py, then the commit record in the built package."""

    def run(self) -> None:
        """Build the packages, then write the record (not for an editable install)."""
        super().run()
        if not self.editable_mode:
            write_record(Path(self.build_lib) / "wavelander", work_tree_state(ROOT))


class SdistWithCommit(sdist):
    """setuptools' sdist, with the commit record in the release tree's package."""

    def make_release_tree(self, base_dir: str, files: list[str]) -> None:
        """Lay out the sdist's files, then write the record among them (the state read first: the release tree is
        laid out inside the checkout, where it would count as an uncommitted change)."""
        state = work_tree_state(ROOT)
        super().make_release_tree(base_dir, files)
        write_record(Path(base_dir) / "wavelander", state)
