"""A policy that outputs NaN or inf: refused at load time when a probe shows it, a named failure of its own
episode when it happens later (never touching the other rows of the lock-step batch), a failsafe in `fly`."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
import torch
from helpers.commander import fly_fresh, make_commander
from helpers.policies import save_policy

from wavelander.config import compose
from wavelander.deploy.commander import guard_setpoint
from wavelander.errors import CheckpointError
from wavelander.landing.policy import load_policy
from wavelander.runtime.registry import run_stage


class LateNaN(torch.nn.Module):
    """Descends at 0.2 m/s and counts its calls in the hidden state; from call `after` on it outputs NaN."""

    def __init__(self, after: int) -> None:
        super().__init__()
        self.after = after

    def forward(self, obs: torch.Tensor, hidden: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        hidden = hidden + 1.0
        broken = hidden[0, :, :1] > self.after
        action = torch.where(broken, torch.full_like(obs[:, :1], float("nan")), torch.full_like(obs[:, :1], -0.2))
        return action, hidden


def test_a_policy_that_outputs_nan_on_the_probe_is_refused_at_load(tmp_path: Path) -> None:
    path = save_policy(tmp_path / "exported", LateNaN(after=2))
    with pytest.raises(CheckpointError, match="non-finite action") as raised:
        load_policy(str(path), str(tmp_path))
    assert "\n" not in raised.value.one_line()


def _episodes(isolated: list[str], *overrides: str) -> list[dict]:
    common = [*isolated, "vehicle=cf2", "wave=30deg", "eval.seeds=3", "eval.time_limit_s=6", *overrides]
    run_dir = run_stage("evaluate", compose(common), common)
    with open(run_dir / "episodes.csv", newline="") as handle:
        return list(csv.DictReader(handle))


def test_a_nan_command_fails_its_episode_by_name_and_leaves_the_batch_alone(
    tmp_path: Path, isolated: list[str]
) -> None:
    policy = save_policy(tmp_path / "late" / "exported", LateNaN(after=40))
    mixed = _episodes(isolated, "eval.strategies=[wavelander,constant]", f"eval.policy={policy}")
    alone = _episodes(isolated, "eval.strategies=[constant]")
    broken = [r for r in mixed if r["strategy"] == "wavelander"]
    assert len(broken) == 3 and all(r["contact"] == "nonfinite_command" and r["success"] == "0" for r in broken)
    assert [r for r in mixed if r["strategy"] == "constant"] == alone


class NanPolicy:
    observation = "paper"

    def reset(self, n: int) -> None:
        pass

    def act(self, obs: np.ndarray) -> np.ndarray:
        return np.array([np.nan])


def test_fly_turns_a_non_finite_policy_output_into_the_failsafe() -> None:
    commander, _ = make_commander()
    commander.policy = NanPolicy()
    decisions = fly_fresh(commander, 12)
    assert decisions[-1].mode == "failsafe" and "non-finite" in decisions[-1].reason
    assert all(np.isfinite(d.v_ned).all() and d.v_ned[2] <= 0 for d in decisions)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_guard_setpoint_never_passes_a_non_finite_value(bad: float) -> None:
    for fresh in (True, False):
        v = guard_setpoint(np.array([bad, 0.1, bad]), fresh)
        assert np.isfinite(v).all() and v[1] == 0.1
        assert fresh or v[2] <= 0.0
