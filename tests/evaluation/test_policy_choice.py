"""Which policy a flying command flies: --policy, else a train or export run's newest export (never an ablation
cell's), else the shipped one; a real vehicle (`fly`) only --policy or the shipped one. --dry-run names it."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest
from helpers.policies import write_policy
from typer.testing import CliRunner
from wavelander.cli.main import app

from wavelander.landing.policy import choose_policy
from wavelander.policies import shipped_policy

runner = CliRunner()


def _train_then_sweep(root: Path) -> tuple[Path, Path]:
    """A train run's export, then a newer ablation cell's export (as a tiny sweep after a tiny train leaves)."""
    trained = write_policy(root / "train" / "20260101-000000-train")
    os.utime(trained, (time.time() - 100, time.time() - 100))
    cell = write_policy(root / "ablate" / "sweep" / "cells" / "c0" / "train" / "seed-0")
    return trained, cell


def test_the_implicit_pick_is_a_train_runs_export_never_a_cells(tmp_path: Path) -> None:
    trained, _ = _train_then_sweep(tmp_path)
    assert choose_policy(None, str(tmp_path)).path == trained
    exported = write_policy(tmp_path / "export" / "20260102-000000-export")
    assert choose_policy(None, str(tmp_path)).path == exported


def test_only_cells_exports_means_the_shipped_policy(tmp_path: Path) -> None:
    write_policy(tmp_path / "ablate" / "sweep" / "cells" / "c0" / "train" / "seed-0")
    assert choose_policy(None, str(tmp_path)).path == shipped_policy()


@pytest.mark.parametrize("command", ["eval", "render", "eval-perception"])
def test_dry_run_names_the_train_runs_policy(tmp_path: Path, command: str) -> None:
    trained, cell = _train_then_sweep(tmp_path)
    result = runner.invoke(app, [command, f"output_dir={tmp_path}", "--dry-run"])
    assert result.exit_code == 0, result.output
    assert f"policy: {trained}" in result.output and str(cell) not in result.output


@pytest.mark.parametrize("command", [["fly"], ["sim-mavlink", "--with-node"]])
def test_fly_dry_run_names_the_shipped_policy_or_the_given_one(tmp_path: Path, command: list[str]) -> None:
    trained, _ = _train_then_sweep(tmp_path)
    result = runner.invoke(app, [*command, f"output_dir={tmp_path}", "--dry-run"])
    assert result.exit_code == 0, result.output
    if command == ["fly"]:
        assert f"policy: {shipped_policy()}" in result.output and str(trained) not in result.output
    else:
        assert f"policy: {trained}" in result.output
    given = runner.invoke(app, [*command, f"output_dir={tmp_path}", "--policy", str(trained), "--dry-run"])
    assert given.exit_code == 0 and f"policy: {trained}" in given.output


@pytest.mark.parametrize("command", [["eval"], ["fly"], ["sim-mavlink", "--with-node"]])
def test_policy_shipped_names_the_shipped_policy_beside_newer_exports(tmp_path: Path, command: list[str]) -> None:
    """`--policy shipped` (as `init_from=shipped` in train) compares against the shipped policy in a folder of one's
    own runs, where the implicit pick would take the newest export."""
    trained, _ = _train_then_sweep(tmp_path)
    result = runner.invoke(app, [*command, f"output_dir={tmp_path}", "--policy", "shipped", "--dry-run"])
    assert result.exit_code == 0, result.output
    assert f"policy: {shipped_policy()} (the shipped policy)" in result.output and str(trained) not in result.output
    assert choose_policy("shipped", str(tmp_path), backend="onnx").path == shipped_policy().with_name("policy.onnx")


def test_a_folder_without_a_policy_says_so_and_leaves_no_run_folder(tmp_path: Path) -> None:
    empty = tmp_path / "empty"
    empty.mkdir()
    out = tmp_path / "out"
    result = runner.invoke(app, ["eval", f"output_dir={out}", "--policy", str(empty), "--seeds", "1"])
    assert result.exit_code != 0
    assert f"the folder {empty} holds no policy" in result.output
    assert not out.exists()
