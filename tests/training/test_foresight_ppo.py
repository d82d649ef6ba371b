"""ppo.foresight_loss_coef: after each PPO update the actor's GRU learns to predict the pad's coming tilt (what the
critic's foresight holds), through a head that is checkpointed but never exported, while the policy's actions stay
where PPO left them; the actor's MLP and noise are PPO's alone."""

from __future__ import annotations

from pathlib import Path

import torch
from helpers.training import TINY, with_settings
from mlflow.tracking import MlflowClient
from typer.testing import CliRunner
from wavelander.cli.main import app

from wavelander.config.compose import compose
from wavelander.training.checkpoint import load_checkpoint
from wavelander.training.env import LandingEnv
from wavelander.training.foresight_ppo import ForesightPPO
from wavelander.training.trainer import runner_config

FORESIGHT = ["env.critic_foresight_s=0.5", "ppo.foresight_loss_coef=1.0"]


def _algorithm_after_one_rollout() -> ForesightPPO:
    """rsl-rl's construction of the configured algorithm over a 1-D env, with one rollout in its storage."""
    torch.manual_seed(0)
    budget = ["ppo.num_envs=64", "ppo.num_steps_per_env=32", "ppo.num_mini_batches=2", "ppo.init_noise_std=0.05"]
    config = compose([*budget, *FORESIGHT])
    env = LandingEnv(config, 64, "cpu", seed=0)
    train_cfg = {**runner_config(config), "multi_gpu": None}
    obs = env.get_observations()
    algorithm = ForesightPPO.construct_algorithm(obs, env, train_cfg, "cpu")
    assert isinstance(algorithm, ForesightPPO) and algorithm.foresight_size == 5
    algorithm.train_mode()
    with torch.inference_mode():
        for _ in range(config.ppo.num_steps_per_env):
            obs, reward, done, extras = env.step(algorithm.act(obs))
            algorithm.process_env_step(obs, reward, done, extras)
        algorithm.compute_returns(obs)
    return algorithm


def test_the_foresight_phase_teaches_the_gru_the_coming_tilt_and_keeps_the_actions() -> None:
    """With a narrow action noise (0.05 m/s) the same GRU change moves the policy's distribution by a KL of 0.12
    without the phase's KL term; with it, under 0.03."""
    algorithm = _algorithm_after_one_rollout()
    actor = algorithm._raw_actor
    untouched = {k: v.clone() for k, v in actor.state_dict().items() if not k.startswith("rnn.")}
    gru = {k: v.clone() for k, v in actor.state_dict().items() if k.startswith("rnn.")}
    (rollouts,) = algorithm.storage.recurrent_mini_batch_generator(1, 1)
    with torch.no_grad():
        _, before = algorithm._actions(rollouts)
    losses = [algorithm._foresight_phase() for _ in range(40)]
    assert losses[-1] < 0.3 * losses[0], losses
    with torch.no_grad():
        _, after_phases = algorithm._actions(rollouts)
    assert float(actor.distribution.kl_divergence(before, after_phases).mean()) < 0.03
    after = actor.state_dict()
    assert all(torch.equal(after[k], v) for k, v in untouched.items()), "the MLP, noise and normaliser are PPO's"
    assert any(not torch.equal(after[k], v) for k, v in gru.items()), "the GRU learns the prediction"


def test_a_run_with_the_foresight_loss_logs_it_and_checkpoints_the_head_outside_the_export(
    tmp_path: Path, isolated: list[str]
) -> None:
    budget = with_settings(TINY, "ppo.max_iterations=2", "run_name=foresight", *FORESIGHT)
    result = CliRunner().invoke(app, ["train", *isolated, *budget])
    assert result.exit_code == 0, result.output
    run = next((tmp_path / "train").glob("*-foresight"))
    payload = load_checkpoint(run / "checkpoints" / "model_1.pt")
    assert payload["foresight_head_state_dict"]["weight"].shape == (5, 64)
    assert "foresight_optimizer_state_dict" in payload
    exported = torch.jit.load(str(run / "exported" / "policy.pt")).state_dict()
    assert not any("foresight" in name for name in exported)
    client = MlflowClient(f"sqlite:///{tmp_path}/mlflow.db")
    (mlflow_run,) = client.search_runs([client.get_experiment_by_name("wavelander").experiment_id])
    assert [m.step for m in client.get_metric_history(mlflow_run.info.run_id, "Loss/foresight")] == [0, 1]
