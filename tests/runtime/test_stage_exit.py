"""The rendering and MAVLink stages exit 0 after success and with a one-line error, never a signal, after a
failure: each command runs in a child process, as a user runs it, on a fresh output folder (so the shipped policy
is the default) and with MUJOCO_GL unset (the stages default it to egl)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SHORT = ["eval.time_limit_s=2", "tracking.enabled=false"]
"""Two simulated seconds per episode are enough to exercise every GL and thread path."""


@pytest.fixture(scope="module")
def offscreen_gl() -> None:
    """Skip where no offscreen EGL context can be made."""
    check = "from wavelander.deploy.render import gl_available; raise SystemExit(0 if gl_available() else 77)"
    result = subprocess.run([sys.executable, "-c", check], env=child_env(), cwd=ROOT, timeout=300)
    if result.returncode != 0:
        pytest.skip("no offscreen EGL context here")


def child_env() -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "MLFLOW_TRACKING_URI")}
    return {**env, "OMP_NUM_THREADS": "1"}


def wavelander(tmp_path: Path, *args: str) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "wavelander", *args, f"output_dir={tmp_path}"]
    return subprocess.run(command, env=child_env(), cwd=ROOT, capture_output=True, text=True, timeout=600)


def assert_clean_error(result: subprocess.CompletedProcess, message: str) -> None:
    assert result.returncode == 2, f"exit {result.returncode}\n{result.stderr[-2000:]}"
    error = [line for line in result.stderr.splitlines() if line.startswith("error: ")]
    assert len(error) == 1 and message in error[0], result.stderr[-2000:]


ERRORS = {
    "render": ["render"],
    "eval-perception": ["eval-perception", "--seeds", "1"],
    "sim-mavlink": ["sim-mavlink", "--with-node"],
}


@pytest.mark.parametrize("command", list(ERRORS))
def test_a_missing_policy_is_a_one_line_error_naming_an_option_that_exists(
    tmp_path: Path, offscreen_gl: None, command: str
) -> None:
    result = wavelander(tmp_path, *ERRORS[command], "--policy", str(tmp_path / "nope.pt"), *SHORT)
    assert_clean_error(result, "policy file not found")
    assert "--policy" in result.stderr


@pytest.mark.slow
def test_sim_mavlink_stops_its_rendering_thread_when_the_node_fails(tmp_path: Path, offscreen_gl: None) -> None:
    pytest.importorskip("pupil_apriltags")
    pytest.importorskip("pymavlink")
    # The endpoint serves (and renders tag frames) in its thread while the node cannot open its own link.
    result = wavelander(
        tmp_path, "sim-mavlink", "--with-node", "--perception", "apriltag", "deploy.connect=udpin:192.0.2.1:14540"
    )
    assert_clean_error(result, "cannot open MAVLink connection")


@pytest.mark.slow
def test_render_exits_0_and_says_it_took_the_shipped_policy(tmp_path: Path, offscreen_gl: None) -> None:
    pytest.importorskip("imageio_ffmpeg")
    result = wavelander(tmp_path, "render", "--width", "64", "--height", "48", *SHORT)
    assert result.returncode == 0, result.stderr[-2000:]
    assert "the shipped policy" in result.stderr
    assert list(tmp_path.glob("render/*/render.mp4"))


@pytest.mark.slow
def test_eval_perception_exits_0(tmp_path: Path, offscreen_gl: None) -> None:
    pytest.importorskip("pupil_apriltags")
    result = wavelander(tmp_path, "eval-perception", "--seeds", "1", *SHORT)
    assert result.returncode == 0, result.stderr[-2000:]
    assert list(tmp_path.glob("eval-perception/*/perception.csv"))
    assert "more than one new minima" not in result.stdout + result.stderr  # the AprilTag C library's diagnostic


@pytest.mark.slow
def test_sim_mavlink_with_node_exits_0(tmp_path: Path, offscreen_gl: None) -> None:
    pytest.importorskip("pymavlink")
    result = wavelander(
        tmp_path, "sim-mavlink", "--with-node", "deploy.sim.duration_s=20", "deploy.max_duration_s=20", *SHORT[1:]
    )
    assert result.returncode == 0, result.stderr[-2000:]
    assert "the shipped policy" in result.stderr
    assert list(tmp_path.glob("sim-mavlink/*/endpoint.json"))
