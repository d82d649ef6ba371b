"""Run files a user or a disk damaged are one-line errors naming the file, never a traceback: a checkpoint that does
not record its network, an overrides.txt that is not UTF-8 text."""

from __future__ import annotations

from pathlib import Path

import pytest
import torch
from helpers.checkpoints import write_checkpoint
from typer.testing import CliRunner
from wavelander.cli.main import app


def _one_error(result) -> str:
    assert result.exit_code == 2 and "Traceback" not in result.output, result.output
    (line,) = result.stderr.strip().splitlines()
    assert line.startswith("error: ")
    return line


def test_exporting_a_checkpoint_without_its_architecture_is_one_line(tmp_path: Path) -> None:
    checkpoint = tmp_path / "model_0.pt"
    torch.save({"actor_state_dict": {}, "critic_state_dict": {}, "iter": 0, "infos": {"best_success": 0.5}}, checkpoint)
    line = _one_error(CliRunner().invoke(app, ["export", str(checkpoint), f"output_dir={tmp_path}"]))
    assert f"checkpoint {checkpoint} does not record its network" in line and "fix: export a checkpoint" in line


def test_exporting_a_checkpoint_with_nan_weights_is_one_line(tmp_path: Path) -> None:
    checkpoint = write_checkpoint(tmp_path / "model_3.pt", iteration=3)
    payload = torch.load(checkpoint, weights_only=True)
    weights = payload["actor_state_dict"]
    name = next(k for k, v in weights.items() if v.is_floating_point() and "mlp" in k)
    weights[name][0] = float("nan")
    torch.save(payload, checkpoint)
    line = _one_error(CliRunner().invoke(app, ["export", str(checkpoint), f"output_dir={tmp_path}"]))
    assert f"checkpoint {checkpoint} has non-finite actor weights ({name})" in line and "fix: export an earlier" in line


@pytest.mark.parametrize("command", [["eval", "resume={run}"], ["train", "--config", "{run}/config.yaml"]])
def test_an_overrides_txt_that_is_not_utf8_is_one_line(tmp_path: Path, command: list[str]) -> None:
    run = tmp_path / "run"
    run.mkdir()
    (run / "overrides.txt").write_bytes(b"seed=1\n\xff\xfeeval.seeds=2\n")
    (run / "config.yaml").write_text("seed: 1\n")
    given = [part.format(run=run) for part in command]
    line = _one_error(CliRunner().invoke(app, [*given, f"output_dir={tmp_path}", "--dry-run"]))
    assert f"{run / 'overrides.txt'} is not UTF-8 text (byte 7)" in line and "fix: restore the run's overrides" in line
