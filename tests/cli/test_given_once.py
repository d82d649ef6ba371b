"""A run's settings are given once: a flag and its override disagreeing, or a sweep given to a command that runs
once, is a one-line error naming both (before any work), not a silent winner."""

from __future__ import annotations

from typer.testing import CliRunner
from wavelander.cli.main import app

runner = CliRunner()


def test_a_flag_and_its_override_with_two_values_are_refused(isolated: list[str]) -> None:
    result = runner.invoke(app, ["eval", "--dry-run", *isolated, "--seeds", "7", "eval.seeds=5"])
    assert result.exit_code != 0
    assert "error: eval.seeds is given twice, as 7 and as 5" in result.output
    assert "fix: give eval.seeds once, as its flag or as eval.seeds=" in result.output


def test_the_same_value_twice_is_no_conflict(isolated: list[str]) -> None:
    result = runner.invoke(app, ["eval", "--dry-run", *isolated, "--seeds", "7", "eval.seeds=7"])
    assert result.exit_code == 0, result.output
    assert "seeds: 7" in result.output


def test_a_sweep_given_to_train_points_at_ablate(isolated: list[str]) -> None:
    result = runner.invoke(app, ["train", "--dry-run", *isolated, "reward.sigma_theta=0.02,0.012"])
    assert result.exit_code != 0
    assert "reward.sigma_theta=0.02,0.012 is a sweep (several values), and this command runs once" in result.output
    assert "fix: give one value, or sweep it with `wavelander ablate reward.sigma_theta=0.02,0.012`" in result.output
