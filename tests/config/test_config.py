"""Composition: every preset composes, the paper's values are the defaults, and bad input is refused clearly."""

from __future__ import annotations

import importlib
import shutil
from pathlib import Path

import pytest

from wavelander.config import compose
from wavelander.config.compose import GROUPS, available_options, config_dir
from wavelander.errors import ConfigError


@pytest.mark.parametrize(("group", "option"), [(g, o) for g in GROUPS for o in available_options(g)])
def test_every_preset_composes_and_validates(group: str, option: str) -> None:
    config = compose([f"{group}={option}"])
    # a recipe sets keys of other groups (tests/training/test_recipe.py says which); a tuned baseline, its
    # strategy's keys
    if group == "experiment" or "/" in group:
        assert config != compose()
        return
    node = config.eval.disturbance if group == "disturbance" else getattr(config, group)
    assert node.name == option


def test_a_composed_config_is_the_callers_own_and_an_edited_preset_is_composed_afresh(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    conf = tmp_path / "conf"
    shutil.copytree(config_dir(), conf)
    monkeypatch.setattr(importlib.import_module("wavelander.config.compose"), "config_dir", lambda: conf)
    mine = compose(["wave=60deg"])
    mine.wave.tilt_bound_deg = 1.0
    assert compose(["wave=60deg"]).wave.tilt_bound_deg == 60.0, "a caller's change does not reach the next caller"
    preset = conf / "wave" / "60deg.yaml"
    preset.write_text(preset.read_text().replace("tilt_bound_deg: 60.0", "tilt_bound_deg: 55.0"))
    assert compose(["wave=60deg"]).wave.tilt_bound_deg == 55.0, "the edited preset, not the earlier composition"


def test_reward_defaults_are_the_papers_table() -> None:
    reward = compose().reward
    assert (reward.sigma_h, reward.theta_safe, reward.sigma_theta) == (1.1, 0.08, 0.012)
    assert (reward.sigma_td_theta, reward.sigma_td_hdot) == (0.10, 0.45)
    assert (reward.w_prog, reward.w_td, reward.w_a, reward.w_time) == (10.0, 1000.0, 0.1, 0.01)


def test_ppo_paper_preset_is_the_papers_setup() -> None:
    ppo = compose(["ppo=paper"]).ppo
    assert (ppo.num_envs, ppo.num_steps_per_env, ppo.max_iterations) == (30000, 64, 1000)
    assert (ppo.actor_hidden_dims, ppo.critic_hidden_dims, ppo.rnn_hidden_dim) == ([128, 64], [256, 128], 64)
    assert (ppo.learning_rate, ppo.desired_kl, ppo.num_learning_epochs, ppo.num_mini_batches) == (1e-3, 0.01, 5, 16)
    assert (ppo.gamma, ppo.lam, ppo.clip_param, ppo.entropy_coef) == (0.995, 0.97, 0.2, 0.008)
    assert (ppo.init_noise_std, ppo.value_loss_coef, ppo.max_grad_norm) == (1.5, 1.0, 1.0)


@pytest.mark.parametrize("bound", [30, 40, 60])
def test_evaluation_wave_presets_follow_the_paper(bound: int) -> None:
    wave = compose([f"wave={bound}deg"]).wave
    assert wave.tilt_bound_deg == bound
    assert (wave.components_min, wave.components_max) == (6, 6)
    assert (wave.freq_min_hz, wave.freq_max_hz) == (0.05, 1.0)


def test_override_reaches_the_config() -> None:
    assert compose(["reward.sigma_theta=0.02"]).reward.sigma_theta == 0.02


def test_unknown_group_option_names_the_group_and_lists_options() -> None:
    with pytest.raises(ConfigError) as raised:
        compose(["vehicle=nope"])
    message = raised.value.one_line()
    assert "vehicle" in message and "nope" in message and "cf2" in message and "x2" in message


def test_wrong_type_names_the_key_and_expected_type() -> None:
    with pytest.raises(ConfigError) as raised:
        compose(["reward.sigma_theta=abc"])
    message = raised.value.one_line()
    assert "reward.sigma_theta" in message and "float" in message


@pytest.mark.parametrize(
    ("override", "key"),
    [
        ("reward.sigma_theta=-0.1", "reward.sigma_theta"),
        ("reward.w_td=-5", "reward.w_td"),
        ("wave.tilt_bound_deg=95", "wave.tilt_bound_deg"),
        ("wave.tilt_bound_deg=0", "wave.tilt_bound_deg"),
        ("wave.freq_min_hz=2.0", "wave.freq_min_hz"),
        ("ppo.num_envs=0", "ppo.num_envs"),
        ("control_dt=0", "control_dt"),
        ("ppo.foresight_loss_coef=1", "env.critic_foresight_s"),
    ],
)
def test_meaningless_values_are_refused_with_key_and_range(override: str, key: str) -> None:
    with pytest.raises(ConfigError) as raised:
        compose([override])
    assert key in raised.value.one_line()
    assert raised.value.fix


@pytest.mark.parametrize("override", ["reward.sigma_thta=0.1", "+reward.extra=1", "+foo=1"])
def test_unknown_keys_are_refused(override: str) -> None:
    with pytest.raises(ConfigError, match="is not a config option"):
        compose([override])


def test_unparseable_override_is_a_config_error() -> None:
    with pytest.raises(ConfigError, match="cannot parse override"):
        compose(["reward.sigma_theta=[1,"])
