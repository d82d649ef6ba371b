"""`wavelander tune`: an Optuna study over Hydra sweep syntax, on tuning seeds of its own, logged to MLflow,
resumable, with its best overrides in best.yaml and on one line."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner
from wavelander.cli.main import app

runner = CliRunner()
SMALL = [
    "eval.wait_calm.tilt_max=interval(0.03,0.12)",
    "eval.strategies=[wait_calm]",
    "eval.vehicles=[cf2]",
    "eval.waves=[30deg]",
    "eval.time_limit_s=10",
    "eval.threads=1",
    "--seeds",
    "2",
]


def _study(output: str) -> Path:
    return Path(output.split("study folder: ")[-1].strip())


def test_a_two_trial_study_writes_best_yaml_and_logs_a_parent_run_with_a_child_per_trial(
    isolated: list[str],
) -> None:
    import mlflow

    result = runner.invoke(app, ["tune", *isolated, *SMALL, "--trials", "2"])
    assert result.exit_code == 0, result.output
    folder = _study(result.output)
    trials = json.loads((folder / "trials.json").read_text())["trials"]
    assert [t["state"] for t in trials] == ["COMPLETE", "COMPLETE"]
    best = yaml.safe_load((folder / "best.yaml").read_text())
    assert best["value"] == max(t["value"] for t in trials) and best["tuning"]["master_seed"] == 1000
    key, value = best["line"].split("=")
    assert key == "eval.wait_calm.tilt_max" and 0.03 <= float(value) <= 0.12 and len(value) > 8  # every digit
    assert f"(trial {best['trial']}): {key}={float(value):.4g} (every digit in {folder / 'best.yaml'})" in result.output
    assert value not in result.output
    so_far = [line for line in result.output.splitlines() if "best so far" in line]
    assert len(so_far) == 2 and all(re.search(r"best so far \d\.\d{4}$", line) for line in so_far), so_far
    evaluated = yaml.safe_load((Path(trials[1]["run_dir"]) / "evaluate" / "config.yaml").read_text())
    assert evaluated["seed"] == 1000 and evaluated["eval"]["seeds"] == 2
    client = mlflow.MlflowClient(isolated[1].split("=", 1)[1])
    runs = client.search_runs(client.get_experiment_by_name("wavelander").experiment_id)
    studies = {r.info.run_id for r in runs if r.data.tags.get("stage") == "tune"}
    children = [r for r in runs if r.data.tags.get("mlflow.parentRunId") in studies]
    assert len(studies) == 1 and len(children) == 2 and all("success_rate" in r.data.metrics for r in children)


@pytest.mark.slow
def test_a_rerun_extends_the_study_and_finishes_an_interrupted_trial(isolated: list[str]) -> None:
    first = runner.invoke(app, ["tune", *isolated, *SMALL, "--trials", "1"])
    assert first.exit_code == 0, first.output
    folder = _study(first.output)
    kept = json.loads((folder / "trials.json").read_text())["trials"][0]
    result = runner.invoke(app, ["tune", *isolated, *SMALL, "--trials", "2"])
    assert result.exit_code == 0, result.output
    assert _study(result.output) == folder and "1 of 2 trials finished before" in result.output
    trials = json.loads((folder / "trials.json").read_text())["trials"]
    assert [t["state"] for t in trials] == ["COMPLETE", "COMPLETE"] and trials[0] == kept

    record = json.loads((folder / "trials.json").read_text())
    record["trials"][1]["state"] = "RUNNING"  # as an interrupt in the middle of trial 1 leaves it
    (folder / "trials.json").write_text(json.dumps(record))
    again = runner.invoke(app, ["tune", *isolated, *SMALL, "--trials", "2"])
    assert again.exit_code == 0, again.output
    key, value = trials[1]["overrides"][0].split("=")
    assert f"trial 1 (2 of 2): {key}={float(value):.4g}\n" in again.output and "reused" in again.output


@pytest.mark.parametrize(
    "args, expected",
    [
        (["eval.strategies=[wait_calm]"], "nothing to tune"),
        (["eval.nope=interval(0,1)"], "tuned key eval.nope: 'eval.nope' is not a config option"),
        (["seed=interval(0,5)"], "'seed' cannot be tuned"),
        (["eval.wait_calm.tilt_max=interval(0.2,0.1)"], "empty search space"),
        (["eval.wait_calm.tilt_max=interval(0.03,0.1)", "tune.master_seed=0"], "is the report's master seed"),
        (["eval.wait_calm.tilt_max=interval(0.03,0.1)", "--metric", "luck"], "'luck' is not one of success_rate"),
        (["eval.wait_calm.tilt_max=interval(0.03,"], "cannot parse override"),
    ],
)
def test_bad_input_is_a_one_line_error(args: list[str], expected: str, isolated: list[str]) -> None:
    result = runner.invoke(app, ["tune", *isolated, *args])
    assert result.exit_code != 0 and expected in result.output, result.output
    assert "Traceback" not in result.output and len(result.output.strip().splitlines()) == 1


def test_dry_run_lists_the_space_and_says_when_trials_train(isolated: list[str]) -> None:
    result = runner.invoke(app, ["tune", *isolated, "reward.sigma_theta=tag(log,interval(0.01,0.1))", "--dry-run"])
    assert result.exit_code == 0, result.output
    assert "reward.sigma_theta: float in [0.01, 0.1] (log-uniform)" in result.output
    assert "every trial trains a policy" in result.output and "master seed 1000" in result.output


@pytest.mark.slow
def test_a_training_key_trains_each_trial_through_the_ablation_cell(isolated: list[str]) -> None:
    tiny = ["ppo.num_envs=32", "ppo.max_iterations=2", "ppo.num_steps_per_env=16", "ppo.num_mini_batches=2"]
    tiny += ["ppo.validation_episodes=8", "ppo.validation_waves=[]", "eval.vehicles=[cf2]", "eval.waves=[30deg]"]
    args = ["tune", *isolated, "reward.sigma_theta=interval(0.02,0.05)", *tiny, "eval.time_limit_s=8"]
    result = runner.invoke(app, [*args, "--trials", "1", "--seeds", "2"])
    assert result.exit_code == 0, result.output
    trial = json.loads((_study(result.output) / "trials.json").read_text())["trials"][0]
    assert (Path(trial["run_dir"]) / "train" / "exported" / "policy.pt").is_file()
    evaluated = yaml.safe_load((Path(trial["run_dir"]) / "evaluate" / "config.yaml").read_text())
    assert evaluated["eval"]["strategies"] == ["wavelander"] and evaluated["seed"] == 1000


def test_tune_settings_are_placement_so_a_bigger_study_reuses_its_trials_evaluations() -> None:
    from wavelander.ablation.plan import identity
    from wavelander.config import compose
    from wavelander.config.presets import cell_configs
    from wavelander.evaluation.resume import eval_plan

    plain, tuned = compose([]), compose(["tune.trials=40", "tune.seeds=5"])
    assert eval_plan(plain, *cell_configs(plain, [])) == eval_plan(tuned, *cell_configs(tuned, []))
    assert identity(plain, {}) == identity(tuned, {})


@pytest.mark.parametrize("preset", ["tuned_cf2", "tuned_x2"])
def test_tuned_presets_apply_after_the_eval_preset_and_state_how_they_were_found(preset: str) -> None:
    from wavelander.config import compose
    from wavelander.config.compose import config_dir

    text = (config_dir() / "eval" / "wait_calm" / f"{preset}.yaml").read_text()
    assert "master seed 1000" in text and "15 trials" in text and "--seeds 20" in text
    values = yaml.safe_load(text)
    config = compose(["eval=paper", f"eval/wait_calm={preset}"])
    assert config.eval.name == "paper" and config.eval.vehicles == ["cf2", "x2"]
    assert {key: getattr(config.eval.wait_calm, key) for key in values} == values


def test_an_unknown_tuned_preset_is_a_one_line_error() -> None:
    from wavelander.config import compose
    from wavelander.errors import ConfigError

    with pytest.raises(ConfigError, match="unknown eval/wait_calm option 'nope'"):
        compose(["eval/wait_calm=nope"])
