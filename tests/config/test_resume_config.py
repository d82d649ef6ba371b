"""resume=<run> and --config <run>/config.yaml restore the run's own settings (the overrides beside them change
them; --dry-run shows the result), and bad resume=/init_from=/export paths fail before any run folder exists."""

from __future__ import annotations

import shlex
from pathlib import Path

import pytest
import torch
import yaml
from helpers.policies import write_policy
from typer.testing import CliRunner
from wavelander.cli.main import app

import wavelander.stages.evaluate as evaluate
import wavelander.stages.train as train
from wavelander.config.presets import cell_configs
from wavelander.evaluation import resume

runner = CliRunner()


def _network(hidden: list[int], rnn_hidden: int, rnn_layers: int) -> dict[str, torch.Tensor]:
    """Weights of the shapes an actor or critic of these sizes holds (what a resume's network check reads)."""
    state = {f"mlp.{2 * index}.weight": torch.zeros(size, 1) for index, size in enumerate([*hidden, 1])}
    state.update({f"rnn.rnn.weight_hh_l{k}": torch.zeros(3 * rnn_hidden, rnn_hidden) for k in range(rnn_layers)})
    return state


def _interrupted(monkeypatch: pytest.MonkeyPatch, stage, arguments: list[str]) -> Path:
    """A run folder as an interrupted run leaves it (the stage raises KeyboardInterrupt at once after writing a
    checkpoint of the config's network sizes)."""

    def interrupted(config, ctx, **options) -> None:
        (ctx.run_dir / "checkpoints").mkdir()
        ppo = config.ppo
        torch.save(
            {
                "actor_state_dict": _network(list(ppo.actor_hidden_dims), ppo.rnn_hidden_dim, ppo.rnn_num_layers),
                "critic_state_dict": _network(list(ppo.critic_hidden_dims), ppo.rnn_hidden_dim, ppo.rnn_num_layers),
                "iter": 0,
                "infos": {},
            },
            ctx.run_dir / "checkpoints" / "model_0.pt",
        )
        raise KeyboardInterrupt

    monkeypatch.setattr(stage, "run", interrupted)
    result = runner.invoke(app, arguments)
    assert result.exit_code == 130, result.output
    return Path(result.stderr.split("kept in ", 1)[1].split(";", 1)[0])


def _dry(arguments: list[str]) -> dict:
    result = runner.invoke(app, [*arguments, "--dry-run"])
    assert result.exit_code == 0, result.output
    return yaml.safe_load(result.stdout)


def test_train_resume_restores_the_runs_settings_and_overrides_beside_it_change_them(
    tmp_path: Path, isolated: list[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    run = _interrupted(monkeypatch, train, ["train", *isolated, "ppo.max_iterations=30", "reward.sigma_theta=0.02"])
    restored = _dry(["train", f"resume={run}"])
    assert restored["ppo"]["max_iterations"] == 30 and restored["reward"]["sigma_theta"] == 0.02
    assert restored["output_dir"] == str(tmp_path) and restored["resume"] == str(run)
    changed = _dry(["train", f"resume={run}", "ppo.max_iterations=40"])
    assert changed["ppo"]["max_iterations"] == 40 and changed["reward"]["sigma_theta"] == 0.02


def test_train_config_reruns_a_run_from_its_saved_config(
    tmp_path: Path, isolated: list[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    run = _interrupted(monkeypatch, train, ["train", *isolated, "ppo.max_iterations=30", "wave=40deg"])
    again = _dry(["train", "--config", str(run / "config.yaml"), "seed=3"])
    assert again["ppo"]["max_iterations"] == 30 and again["wave"]["tilt_bound_deg"] == 40.0
    assert again["seed"] == 3 and again["resume"] is None
    result = runner.invoke(app, ["train", "--config", str(tmp_path / "nowhere.yaml"), "--dry-run"])
    assert result.exit_code == 2 and "is not a run's config.yaml" in result.output


def test_eval_interrupt_names_the_policy_it_flew_and_resume_keeps_it(
    tmp_path: Path, isolated: list[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    flown = write_policy(tmp_path / "train" / "a")

    def interrupted(config, ctx, **options) -> None:
        config, _ = evaluate._chosen(config, ctx.run_dir)
        resume.write_plan(ctx.run_dir, resume.eval_plan(config, *cell_configs(config, ctx.overrides)))
        raise KeyboardInterrupt

    monkeypatch.setattr(evaluate, "run", interrupted)
    result = runner.invoke(app, ["eval", *isolated, "--seeds", "3"])
    assert result.exit_code == 130, result.output
    command = shlex.split(result.stderr.split("fly only the others with: ", 1)[1])
    assert f"eval.policy={flown}" in command
    newer = write_policy(tmp_path / "train" / "b")
    assert newer != flown
    for arguments in (command[1:], command[1:3]):
        restored = _dry(arguments)
        assert restored["eval"]["policy"] == str(flown) and restored["eval"]["seeds"] == 3


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["train", "resume={tmp}/nowhere"], "MLflow run id"),
        (["train", "init_from={tmp}/none.pt"], "does not exist"),
        (["export", "{tmp}/none.pt"], "does not exist"),
        (["export", "{tmp}"], "has no checkpoints"),
    ],
)
def test_bad_paths_fail_before_any_run_folder_or_mlflow_run(tmp_path: Path, arguments: list[str], message: str) -> None:
    out = tmp_path / "out"
    given = [a.format(tmp=tmp_path) for a in arguments]
    result = runner.invoke(app, [*given, f"output_dir={out}", f"tracking.uri=sqlite:///{out}/mlflow.db"])
    assert result.exit_code == 2 and message in result.output and "Traceback" not in result.output
    assert not (out / "train").exists() and not (out / "export").exists()
    if (out / "mlflow.db").exists():  # looking an MLflow run id up opens the store, and starts no run in it
        from mlflow.tracking import MlflowClient

        assert MlflowClient(f"sqlite:///{out}/mlflow.db").search_runs(["0"]) == []
