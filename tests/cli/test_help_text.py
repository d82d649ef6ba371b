"""Help that tells the truth: each command's --policy help names the policy that command flies by default."""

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
