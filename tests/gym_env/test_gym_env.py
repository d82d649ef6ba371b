"""wavelander/Landing-v0 in Gymnasium and SB3: the training env's batch behind each library's own interface."""

from __future__ import annotations

import subprocess
import sys

import gymnasium
import numpy as np
import pytest
import torch
from gymnasium.utils.env_checker import check_env
from gymnasium.vector import AutoresetMode

import wavelander.gym
from wavelander.config import compose
from wavelander.errors import ActionError, ConfigError
from wavelander.training.env import LandingEnv


def test_make_vec_steps_eight_envs_200_times_with_box_spaces_and_a_declared_autoreset_mode() -> None:
    envs = gymnasium.make_vec(wavelander.gym.ENV_ID, num_envs=8)
    assert envs.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP
    assert envs.single_observation_space.shape == (4,) and envs.single_action_space.shape == (1,)
    assert envs.single_action_space.high[0] == pytest.approx(0.45)
    obs, info = envs.reset(seed=3)
    assert obs.shape == (8, 4) and obs.dtype == np.float32 and info["critic"].shape[0] == 8
    ended = 0
    for _ in range(200):
        obs, reward, terminated, truncated, info = envs.step(np.full((8, 1), -0.45, dtype=np.float32))
        assert obs.shape == (8, 4) and reward.shape == (8,) and terminated.dtype == bool
        if "final_obs" in info:
            mask = info["_final_obs"]
            assert np.array_equal(mask, terminated | truncated)
            assert all(o.shape == (4,) for o in info["final_obs"][mask])
            assert np.all(info["final_info"]["touchdown"][mask] == terminated[mask])
            ended += int(mask.sum())
    assert ended >= 1


def test_the_vector_env_is_the_training_env_with_its_seed() -> None:
    """No second implementation: reset(seed=s) and the same actions replay LandingEnv(config, N, seed=s)."""
    envs = gymnasium.make_vec(wavelander.gym.ENV_ID, num_envs=16)
    obs, _ = envs.reset(seed=7)
    reference = LandingEnv(compose(["wave=train"]), 16, seed=7)
    assert np.array_equal(obs, reference.get_observations()["policy"].numpy())
    for _ in range(60):
        obs, reward, *_ = envs.step(np.full((16, 1), -0.3, dtype=np.float32))
        expected, expected_reward, _, _ = reference.step(torch.full((16, 1), -0.3))
        assert np.array_equal(obs, expected["policy"].numpy())
        assert np.allclose(reward, expected_reward.numpy())


def test_the_ending_step_reports_the_last_observation_not_the_next_episodes_first() -> None:
    envs = gymnasium.make_vec(wavelander.gym.ENV_ID, num_envs=32)
    envs.reset(seed=1)
    for _ in range(300):
        obs, _, terminated, _, info = envs.step(np.full((32, 1), -0.45, dtype=np.float32))
        if terminated.any():
            row = int(np.flatnonzero(terminated)[0])
            assert info["final_obs"][row][0] < 0.1  # touched down: h near zero, with observation noise
            assert obs[row][0] > 0.2  # the next episode starts at least 0.3 m up
            return
    pytest.fail("no touchdown in 300 steps of full descent")


def test_overrides_go_through_the_same_hydra_groups_and_bad_ones_are_one_line_errors() -> None:
    envs = gymnasium.make_vec(wavelander.gym.ENV_ID, num_envs=2, overrides=["wave=60deg", "vehicle=x2"])
    assert envs.unwrapped.config.wave.name == "60deg" and envs.unwrapped.config.vehicle.name == "x2"
    with pytest.raises(ConfigError, match="unknown wave option '80deg'"):
        gymnasium.make_vec(wavelander.gym.ENV_ID, num_envs=2, overrides=["wave=80deg"])


def test_make_gives_a_single_env_that_passes_gymnasiums_checker() -> None:
    env = gymnasium.make(wavelander.gym.ENV_ID)
    check_env(env.unwrapped, skip_render_check=True)
    obs, info = env.reset(seed=0)
    assert obs.shape == (4,) and "critic" in info
    for _ in range(2000):
        obs, reward, terminated, truncated, info = env.step(np.array([-0.45], dtype=np.float32))
        if terminated or truncated:
            assert isinstance(reward, float) and {"touchdown", "success", "critic"} <= set(info)
            return
    pytest.fail("the episode never ended")


def test_sb3_ppo_learns_2048_steps_on_one_vec_env_over_the_batch() -> None:
    from stable_baselines3 import PPO

    env = wavelander.gym.make_sb3_vec_env(8, seed=0, overrides=["wave=30deg"])
    assert env.num_envs == 8 and env.observation_space.shape == (4,)
    model = PPO("MlpPolicy", env, n_steps=256, batch_size=256, n_epochs=1, seed=0, device="cpu")
    model.learn(total_timesteps=2048)
    assert model.num_timesteps == 2048
    action, _ = model.predict(env.reset(), deterministic=True)
    assert action.shape == (8, 1) and np.all(np.abs(action) <= 0.45)


def test_sb3_infos_carry_the_terminal_observation_and_time_outs() -> None:
    env = wavelander.gym.make_sb3_vec_env(16, seed=2)
    env.reset()
    for _ in range(300):
        _, _, dones, infos = env.step(np.full((16, 1), -0.45, dtype=np.float32))
        if dones.any():
            row = int(np.flatnonzero(dones)[0])
            assert infos[row]["terminal_observation"].shape == (4,)
            assert infos[row]["TimeLimit.truncated"] is False
            return
    pytest.fail("no episode ended")


def test_a_fresh_process_makes_the_env_by_id_after_import_wavelander_or_with_the_module_in_the_id() -> None:
    """What a client that takes an env id on its command line (CleanRL, rl-baselines3-zoo) can rely on."""
    for code in (
        "import gymnasium, wavelander; gymnasium.make_vec('wavelander/Landing-v0', num_envs=2).reset(seed=0)",
        "import gymnasium; gymnasium.make('wavelander.gym:wavelander/Landing-v0').reset(seed=0)",
    ):
        result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
        assert result.returncode == 0, code + "\n" + result.stderr[-2000:]


def test_sb3_make_vec_env_trains_on_the_id_with_its_default_rgb_array_render_mode() -> None:
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env

    env = make_vec_env(wavelander.gym.ENV_ID, n_envs=4, seed=0)
    assert env.get_attr("render_mode") == ["rgb_array"] * 4
    model = PPO("MlpPolicy", env, n_steps=64, batch_size=64, n_epochs=1, seed=0, device="cpu")
    model.learn(total_timesteps=256)
    assert model.num_timesteps == 256
    frames = env.get_images()
    assert len(frames) == 4 and all(f.shape == (96, 96, 3) and f.dtype == np.uint8 for f in frames)


def test_rgb_array_frames_show_the_uav_lower_as_it_descends_and_other_render_modes_are_refused() -> None:
    env = gymnasium.make(wavelander.gym.ENV_ID, render_mode="rgb_array", overrides=["wave=30deg"])
    env.reset(seed=0)
    uav_row = lambda frame: int(np.flatnonzero((frame == (200, 40, 40)).all(axis=2).any(axis=1))[0])  # noqa: E731
    first = uav_row(env.render())
    for _ in range(30):
        env.step(np.array([-0.45], dtype=np.float32))
    assert uav_row(env.render()) > first  # rows count down the frame
    plain = gymnasium.make(wavelander.gym.ENV_ID)
    plain.reset(seed=0)
    assert plain.render() is None
    with pytest.raises(ConfigError, match="render_mode='human' is not supported"):
        gymnasium.make_vec(wavelander.gym.ENV_ID, num_envs=2, render_mode="human")


def test_the_vector_env_declares_its_autoreset_mode_as_an_attribute_and_masks_final_info() -> None:
    envs = gymnasium.make_vec(wavelander.gym.ENV_ID, num_envs=32)
    assert envs.autoreset_mode == AutoresetMode.SAME_STEP
    envs.reset(seed=1)
    for _ in range(300):
        _, _, terminated, truncated, info = envs.step(np.full((32, 1), -0.45, dtype=np.float32))
        if "final_info" in info:
            assert np.array_equal(info["_final_info"], terminated | truncated)
            return
    pytest.fail("no episode ended")


def test_torchrl_wraps_the_vector_env_and_its_specs_check() -> None:
    from torchrl.envs import GymWrapper
    from torchrl.envs.utils import check_env_specs

    env = GymWrapper(gymnasium.make_vec(wavelander.gym.ENV_ID, num_envs=4))
    check_env_specs(env)
    descend = lambda td: td.set("action", torch.full((4, 1), -0.45))  # noqa: E731
    rollout = env.rollout(200, descend, break_when_any_done=False)
    assert rollout.batch_size == (4, 200) and rollout["next", "done"].any()


def test_seed_lists_follow_gymnasiums_expansion_of_an_int_and_replay_and_wrong_lengths_are_refused() -> None:
    envs = gymnasium.make_vec(wavelander.gym.ENV_ID, num_envs=3)
    from_int, _ = envs.reset(seed=5)
    assert np.array_equal(envs.reset(seed=[5, 6, 7])[0], from_int)
    other, _ = envs.reset(seed=[9, 2, 4])
    assert np.array_equal(envs.reset(seed=[9, 2, 4])[0], other) and not np.array_equal(other, from_int)
    with pytest.raises(ConfigError, match="reset got 2 seeds for 3 envs"):
        envs.reset(seed=[1, 2])
    with pytest.raises(ConfigError, match="some None"):
        envs.reset(seed=[1, None, 2])


def test_vector_observation_wrappers_run_on_the_sync_vectorization_and_refuse_the_batched_one() -> None:
    from gymnasium.wrappers.vector import NormalizeObservation

    with pytest.raises(ValueError, match="autoreset_mode"):
        NormalizeObservation(gymnasium.make_vec(wavelander.gym.ENV_ID, num_envs=2))
    envs = NormalizeObservation(gymnasium.make_vec(wavelander.gym.ENV_ID, num_envs=2, vectorization_mode="sync"))
    envs.reset(seed=0)
    for _ in range(300):
        obs, *_ = envs.step(np.full((2, 1), -0.3, dtype=np.float32))
    assert obs.shape == (2, 4) and np.isfinite(obs).all()


def test_vec_monitor_over_the_sb3_vec_env_reports_episode_returns() -> None:
    from stable_baselines3.common.vec_env import VecMonitor

    env = VecMonitor(wavelander.gym.make_sb3_vec_env(16, seed=2))
    env.reset()
    for _ in range(300):
        _, _, dones, infos = env.step(np.full((16, 1), -0.45, dtype=np.float32))
        if dones.any():
            episode = infos[int(np.flatnonzero(dones)[0])]["episode"]
            assert episode["l"] > 0 and np.isfinite(episode["r"])
            return
    pytest.fail("no episode ended")


def test_a_sac_actor_acts_in_minus_one_to_one_and_sb3_scales_it_by_the_action_clip() -> None:
    """What the README tells a SAC/TD3 user: the actor's output times 0.45 is the command in m/s."""
    from stable_baselines3 import SAC

    model = SAC("MlpPolicy", wavelander.gym.make_sb3_vec_env(2, seed=0), learning_starts=0, device="cpu", seed=0)
    obs = np.array([[1.0, -0.2, 0.1, 0.0], [0.3, 0.1, 0.05, 0.2]], dtype=np.float32)
    with torch.no_grad():
        squashed = model.actor(torch.as_tensor(obs), deterministic=True).numpy()
    command, _ = model.predict(obs, deterministic=True)
    assert np.all(np.abs(squashed) <= 1.0) and np.allclose(command, 0.45 * squashed, atol=1e-6)


def test_a_wrong_action_shape_or_a_nan_action_is_a_one_line_error_not_nan_observations() -> None:
    envs = gymnasium.make_vec(wavelander.gym.ENV_ID, num_envs=3)
    envs.reset(seed=0)
    with pytest.raises(ActionError) as shape:
        envs.step(np.zeros((2, 1), dtype=np.float32))
    assert shape.value.one_line().startswith("actions of shape (2, 1) for 3 envs, expected (3, 1); fix: pass one")
    with pytest.raises(ValueError) as nan:
        envs.step(np.array([[0.0], [np.nan], [0.0]], dtype=np.float32))
    assert isinstance(nan.value, ActionError)
    assert nan.value.one_line().startswith("action nan for env 1 is not finite; fix: check the policy's output")
    env = gymnasium.make(wavelander.gym.ENV_ID).unwrapped
    env.reset(seed=0)
    with pytest.raises(ActionError, match=r"action of shape \(2,\), expected \(1,\)"):
        env.step(np.zeros(2, dtype=np.float32))
    with pytest.raises(ActionError, match="is not finite"):
        env.step(np.array([np.inf], dtype=np.float32))
    obs, *_ = env.step(np.array([-0.2], dtype=np.float32))  # still usable after a refused action
    assert np.isfinite(obs).all()
