"""Worker processes for the evaluation grid: each batch runs in a forked process; rows come back on a queue.

A batch's per-step work is largely Python, and threads share one interpreter lock, so batches run in processes
to use every core. They are forked, so that the loaded policy, vehicles and wave tracks are inherited rather than
pickled, and each finished episode's rows reach the parent (which writes episodes.csv) as soon as they exist.
"""

from __future__ import annotations

import multiprocessing
import queue
from collections.abc import Callable
from concurrent.futures import Future, ProcessPoolExecutor
from typing import Any

Task = Callable[[int, Callable[[list[dict]], None], Any], Any]
"""task(index, on_finish, stop) runs unit `index`, reporting finished rows to on_finish and returning its result;
it ends early once stop.is_set()."""

_WORKER: tuple[Task, Any, Any] | None = None
"""The task, the row queue and the stop event of this worker process (set by _start)."""


def _start(task: Task, rows: Any, stop: Any) -> None:
    global _WORKER
    _WORKER = (task, rows, stop)


def _run(index: int) -> Any:
    assert _WORKER is not None
    task, rows, stop = _WORKER
    return task(index, rows.put, stop)


def run_in_processes(
    task: Task, units: int, rows_expected: int, workers: int, on_finish: Callable[[list[dict]], None]
) -> list[Any]:
    """Run units 0..units-1 of `task` in `workers` forked processes; the results in unit order.

    on_finish runs in this process for every batch of rows, until all rows_expected rows have arrived (rows may
    still be in the queue when their unit's result is back). A failure in any unit stops the others and is raised.
    """
    context = multiprocessing.get_context("fork")
    rows, stop = context.Queue(), context.Event()
    with ProcessPoolExecutor(workers, mp_context=context, initializer=_start, initargs=(task, rows, stop)) as pool:
        futures: list[Future] = [pool.submit(_run, k) for k in range(units)]
        try:
            received = 0
            while received < rows_expected:
                try:
                    finished = rows.get(timeout=0.1)
                except queue.Empty:
                    for future in futures:
                        if future.done() and future.exception() is not None:
                            future.result()
                    continue
                on_finish(finished)
                received += len(finished)
            return [future.result() for future in futures]
        except BaseException:
            stop.set()
            raise
