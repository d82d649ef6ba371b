"""The command line as a user meets it: fast help, dry runs, one-line errors with non-zero exits, waves."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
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
        (["eval", "vehicle=nope"], "choose one of vehicle: cf2, cf2_realistic, x2, x2_realistic"),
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
    recorded = yaml.safe_load((out / "config.yaml").read_text())
    assert recorded["waves"] == {"seeds": 6, "duration_s": 10.0}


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


def test_policy_paths_with_equals_signs_reach_the_config(tmp_path: Path) -> None:
    from helpers.policies import write_policy

    policy = write_policy(tmp_path / "runs" / "a=b,c")
    result = runner.invoke(app, ["eval", "--policy", str(policy), "--dry-run"])
    assert result.exit_code == 0, result.output
    assert f"policy: {policy}" in result.output


def test_training_on_an_evaluation_only_motion_is_refused(isolated: list[str]) -> None:
    result = runner.invoke(app, ["train", *isolated, "wave=ship_ss4"])
    assert result.exit_code != 0
    assert "evaluation-only motion" in result.output and "Traceback" not in result.output


def _dry_run(args: list[str]) -> dict:
    result = runner.invoke(app, [*args, "--dry-run"])
    assert result.exit_code == 0, result.output
    return yaml.safe_load(result.output)


def test_fly_connect_reaches_the_composed_config() -> None:
    assert _dry_run(["fly", "--connect", "udpin:1.2.3.4:9"])["deploy"]["connect"] == "udpin:1.2.3.4:9"


@pytest.mark.parametrize(
    ("args", "path", "expected"),
    [
        (
            ["fly", "--arm", "--failsafe", "hold", "--policy", "{tmp}/p/policy.pt"],
            "deploy",
            {"arm": True, "failsafe": "hold"},
        ),
        (
            ["fly", "--camera", "/dev/video2", "--autopilot", "px4"],
            "deploy",
            {"camera": "/dev/video2", "autopilot": "px4"},
        ),
        (
            ["sim-mavlink", "--with-node", "--latency", "0.05", "--loss", "0.1"],
            "deploy.sim",
            {"with_node": True, "latency_s": 0.05, "loss": 0.1},
        ),
        (
            ["sim-mavlink", "--perception", "apriltag", "--connect", "udpout:h:1"],
            "deploy.sim",
            {"perception": "apriltag", "connect": "udpout:h:1"},
        ),
        (
            ["render", "--episodes", "3", "--perception", "apriltag", "--fps", "10", "--width", "64", "--height", "48"],
            "deploy.render",
            {"episodes": 3, "perception": "apriltag", "fps": 10, "width": 64, "height": 48},
        ),
        (["eval-perception", "--seeds", "3"], "deploy", {"perception_seeds": 3}),
        (["waves", "--seeds", "4", "--duration", "2.5"], "waves", {"seeds": 4, "duration_s": 2.5}),
        (["export", "{tmp}/run it's/model_1.pt"], "export", {"source": "{tmp}/run it's/model_1.pt"}),
        (["reproduce", "--seeds", "5", "--extended"], "eval", {"seeds": 5, "name": "extended"}),
    ],
)
def test_every_flag_is_a_config_override(tmp_path: Path, args: list[str], path: str, expected: dict) -> None:
    from helpers.checkpoints import write_checkpoint
    from helpers.policies import TinyPolicy, save_policy

    save_policy(tmp_path / "p", TinyPolicy())  # paths are checked before a run (and a dry run) starts: they must exist
    write_checkpoint(tmp_path / "run it's" / "model_1.pt")
    args = [a.format(tmp=tmp_path) for a in args]
    expected = {k: v.format(tmp=tmp_path) if isinstance(v, str) else v for k, v in expected.items()}
    section = _dry_run(args)
    for key in path.split("."):
        section = section[key]
    assert {k: section[k] for k in expected} == expected


@pytest.mark.parametrize(
    ("args", "key"),
    [
        (["render", "--perception", "nope"], "deploy.render.perception"),
        (["fly", "--failsafe", "dive"], "deploy.failsafe"),
    ],
)
def test_flag_values_are_range_checked_like_overrides(args: list[str], key: str) -> None:
    result = runner.invoke(app, [*args, "--dry-run"])
    assert result.exit_code != 0
    assert key in result.output and "Traceback" not in result.output
