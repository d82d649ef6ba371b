"""Every preset in conf/ composes into a valid config under its own name, and the files its comments name exist."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from wavelander.config.compose import GROUPS, available_options, compose, config_dir

ROOT = Path(__file__).resolve().parents[2]
PRESETS = [(group, option) for group in GROUPS for option in available_options(group)]


def test_every_group_has_presets() -> None:
    assert {group for group, _ in PRESETS} == set(GROUPS)


@pytest.mark.parametrize(("group", "option"), PRESETS, ids=[f"{g}={o}" for g, o in PRESETS])
def test_every_preset_composes_under_its_own_name(group: str, option: str) -> None:
    config = compose([f"{group}={option}"])
    if "/" in group:  # a nested group (eval/wait_calm) sets a strategy's parameters and has no name of its own
        path = group.split("/")
        assert getattr(getattr(config, path[0]), path[1]) != getattr(getattr(compose([]), path[0]), path[1])
        return
    node = {"eval": config.eval, "disturbance": config.eval.disturbance}.get(group, getattr(config, group, None))
    if group != "experiment":  # a recipe sets keys of several groups and has no name of its own
        assert node.name == option


def named_paths(text: str) -> list[str]:
    """The repository paths a YAML comment names (wavelander/..., a trailing full stop dropped)."""
    return [m.rstrip(".") for m in re.findall(r"wavelander/[\w/.-]+", text)]


def test_the_path_finder_sees_paths_at_the_end_of_a_sentence() -> None:
    assert named_paths("# see wavelander/motion/spectrum.py. And wavelander/sim/assets/") == [
        "wavelander/motion/spectrum.py",
        "wavelander/sim/assets/",
    ]


def test_every_file_a_preset_names_exists() -> None:
    named = {
        (preset.relative_to(config_dir()).as_posix(), path)
        for preset in config_dir().rglob("*.yaml")
        for path in named_paths(preset.read_text())
    }
    assert named, "the presets name no file: the check would pass vacuously"
    assert {(preset, path) for preset, path in named if not (ROOT / path).exists()} == set()


def test_the_reference_table_lists_every_preset() -> None:
    rows = re.findall(
        r"^\| `([\w/]+)` \| (.+?) \|", (ROOT / "docs" / "reference" / "cli.md").read_text(), flags=re.MULTILINE
    )
    listed = {group: set(re.findall(r"`([\w.]+)`", cell)) for group, cell in rows if group in GROUPS}
    assert listed == {group: set(available_options(group)) for group in GROUPS}
