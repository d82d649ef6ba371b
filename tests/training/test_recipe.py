"""The recommended recipe is a named preset over the paper's setup, which stays as the paper states it."""

from __future__ import annotations

from dataclasses import replace

import pytest

from wavelander.config import compose
from wavelander.errors import ConfigError
from wavelander.stages.composition import stage_overrides


def test_the_papers_setup_is_unchanged_by_the_recipe() -> None:
    paper = compose(["reward=paper", "ppo=paper"])
    assert (paper.ppo.gamma, paper.reward.sigma_td_theta, paper.reward.w_time) == (0.995, 0.10, 0.01)
    assert (paper.reward.w_prog, paper.reward.sigma_h, paper.reward.w_td) == (10.0, 1.1, 1000.0)


def test_experiment_recommended_sets_the_swept_choices_on_top_of_the_cpu_preset() -> None:
    config = compose(stage_overrides("train", ["experiment=recommended", "device=cpu"]))
    assert config.ppo.name == "cpu" and config.ppo.gamma == 0.999 and config.ppo.max_iterations == 300
    assert config.ppo.select_checkpoint == "bounds" and compose(["ppo=cpu"]).ppo.select_checkpoint == "training"
    assert config.env.episode_length_s == 30.0
    assert (config.reward.name, config.reward.sigma_td_theta, config.reward.w_time) == ("recommended", 0.06, 0.5)


def test_experiment_finetune_is_stage_one_plus_the_command_limit_and_the_gear_contact() -> None:
    """Stage 2 of the recipe keeps stage 1's choices (what init_from continues) and adds only its own."""
    stage1 = compose(stage_overrides("train", ["experiment=recommended", "device=cpu"]))
    stage2 = compose(stage_overrides("train", ["experiment=finetune", "device=cpu"]))
    assert (stage2.ppo.gamma, stage2.reward, stage2.ppo.select_checkpoint) == (0.999, stage1.reward, "bounds")
    assert stage2.env.command_rate_max == 0.2 and stage2.ppo.max_iterations == 200
    assert compose(stage_overrides("train", ["experiment=smooth", "device=cpu"])).ppo.max_iterations == 100
    assert (stage2.env.gear_half_span_min, stage2.env.gear_half_span_max) == (0.02, 0.12)
    assert stage2.curriculum.name == "none"
    assert (stage1.env.gear_half_span_max, stage1.env.command_rate_max) == (0, None)


def test_keys_given_after_the_recipe_still_win() -> None:
    config = compose(["experiment=recommended", "ppo.gamma=0.99", "reward=paper"])
    assert config.ppo.gamma == 0.99 and config.reward.name == "paper"


def test_an_unknown_recipe_names_the_ones_there_are() -> None:
    with pytest.raises(ConfigError, match="unknown experiment option 'nope'") as error:
        compose(["experiment=nope"])
    assert "recommended" in error.value.one_line()


def test_experiment_robust_is_stage_two_plus_thrust_limits_and_rotor_lag_and_the_recipe_has_neither() -> None:
    """Issue 32's fine-tune: stage 2 of the recipe over real vehicles' thrust margins and rotor lag."""
    stage2 = compose(stage_overrides("train", ["experiment=finetune", "device=cpu"]))
    robust = compose(stage_overrides("train", ["experiment=robust", "device=cpu"]))
    added = {
        "thrust_to_weight_min": 1.4,
        "thrust_to_weight_max": 2.5,
        "idle_thrust_fraction": 0.05,
        "rotor_tau_min_s": 0.015,
        "rotor_tau_max_s": 0.08,
    }
    assert robust.env == replace(stage2.env, **added)
    assert robust.ppo == replace(stage2.ppo, init_noise_std=0.3)  # the start from an export's noise
    assert (robust.reward, robust.curriculum) == (stage2.reward, stage2.curriculum)
    for config in (stage2, compose(["reward=paper", "ppo=paper"])):
        assert (config.env.thrust_to_weight_min, config.env.rotor_tau_max_s) == (None, 0.0)
