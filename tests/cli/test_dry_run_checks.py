"""`--dry-run` runs the checks the run runs: what the run would refuse, the dry run refuses in the same line."""

from __future__ import annotations

from pathlib import Path

import pytest
import torch
from typer.testing import CliRunner
from wavelander.cli.main import app

runner = CliRunner()
no_cuda = pytest.mark.skipif(torch.cuda.is_available(), reason="needs a machine without CUDA")


@no_cuda
@pytest.mark.parametrize("command", ["train", "eval", "export"])
def test_device_cuda_without_cuda_fails_the_dry_run_in_one_line(command: str, isolated: list[str]) -> None:
    result = runner.invoke(app, [command, "--dry-run", *isolated, "device=cuda"])
    assert result.exit_code != 0
    assert "error: device=cuda but CUDA is not available here; fix: use device=cpu or device=auto" in result.output


@pytest.mark.parametrize("dry_run", [["--dry-run"], []])
def test_a_fine_tuning_experiment_without_init_from_is_refused_before_any_run_folder(
    dry_run: list[str], isolated: list[str], tmp_path: Path
) -> None:
    result = runner.invoke(app, ["train", *dry_run, *isolated, "experiment=finetune", "device=cpu"])
    assert result.exit_code != 0 and "Traceback" not in result.output
    assert (
        "fine-tunes a trained run (init_from_required) but no init_from is given; fix: add init_from=" in result.output
    )
    assert not (tmp_path / "train").exists()


def test_a_fine_tuning_experiment_dry_run_with_its_weights_passes_that_check(isolated: list[str]) -> None:
    """init_from is then checked as a checkpoint (a missing file here), not refused as absent."""
    result = runner.invoke(app, ["train", "--dry-run", *isolated, "experiment=smooth", "init_from=nowhere.pt"])
    assert result.exit_code != 0 and "init_from_required" not in result.output and "nowhere.pt" in result.output
