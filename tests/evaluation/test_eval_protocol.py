"""The paired-seed protocol: streams, touchdown metrics, behaviour on the presets, batch independence."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers.policies import write_policy

from wavelander.config import compose
from wavelander.config.presets import cell_configs
from wavelander.evaluation.grid import run_grid
from wavelander.evaluation.protocol import EpisodeSpec, Trace, observation_noise, simulate
from wavelander.evaluation.strategies import STRATEGIES, Strategy
from wavelander.landing.episode import initial_conditions
from wavelander.motion.multisine import episode_rngs, rollout, sample_episode_params
from wavelander.motion.platform import episode_motion
from wavelander.sim.vehicle import load_vehicle


def _run(overrides: list[str], strategy: str = "constant", seeds: int = 4, **kwargs):
    config = compose([*overrides, f"eval.seeds={seeds}", f"eval.strategies=[{strategy}]"])
    vehicle = load_vehicle(config.vehicle, config.eval.physics_dt)
    tracks = {config.wave.name: episode_motion(config.seed, config.wave, range(seeds), config.eval.time_limit_s)}
    specs = [EpisodeSpec(config.vehicle.name, config.wave.name, strategy, i) for i in range(seeds)]
    rows: list[dict] = []
    simulate(
        specs, config, vehicle, config.vehicle, tracks, initial_conditions(config, seeds), {}, rows.extend, **kwargs
    )
    return sorted(rows, key=lambda r: r["seed"]), config


def test_pad_motion_is_the_stream_wavelander_waves_shows() -> None:
    config = compose(["wave=40deg", "seed=3"])
    track = episode_motion(config.seed, config.wave, range(5), 2.0)
    for i in (0, 4):
        rngs = episode_rngs(3, [i])
        alone = rollout(sample_episode_params(config.wave, rngs), rngs, track.pose.shape[1] - 1)
        np.testing.assert_array_equal(track.pose[i], alone.pose[0])


def test_initial_states_do_not_shift_when_seeds_are_added() -> None:
    config = compose(["seed=5"])
    few, many = initial_conditions(config, 3), initial_conditions(config, 20)
    np.testing.assert_array_equal(few, many[:3])
    assert (many[:, 0] >= config.eval.init_height_min).all() and (many[:, 0] <= config.eval.init_height_max).all()
    radius = np.hypot(many[:, 1], many[:, 2])
    assert (radius >= config.eval.init_offset_min).all() and (radius <= config.eval.init_offset_max).all()


@pytest.mark.parametrize("vehicle", ["cf2", "x2"])
def test_constant_descent_on_a_calm_pad_lands_level_at_h_zero(vehicle: str) -> None:
    calm = [
        f"vehicle={vehicle}",
        "wave.tilt_bound_deg=0.1",
        "wave.heave_bound_m=0.0",
        "wave.ou_sigma_max=0.0",
        "wave.ou_sigma_min=0.0",
    ]
    rows, config = _run(calm, seeds=3)
    for row in rows:
        assert row["landed"] and row["success"] and row["contact"] == "gear"
        assert row["theta_td"] < 0.01
        assert abs(row["h_td"]) < 1e-3, "first contact of level gear on a level pad is at h = 0"
        assert row["impact_speed"] == pytest.approx(0.3, abs=0.02)
        assert row["lateral_offset"] <= config.eval.align_radius_m
        assert row["align_time"] > 0 and row["retreats"] == 0
        height = initial_conditions(config, 3)[row["seed"], 0]
        assert row["time_to_touchdown"] == pytest.approx(row["align_time"] + height / 0.3, abs=0.5)


@pytest.mark.parametrize("vehicle", ["cf2", "x2"])
def test_no_flip_or_runaway_on_the_60deg_preset_while_descending(vehicle: str) -> None:
    rows, config = _run([f"vehicle={vehicle}", "wave=60deg"], seeds=8)
    limit = np.radians(config.vehicle.tilt_limit_deg)
    for row in rows:
        assert row["landed"], "every descent reaches the pad"
        assert row["max_body_tilt"] < limit + 0.1
        assert row["theta_td"] == pytest.approx(row["pad_tilt_td"], abs=0.1), "the vehicle stays near level"


class _Bounce(Strategy):
    """Test strategy: descend, but climb whenever closer than 0.4 m (never lands)."""

    name = "bounce"

    def command(self, rows: np.ndarray, obs: np.ndarray) -> np.ndarray:
        return np.where(obs[:, 0] < 0.4, 0.2, -0.3)


def test_a_strategy_that_never_lands_times_out_and_counts_retreats(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(STRATEGIES, "bounce", _Bounce)
    rows, _ = _run(["eval.time_limit_s=8"], strategy="bounce", seeds=2)
    for row in rows:
        assert not row["landed"] and not row["success"] and row["contact"] == "none"
        assert np.isnan(row["theta_td"]) and np.isnan(row["time_to_touchdown"])
        assert row["retreats"] >= 2
        assert row["command_change"] > 0.01, "switching between climb and descent is not smooth"


def test_constant_descent_never_changes_its_command_after_engaging() -> None:
    rows, _ = _run([], seeds=2)
    assert [row["command_change"] for row in rows] == [0.0, 0.0]


def test_traces_record_each_control_step_up_to_touchdown() -> None:
    traces = {0: Trace(EpisodeSpec("cf2", "30deg", "constant", 0))}
    rows, config = _run([], seeds=2, traces=traces)
    columns = traces[0].columns
    assert columns["contact"][-1] == 1 and sum(columns["contact"]) == 1
    assert columns["t"][-1] == pytest.approx(rows[0]["time_to_touchdown"])
    assert np.diff(columns["t"][:-1]) == pytest.approx(config.control_dt)
    engaged = np.array(columns["engaged"][:-1], dtype=bool)
    assert (np.array(columns["v_ref"][:-1])[~engaged] == 0).all(), "altitude hold before alignment"
    assert np.array(columns["v_ref"][:-1])[engaged] == pytest.approx(-0.3)


def _same(a: dict, b: dict) -> bool:
    """Row equality with NaN equal to NaN."""
    return a.keys() == b.keys() and all(a[k] == b[k] or (a[k] != a[k] and b[k] != b[k]) for k in a)


def test_results_do_not_depend_on_batch_size_compaction_or_threads(tmp_path: Path) -> None:
    policy = write_policy(tmp_path / "train", bias=-0.4)
    base = ["eval.seeds=3", "eval.vehicles=[cf2]", "eval.waves=[60deg]", f"eval.policy={policy}", "eval.time_limit_s=8"]
    results = []
    runs = (
        ["eval.batch_size=0", "eval.threads=1"],
        ["eval.batch_size=2", "eval.compact_fraction=0", "eval.threads=2"],
        ["eval.batch_size=4", "eval.threads=2"],
    )
    for extra in runs:
        overrides = [*base, *extra]
        config = compose(overrides)
        vehicles, waves = cell_configs(config, overrides)
        folder = tmp_path / str(len(results))
        folder.mkdir()
        rows, _, _ = run_grid(config, vehicles, waves, folder)
        results.append(rows)
        assert (folder / "episodes.csv").read_text().count("\n") == 7
    assert {r["strategy"] for r in results[0]} == {"wavelander", "constant"}
    assert any(r["landed"] for r in results[0] if r["strategy"] == "wavelander")
    for other in results[1:]:
        assert all(_same(a, b) for a, b in zip(results[0], other, strict=True))


@pytest.mark.parametrize("deck", ["drift_0.2", "usv_1ms", "ship_3ms"])
def test_constant_descent_lands_on_a_deck_that_makes_way(deck: str) -> None:
    """The lateral loop follows a drifting, swaying or steaming deck down to touchdown; the lateral offset is
    recorded, and the touchdown velocity relative to the moving pad is the descent, not the deck's speed."""
    rows, config = _run(["wave=30deg", f"disturbance={deck}"], seeds=3)
    for row in rows:
        assert row["landed"] and row["contact"] == "gear"
        assert 0 <= row["lateral_offset"] < 2 * config.eval.align_radius_m
        assert 0.05 < row["touchdown_normal_speed"] < 1.0
        assert row["touchdown_tangential_speed"] < 0.3


@pytest.mark.parametrize("name", ["cf2_realistic", "x2_realistic"])
def test_the_realistic_vehicles_fly_and_land_under_constant_descent(name: str) -> None:
    rows, _ = _run(["wave=30deg", f"vehicle={name}"], seeds=3)
    for row in rows:
        assert row["landed"] and row["contact"] == "gear"
        assert row["max_body_tilt"] < 0.6
        assert 0.05 < row["touchdown_normal_speed"] < 1.0


def test_observation_noise_is_off_by_default_and_paired_per_seed_when_on() -> None:
    assert not observation_noise(compose([]), 0, 10).any()
    config = compose(["eval.obs_noise=true", "seed=2"])
    first, again, other = (
        observation_noise(config, 0, 50),
        observation_noise(config, 0, 50),
        observation_noise(config, 1, 50),
    )
    np.testing.assert_array_equal(first, again)
    assert not np.array_equal(first, other)
    assert first[:, 0].std() == pytest.approx(config.env.obs_noise_height, rel=0.5)
    assert first[:, 2].std() == pytest.approx(config.env.obs_noise_attitude, rel=0.5)
