"""Jobs launched through Hydra's launchers (basic, joblib, submitit_local, submitit_slurm), in a child process.

The ablation sweep's cells and a sharded evaluation's shards are both Hydra multiruns of a small app
(`python -m <app> --multirun key=0,1,...`): Hydra's own launchers run the jobs here or on a cluster, and the child
runs in its own process group, so that an interrupt reaches every job.
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys

from wavelander.config.compose import quote_value

STOP_GRACE_S = 60.0
"""Seconds the launched jobs get to record an interrupt before they are terminated, then killed."""


def multirun_command(app: str, sweep: list[str], launcher: str, n_jobs: int, sweep_dir: str) -> list[str]:
    """The command that runs the Hydra app module `app` over `sweep` (key=a,b,... and fixed key=value) with the
    launcher; Hydra's own files go to sweep_dir."""
    command = [sys.executable, "-m", app, "--multirun", *sweep, f"hydra.sweep.dir={quote_value(sweep_dir)}"]
    if launcher != "basic":
        command.append(f"hydra/launcher={launcher}")
    if launcher == "joblib":
        command.append(f"hydra.launcher.n_jobs={n_jobs}")
    return command


def _ignore_interrupts() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def run_children(command: list[str], jobs_in_workers: bool = False, env: dict[str, str] | None = None) -> int:
    """Run the launcher in its own process group; an interrupt or SIGTERM of this process is passed on to the
    whole group as SIGINT (then SIGTERM after STOP_GRACE_S), so that every job ends its runs KILLED, not stuck.
    Where the jobs run in joblib's worker processes, the launcher's own process ignores SIGINT: joblib would
    otherwise kill its workers at once, before their jobs record the interrupt."""
    child = subprocess.Popen(
        command,
        start_new_session=True,
        preexec_fn=_ignore_interrupts if jobs_in_workers else None,
        env={**(env or os.environ), "PYTHONSAFEPATH": "1"},  # jobs import the wavelander this process runs
    )
    try:
        return child.wait()
    except BaseException:
        for sent in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
            with contextlib.suppress(ProcessLookupError):
                os.killpg(child.pid, sent)
            try:
                child.wait(timeout=STOP_GRACE_S)
                break
            except subprocess.TimeoutExpired:
                continue
        raise
