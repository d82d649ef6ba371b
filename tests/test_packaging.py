"""An installed (not only editable) wavelander ships every package and finds its configs."""

from __future__ import annotations

from pathlib import Path

import pytest

from wavelander.config.compose import config_dir

ROOT = Path(__file__).resolve().parents[1]


def test_every_source_package_is_declared_for_the_wheel() -> None:
    tomllib = pytest.importorskip("tomllib")
    declared = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = {"wavelander.conf"}
    for top in ("wavelander", "cli"):
        for init in (ROOT / top).rglob("__init__.py"):
            found.add(".".join(init.parent.relative_to(ROOT).parts))
    assert found == declared


def test_configs_are_found_through_the_package() -> None:
    assert (config_dir() / "config.yaml").exists()
    assert {p.name for p in config_dir().iterdir() if p.is_dir()} >= {"wave", "vehicle", "reward", "curriculum", "ppo"}
