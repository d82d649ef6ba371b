"""The train stage end to end: CLI run with a temporary MLflow store, resume, safe loading, seeded replay."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
import torch
from helpers.training import TINY
from mlflow.tracking import MlflowClient
from typer.testing import CliRunner
from wavelander.cli.main import app

from wavelander.config import compose
from wavelander.errors import CheckpointError, ConfigError
from wavelander.runtime.registry import run_stage
from wavelander.stages.composition import stage_overrides
from wavelander.training.checkpoint import load_checkpoint, periodic_checkpoints
from wavelander.training.trainer import Trainer


def train(isolated: list[str], *overrides: str) -> Path:
    full = stage_overrides("train", [*isolated, *TINY, *overrides])
    return run_stage("train", compose(full), full)


def mlflow_run(tmp_path: Path, run_dir: Path):
    client = MlflowClient(f"sqlite:///{tmp_path}/mlflow.db")
    experiment = client.get_experiment_by_name("wavelander")
    runs = client.search_runs([experiment.experiment_id], f"tags.run_dir = '{run_dir.resolve()}'")
    assert len(runs) == 1
    return client, runs[0]


def test_two_iterations_through_the_cli_log_to_mlflow_and_export(tmp_path: Path, isolated: list[str]) -> None:
    result = CliRunner().invoke(app, ["train", *isolated, *TINY, "ppo.max_iterations=2", "run_name=cli"])
    assert result.exit_code == 0, result.output
    run_dir = next((tmp_path / "train").iterdir())
    exported = run_dir / "exported"
    assert (exported / "policy.pt").is_file() and (exported / "policy.onnx").is_file()
    assert not (run_dir / "checkpoints" / "git").exists()  # provenance.json holds the commit; no empty git/ folder
    meta = json.loads((exported / "policy.json").read_text())
    assert meta["observation"] == ["h", "hdot", "tilt", "tilt_rate"] and meta["action_clip"] == 0.45
    assert meta["control_dt"] == 0.02 and meta["rnn_hidden_dim"] == 64 and meta["obs_size"] == 4
    client, run = mlflow_run(tmp_path, run_dir)
    assert run.info.status == "FINISHED"
    metrics = run.data.metrics
    assert not any(name.startswith("/") or name.endswith("reward/time") for name in metrics)
    for name in (
        "Loss/value",
        "Train/mean_reward",
        "Validation/success",
        "Episode_Reward/touchdown",
        "Episode_Reward/time",
    ):
        assert name in metrics, sorted(metrics)
    assert len(client.get_metric_history(run.info.run_id, "Loss/value")) == 2
    artifacts = {a.path for a in client.list_artifacts(run.info.run_id)}
    assert {"checkpoints", "exported", "rsl_rl.json"} <= artifacts
    assert json.loads((run_dir / "validation.json").read_text())[-1]["iteration"] == 1


def test_resume_restores_iteration_optimiser_normaliser_and_curriculum(tmp_path: Path, isolated: list[str]) -> None:
    first = train(isolated, "ppo.max_iterations=4", "run_name=first")
    _, run = mlflow_run(tmp_path, first)
    before = load_checkpoint(first / "checkpoints" / "model_3.pt")
    for source in (str(first), run.info.run_id):
        resumed = train(isolated, "ppo.max_iterations=6", f"resume={source}")
        names = [p.name for p in periodic_checkpoints(resumed)]
        assert names == ["model_4.pt", "model_5.pt"], names
        after = load_checkpoint(resumed / "checkpoints" / "model_4.pt")
        assert after["infos"]["curriculum"]["iteration"] == 5
        count = after["actor_state_dict"]["obs_normalizer.count"]
        assert count > before["actor_state_dict"]["obs_normalizer.count"]
        steps = [c["optimizer_state_dict"]["state"][0]["step"].item() for c in (before, after)]
        assert steps[1] == steps[0] + 2
        assert (resumed / "checkpoints" / "best.pt").is_file()


def test_missing_or_corrupt_checkpoints_are_one_line_errors(tmp_path: Path, isolated: list[str]) -> None:
    broken = tmp_path / "broken.pt"
    broken.write_bytes(b"not a checkpoint")
    with pytest.raises(CheckpointError, match="cannot be read"):
        load_checkpoint(broken)
    with pytest.raises(CheckpointError, match="does not exist"):
        load_checkpoint(tmp_path / "absent.pt")
    result = CliRunner().invoke(app, ["export", str(broken), *isolated])
    errors = [line for line in result.output.splitlines() if line.startswith("error:")]
    assert result.exit_code == 2 and len(errors) == 1 and "cannot be read" in errors[0]
    result = CliRunner().invoke(app, ["train", *isolated, *TINY, f"resume={tmp_path / 'nowhere'}"])
    assert result.exit_code == 2 and "Traceback" not in result.output and "MLflow run id" in result.output


def test_seeded_training_is_reproducible(isolated: list[str]) -> None:
    a = train(isolated, "ppo.max_iterations=1", "run_name=a")
    b = train(isolated, "ppo.max_iterations=1", "run_name=b")
    c = train(isolated, "ppo.max_iterations=1", "run_name=c", "seed=1")
    weights = [load_checkpoint(run / "checkpoints" / "model_0.pt")["actor_state_dict"] for run in (a, b, c)]
    assert all(torch.equal(weights[0][k], weights[1][k]) for k in weights[0])
    assert not all(torch.equal(weights[0][k], weights[2][k]) for k in weights[0])


def test_an_interrupted_run_keeps_its_checkpoints_and_resumes(
    tmp_path: Path, isolated: list[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    original = Trainer.on_iteration

    def interrupt_after_second_update(self: Trainer, summary: dict) -> None:
        original(self, summary)
        if summary["iteration"] == 1:
            raise KeyboardInterrupt

    monkeypatch.setattr(Trainer, "on_iteration", interrupt_after_second_update)
    with pytest.raises(KeyboardInterrupt):
        train(isolated, "ppo.max_iterations=4", "run_name=cut")
    monkeypatch.undo()
    cut = next((tmp_path / "train").glob("*-cut"))
    assert json.loads((cut / "status.json").read_text())["status"] == "KILLED"
    assert [p.name for p in periodic_checkpoints(cut)] == ["model_0.pt"]
    assert not list((cut / "checkpoints").glob(".*tmp*"))
    resumed = train(isolated, "ppo.max_iterations=3", f"resume={cut}")
    assert [p.name for p in periodic_checkpoints(resumed)] == ["model_1.pt", "model_2.pt"]


@pytest.mark.slow
def test_selecting_on_the_bounds_exports_the_candidate_with_the_best_mean_bound_success(isolated: list[str]) -> None:
    run = train(
        isolated,
        "ppo.max_iterations=4",
        "ppo.select_checkpoint=bounds",
        "ppo.select_episodes=8",
        "ppo.validation_waves=[30deg,60deg]",
        "env.episode_length_s=2",
    )
    with (run / "selection.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    # the ramp ends at 0.2 x 4 iterations: model_1 .. model_3, then best.pt
    assert [row["checkpoint"] for row in rows] == ["model_1.pt", "model_2.pt", "model_3.pt", "best.pt"]
    for row in rows:
        assert float(row["mean"]) == pytest.approx((float(row["success_30deg"]) + float(row["success_60deg"])) / 2)
        assert 0.0 <= float(row["command_change"]) <= 0.9, "|change of v_ref| per step stays within the clip range"
    chosen = [row for row in rows if row["chosen"] == "1"]
    assert len(chosen) == 1 and float(chosen[0]["mean"]) == max(float(row["mean"]) for row in rows)
    summary = json.loads((run / "training_summary.json").read_text())
    assert summary["exported_from"].endswith(chosen[0]["checkpoint"])
    assert summary["exported_iteration"] == int(chosen[0]["iteration"])
    assert summary["bounds"]["60deg"]["policy"] == pytest.approx(float(chosen[0]["success_60deg"]), abs=1e-4)


def test_an_unknown_selection_rule_is_refused_at_compose_time() -> None:
    with pytest.raises(ConfigError, match="select_checkpoint"):
        compose(["ppo.select_checkpoint=newest"])


def test_init_from_starts_a_new_run_from_another_runs_weights(isolated: list[str]) -> None:
    source = train(isolated, "ppo.max_iterations=2", "run_name=source", "ppo.init_noise_std=0.3")
    weights = source / "checkpoints" / "model_1.pt"
    tuned = train(isolated, "ppo.max_iterations=1", "run_name=tuned", f"init_from={weights}")
    source_count = float(load_checkpoint(weights)["actor_state_dict"]["obs_normalizer.count"])
    tuned_count = float(
        load_checkpoint(tuned / "checkpoints" / "model_0.pt")["actor_state_dict"]["obs_normalizer.count"]
    )
    assert tuned_count == source_count + 32 * 8, "the normaliser goes on from the source's statistics (+ one rollout)"
    std = load_checkpoint(tuned / "checkpoints" / "model_0.pt")["actor_state_dict"]["distribution.std_param"]
    assert float(std.mean()) < 1.0, "the actor (its learned noise included) comes from the source, not init"
    assert [p.name for p in periodic_checkpoints(tuned)] == ["model_0.pt"], "the iteration count starts afresh"


@pytest.mark.parametrize(
    "given, error, message",
    [
        ("resume", ConfigError, "give only one"),
        ("missing", CheckpointError, "does not exist"),
    ],
)
def test_init_from_bad_input_is_a_one_line_error(
    tmp_path: Path, isolated: list[str], given: str, error: type, message: str
) -> None:
    overrides = [f"init_from={tmp_path}/none.pt"] + ([f"resume={tmp_path}"] if given == "resume" else [])
    with pytest.raises(error, match=message) as raised:
        train(isolated, "ppo.max_iterations=1", *overrides)
    assert "\n" not in raised.value.one_line()
