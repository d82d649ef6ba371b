"""env.observation=attitude: the actor also sees the pad's roll, pitch and their rates, and every consumer of the
exported policy (policy.json, the loader, the MuJoCo evaluation, the Gymnasium face) builds that observation."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest
import torch
from typer.testing import CliRunner
from wavelander.cli.main import app

from wavelander.config import compose
from wavelander.errors import ConfigError
from wavelander.gym.vector import LandingVectorEnv
from wavelander.landing.policy import load_policy
from wavelander.stages.composition import stage_overrides
from wavelander.training.env import LandingEnv

runner = CliRunner()
ATTITUDE = ["h", "hdot", "tilt", "tilt_rate", "roll", "pitch", "roll_rate", "pitch_rate"]


def config(*overrides: str):
    return compose(stage_overrides("train", ["device=cpu", *overrides]))


def test_the_attitude_env_shows_the_papers_four_then_the_pads_roll_pitch_and_rates() -> None:
    paper = LandingEnv(config(), 64, seed=3)
    attitude = LandingEnv(config("env.observation=attitude"), 64, seed=3)
    assert paper.get_observations()["policy"].shape == (64, 4)
    assert attitude.get_observations()["policy"].shape == (64, 8)
    clean = attitude.get_observations()["critic"]
    torch.testing.assert_close(clean[:, :4], paper.get_observations()["critic"][:, :4])
    pose = attitude.wave_state.pose
    torch.testing.assert_close(clean[:, 4:6], pose[:, 1:3], atol=1e-6, rtol=0)
    before = pose[:, 1:3].clone()
    obs, *_ = attitude.step(torch.zeros(64, 1))
    rates = (attitude.get_observations()["critic"][:, 4:6] - before) / attitude.dt
    torch.testing.assert_close(obs["critic"][:, 6:8], rates, atol=1e-4, rtol=0)


def test_an_unknown_observation_kind_is_refused_at_compose() -> None:
    try:
        config("env.observation=euler")
    except ConfigError as error:
        assert "env.observation" in str(error) and "paper, attitude" in str(error)
    else:
        raise AssertionError("env.observation=euler was accepted")


def test_the_gym_face_has_the_configured_observation_size() -> None:
    env = LandingVectorEnv(num_envs=4, overrides=["env.observation=attitude"])
    obs, _ = env.reset(seed=0)
    assert env.single_observation_space.shape == (8,) and obs.shape == (4, 8)


@pytest.mark.slow
def test_an_attitude_policy_trains_exports_and_flies_in_mujoco(tmp_path: Path, isolated: list[str]) -> None:
    tiny = ["ppo.num_envs=32", "ppo.num_steps_per_env=8", "ppo.num_mini_batches=2", "ppo.num_learning_epochs=1"]
    tiny += ["ppo.validation_episodes=16", "ppo.validation_waves=[]", "ppo.max_iterations=1", "run_name=t"]
    trained = runner.invoke(app, ["train", *isolated, *tiny, "env.episode_length_s=0.1", "env.observation=attitude"])
    assert trained.exit_code == 0, trained.output
    (exported,) = (tmp_path / "train").glob("*-t/exported")
    meta = json.loads((exported / "policy.json").read_text())
    assert meta["observation"] == ATTITUDE and meta["obs_size"] == 8 and len(meta["units"]) == 8
    for backend in ("torchscript", "onnx"):
        policy = load_policy(str(exported / "policy.pt"), str(tmp_path), backend)
        policy.reset(3)
        assert policy.observation == "attitude" and policy.act(np.zeros((3, 8))).shape == (3,)
    args = ["eval", *isolated, "--policy", str(exported / "policy.pt"), "--seeds", "2", "run_name=e"]
    flown = runner.invoke(app, [*args, "eval.strategies=[wavelander,wait_calm]"])
    assert flown.exit_code == 0, flown.output
    (run,) = (tmp_path / "evaluate").glob("*-e")
    rows = list(csv.DictReader((run / "episodes.csv").open()))
    assert sorted((row["strategy"], row["seed"]) for row in rows) == [
        ("wait_calm", "0"),
        ("wait_calm", "1"),
        ("wavelander", "0"),
        ("wavelander", "1"),
    ]
