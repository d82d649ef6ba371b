"""`torchrun --nproc_per_node=2 ... train`: two CPU processes over gloo train one policy (the same weights on both
after every update), each on its half of ppo.num_envs seeded seed + rank; rank 0 alone writes a run folder of the
same shape as a one-process run's and one MLflow run; a resume with as many processes goes on as the uninterrupted
run; settings torchrun cannot run are one line with a fix."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
import torch
from helpers.training import TINY as TRAINING_TINY
from helpers.training import with_settings
from mlflow.tracking import MlflowClient
from typer.testing import CliRunner
from wavelander.cli.main import app

from wavelander.config import compose
from wavelander.runtime.registry import run_stage
from wavelander.stages.composition import stage_overrides
from wavelander.training.checkpoint import load_checkpoint
from wavelander.training.resume import CONTINUATION, PEERS, own_state

TINY = ["device=cpu", *TRAINING_TINY]
"""Seconds of training per process; a validation round and a checkpoint every iteration, so that rank 1 waits for
rank 0's round every time."""
PROBE = Path(__file__).resolve().parents[1] / "helpers" / "ranked_weights.py"
TORCHRUN = Path(sys.executable).with_name("torchrun")


def torchrun(tmp_path: Path, *overrides: str, **probes: str) -> subprocess.CompletedProcess[str]:
    """The train command in two torchrun CPU processes, the MLflow store in tmp_path."""
    env = {**os.environ, **probes, "PYTHONSAFEPATH": "1"}
    env.pop("MLFLOW_TRACKING_URI", None)
    isolated = [f"output_dir={tmp_path}", f"tracking.uri=sqlite:///{tmp_path}/mlflow.db"]
    command = [str(TORCHRUN), "--standalone", "--nproc_per_node=2", str(PROBE), "train", *isolated, *TINY]
    child = subprocess.Popen(
        [*command, *overrides],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
        start_new_session=True,
    )
    try:
        stdout, stderr = child.communicate(timeout=300)
    except subprocess.TimeoutExpired:
        os.killpg(child.pid, signal.SIGKILL)  # torchrun and both ranks: a hung collective must not outlive the test
        raise
    return subprocess.CompletedProcess(child.args, child.returncode, stdout, stderr)


def files(run_dir: Path) -> list[str]:
    return sorted(str(path.relative_to(run_dir)) for path in run_dir.rglob("*") if path.is_file())


FORESIGHT_LOSS = ["env.critic_foresight_s=0.3", "ppo.foresight_loss_coef=1.0"]
"""PPO with the foresight phase, whose GRU and head gradients are averaged over the ranks too: a rank that stepped
on its own gradients would hold other GRU weights at the next update's digest."""


@pytest.mark.slow
@pytest.mark.parametrize("algorithm", [[], FORESIGHT_LOSS], ids=["ppo", "foresight_loss"])
def test_two_processes_hold_the_same_weights_after_every_update_and_write_one_run(
    tmp_path: Path, isolated: list[str], algorithm: list[str]
) -> None:
    weights = tmp_path / "weights"
    weights.mkdir()
    result = torchrun(tmp_path / "two", "ppo.max_iterations=2", "run_name=two", *algorithm, WEIGHTS_DIR=str(weights))
    assert result.returncode == 0, result.stderr[-3000:]

    digests = [(weights / f"rank{rank}.txt").read_text().split() for rank in (0, 1)]
    assert len(digests[0]) == 2 and digests[0][0] != digests[0][1]  # two updates, each changed the weights
    assert digests[0] == digests[1]  # the gradients were averaged: both ranks took the same steps

    runs = list((tmp_path / "two" / "train").iterdir())
    assert len(runs) == 1  # rank 1 made no folder of its own
    assert [line for line in result.stdout.splitlines() if line.startswith("run folder:")] == [f"run folder: {runs[0]}"]
    assert result.stderr.count("(2/2 done)") == 1  # only rank 0 reports
    full = stage_overrides("train", [*isolated, *TINY, "ppo.max_iterations=2", "run_name=one", *algorithm])
    alone = run_stage("train", compose(full), full)
    assert files(runs[0]) == files(alone)

    client = MlflowClient(f"sqlite:///{tmp_path}/two/mlflow.db")
    found = client.search_runs([client.get_experiment_by_name("wavelander").experiment_id])
    assert len(found) == 1 and found[0].info.status == "FINISHED"

    last = load_checkpoint(runs[0] / "checkpoints" / "model_1.pt")
    assert len(last[PEERS]) == 1  # rank 1's continuation state, for a resume
    ours, theirs = last[CONTINUATION]["env"], last[PEERS][0]["env"]
    assert ours["rng"] != theirs["rng"]  # seeded seed + rank: the ranks fly other episodes
    assert ours["observations"]["policy"].shape[0] == 16 == theirs["observations"]["policy"].shape[0]  # half each


def _same(a: object, b: object, where: str) -> None:
    """a and b are equal down to every tensor's bits."""
    if isinstance(a, torch.Tensor):
        assert isinstance(b, torch.Tensor) and torch.equal(a, b), where
    elif isinstance(a, dict):
        assert isinstance(b, dict) and list(a) == list(b), where
        for key in a:
            _same(a[key], b[key], f"{where}.{key}")
    elif isinstance(a, list | tuple):
        assert isinstance(b, list | tuple) and len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _same(x, y, f"{where}[{i}]")
    else:
        assert a == b, where


@pytest.mark.slow
def test_an_interrupted_torchrun_run_resumed_with_torchrun_equals_the_uninterrupted_one(tmp_path: Path) -> None:
    whole = torchrun(tmp_path, "ppo.max_iterations=3", "run_name=whole")
    assert whole.returncode == 0, whole.stderr[-3000:]
    cut = torchrun(tmp_path, "ppo.max_iterations=3", "run_name=cut", STOP_AFTER="1")  # model_1.pt is not written
    assert cut.returncode != 0
    folders = {path.name.rsplit("-", 1)[-1]: path for path in (tmp_path / "train").iterdir()}
    assert files(folders["cut"] / "checkpoints") == ["best.pt", "model_0.pt"]
    resumed = torchrun(tmp_path, f"resume={folders['cut']}")
    assert resumed.returncode == 0, resumed.stderr[-3000:]
    assert "holds no generator or env state" not in resumed.stderr
    for name in ("model_0.pt", "model_1.pt", "model_2.pt", "best.pt"):
        _same(*(load_checkpoint(folders[run] / "checkpoints" / name) for run in ("whole", "cut")), name)


NO_CUDA = pytest.mark.skipif(torch.cuda.is_available(), reason="a machine without CUDA")
WITH_CUDA = pytest.mark.skipif(not torch.cuda.is_available(), reason="a machine with CUDA")


@pytest.mark.parametrize(
    ("setting", "expected"),
    [
        ("ppo.num_envs=33", "ppo.num_envs=33 (the total over all processes) does not split evenly over torchrun's 2"),
        ("ppo.num_mini_batches=17", "ppo.num_mini_batches=17 is more than the 16 environments of each of torchrun's"),
        pytest.param(
            "device=cuda",
            "device=cuda but CUDA is not available here; fix: use device=cpu or device=auto (torchrun's CPU",
            marks=NO_CUDA,
        ),
        pytest.param("device=cuda:1", "device=cuda:1 under torchrun, where each process trains on", marks=WITH_CUDA),
    ],
)
def test_settings_torchrun_cannot_run_are_one_line_with_a_fix(
    setting: str, expected: str, isolated: list[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    for key, value in {"WORLD_SIZE": "2", "RANK": "0", "LOCAL_RANK": "0"}.items():
        monkeypatch.setenv(key, value)  # what torchrun sets in each process
    result = CliRunner().invoke(app, ["train", *isolated, *with_settings(TINY, setting)])
    assert result.exit_code == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and expected in lines[0] and "; fix: " in lines[0], result.stderr
    assert not (Path(isolated[0].split("=", 1)[1]) / "train").exists()  # refused before any run folder


def test_torchrun_runs_no_other_command(isolated: list[str], monkeypatch: pytest.MonkeyPatch) -> None:
    for key, value in {"WORLD_SIZE": "2", "RANK": "0", "LOCAL_RANK": "0"}.items():
        monkeypatch.setenv(key, value)
    result = CliRunner().invoke(app, ["eval", *isolated, "device=cpu"])
    assert result.exit_code == 2
    assert "torchrun started 2 processes of `evaluate`, which runs in one process; fix:" in result.stderr


def test_a_checkpoint_gives_each_rank_its_own_state_only_with_as_many_processes() -> None:
    two = {CONTINUATION: {"rank": 0}, PEERS: [{"rank": 1}]}
    assert [own_state(two, rank, 2) for rank in (0, 1)] == [{"rank": 0}, {"rank": 1}]
    assert own_state(two, 0, 1) is None and own_state(two, 0, 4) is None  # its envs were split in two
    one = {CONTINUATION: {"rank": 0}}
    assert own_state(one, 0, 1) == {"rank": 0} and own_state(one, 1, 2) is None
    assert own_state({}, 0, 1) is None  # written before continuation states existed
