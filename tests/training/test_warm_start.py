"""init_from an exported policy: the shipped policy has no training checkpoint, so a fine-tune starts from its
export's actor (normaliser, GRU, MLP), with a fresh critic."""

from __future__ import annotations

from pathlib import Path

import pytest
import torch
from tensordict import TensorDict

from wavelander.errors import CheckpointError
from wavelander.policies import shipped_policy
from wavelander.training.export import InferencePolicy, actor_kwargs
from wavelander.training.warm_start import exported_policy_file, load_exported_actor

ARCH = {
    "hidden_dims": [128, 64], "activation": "elu", "obs_normalization": True, "rnn_type": "gru",
    "rnn_hidden_dim": 64, "rnn_num_layers": 1, "init_std": 0.3,
}  # fmt: skip


def _actor(**changes):
    from rsl_rl.models import RNNModel

    obs = TensorDict({"policy": torch.zeros(1, 4)}, batch_size=[1])
    return RNNModel(obs, {"actor": ["policy"]}, "actor", 1, **actor_kwargs({**ARCH, **changes}))


def test_the_shipped_policy_is_an_export_init_from_can_start_from() -> None:
    assert exported_policy_file("shipped") == shipped_policy()
    assert exported_policy_file(str(shipped_policy().parent)) == shipped_policy()
    assert exported_policy_file("outputs/train/some-run") is None


def test_the_started_actor_acts_as_the_exported_policy() -> None:
    actor = _actor()
    load_exported_actor(actor, shipped_policy())
    exported = torch.jit.load(str(shipped_policy()))
    obs = torch.tensor([[1.2, -0.1, 0.05, 0.2], [0.3, -0.3, 0.2, -0.4]])
    hidden = torch.zeros(1, 2, 64)
    ours, _ = InferencePolicy(actor)(obs, hidden)
    theirs, _ = exported(obs, hidden)
    torch.testing.assert_close(ours, theirs, rtol=0, atol=1e-6)


def test_an_export_that_does_not_fit_the_actor_is_a_checkpoint_error(tmp_path: Path) -> None:
    with pytest.raises(CheckpointError, match="does not fit this run's actor"):
        load_exported_actor(_actor(rnn_hidden_dim=32), shipped_policy())
    (tmp_path / "policy.json").write_text("{}")
    (tmp_path / "policy.pt").write_bytes(b"not a module")
    with pytest.raises(CheckpointError, match="is not an exported policy"):
        load_exported_actor(_actor(), exported_policy_file(str(tmp_path)))


def test_train_init_from_shipped_starts_from_its_actor(tmp_path: Path, isolated: list[str]) -> None:
    from typer.testing import CliRunner
    from wavelander.cli.main import app

    tiny = ["ppo.num_envs=32", "ppo.max_iterations=1", "ppo.num_steps_per_env=16", "ppo.num_mini_batches=2"]
    tiny += ["ppo.validation_episodes=8", "ppo.validation_waves=[]"]
    tiny += ["ppo.learning_rate=1e-12", "ppo.init_noise_std=0.1"]
    result = CliRunner().invoke(app, ["train", *isolated, *tiny, "init_from=shipped", "run_name=warm"])
    assert result.exit_code == 0, result.output
    run = next((tmp_path / "train").iterdir())
    checkpoint = torch.load(next((run / "checkpoints").glob("model_*.pt")), weights_only=False)
    actor = _actor()
    actor.load_state_dict(checkpoint["actor_state_dict"])
    exported = torch.jit.load(str(shipped_policy())).state_dict()
    torch.testing.assert_close(actor.state_dict()["mlp.4.weight"], exported["mlp.4.weight"], rtol=0, atol=1e-6)


def test_a_critic_widened_for_foresight_values_as_before_and_scales_its_new_inputs() -> None:
    """A start from a checkpoint whose critic saw fewer inputs (a run adding env.critic_foresight_s): the new
    inputs get zero weight, so the critic's values are those of the checkpoint whatever they hold, and normaliser
    statistics of the run's first observations; a critic with more inputs than the run's is refused."""
    from rsl_rl.models import RNNModel

    from wavelander.training.warm_start import widen_critic_input

    def critic(inputs: int) -> RNNModel:
        obs = TensorDict({"critic": torch.zeros(1, inputs)}, batch_size=[1])
        kwargs = {**actor_kwargs(ARCH), "hidden_dims": [32, 16], "distribution_cfg": None}
        return RNNModel(obs, {"critic": ["critic"]}, "critic", 1, **kwargs)

    torch.manual_seed(0)
    old, new = critic(15), critic(25)
    old.obs_normalizer.update(torch.randn(512, 15) * 3 + 1)
    first = torch.cat([torch.randn(512, 15), 0.5 + 0.2 * torch.randn(512, 10)], dim=1)
    new.load_state_dict(widen_critic_input(old.state_dict(), first))
    state = torch.randn(8, 15)
    for extra in (torch.zeros(8, 10), 5 * torch.randn(8, 10)):
        old.reset(), new.reset()
        values_old = old(TensorDict({"critic": state}, batch_size=[8]))
        values_new = new(TensorDict({"critic": torch.cat([state, extra], dim=1)}, batch_size=[8]))
        torch.testing.assert_close(values_new, values_old, rtol=0, atol=1e-6)
    scaled = new.obs_normalizer(first)[:, 15:]
    assert scaled.mean().abs() < 1e-3 and (scaled.std(0) - 1).abs().max() < 0.1
    unchanged = old.state_dict()
    assert widen_critic_input(unchanged, torch.zeros(4, 15)) is unchanged
    with pytest.raises(CheckpointError, match="critic sees 25 inputs, this run's 15"):
        widen_critic_input(new.state_dict(), torch.zeros(4, 15))
