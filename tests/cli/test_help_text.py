"""Help that tells the truth: each command's --policy help names the policy that command flies by default, flags
show no value type, the config groups and their presets are listed, --grid names its choices."""

from __future__ import annotations

import re

import pytest
from typer.testing import CliRunner
from wavelander.cli.main import app

runner = CliRunner()


def help_text(command: str) -> str:
    result = runner.invoke(app, [command, "--help"], env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    return re.sub(r"[\s│]+", " ", result.output)


@pytest.mark.parametrize("command", ["fly", "reproduce"])
def test_commands_that_fly_only_what_they_are_given_say_the_shipped_policy_is_their_default(command: str) -> None:
    text = help_text(command)
    assert "or any ONNX policy file" in text and "default: the shipped one, never an export not given" in text


@pytest.mark.parametrize("command", ["eval", "render", "sim-mavlink"])
def test_commands_that_search_output_dir_say_so(command: str) -> None:
    assert "default: the newest export under output_dir, else shipped" in help_text(command)


COMMANDS = ["train", "eval", "export", "ablate", "tune", "reproduce", "waves", "fly", "sim-mavlink", "render"]


@pytest.mark.parametrize("command", [*COMMANDS, "eval-perception", "ui"])
def test_flags_show_no_value_type(command: str) -> None:
    result = runner.invoke(app, [command, "--help"], env={"COLUMNS": "200"})
    flags = [line for line in result.output.splitlines() if "--dry-run" in line or "--help " in line]
    assert len(flags) == 2 and "<bool>" not in result.output, result.output


def test_the_top_level_help_shows_no_value_type_beside_its_flags() -> None:
    result = runner.invoke(app, ["--help"], env={"COLUMNS": "200"})
    assert "--version" in result.output and "<bool>" not in result.output


@pytest.mark.parametrize("command", [*COMMANDS, None])
def test_help_lists_every_config_group_with_its_presets(command: str | None) -> None:
    result = runner.invoke(app, [command, "--help"] if command else ["--help"], env={"COLUMNS": "400"})
    text = re.sub(r" *\n *", "\n", re.sub(r"[ │]+", " ", result.output))
    assert "Config groups and their presets" in text
    assert "\nvehicle: cf2, cf2_realistic, x2, x2_realistic\n" in text
    assert "\neval/wait_calm: tuned_cf2, tuned_x2\n" in text
    for group in ("wave", "reward", "curriculum", "ppo", "eval", "disturbance", "experiment"):
        assert f"\n{group}: " in text


def test_grid_help_names_its_choices() -> None:
    assert "--grid <str> Evaluation preset to run (eval=): default, extended, paper, tilt_sweep" in help_text("eval")
