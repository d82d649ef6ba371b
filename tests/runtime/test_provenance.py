"""Provenance says what it knows: an installed package records its version and an unknown commit (never the
commit of a git repository the install sits in), and ablation cells import the same wavelander as their sweep."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from helpers.installed import install_non_editable

import wavelander
from wavelander.runtime.launcher import run_children

ROOT = Path(__file__).resolve().parents[2]
PROBE = (
    "import json, sys; sys.path.insert(0, sys.argv[1]); from wavelander.runtime import provenance; "
    "print(json.dumps(provenance.provenance([])))"
)


def test_the_source_tree_records_its_commit() -> None:
    """The checkout's own package, whether this session imports it (editable) or an installed copy (as CI)."""
    out = subprocess.run([sys.executable, "-c", PROBE, str(ROOT)], capture_output=True, text=True, check=True)
    origin = json.loads(out.stdout)
    assert len(origin["git_commit"]) == 40 and isinstance(origin["git_dirty"], bool)


def test_an_installed_package_inside_another_repository_records_an_unknown_commit(tmp_path: Path) -> None:
    subprocess.run(["git", "init", "-q", str(tmp_path)], check=True)
    site = tmp_path / "venv" / "site-packages"
    package = Path(wavelander.__file__).parent  # a copy of the package outside any work tree, as pip installs it,
    ignored = shutil.ignore_patterns("policies", "__pycache__", "build_commit.json")  # but with no build record
    shutil.copytree(package, site / "wavelander", ignore=ignored)
    out = subprocess.run([sys.executable, "-c", PROBE, str(site)], capture_output=True, text=True, check=True)
    origin = json.loads(out.stdout)
    assert origin["git_commit"].startswith("unknown (installed wavelander ") and origin["git_dirty"] is None


@pytest.mark.skipif(sys.version_info < (3, 11), reason="PYTHONSAFEPATH needs Python 3.11")
def test_sweep_children_do_not_import_a_wavelander_folder_in_the_working_directory(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    (tmp_path / "wavelander").mkdir()
    (tmp_path / "wavelander" / "__init__.py").write_text("")
    monkeypatch.chdir(tmp_path)
    found = tmp_path / "found.txt"
    code = f"import wavelander, pathlib; pathlib.Path({str(found)!r}).write_text(wavelander.__file__)"
    assert run_children([sys.executable, "-c", code]) == 0
    assert found.read_text() == wavelander.__file__


def test_a_package_built_from_a_clone_records_the_clones_commit_at_install(tmp_path: Path) -> None:
    """`git clone` then `pip install .` (not editable): the wheel carries the commit it was built from, and so does
    a wheel built from an sdist made in the clone."""
    clone = tmp_path / "clone"
    subprocess.run(["git", "clone", "--quiet", str(ROOT), str(clone)], check=True)
    head = subprocess.run(["git", "-C", str(clone), "rev-parse", "HEAD"], capture_output=True, text=True).stdout
    sdist = (
        subprocess.run(
            [
                sys.executable,
                "-c",
                "import sys; from setuptools import build_meta; print(build_meta.build_sdist(sys.argv[1]))",
                str(tmp_path / "dist"),
            ],
            cwd=clone,
            capture_output=True,
            text=True,
            check=True,
        )
        .stdout.strip()
        .splitlines()[-1]
    )
    for name, source in (("from-clone", clone), ("from-sdist", tmp_path / "dist" / sdist)):
        python = install_non_editable(source, tmp_path / name)
        out = subprocess.run([str(python), "-c", PROBE, ""], cwd=tmp_path, capture_output=True, text=True, check=True)
        origin = json.loads(out.stdout)
        assert (origin["git_commit"], origin["git_dirty"]) == (head.strip(), False), name
