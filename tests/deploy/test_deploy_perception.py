"""tag36h11 bitmaps and the tag estimator on rendered MuJoCo frames (skipped without pupil-apriltags or GL).

The rendered-frame check runs in a child process with MUJOCO_GL=egl: MuJoCo binds its GL backend when it is
first imported, which other tests in the session may already have done without it.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from wavelander.deploy.tags import CODES, tag_cells, tag_image

CASES = [
    # gear height h (m), pad roll, pad pitch, vehicle roll, pitch, yaw (rad), lateral offset of the body (m)
    (1.0, 0.0, 0.0, 0.0, 0.0, 0.0, (0.0, 0.0)),
    (0.5, 0.15, -0.1, 0.05, 0.08, 0.4, (0.1, -0.05)),
    (1.5, 0.25, 0.2, -0.1, 0.05, -1.0, (-0.2, 0.1)),
    (0.25, 0.1, 0.1, 0.0, 0.0, 2.0, (0.02, 0.01)),
]


def test_bitmap_has_the_family_layout_and_differs_by_id():
    cells = tag_cells(0)
    assert cells.shape == (10, 10)
    assert (cells[0] == 255).all() and (cells[:, 0] == 255).all()  # white outer ring
    assert (cells[1, 1:9] == 0).all() and (cells[1:9, 8] == 0).all()  # black ring
    assert int((cells[2:8, 2:8] == 255).sum()) == bin(CODES[0]).count("1")  # one white cell per set bit
    assert not np.array_equal(tag_cells(0), tag_cells(1))
    with pytest.raises(ValueError, match="not in wavelander's table"):
        tag_cells(99)


@pytest.mark.parametrize("tag_id", sorted(CODES))
def test_generated_bitmap_decodes_as_its_id_with_no_bit_errors(tag_id):
    apriltags = pytest.importorskip("pupil_apriltags")
    image = np.full((300, 300), 255, dtype=np.uint8)
    image[50:250, 50:250] = tag_image(tag_id, 20)
    found = apriltags.Detector(families="tag36h11").detect(image)
    assert [(d.tag_id, d.hamming) for d in found] == [(tag_id, 0)]


def rendered_errors() -> list[dict]:
    """Render each case from the onboard camera, estimate, and compare with the truth (child process only)."""
    from wavelander.config import compose
    from wavelander.config.deploy import DeployConfig
    from wavelander.deploy.estimator import pad_geometry
    from wavelander.deploy.frames import euler_to_mat, quat_to_mat
    from wavelander.deploy.perception import TagDetector, extrinsics
    from wavelander.deploy.render import RenderScene
    from wavelander.landing.attitude import quat_from_roll_pitch, tilt_from_quat
    from wavelander.sim.vehicle import load_vehicle

    config = compose([])
    config.deploy = DeployConfig()
    scene = RenderScene(config)
    detector = TagDetector(config.deploy.tags, scene.intrinsics, extrinsics(config.deploy))
    gear = load_vehicle(config.vehicle, config.eval.physics_dt).gear_point
    out = []
    for h, pad_roll, pad_pitch, roll, pitch, yaw, offset in CASES:
        pad_quat = np.asarray(quat_from_roll_pitch(np.float64(pad_roll), np.float64(pad_pitch)))
        r_body = euler_to_mat(roll, pitch, yaw)
        pad = np.array([0.0, 0.0, 0.1])
        body = np.array([offset[0], offset[1], pad[2] + h - (r_body @ gear)[2]])
        scene.show(body, r_body, pad, quat_to_mat(pad_quat))
        seen = detector.measure(scene.onboard_gray())
        if seen is None:
            out.append({"h": h, "seen": False})
            continue
        g = pad_geometry(seen[1], seen[0], r_body, gear)
        out.append(
            {
                "h": h,
                "seen": True,
                "h_error": abs(g.h - h),
                "tilt_error": abs(float(tilt_from_quat(g.pad_quat)) - float(tilt_from_quat(pad_quat))),
                "lateral_error": float(np.hypot(*(g.lateral_error - (pad[:2] - body[:2])))),
            }
        )
    return out


def run_child(*args: str) -> object:
    """Run this file with MUJOCO_GL set and return the JSON it prints last; skip where no GL context exists."""
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl"), "OMP_NUM_THREADS": "1"}
    child = subprocess.run([sys.executable, __file__, *args], env=env, capture_output=True, text=True, timeout=120)
    if child.returncode == 77:
        pytest.skip(f"no offscreen GL here: {child.stdout.strip()}")
    assert child.returncode == 0, child.stderr[-2000:]
    return json.loads(child.stdout.strip().splitlines()[-1])


def test_estimator_error_bounds_on_rendered_frames():
    pytest.importorskip("pupil_apriltags")
    results = run_child("errors")
    assert all(r["seen"] for r in results), results
    for r in results:  # bounds at 320 x 240, 80 deg vertical field of view, a 0.2 m tag
        assert r["h_error"] < 0.02, r
        assert r["lateral_error"] < 0.01, r
        assert r["tilt_error"] < 0.04, r


def save_descending_policy(folder) -> None:
    """An exported-format TorchScript GRU policy that descends and slows near the pad: v = -(0.5 h + 0.15)."""
    from helpers.policies import SlowingDescent, save_policy

    save_policy(folder, SlowingDescent())


def rendered_flight(folder: str) -> dict:
    """The render stage with perception=apriltag on calm waves (child process only): its render.json."""
    from pathlib import Path
    from types import SimpleNamespace

    from rich.console import Console

    from wavelander.config import compose
    from wavelander.config.deploy import DeployConfig
    from wavelander.stages import render

    config = compose(["wave.tilt_bound_deg=2", "wave.heave_bound_m=0.02", "eval.init_height_max=1.0"])
    config.deploy = DeployConfig(policy=str(Path(folder) / "exported"))
    ctx = SimpleNamespace(
        run_dir=Path(folder),
        console=Console(stderr=True),
        log_metrics=lambda *a, **k: None,
        log_artifact=lambda *a, **k: None,
    )
    config.deploy.render.perception = "apriltag"
    render.run(config, ctx)
    return json.loads((Path(folder) / "render.json").read_text())


def compared_flights(folder: str) -> list[dict]:
    """eval-perception for one seed of the 30 deg preset (child process only): its perception.csv rows."""
    import csv
    from pathlib import Path
    from types import SimpleNamespace

    from rich.console import Console

    from wavelander.config import compose
    from wavelander.config.deploy import DeployConfig
    from wavelander.stages import eval_perception

    config = compose(["wave=30deg"])
    config.deploy = DeployConfig(policy=str(Path(folder) / "exported"))
    ctx = SimpleNamespace(
        run_dir=Path(folder),
        console=Console(stderr=True),
        log_metrics=lambda *a, **k: None,
        log_artifact=lambda *a, **k: None,
    )
    config.deploy.perception_seeds = 1
    eval_perception.run(config, ctx)
    with (Path(folder) / "perception.csv").open() as f:
        return list(csv.DictReader(f))


@pytest.mark.slow
def test_eval_perception_flies_the_same_seed_on_state_and_on_rendered_tags(tmp_path):
    pytest.importorskip("pupil_apriltags")
    save_descending_policy(tmp_path / "exported")
    state, apriltag = run_child("compare", str(tmp_path))
    assert (state["perception"], apriltag["perception"]) == ("state", "apriltag")
    assert state["landed"] == apriltag["landed"] == "True"
    assert float(state["tag_misses"]) == 0
    assert float(apriltag["h_error_mean"]) < 0.03
    # same seed, same policy: touchdown within a few control periods of each other
    assert abs(float(state["time_to_touchdown"]) - float(apriltag["time_to_touchdown"])) < 0.5


def mavlink_flight(folder: str) -> dict:
    """Node against sim-mavlink over loopback, the endpoint publishing the tag from rendered frames (child)."""
    from pathlib import Path

    sys.path[:0] = [str(Path(__file__).parent), str(Path(__file__).parents[1])]
    from test_deploy_mavlink import flight

    result, report = flight(Path(folder) / "exported", Path(folder), sim={"perception": "apriltag"})
    return {"outcome": result.outcome, "failsafe_ticks": result.failsafe_ticks, "touchdown": report.touchdown}


@pytest.mark.slow
@pytest.mark.realtime  # a MAVLink loop on rendered frames in wall-clock time: the machine to itself (conftest)
def test_mavlink_in_the_loop_lands_on_tags_from_rendered_frames(tmp_path):
    pytest.importorskip("pupil_apriltags")
    pytest.importorskip("pymavlink")
    save_descending_policy(tmp_path / "exported")
    summary = run_child("mavlink", str(tmp_path))
    assert summary["outcome"] == "landed" and summary["failsafe_ticks"] == 0, summary
    assert summary["touchdown"]["success"]


@pytest.mark.slow
def test_render_stage_lands_through_rendered_frames_and_writes_an_mp4(tmp_path):
    pytest.importorskip("pupil_apriltags")
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
    save_descending_policy(tmp_path / "exported")
    summary = run_child("render", str(tmp_path))
    episode = summary["episodes"][0]
    assert episode["touchdown"] is not None and episode["touchdown"]["success"], episode
    assert episode["failsafe_ticks"] == 0  # the two-tag pad stays in view down to touchdown
    assert episode["h_error_mean"] < 0.03
    reader = imageio_ffmpeg.read_frames(str(tmp_path / "render.mp4"))
    meta = next(reader)
    assert tuple(meta["size"]) == (640, 240)  # chase | onboard, side by side
    assert sum(1 for _ in reader) == summary["frames"] > 50


if __name__ == "__main__":
    from wavelander.deploy.render import gl_available

    if not gl_available():
        print(f"MUJOCO_GL={os.environ.get('MUJOCO_GL')}: no context")
        sys.exit(77)
    modes = {
        "errors": rendered_errors,
        "render": rendered_flight,
        "compare": compared_flights,
        "mavlink": mavlink_flight,
    }
    print(json.dumps(modes[sys.argv[1]](*sys.argv[2:])), flush=True)
    # Skip interpreter teardown: EGL's exit handlers intermittently segfault after the work is done.
    os._exit(0)
