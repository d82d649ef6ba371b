"""Labels say what they show: a sweep folder keeps its values apart, waves.png says how many realisations it draws."""

from __future__ import annotations

from pathlib import Path

import pytest

import wavelander.stages.waves as waves
from wavelander.ablation.plan import sweep_dir
from wavelander.ablation.sweep import expand
from wavelander.config import compose
from wavelander.runtime.registry import run_stage


def test_a_sweep_folder_keeps_its_values_apart() -> None:
    sweep = expand(["reward.sigma_theta=0.02,0.012"])
    name = sweep_dir(compose(list(sweep.fixed)), sweep).name
    assert "reward.sigma_theta-0.012_0.02" in name, name


def test_waves_png_says_how_many_of_the_realisations_it_draws(
    tmp_path: Path, isolated: list[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    drawn: list[tuple[str, int]] = []
    monkeypatch.setattr(waves, "plot_trajectories", lambda t, title, path, calm, shown: drawn.append((title, shown)))
    config = compose([*isolated, "waves.seeds=20", "waves.duration_s=1", "tracking.enabled=false"])
    run_stage("waves", config, [], run_dir=tmp_path / "w")
    ((title, shown),) = drawn
    assert shown == 4 and "4 of 20 realisations" in title


def test_an_export_run_is_named_after_its_whole_source_run(tmp_path: Path) -> None:
    import yaml
    from helpers.checkpoints import write_checkpoint
    from typer.testing import CliRunner
    from wavelander.cli.main import app

    checkpoint = tmp_path / "20260101-000000-train_wave-40deg_reward.sigma_theta-0.02_ppo.max_iterations-30"
    checkpoint = checkpoint / "checkpoints" / "model_29.pt"
    write_checkpoint(checkpoint, iteration=29)
    result = CliRunner().invoke(app, ["export", str(checkpoint), f"output_dir={tmp_path}", "--dry-run"])
    assert result.exit_code == 0, result.output
    assert yaml.safe_load(result.stdout)["run_name"] == f"export_{checkpoint.parents[1].name}_model_29"


def test_a_plan_refusal_names_the_preset_that_differs(tmp_path: Path) -> None:
    from wavelander.errors import ConfigError
    from wavelander.evaluation import resume

    before = {"eval.name": "paper", "eval.seeds": 100, **{f"cells.vehicles.x2.k{i}": i for i in range(100)}}
    after = {"eval.name": "default", "eval.seeds": 3, **{f"cells.vehicles.x2.k{i}": -i for i in range(100)}}
    resume.write_plan(tmp_path, before)
    with pytest.raises(ConfigError) as raised:
        resume.check_same_plan(tmp_path, after)
    line = raised.value.one_line()
    assert "(eval preset: paper there, default here and 100 more setting(s))" in line, line
    assert f"wavelander eval resume={tmp_path}, which restores them" in line
