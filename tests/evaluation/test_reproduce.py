"""`wavelander reproduce`: the paper grid with a policy, side by side with the paper's table; --extended."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest
from helpers.policies import write_policy
from typer.testing import CliRunner
from wavelander.cli.main import app

from wavelander.config.presets import tuned_strategy
from wavelander.evaluation.reproduction import PAPER_TABLE, comparison


def _summary(ours: float, base: float, p: float) -> dict:
    cell = {"vehicle": "cf2", "wave": "30deg", "success_ci95": [0.0, 1.0]}
    return {
        "vehicles": ["cf2"],
        "waves": ["30deg"],
        "cells": [
            {**cell, "strategy": "constant", "success_rate": base},
            {**cell, "strategy": "wavelander", "success_rate": ours, "mcnemar_vs_constant": {"p_value": p}},
        ],
    }


def test_comparison_sets_margins_against_the_papers() -> None:
    (row,) = comparison(_summary(0.70, 0.30, 0.001))
    assert row["paper_wavelander"] == PAPER_TABLE[("wavelander", "cf2")]["30deg"] == 0.66
    assert row["paper_constant"] == 0.33
    assert abs(row["margin"] - 0.40) < 1e-12 and abs(row["paper_margin"] - 0.33) < 1e-12
    assert row["beats_constant"] and row["margin_at_least_papers"]
    (weak,) = comparison(_summary(0.40, 0.30, 0.2))
    assert not weak["beats_constant"] and not weak["margin_at_least_papers"]


def test_reproduce_writes_the_side_by_side_table(tmp_path: Path, isolated: list[str]) -> None:
    policy = write_policy(tmp_path / "policy")
    grid = ["eval.vehicles=[cf2]", "eval.waves=[30deg]"]
    result = CliRunner().invoke(app, ["reproduce", *isolated, *grid, "--seeds", "3", "--policy", str(policy)])
    assert result.exit_code == 0, result.output
    assert result.output.count("Reproduction of the paper's Table II") == 1  # one table printed: not the grid's too
    assert "Percentage of landings" not in result.output
    run = next((tmp_path / "reproduce").iterdir())
    assert f"WaveLander flew `{policy}`, not the shipped policy." in (run / "table.md").read_text()
    table = (run / "reproduction.md").read_text()
    assert "| CF2 | 30deg |" in table and "33%" in table and "66%" in table
    rows = json.loads((run / "reproduction.json").read_text())
    assert rows[0]["vehicle"] == "cf2" and rows[0]["paper_margin"] is not None
    for name in ("episodes.csv", "summary.json", "theta_td_bins.png", "theta_td_cdf.png", "policy_behaviour.png"):
        assert (run / name).exists(), name


@pytest.mark.slow
def test_reproduce_extended_reports_every_strategy_against_the_oracle_and_the_tuned_rule(
    tmp_path: Path, isolated: list[str]
) -> None:
    policy = write_policy(tmp_path / "policy")
    strategies = "eval.strategies=[wavelander,constant,wait_calm,oracle]"
    grid = ["eval.vehicles=[cf2]", "eval.waves=[30deg,ship_ss4]", strategies]
    arguments = ["reproduce", "--extended", *isolated, *grid, "--seeds", "2", "--policy", str(policy)]
    result = CliRunner().invoke(app, arguments)
    assert result.exit_code == 0, result.output
    run = next((tmp_path / "reproduce").iterdir())
    table = (run / "extended.md").read_text()
    assert "| CF2 | ship_ss4 |" in table and "oracle" in table and "x p=" in table
    assert "| oracle 0.5 s | oracle 1 s | oracle 2 s | oracle 4 s | oracle (full) |" in table
    tuned = table.split("## Against the tuned rules")[1].split("##")[0]
    assert "| CF2 | 30deg | wait_calm |" in tuned and "| CF2 | ship_ss4 | wait_calm |" in tuned and " p=" in tuned
    flown = json.loads((run / "wait_calm_tuned_cf2" / "summary.json").read_text())
    assert flown["parameters"] == dataclasses.asdict(tuned_strategy("wait_calm", "cf2"))
    assert flown["strategies"] == ["wait_calm"]
    assert flown["cells"][0]["mcnemar_policy_vs_tuned"]["pairs"] == 2
    realistic = table.split("## Realistic vehicles (")[1].split("##")[0]
    assert (
        "| wavelander | CF2_REALISTIC | 30deg |" in realistic and "ship_ss4" not in realistic and " pts |" in realistic
    )
    assert "| CF2_REALISTIC | 30deg | wait_calm |" in table.split("against the tuned rules of their base vehicle")[1]
    for deck in ("drift_0.2", "usv_1ms", "ship_3ms"):
        assert f"## Moving deck: {deck}" in table
    grids = ("wait_calm_tuned_cf2", "oracle_horizon_1s", "disturbance_mass_heavy", "vehicles_realistic")
    for grid in (*grids, "wait_calm_tuned_cf2_realistic", "deck_ship_3ms"):  # each its own table, figures
        assert {"table.md", "theta_td_bins.png", "theta_td_cdf.png"} <= {p.name for p in (run / grid).iterdir()}
