"""Thrust limits and rotor lag in the 1-D env: the defaults are today's env bit for bit; the new stages behave."""

from __future__ import annotations

import hashlib
import math
from dataclasses import replace

import numpy as np
import pytest
import torch

from wavelander.config import compose
from wavelander.errors import ConfigError
from wavelander.stages.composition import stage_overrides
from wavelander.training.env import LandingEnv
from wavelander.training.vertical import GRAVITY, vertical_response

# sha256 of a seeded rollout recorded from the env before thrust limits and rotor lag existed (commit cf4b45f).
BEFORE = {
    "paper": "77258e4b61c9c54ea62e2cccc012a56c6c8ad432a6830b9d9abb50ea02aba77e",
    "finetune": "659c1256e14a85b5456f0acdf23350a7b54965cb4a25f656be940b4fdfc7c183",
}


def rollout_digest(overrides: list[str], num_envs: int = 64, steps: int = 300, seed: int = 7) -> str:
    """sha256 of every observation, reward, done flag and vehicle state of a seeded rollout with random actions."""
    env = LandingEnv(compose(stage_overrides("train", [*overrides, "device=cpu"])), num_envs, seed=seed)
    actions = torch.Generator().manual_seed(11)
    digest = hashlib.sha256(env.get_observations()["critic"].numpy().tobytes())
    for _ in range(steps):
        obs, reward, done, _ = env.step(0.5 * torch.randn(num_envs, 1, generator=actions) - 0.1)
        for tensor in (obs["policy"], obs["critic"], reward, done, env.z, env.v):
            digest.update(tensor.contiguous().numpy().tobytes())
    return digest.hexdigest()


@pytest.mark.parametrize(
    ("name", "overrides"), [("paper", ["reward=paper", "ppo=paper"]), ("finetune", ["experiment=finetune"])]
)
def test_the_default_env_replays_the_env_before_thrust_limits_bit_for_bit(name: str, overrides: list[str]) -> None:
    assert rollout_digest(overrides) == BEFORE[name]


REALISTIC = {
    "thrust_to_weight_min": 1.4,
    "thrust_to_weight_max": 2.5,
    "idle_thrust_fraction": 0.05,
    "rotor_tau_min_s": 0.015,
    "rotor_tau_max_s": 0.08,
}


def make(num_envs: int, seed: int = 0, **env: object) -> LandingEnv:
    config = compose(["wave=train"])
    return LandingEnv(replace(config, env=replace(config.env, **env)), num_envs, seed=seed)


def test_the_drawn_vehicles_span_the_ranges_and_their_bounds_follow_from_thrust_to_weight_and_mass() -> None:
    env = make(4096, **REALISTIC)
    tw, lag = env.thrust_to_weight, env.rotor_tau
    assert tw.min() >= 1.4 and tw.max() <= 2.5 and tw.min() < 1.42 and tw.max() > 2.48
    assert lag.min() >= 0.015 and lag.max() <= 0.08 and lag.min() < 0.016 and lag.max() > 0.079
    ratio = tw / env.mass_scale
    torch.testing.assert_close(env.accel_max, GRAVITY * (ratio - 1.0))
    torch.testing.assert_close(env.accel_min, GRAVITY * (0.05 * ratio - 1.0))
    assert (env.accel_min < 0).all() and (env.accel_max > 0).all(), "every drawn vehicle can hover"


def test_limits_leave_the_other_draws_of_a_seed_alone() -> None:
    plain, limited = make(256, seed=5), make(256, seed=5, **REALISTIC)
    for a, b in (
        (plain.z, limited.z),
        (plain.tau, limited.tau),
        (plain.wave_params.amplitude, limited.wave_params.amplitude),
    ):
        assert torch.equal(a, b)
    assert torch.isinf(plain.accel_max).all() and (plain.rotor_tau == 0).all()


def test_a_saturating_vehicle_never_accelerates_beyond_its_bounds() -> None:
    """Full-scale climbs and descents, held for a second each: the delivered acceleration, and the mean one over
    each step, stay inside [accel_min, accel_max], and the commands do drive them onto the bounds."""
    for lag in (0.0, 0.08):
        weak = {"thrust_to_weight_max": 1.6, "rotor_tau_min_s": lag, "rotor_tau_max_s": lag, "delay_steps_max": 0}
        env = make(512, **{**REALISTIC, **weak})
        at_bound = 0
        for step in range(200):
            v, low, high = env.v.clone(), env.accel_min.clone(), env.accel_max.clone()
            _, _, done, _ = env.step(torch.full((512, 1), 0.45 if step // 50 % 2 == 0 else -0.45))
            kept = ~done.bool()
            mean = (env.v - v) / env.dt
            assert (mean[kept] <= high[kept] + 1e-3).all() and (mean[kept] >= low[kept] - 1e-3).all()
            accel = env.accel[kept]
            assert (accel <= high[kept] + 1e-5).all() and (accel >= low[kept] - 1e-5).all()
            at_bound += int((accel > 0.95 * high[kept]).sum())
        assert at_bound > 500, "the climbs saturate"


def test_the_rotor_lag_shows_its_time_constant_in_the_delivered_acceleration() -> None:
    """A step of v_ref on a very slow velocity loop (its command nearly constant): the delivered acceleration
    reaches 1 - 1/e of its command after rotor_tau, within 10 %."""
    for rotor_tau in (0.015, 0.04, 0.08):
        response = vertical_response(np.full(400, 0.3), tau=100.0, dt=0.001, rotor_tau=rotor_tau, substeps=1)
        times = np.arange(1, 401) * 0.001
        rise = times[np.argmax(response["accel"] >= (1.0 - math.exp(-1.0)) * 0.3 / 100.0)]
        assert rise == pytest.approx(rotor_tau, rel=0.1)


def test_the_env_delivers_a_saturated_command_through_its_drawn_rotor_lag() -> None:
    """Climb at full thrust from hover: the delivered acceleration rises as accel_max (1 - exp(-t / rotor_tau));
    the time constant fitted from the env's samples is the drawn one within 10 %."""
    env = make(
        256, thrust_to_weight_min=1.2, thrust_to_weight_max=1.3, mass_range=0.0, damping_min=12.0,
        init_speed_max=0.0, delay_steps_max=0, rotor_tau_min_s=0.015, rotor_tau_max_s=0.08,
    )  # fmt: skip
    samples = []
    for _ in range(3):
        env.step(torch.full((256, 1), 0.45))
        samples.append(env.accel / env.accel_max)
    times = env.dt * torch.arange(1, 4)[:, None]
    fitted = -times / torch.log1p(-torch.stack(samples).clamp(max=1 - 1e-6))
    rising = torch.stack(samples) < 0.98
    assert rising[0].all()
    ratio = (fitted / env.rotor_tau)[rising]
    assert ((ratio > 0.9) & (ratio < 1.1)).all()


def test_an_unbounded_lag_free_substep_is_the_exact_first_order_step() -> None:
    exact = vertical_response(np.full(60, -0.4), tau=0.06, dt=0.02)
    stepped = vertical_response(np.full(60, -0.4), tau=0.06, dt=0.02, accel_min=-1e9, accel_max=1e9)
    np.testing.assert_allclose(stepped["v"], exact["v"], atol=1e-12)
    np.testing.assert_allclose(stepped["z"], exact["z"], atol=1e-5)


def test_the_response_applies_the_delay_as_the_env_does() -> None:
    response = vertical_response(np.full(10, -0.3), tau=0.1, dt=0.02, delay_steps=3, accel_max=1.0, rotor_tau=0.03)
    assert (response["v"][:3] == 0).all() and (response["v"][3:] < 0).all()
    env = make(1, delay_steps_max=0, init_speed_max=0.0, thrust_to_weight_min=1.5, thrust_to_weight_max=1.5,
               mass_range=0.0, rotor_tau_min_s=0.03, rotor_tau_max_s=0.03)  # fmt: skip
    mirrored = vertical_response(
        np.full(10, -0.3), tau=float(env.tau[0]), dt=env.dt, accel_min=float(env.accel_min[0]),
        accel_max=float(env.accel_max[0]), rotor_tau=0.03,
    )  # fmt: skip
    speeds = []
    for _ in range(10):
        env.step(torch.full((1, 1), -0.3))
        speeds.append(float(env.v[0]))
    np.testing.assert_allclose(speeds, mirrored["v"], atol=1e-5)


def test_limited_envs_replay_exactly_and_seeds_differ() -> None:
    def rollout(seed: int) -> torch.Tensor:
        env = make(64, seed=seed, **REALISTIC)
        actions = torch.Generator().manual_seed(1)
        return torch.stack([env.step(torch.randn(64, 1, generator=actions))[0]["policy"] for _ in range(100)])

    assert torch.equal(rollout(3), rollout(3)) and not torch.equal(rollout(3), rollout(4))


@pytest.mark.parametrize(
    ("overrides", "field"),
    [
        (["env.thrust_to_weight_min=2.0", "env.thrust_to_weight_max=1.5"], "env.thrust_to_weight_min"),
        (["env.thrust_to_weight_min=0.9", "env.thrust_to_weight_max=1.5"], "env.thrust_to_weight_min"),
        (["env.thrust_to_weight_min=1.2", "env.thrust_to_weight_max=1.5"], "env.mass_range"),
        (["env.thrust_to_weight_min=1.5"], "env.thrust_to_weight_max"),
        (["env.rotor_tau_min_s=0.05", "env.rotor_tau_max_s=0.02"], "env.rotor_tau_min_s"),
        (["env.rotor_tau_max_s=-0.01"], "env.rotor_tau_max_s"),
        (["env.thrust_to_weight_min=1.5", "env.thrust_to_weight_max=2.5", "env.idle_thrust_fraction=0.3"],
         "env.idle_thrust_fraction"),
    ],
)  # fmt: skip
def test_bad_ranges_are_refused_in_one_line_naming_the_field_and_the_fix(overrides: list[str], field: str) -> None:
    with pytest.raises(ConfigError) as error:
        compose(overrides)
    line = error.value.one_line()
    assert "\n" not in line and field in error.value.problem and "fix:" in line and field in line.split("fix:")[1]
