"""The batched landing env: shapes, dynamics, touchdown and time-out, randomisation ranges, seeded replay."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest
import torch

from wavelander.config import compose
from wavelander.errors import ConfigError
from wavelander.training.env import LandingEnv
from wavelander.training.reward import TERMS


def make(num_envs: int = 64, seed: int = 0, **env: object) -> LandingEnv:
    config = compose(["wave=train"])
    config = replace(config, env=replace(config.env, **env))
    return LandingEnv(config, num_envs, seed=seed)


def test_shapes_and_finite_values_under_random_actions() -> None:
    env = make(128)
    obs = env.get_observations()
    assert obs["policy"].shape == (128, 4) and obs["critic"].shape[0] == 128
    for _ in range(300):
        obs, reward, done, extras = env.step(torch.randn(128, 1, generator=env.generator))
        assert reward.shape == (128,) and done.shape == (128,) and extras["time_outs"].shape == (128,)
        assert all(torch.isfinite(v).all() for v in obs.values()) and torch.isfinite(reward).all()


def test_actor_gets_noise_and_critic_the_clean_observation() -> None:
    env = make(4096)
    obs = env.get_observations()
    noise = obs["policy"] - obs["critic"][:, :4]
    assert noise[:, :2].std().item() == pytest.approx(0.02, rel=0.1)
    assert noise[:, 2:].std().item() == pytest.approx(0.01, rel=0.1)
    assert torch.allclose(obs["critic"][:, 0], env.z - env.wave_state.pose[:, 0])


def test_constant_descent_touches_down_and_the_episode_restarts() -> None:
    env = make(256)
    landed = torch.zeros(256, dtype=torch.bool)
    for _ in range(300):
        _, _, done, extras = env.step(torch.full((256, 1), -0.45))
        touch = done.bool() & ~extras["time_outs"]
        assert torch.equal(touch, extras["outcome"]["contact"])
        assert (env.episode_length_buf[touch] == 0).all()
        restarted_h = env.get_observations()["critic"][touch, 0]
        assert ((restarted_h >= 0.3 - 1e-5) & (restarted_h <= 2.0 + 1e-5)).all()
        landed |= touch
    assert landed.all()


def test_a_wide_gear_touches_a_tilted_pad_above_its_centre_and_leaves_the_other_draws_alone() -> None:
    """env.gear_half_span_*: contact where the gear's first foot meets the pad, so a wide gear lands
    earlier than the paper's point gear on a tilted pad; the episodes, waves and noise are the same draws."""
    point, wide = make(256, seed=5), make(256, seed=5, gear_half_span_min=0.09, gear_half_span_max=0.11)
    assert torch.equal(point.z, wide.z) and torch.equal(point.wave_params.amplitude, wide.wave_params.amplitude)
    assert ((wide.gear_half_span >= 0.09) & (wide.gear_half_span <= 0.11)).all() and (point.gear_half_span == 0).all()
    first_point = torch.full((256,), -1)
    first_wide = torch.full((256,), -1)
    action = torch.full((256, 1), -0.3)
    for step in range(400):
        point_contact = point.step(action)[3]["outcome"]["contact"]
        wide_contact = wide.step(action)[3]["outcome"]["contact"]
        first_point[point_contact & (first_point < 0)] = step
        first_wide[wide_contact & (first_wide < 0)] = step
    both = (first_point >= 0) & (first_wide >= 0)
    assert both.all()
    assert (first_wide[both] <= first_point[both]).all()
    assert (first_wide[both] < first_point[both]).sum() > 20


def test_inverted_gear_span_range_is_refused() -> None:
    with pytest.raises(ConfigError, match="gear_half_span_min"):
        compose(["env.gear_half_span_min=0.1", "env.gear_half_span_max=0.05"])


def test_hover_times_out_at_the_limit_and_reports_a_time_out() -> None:
    env = make(64, episode_length_s=0.2, init_height_min=1.5, init_speed_max=0.0)
    for step in range(1, 11):
        _, _, done, extras = env.step(torch.zeros(64, 1))
        assert bool(done.all()) == (step == 10)
        assert bool(extras["time_outs"].all()) == (step == 10)


def test_episode_reward_is_the_sum_of_the_logged_terms_times_dt() -> None:
    env = make(32)
    total = torch.zeros(32)
    for _ in range(400):
        _, reward, done, extras = env.step(torch.full((32, 1), -0.3))
        total += reward
        if done.any():
            ended = done.bool()
            logged = sum(extras["log"][f"Episode_Reward/{term}"] for term in TERMS)
            assert torch.allclose(total[ended], logged * env.dt, rtol=1e-4, atol=1e-4)
            total[ended] = 0.0


def test_velocity_loop_is_first_order_with_tau_mass_over_damping() -> None:
    env = make(512, init_speed_max=0.0, delay_steps_max=0)
    tau = env.mass_scale / env.damping
    assert torch.allclose(env.tau, tau)
    env.step(torch.full((512, 1), -0.4))
    expected = -0.4 * (1.0 - torch.exp(-env.dt / tau))
    assert torch.allclose(env.v, expected, atol=1e-6)
    for _ in range(3):
        env.step(torch.full((512, 1), 1.0))
    assert env.v.max().item() <= 0.45 + 1e-6


def test_delay_applies_the_command_after_the_drawn_number_of_steps() -> None:
    env = make(512, init_speed_max=0.0, init_height_min=1.5)
    first_move = torch.full((512,), -1)
    for step in range(5):
        env.step(torch.full((512, 1), -0.4))
        moved = (env.v.abs() > 1e-6) & (first_move < 0)
        first_move[moved] = step
    assert torch.equal(first_move, env.delay)


def test_command_rate_limit_bounds_each_step_of_v_ref_from_hover() -> None:
    env = make(256, delay_steps_max=0, command_rate_max=0.05)
    actions = torch.randn(60, 256, 1, generator=torch.Generator().manual_seed(3))
    previous = torch.zeros(256)
    changes = []
    for action in actions:
        _, _, done, extras = env.step(action)
        command = env.commands[:, 0].clone()
        changes.append(extras["outcome"]["command_change"])
        assert ((command - previous).abs() <= 0.05 + 1e-6)[~done.bool()].all()
        previous = torch.where(done.bool(), 0.0, command)
    assert max(float(c.max()) for c in changes) == pytest.approx(0.05, abs=1e-6), "random actions hit the limit"
    free = make(256, delay_steps_max=0)
    free.step(torch.full((256, 1), -1.0))
    assert torch.allclose(free.commands[:, 0], torch.tensor(-0.45)), "no limit: the first command is the clip"


def test_randomisation_stays_in_its_ranges_and_covers_them() -> None:
    env = make(4096)
    assert set(env.delay.unique().tolist()) == {0, 1, 2, 3}
    assert env.mass_scale.min() >= 0.7 and env.mass_scale.max() <= 1.3
    assert env.mass_scale.min() < 0.72 and env.mass_scale.max() > 1.28
    assert env.damping.min() >= 3.0 and env.damping.max() <= 12.0
    counts = (env.wave_params.amplitude[:, 0] > 0).sum(-1)
    assert counts.min() == 3 and counts.max() == 8


def test_tilt_scale_shrinks_the_pad_tilt_of_new_episodes() -> None:
    env = make(64)
    env.set_tilt_scale(0.25)
    restarted = torch.zeros(64, dtype=torch.bool)
    for _ in range(300):
        _, _, done, _ = env.step(torch.full((64, 1), -0.45))
        restarted |= done.bool()
    assert restarted.all()
    assert env.wave_params.bound[:, 1].max().item() <= math.radians(60) * 0.25 + 1e-6


def test_seeded_envs_replay_exactly_and_seeds_differ() -> None:
    def rollout(seed: int) -> tuple[torch.Tensor, torch.Tensor]:
        env = make(64, seed=seed)
        observations, rewards = [], []
        for k in range(150):
            obs, reward, _, _ = env.step(torch.full((64, 1), -0.3 + 0.002 * k))
            observations.append(obs["policy"])
            rewards.append(reward)
        return torch.stack(observations), torch.stack(rewards)

    a, b, c = rollout(3), rollout(3), rollout(4)
    assert torch.equal(a[0], b[0]) and torch.equal(a[1], b[1])
    assert not torch.equal(a[0], c[0])


def _true_tilt(env: LandingEnv) -> torch.Tensor:
    from wavelander.landing.attitude import quat_from_roll_pitch, tilt_from_quat

    return tilt_from_quat(quat_from_roll_pitch(env.wave_state.pose[:, 1], env.wave_state.pose[:, 2]))


def test_tilt_rate_is_the_backward_difference_even_when_other_envs_reset() -> None:
    overrides = ["wave=30deg", "env.obs_noise_attitude=0", "env.init_height_min=0.3", "env.init_height_max=3.0"]
    env = LandingEnv(compose(overrides), 128, seed=3)
    previous, checked = _true_tilt(env), 0
    for _ in range(200):
        _, _, done, _ = env.step(torch.full((128, 1), -0.3))
        tilt, observed = _true_tilt(env), env.get_observations()["policy"]
        kept = ~done.bool()
        if bool((~kept).any()):
            expected = (tilt - previous) / env.dt
            torch.testing.assert_close(observed[kept, 3], expected[kept], atol=1e-4, rtol=0)
            checked += int(kept.sum())
        previous = tilt
    assert checked > 1000


def test_touchdown_outcome_keeps_the_tilt_at_contact_after_the_env_resets() -> None:
    env = LandingEnv(compose(["wave=60deg", "env.init_height_min=0.3", "env.init_height_max=2.0"]), 128, seed=4)
    for _ in range(300):
        tilt_before = _true_tilt(env)
        _, _, done, extras = env.step(torch.full((128, 1), -0.45))
        touched = done.bool() & extras["outcome"]["contact"]
        if bool(touched.any()):
            break
    contact_tilt = extras["outcome"]["tilt"][touched]
    assert not torch.allclose(contact_tilt, _true_tilt(env)[touched])
    assert torch.all((contact_tilt - tilt_before[touched]).abs() < 0.05)


def test_the_critic_sees_the_pads_coming_tilt_and_without_foresight_it_is_the_papers_critic() -> None:
    """env.critic_foresight_s appends the pad's multisine tilt every 0.1 s ahead to the critic's input and changes
    nothing else; with no OU noise and no smoothing it is the tilt the pad then has (the wave model lags it by one
    wave step, 10 ms), and it says more about that tilt than the tilt now does."""
    calm = ["wave=60deg", "wave.ou_sigma_min=0", "wave.ou_sigma_max=0", "wave.smoothing_alpha=1"]
    calm += ["env.init_height_min=1.5", "env.episode_length_s=30"]
    plain = LandingEnv(compose(calm), 256, seed=6)
    ahead = LandingEnv(compose([*calm, "env.critic_foresight_s=1.0"]), 256, seed=6)
    width = plain.get_observations()["critic"].shape[1]
    assert ahead.get_observations()["critic"].shape[1] == width + 10
    recorded, seen = [], []
    for _ in range(60):
        seen.append(ahead.get_observations()["critic"][:, 2])
        recorded.append(ahead.get_observations()["critic"][:, width:])
        obs, _, done, _ = ahead.step(torch.zeros(256, 1))
        reference, _, _, _ = plain.step(torch.zeros(256, 1))
        assert not done.any()
        assert torch.equal(obs["critic"][:, :width], reference["critic"]) and torch.equal(
            obs["policy"], reference["policy"]
        )
    for horizon in (1, 5, 10):  # 0.1, 0.5 and 1.0 s ahead: 5, 25 and 50 control steps
        later = 5 * horizon
        predicted = torch.stack([recorded[k][:, horizon - 1] for k in range(60 - later)])
        actual = torch.stack([seen[k + later] for k in range(60 - later)])
        now = torch.stack(seen[: 60 - later])
        error = (predicted - actual).abs().mean()
        assert error < 0.01 and error < 0.2 * (now - actual).abs().mean()
