"""examples/sb3_ppo_to_onnx.py as a user runs it: from the checkout, after a non-editable `pip install .`, without
safe-path: SB3 PPO on the Gymnasium env, ONNX export, the paper grid in MuJoCo through the installed command."""

from __future__ import annotations

import importlib.util
import json
import os
import shutil
import subprocess
from pathlib import Path
from types import ModuleType

import pytest
from helpers.installed import install_non_editable

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "sb3_ppo_to_onnx.py"


def example() -> ModuleType:
    spec = importlib.util.spec_from_file_location("sb3_ppo_to_onnx", EXAMPLE)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def user_env() -> dict[str, str]:
    """The environment of a user's shell: no PYTHONSAFEPATH (the test session sets it for its own children)."""
    return {key: value for key, value in os.environ.items() if key != "PYTHONSAFEPATH"}


def test_the_example_evaluates_through_the_console_script_installed_with_its_python() -> None:
    command = example().wavelander_command()
    assert Path(command).name == "wavelander"
    result = subprocess.run([command, "eval", "--help"], cwd=ROOT, env=user_env(), capture_output=True, text=True)
    assert result.returncode == 0 and "--policy" in result.stdout, result.stderr[-2000:]


def test_the_example_without_the_console_script_stops_before_training_with_the_fix(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    module = example()
    monkeypatch.setattr(module.sysconfig, "get_path", lambda name: str(tmp_path))
    with pytest.raises(SystemExit, match=r"no `wavelander` command in .*; fix: pip install 'wavelander\[rl\]'"):
        module.wavelander_command()


@pytest.mark.slow
def test_the_sb3_example_trains_exports_and_flies_the_paper_grid_after_a_non_editable_install(
    tmp_path: Path, isolated: list[str]
) -> None:
    source = tmp_path / "source"
    files = subprocess.run(
        ["git", "-C", str(ROOT), "ls-files", "--cached", "--others", "--exclude-standard", "-z"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split("\0")
    for name in filter(None, files):
        if (ROOT / name).is_file():
            (source / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, source / name)
    python = install_non_editable(source, tmp_path / "venv")
    out = tmp_path / "out"
    command = [str(python), str(EXAMPLE), "--timesteps", "2048", "--envs", "16", "--seeds", "2", "--out", str(out)]
    command += [isolated[1], "eval.time_limit_s=10"]
    result = subprocess.run(command, cwd=ROOT, env=user_env(), capture_output=True, text=True, timeout=900)
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:]
    summary = json.loads(next((out / "evaluate").glob("*/summary.json")).read_text())
    cells = {(c["vehicle"], c["wave"], c["strategy"]) for c in summary["cells"]}
    expected = {
        (v, w, s) for v in ("cf2", "x2") for w in ("30deg", "40deg", "60deg") for s in ("wavelander", "constant")
    }
    assert cells == expected and summary["policy"].endswith("policy.onnx")
