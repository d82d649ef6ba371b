"""benchmarks/gpu_check.sh: its dry run checks everything but the GPU (the commands at device=cpu and tiny
budgets, the report in a temporary folder, never docs/) and passes; without a GPU the real run stops at once with
one line naming the fix. The dry run trains, exports and evaluates: about 80 s on 2 loaded cores, so it is slow."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "benchmarks" / "gpu_check.sh"
REPORT = ROOT / "docs" / "performance" / "gpu.md"


def _run(tmp_path: Path, *arguments: str) -> subprocess.CompletedProcess[str]:
    env = {"PATH": "/usr/bin:/bin", "PYTHON": sys.executable, "WORK": str(tmp_path / "work"), "PYTHONSAFEPATH": "1"}
    return subprocess.run(["bash", str(SCRIPT), *arguments], capture_output=True, text=True, env=env, timeout=600)


@pytest.mark.slow
def test_the_dry_run_checks_all_but_the_gpu_and_passes(tmp_path: Path) -> None:
    before = (
        (ROOT / "docs" / "performance" / "gpu.md").read_bytes() if (ROOT / "docs/performance/gpu.md").exists() else None
    )
    done = _run(tmp_path, "--dry-run")
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    report = (tmp_path / "work" / "gpu.md").read_text()
    assert "DRY RUN (device=cpu" in report and "| the same episodes.csv |" in report
    assert "train ppo=paper device=cpu: samples/s" in report and "1-D training env alone, 256 envs" in report
    after = (
        (ROOT / "docs" / "performance" / "gpu.md").read_bytes() if (ROOT / "docs/performance/gpu.md").exists() else None
    )
    assert after == before


@pytest.mark.skipif(
    subprocess.run([sys.executable, "-c", "import torch; assert torch.cuda.is_available()"]).returncode == 0,
    reason="a GPU is here: the real run would start",
)
def test_without_a_gpu_the_real_run_is_one_line_naming_the_fix(tmp_path: Path) -> None:
    done = _run(tmp_path)
    assert done.returncode != 0
    assert done.stderr.strip().splitlines()[-1] == (
        "error: no CUDA device here; fix: run it on a GPU machine, or pass --dry-run"
    )


def test_an_unknown_argument_prints_the_usage(tmp_path: Path) -> None:
    done = _run(tmp_path, "--nope")
    assert done.returncode == 2 and done.stderr.strip() == "usage: benchmarks/gpu_check.sh [--dry-run]"
