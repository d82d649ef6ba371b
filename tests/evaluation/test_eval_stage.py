"""`wavelander eval` end to end: outputs, MLflow, the paper grid's layout, bad input, interrupted grids."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
from helpers.policies import write_policy
from typer.testing import CliRunner
from wavelander.cli.main import app

import wavelander.evaluation.grid as grid
from wavelander.config import compose
from wavelander.config.presets import cell_configs
from wavelander.errors import ConfigError
from wavelander.runtime.registry import run_stage

runner = CliRunner()


def test_paper_grid_writes_table_figures_and_logs_to_mlflow(tmp_path: Path, isolated: list[str]) -> None:
    import mlflow

    policy = write_policy(tmp_path / "train", bias=-0.4)
    overrides = [
        *isolated,
        "eval=paper",
        "eval.seeds=2",
        f"eval.policy={policy}",
        "eval.traces=1",
        "eval.time_limit_s=10",
    ]
    run_dir = run_stage("evaluate", compose(overrides), overrides)
    with open(run_dir / "episodes.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 2 * 3 * 2 * 2
    assert {(r["vehicle"], r["wave"]) for r in rows} == {
        (v, w) for v in ("cf2", "x2") for w in ("30deg", "40deg", "60deg")
    }
    summary = json.loads((run_dir / "summary.json").read_text())
    assert len(summary["cells"]) == 12 and summary["sim_s_per_wall_s"] > 0
    assert all("mcnemar_vs_constant" in c for c in summary["cells"] if c["strategy"] == "wavelander")
    table = (run_dir / "table.md").read_text()
    for method in ("Constant descent (CF2)", "Constant descent (X2)", "WaveLander (CF2)", "WaveLander (X2)"):
        assert f"| {method} |" in table
    assert "| Method | 30deg | 40deg | 60deg |" in table
    assert f"WaveLander flew `{policy}`, not the shipped policy." in table
    for figure in ("theta_td_bins.png", "theta_td_cdf.png", "policy_behaviour.png"):
        assert (run_dir / figure).stat().st_size > 10_000
    with open(run_dir / "traces.csv", newline="") as handle:
        traced = {(r["vehicle"], r["wave"], r["strategy"], r["seed"]) for r in csv.DictReader(handle)}
    assert len(traced) == 12 and {t[3] for t in traced} == {"0"}
    client = mlflow.MlflowClient(isolated[1].split("=", 1)[1])
    run = client.search_runs(client.get_experiment_by_name("wavelander").experiment_id)[0]
    assert "cf2.30deg.constant.success_rate" in run.data.metrics
    artifacts = {a.path for a in client.list_artifacts(run.info.run_id)}
    assert {"episodes.csv", "summary.json", "table.md"} <= artifacts


def test_a_table_names_the_policy_file_only_when_it_is_not_the_shipped_one(tmp_path: Path) -> None:
    from wavelander.policies import shipped_policy
    from wavelander.stages.evaluate import named_policy

    assert (
        named_policy(str(shipped_policy())) is None and named_policy(str(shipped_policy().with_suffix(".onnx"))) is None
    )
    assert named_policy(None) is None
    assert named_policy(str(shipped_policy("paper"))) == str(shipped_policy("paper"))
    assert named_policy(str(tmp_path / "policy.pt")) == str(tmp_path / "policy.pt")


def test_listed_presets_keep_the_runs_other_overrides() -> None:
    overrides = ["eval=paper", "vehicle=x2", "vehicle.lateral_kp=2.5", "wave.ou_sigma_max=0.03"]
    vehicles, waves = cell_configs(compose(overrides), overrides)
    assert [v.name for v in vehicles] == ["cf2", "x2"] and all(v.lateral_kp == 2.5 for v in vehicles)
    assert [w.name for w in waves] == ["30deg", "40deg", "60deg"] and all(w.ou_sigma_max == 0.03 for w in waves)
    assert [w.tilt_bound_deg for w in waves] == [30.0, 40.0, 60.0]


def test_unknown_strategy_is_refused_before_any_episode(tmp_path: Path) -> None:
    config = compose(["eval.strategies=[constant,magic]", "eval.seeds=1"])
    with pytest.raises(ConfigError, match="unknown strategy 'magic'"):
        grid.run_grid(config, [config.vehicle], [config.wave], tmp_path)
    assert not (tmp_path / "episodes.csv").exists()


def test_an_interrupted_grid_keeps_its_finished_episodes(
    tmp_path: Path, isolated: list[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    real = grid.simulate

    def interrupted(specs, config, vehicle, vehicle_cfg, tracks, starts, shared, on_finish, *rest):
        def finish_then_stop(rows: list[dict]) -> None:
            on_finish(rows)
            raise KeyboardInterrupt

        real(specs, config, vehicle, vehicle_cfg, tracks, starts, shared, finish_then_stop, *rest)

    monkeypatch.setattr(grid, "simulate", interrupted)
    overrides = [*isolated, "eval.strategies=[constant]", "eval.seeds=3"]
    with pytest.raises(KeyboardInterrupt):
        run_stage("evaluate", compose(overrides), overrides)
    (run_dir,) = (tmp_path / "evaluate").iterdir()
    with open(run_dir / "episodes.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert 1 <= len(rows) < 3 and rows[0]["landed"] == "1"
    assert json.loads((run_dir / "status.json").read_text())["status"] == "KILLED"


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["--seeds", "0"], "greater than or equal to 1"),
        (["eval.seeds=0"], "eval.seeds"),
        (["vehicle=nope"], "choose one of vehicle"),
        (["eval.strategies=[nope]"], "unknown strategy 'nope'"),
        (["--policy", "/nonexistent/policy.pt"], "policy file not found"),
    ],
)
def test_bad_input_is_a_one_line_error(args: list[str], expected: str, isolated: list[str]) -> None:
    result = runner.invoke(app, ["eval", *isolated, "eval.seeds=1", *args])
    assert result.exit_code != 0
    assert expected in result.output
    assert "Traceback" not in result.output
