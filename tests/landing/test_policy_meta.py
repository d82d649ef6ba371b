"""Every field of policy.json is range-checked when a policy is loaded: a value that would override what the network
commands (a zero or negative action clip, a slew-rate limit that pins hover, impossible GRU sizes) is refused in one
line naming the field, for TorchScript and ONNX policies alike, and the shipped policies pass."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from helpers.policies import write_policy
from typer.testing import CliRunner
from wavelander.cli.main import app

from wavelander.errors import CheckpointError
from wavelander.landing.policy import load_policy
from wavelander.policies import shipped_policy

BAD = [
    ("action_clip", 0, "action_clip=0 is out of range"),
    ("action_clip", -0.3, "action_clip=-0.3 is out of range"),
    ("action_clip", 1e9, "action_clip=1000000000.0 is out of range"),
    ("action_clip", "0.45", "action_clip='0.45' is not a number"),
    ("action_clip", float("nan"), "action_clip=nan is not a number"),
    ("control_dt", 0, "control_dt=0 is out of range"),
    ("control_dt", 5.0, "control_dt=5.0 is out of range"),
    ("command_rate_max", 1e-300, "more than 10 s to reach the action clip"),
    ("command_rate_max", -0.2, "is not a positive number or null"),
    ("command_rate_max", float("inf"), "is not a positive number or null"),
    ("rnn_hidden_dim", 0, "rnn_hidden_dim=0 is out of range"),
    ("rnn_hidden_dim", 10**9, "rnn_hidden_dim=1000000000 is out of range"),
    ("rnn_hidden_dim", 8.5, "rnn_hidden_dim=8.5 is not an integer"),
    ("rnn_num_layers", True, "rnn_num_layers=True is not a number"),
    ("rnn_num_layers", -1, "rnn_num_layers=-1 is out of range"),
    ("rnn_type", "lstm", "rnn_type='lstm' is not one of gru"),
    ("obs_size", 4.5, "obs_size=4.5 is not an integer"),
    ("units", ["m", "m/s", "deg", "deg/s"], "are not the observation's"),
    ("iteration", -3, "iteration=-3 is out of range"),
    ("validation_success", 1.5, "validation_success=1.5 is out of range"),
]


def _damaged(tmp_path: Path, key: str, value: object) -> Path:
    path = write_policy(tmp_path / "run")
    meta = json.loads(path.with_name("policy.json").read_text())
    path.with_name("policy.json").write_text(json.dumps({**meta, key: value}))
    return path


@pytest.mark.parametrize("key, value, message", BAD)
def test_an_out_of_range_field_is_a_one_line_error_naming_it(
    tmp_path: Path, key: str, value: object, message: str
) -> None:
    path = _damaged(tmp_path, key, value)
    with pytest.raises(CheckpointError, match=message.replace("(", r"\(").replace("[", r"\[")) as raised:
        load_policy(str(path), str(tmp_path))
    line = raised.value.one_line()
    assert "\n" not in line and str(path.with_name("policy.json")) in line and "fix: re-export" in line


def test_the_fields_of_a_policy_json_beside_an_onnx_policy_are_checked_too(tmp_path: Path) -> None:
    onnx = shipped_policy().with_name("policy.onnx")
    folder = tmp_path / "bare"
    folder.mkdir()
    (folder / "policy.onnx").write_bytes(onnx.read_bytes())
    (folder / "policy.json").write_text(json.dumps({"action_clip": 0}))
    with pytest.raises(CheckpointError, match="action_clip=0 is out of range"):
        load_policy(str(folder / "policy.onnx"), str(tmp_path))


def test_action_clip_zero_is_refused_by_eval_before_any_run(tmp_path: Path) -> None:
    path = _damaged(tmp_path, "action_clip", 0)
    result = CliRunner().invoke(app, ["eval", "--policy", str(path), "--seeds", "1", f"output_dir={tmp_path}"])
    assert result.exit_code == 2
    (line,) = result.stderr.strip().splitlines()
    assert line.startswith("error: ") and "action_clip=0 is out of range" in line
    assert not (tmp_path / "evaluate").exists()


@pytest.mark.parametrize("name", ["default", "paper"])
def test_the_shipped_policies_pass_their_checks(tmp_path: Path, name: str) -> None:
    policy = load_policy(str(shipped_policy(name)), str(tmp_path))
    assert 0 < policy.action_clip <= 5.0


def test_a_policy_slower_than_its_control_period_is_refused_with_its_measured_time(tmp_path: Path) -> None:
    folder = tmp_path / "fast_rate"
    folder.mkdir()
    (folder / "policy.onnx").write_bytes(shipped_policy().with_name("policy.onnx").read_bytes())
    (folder / "policy.json").write_text(json.dumps({"control_dt": 1e-7}))  # 10 MHz: no network keeps up
    with pytest.raises(CheckpointError, match=r"ms per control step of one episode here, more than its control") as e:
        load_policy(str(folder / "policy.onnx"), str(tmp_path))
    assert "period of 0.0001 ms" in e.value.one_line() and "\n" not in e.value.one_line()
