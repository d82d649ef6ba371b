"""One episode-physics path: `eval` and the deploy plant fly the same controller, pad and touchdown metrics."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers.policies import SlowingDescent, save_policy

from wavelander.config import compose
from wavelander.control.cascade import lateral_velocity_reference
from wavelander.deploy.commander import build_commander
from wavelander.deploy.loop import fly_in_process, true_tag
from wavelander.deploy.plant import CascadePlant, velocity_loop_gains
from wavelander.evaluation.protocol import EpisodeSpec, simulate
from wavelander.landing.episode import initial_conditions
from wavelander.landing.policy import load_policy
from wavelander.motion.platform import episode_motion
from wavelander.sim.vehicle import load_vehicle


def test_the_opened_position_loop_passes_the_velocity_setpoint_through_exactly() -> None:
    gains = velocity_loop_gains(compose([]).vehicle)
    rng = np.random.default_rng(0)
    error, rate, integral, setpoint = (rng.normal(size=(5, 2)) for _ in range(4))
    velocity, _ = lateral_velocity_reference(error, rate, integral, setpoint, gains)
    np.testing.assert_array_equal(velocity, setpoint)


def test_one_seed_lands_alike_through_eval_and_through_the_deploy_plant(tmp_path: Path) -> None:
    """Seed 0 of the paper's 30 deg preset, one scripted policy, a perfect link and the simulator's tag pose.

    Tolerances: what still differs is where the lateral loop runs (eval: the cascade's SE(2) PID on the true pad
    every 2 ms physics step; deploy: the node's PID on the tag estimate every 20 ms control tick), so alignment
    latches a few control ticks apart (measured 0.02-0.05 s on seeds 0-3). Touchdown time is held to 5 ticks
    (0.1 s); in that time the 30 deg pad tilts by up to ~0.02 rad and the impact speed moves by a few cm/s. The
    contact geometry (gear point against pad) is the same function on the same physics: 1 mm.
    """
    policy = save_policy(tmp_path / "exported", SlowingDescent())
    config = compose(
        [
            "wave=30deg",
            "eval.obs_noise=false",
            f"eval.policy={policy}",
            f"deploy.policy={policy}",
            "deploy.filter_alpha=1.0",
            "deploy.tag_period_s=0.02",
            "deploy.warmup_measurements=2",
        ]
    )
    e = config.eval
    starts = initial_conditions(config, 1)
    rows: list[dict] = []
    simulate(
        [EpisodeSpec(config.vehicle.name, config.wave.name, "wavelander", 0)],
        config,
        load_vehicle(config.vehicle, e.physics_dt),
        config.vehicle,
        {config.wave.name: episode_motion(config.seed, config.wave, range(1), e.time_limit_s)},
        starts,
        {"wavelander": load_policy(str(policy), config.output_dir)},
        rows.extend,
    )
    plant = CascadePlant(config, starts[0, 0], (starts[0, 1], starts[0, 2]), 0, e.time_limit_s)
    flight = fly_in_process(plant, build_commander(config, lambda _: None), 0.02, e.time_limit_s, true_tag)
    evaluated, deployed = rows[0], flight.touchdown
    assert evaluated["landed"] and deployed is not None
    assert deployed["contact"] == evaluated["contact"] == "gear"
    assert deployed["time_to_touchdown"] == pytest.approx(evaluated["time_to_touchdown"], abs=0.1)
    assert deployed["theta_td"] == pytest.approx(evaluated["theta_td"], abs=0.02)
    assert deployed["pad_tilt_td"] == pytest.approx(evaluated["pad_tilt_td"], abs=0.02)
    assert deployed["impact_speed"] == pytest.approx(evaluated["impact_speed"], abs=0.05)
    assert deployed["lateral_offset"] == pytest.approx(evaluated["lateral_offset"], abs=1e-3)
    assert deployed["h_td"] == pytest.approx(evaluated["h_td"], abs=1e-3)


def test_the_deploy_node_follows_a_deck_that_makes_way_to_touchdown(tmp_path: Path) -> None:
    """sim-mavlink's and render's plant moves its pad as eval does; with the tag-estimated pad velocity fed
    forward (the default), the node aligns over a drifting deck and lands on it, as the evaluation's cascade does."""
    policy = save_policy(tmp_path / "exported", SlowingDescent())
    config = compose(
        [
            "wave=30deg",
            "disturbance=drift_0.2",
            f"deploy.policy={policy}",
            "deploy.tag_period_s=0.02",
        ]
    )
    starts = initial_conditions(config, 1)
    plant = CascadePlant(config, starts[0, 0], (starts[0, 1], starts[0, 2]), 0, config.eval.time_limit_s)
    flight = fly_in_process(plant, build_commander(config, lambda _: None), 0.02, config.eval.time_limit_s, true_tag)
    assert flight.touchdown is not None and flight.touchdown["contact"] == "gear"
    assert flight.touchdown["lateral_offset"] < config.eval.align_radius_m
    pad_xy, _ = plant.pad()
    assert np.hypot(*pad_xy[:2]) > 0.2 * flight.touchdown["time_to_touchdown"], "the deck moved on"
