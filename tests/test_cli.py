"""The command line as a user meets it: fast help, dry runs, one-line errors with non-zero exits, waves."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner
from wavelander.cli.main import app

runner = CliRunner()


def test_help_is_fast_and_imports_no_heavy_library() -> None:
    code = (
        "import sys; from typer.testing import CliRunner; from wavelander.cli.main import app; "
        "result = CliRunner().invoke(app, ['--help']); assert result.exit_code == 0, result.output; "
        "heavy = [m for m in ('torch', 'mujoco', 'mlflow', 'hydra') if m in sys.modules]; "
        "assert not heavy, heavy"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)


def test_version() -> None:
    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0 and "wavelander" in result.output


def test_dry_run_prints_the_composed_config_and_does_no_work(tmp_path: Path) -> None:
    result = runner.invoke(app, ["eval", f"output_dir={tmp_path}", "wave=60deg", "--seeds", "7", "--dry-run"])
    assert result.exit_code == 0, result.output
    assert "tilt_bound_deg: 60.0" in result.output and "seeds: 7" in result.output
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["eval", "vehicle=nope"], "choose one of vehicle: cf2, x2"),
        (["eval", "reward.sigma_theta=abc"], "reward.sigma_theta"),
        (["eval", "wave.tilt_bound_deg=120"], "wave.tilt_bound_deg"),
        (["eval", "wave.freq_min_hz=3"], "wave.freq_min_hz"),
        (["eval", "device=cuda:x"], "device"),
    ],
)
def test_bad_input_is_one_line_and_non_zero(args: list[str], expected: str) -> None:
    result = runner.invoke(app, [*args, "--dry-run"])
    assert result.exit_code != 0
    assert expected in result.output
    assert "Traceback" not in result.output
    assert len([line for line in result.output.splitlines() if line.startswith("error:")]) == 1


def test_waves_prints_statistics_and_writes_a_figure(tmp_path: Path, isolated: list[str]) -> None:
    out = tmp_path / "waves"
    result = runner.invoke(
        app, ["waves", *isolated, "wave=40deg", "--seeds", "6", "--duration", "10", "--out", str(out)]
    )
    assert result.exit_code == 0, result.output
    stats = json.loads((out / "waves.json").read_text())
    assert stats["seeds"] == 6 and 0.0 < stats["calm_fraction"] < 1.0
    assert stats["tilt_max_deg"] >= stats["roll_max_deg"]
    assert (out / "waves.png").stat().st_size > 10_000
    assert "calm_fraction" in result.output


def test_waves_for_a_seed_are_reproducible(tmp_path: Path, isolated: list[str]) -> None:
    outputs = []
    for name in ("a", "b"):
        runner.invoke(
            app, ["waves", *isolated, "seed=3", "--seeds", "4", "--duration", "5", "--out", str(tmp_path / name)]
        )
        outputs.append(json.loads((tmp_path / name / "waves.json").read_text()))
    assert outputs[0] == outputs[1]


def test_every_registered_stage_is_built() -> None:
    from wavelander.runtime.registry import STAGES, resolve

    for name in STAGES:
        assert callable(resolve(name)), name


def test_policy_paths_with_equals_signs_reach_the_config() -> None:
    result = runner.invoke(app, ["eval", "--policy", "runs/a=b,c/policy.pt", "--dry-run"])
    assert result.exit_code == 0, result.output
    assert "policy: runs/a=b,c/policy.pt" in result.output


def test_training_on_an_evaluation_only_motion_is_refused(isolated: list[str]) -> None:
    result = runner.invoke(app, ["train", *isolated, "wave=ship_ss4"])
    assert result.exit_code != 0
    assert "evaluation-only motion" in result.output and "Traceback" not in result.output
