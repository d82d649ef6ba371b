"""Quaternion and tilt maths agree with MuJoCo's conventions and the paper's formulas."""

from __future__ import annotations

import mujoco
import numpy as np
import torch

from wavelander.landing.attitude import (
    normal_from_roll_pitch,
    quat_from_roll_pitch,
    roll_pitch_from_quat,
    tilt_from_quat,
)
from wavelander.landing.observation import OBSERVATIONS, build_observation, observation_size, pad_angles


def test_roll_pitch_round_trip_through_the_papers_formulas() -> None:
    rng = np.random.default_rng(0)
    roll, pitch = rng.uniform(-1.2, 1.2, 50), rng.uniform(-1.2, 1.2, 50)
    back_roll, back_pitch = roll_pitch_from_quat(quat_from_roll_pitch(roll, pitch))
    np.testing.assert_allclose(back_roll, roll, atol=1e-12)
    np.testing.assert_allclose(back_pitch, pitch, atol=1e-12)
    np.testing.assert_allclose(tilt_from_quat(quat_from_roll_pitch(roll, pitch)), np.hypot(roll, pitch), atol=1e-12)


def test_pad_quaternion_is_ry_rx_in_mujoco_convention() -> None:
    roll, pitch = 0.3, -0.4
    matrix = np.zeros(9)
    mujoco.mju_quat2Mat(matrix, quat_from_roll_pitch(np.array(roll), np.array(pitch)))
    rx = np.array([[1, 0, 0], [0, np.cos(roll), -np.sin(roll)], [0, np.sin(roll), np.cos(roll)]])
    ry = np.array([[np.cos(pitch), 0, np.sin(pitch)], [0, 1, 0], [-np.sin(pitch), 0, np.cos(pitch)]])
    np.testing.assert_allclose(matrix.reshape(3, 3), ry @ rx, atol=1e-12)
    np.testing.assert_allclose(normal_from_roll_pitch(np.array(roll), np.array(pitch)), (ry @ rx)[:, 2], atol=1e-12)


def test_observation_is_identical_from_numpy_and_torch() -> None:
    rng = np.random.default_rng(1)
    h, hdot = rng.uniform(0, 2, 8), rng.uniform(-0.5, 0.5, 8)
    quat = quat_from_roll_pitch(rng.uniform(-0.5, 0.5, 8), rng.uniform(-0.5, 0.5, 8))
    previous = pad_angles(quat_from_roll_pitch(rng.uniform(-0.5, 0.5, 8), rng.uniform(-0.5, 0.5, 8)))
    for kind in OBSERVATIONS:
        obs_np, angles_np = build_observation(h, hdot, quat, previous, 0.02, kind)
        obs_t, _ = build_observation(*(torch.as_tensor(x) for x in (h, hdot, quat, previous)), 0.02, kind)
        np.testing.assert_allclose(obs_t.numpy(), obs_np, atol=1e-12)
        np.testing.assert_allclose(obs_np[:, 3], (angles_np[:, 0] - previous[:, 0]) / 0.02, atol=1e-9)
        assert obs_np.shape == (8, observation_size(kind))


def test_the_attitude_observation_is_the_papers_followed_by_roll_pitch_and_their_rates() -> None:
    rng = np.random.default_rng(2)
    roll, pitch = rng.uniform(-0.5, 0.5, 6), rng.uniform(-0.5, 0.5, 6)
    before_roll, before_pitch = roll - 0.01, pitch + 0.02
    quat = quat_from_roll_pitch(roll, pitch)
    previous = pad_angles(quat_from_roll_pitch(before_roll, before_pitch))
    h, hdot = rng.uniform(0, 2, 6), rng.uniform(-0.5, 0.5, 6)
    paper, _ = build_observation(h, hdot, quat, previous, 0.02, "paper")
    attitude, angles = build_observation(h, hdot, quat, previous, 0.02, "attitude")
    np.testing.assert_array_equal(attitude[:, :4], paper)
    np.testing.assert_allclose(attitude[:, 4], roll, atol=1e-12)
    np.testing.assert_allclose(attitude[:, 5], pitch, atol=1e-12)
    np.testing.assert_allclose(attitude[:, 6], 0.01 / 0.02, atol=1e-9)
    np.testing.assert_allclose(attitude[:, 7], -0.02 / 0.02, atol=1e-9)
    np.testing.assert_allclose(angles[:, 0], np.hypot(roll, pitch), atol=1e-12)
