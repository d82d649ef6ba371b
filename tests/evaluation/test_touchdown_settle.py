"""Touchdown beyond the first contact (issue 27): the second after it in MuJoCo with real gear contact, tipped_over
and peak_rebound in episodes.csv, "landed upright" in the summary, and the paper's success left as it was."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner
from wavelander.cli.main import app

from wavelander.config import compose
from wavelander.config.presets import cell_configs
from wavelander.config.settle import SettleConfig
from wavelander.evaluation.grid import run_grid
from wavelander.evaluation.metrics import summarise_cell
from wavelander.evaluation.settle import Settler
from wavelander.landing.attitude import quat_from_roll_pitch
from wavelander.motion.drift import deck_drift
from wavelander.sim.vehicle import load_vehicle

DT = 0.002


@pytest.fixture(scope="module")
def cf2():
    """A Settler for CF2 over a level, still pad, and the gear point's depth below the body origin."""
    config = compose(["vehicle=cf2"])
    vehicle = load_vehicle(config.vehicle, DT)
    settler = Settler(SettleConfig(), config.vehicle, vehicle, DT, 0.5, 0.05)
    return settler, -vehicle.gear_point[2]


def settle(settler, depth: float, roll: float = 0.0, up: float = 0.0, height: float = 0.0, deck: str = "none") -> dict:
    """Settle a CF2 whose gear point is `height` above a level pad, rolled by `roll`, moving up at `up`, the pad
    still or moving as disturbance=`deck` (the vehicle moving with it)."""
    drift = deck_drift(compose([f"disturbance={deck}"]).eval.disturbance)
    qpos = np.r_[0.0, 0.0, depth + height, quat_from_roll_pitch(np.array([roll]), np.array([0.0]))[0]]
    qvel = np.r_[drift.velocity_at(0.0), up, 0.0, 0.0, 0.0]
    pose = np.zeros((400, 3))
    return settler(qpos, qvel, pose, np.zeros_like(pose), 0, 5, drift, DT)


def test_a_level_touchdown_on_a_level_pad_stays_upright(cf2) -> None:
    found = settle(*cf2)
    assert found["tipped_over"] is False
    assert 0.0 <= found["peak_rebound"] < 0.005


def test_a_vehicle_on_its_side_has_tipped_over(cf2) -> None:
    assert settle(*cf2, roll=np.radians(60.0), height=0.03)["tipped_over"] is True


def test_a_bounce_that_comes_down_again_counts_as_tipped_over(cf2) -> None:
    found = settle(*cf2, up=0.6)
    assert found["tipped_over"] is True
    assert found["peak_rebound"] > 0.01


@pytest.mark.parametrize("deck", ["drift_0.2", "ship_3ms"])
def test_a_level_touchdown_on_a_moving_deck_stays_upright(cf2, deck: str) -> None:
    """A vehicle that lands level moving with the deck stays upright on it, at a USV's drift or a ship's speed:
    the settle model carries the deck's velocity, which a kinematic pad's contacts cannot see."""
    settler, depth = cf2
    result = settle(settler, depth, deck=deck)
    assert not result["tipped_over"]
    assert result["peak_rebound"] < 0.005


def test_landed_upright_leaves_out_successes_that_tipped_over() -> None:
    row = {"landed": True, "theta_td": 0.05, "impact_speed": 0.3, "lateral_offset": 0.0, "time_to_touchdown": 5.0}
    row |= {"touchdown_normal_speed": 0.3, "touchdown_tangential_speed": 0.01}
    row |= {"max_pad_tilt": 0.1, "retreats": 0, "command_change": 0.0, "contact": "gear"}
    rows = [{**row, "success": True, "tipped_over": tipped} for tipped in (False, False, True)]
    rows.append({**row, "success": False, "tipped_over": False})
    cell = summarise_cell(rows)
    assert cell["success_rate"] == 0.75 and cell["upright_rate"] == 0.5 and cell["tipped_over"] == 1


def test_episodes_csv_has_the_settle_columns_and_the_papers_success_is_unchanged(tmp_path: Path) -> None:
    def run(extra: list[str]) -> list[dict]:
        overrides = ["eval.seeds=3", "eval.strategies=[constant]", "eval.vehicles=[cf2]", "eval.waves=[30deg]"]
        overrides += extra
        out = tmp_path / str(len(extra))
        out.mkdir()
        config = compose(overrides)
        run_grid(config, *cell_configs(config, overrides), out)
        return list(csv.DictReader((out / "episodes.csv").open()))

    settled, bare = run([]), run(["eval.settle.duration_s=0"])
    assert {"tipped_over", "peak_rebound", "impact_speed"} <= set(settled[0])
    assert all(r["peak_rebound"] != "" for r in settled if r["landed"] == "1")
    paper = ("seed", "landed", "success", "theta_td", "impact_speed", "time_to_touchdown")
    assert [[r[k] for k in paper] for r in settled] == [[r[k] for k in paper] for r in bare]


@pytest.mark.parametrize(
    ("arg", "expected"),
    [
        ("eval.settle.tip_over_deg=0", "eval.settle.tip_over_deg"),
        ("eval.settle.idle_fraction=2", "eval.settle.idle_fraction"),
        ("eval.energy_gate.window_s=5", "eval.energy_gate.window_s"),
    ],
)
def test_bad_settle_or_gate_settings_are_one_line_and_non_zero(arg: str, expected: str) -> None:
    result = CliRunner().invoke(app, ["eval", arg, "--dry-run"])
    assert result.exit_code != 0 and expected in result.output and "Traceback" not in result.output
    assert len([line for line in result.output.splitlines() if line.startswith("error:")]) == 1
