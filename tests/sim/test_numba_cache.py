"""The compiled kernels' cache never stops a run: a corrupt entry is compiled again, an unwritable cache folder
means no cache; the first eval with an empty cache says it is compiling."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from wavelander.sim import kernels
from wavelander.stages.evaluate import COMPILING

CALL = (
    "import numpy as np; from wavelander.sim import kernels as k; out = np.zeros((1, 3, 3)); "
    "k.quat_rows_to_mat(np.array([[1.0, 0, 0, 0]]), out); print(out[0, 0, 0])"
)


def _run(cache_dir: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache_dir)}
    return subprocess.run([sys.executable, "-c", CALL], capture_output=True, text=True, env=env, timeout=300)


def test_a_corrupt_cache_entry_is_compiled_again(tmp_path: Path) -> None:
    first = _run(tmp_path)
    assert first.returncode == 0 and first.stdout.strip() == "1.0", first.stderr
    entries = [p for p in tmp_path.rglob("*") if p.suffix in (".nbi", ".nbc")]
    assert entries
    for entry in entries:
        entry.write_bytes(b"\x80\x04garbage")
    for _ in range(2):  # the second run reads what the first rewrote
        again = _run(tmp_path)
        assert again.returncode == 0 and again.stdout.strip() == "1.0", again.stderr


def test_no_writable_cache_location_means_no_cache(tmp_path: Path) -> None:
    """As with a read-only install: neither the cache folder nor numba's fallbacks (the module's __pycache__,
    the user's cache folder) can be written."""
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    module = tmp_path / "read_only"
    module.mkdir()
    shutil.copy(kernels.__file__, module / "kernels.py")
    (module / "__pycache__").write_text("")  # no folder can be made there
    env = {
        **os.environ,
        "NUMBA_CACHE_DIR": str(blocker / "numba"),
        "XDG_CACHE_HOME": str(blocker),
        "HOME": str(blocker),
        "PYTHONPATH": str(module),
        "PYTHONDONTWRITEBYTECODE": "1",
    }
    call = CALL.replace("from wavelander.sim import kernels as k", "import kernels as k")
    result = subprocess.run([sys.executable, "-c", call], capture_output=True, text=True, env=env, timeout=300)
    assert result.returncode == 0 and result.stdout.strip() == "1.0", result.stderr


KERNEL = """from deck.limits import RATIO
from wavelander.sim.kernels import jit


@jit
def scaled(x):
    return RATIO * x
"""
"""A kernel that compiles in a constant of another module, as control/fused.py does control/hover_thrust.py's."""


def test_a_changed_constant_of_another_module_reaches_the_cached_kernel(tmp_path: Path) -> None:
    package = tmp_path / "src" / "deck"
    package.mkdir(parents=True)
    (package / "__init__.py").write_text("")
    (package / "kernel.py").write_text(KERNEL)
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache"), "PYTHONPATH": str(tmp_path / "src")}
    call = [sys.executable, "-c", "from deck.kernel import scaled; print(scaled(2.0))"]
    printed = []
    for ratio in (1.5, 1.5, 2.5):
        (package / "limits.py").write_text(f"RATIO = {ratio}\n")
        result = subprocess.run(call, capture_output=True, text=True, env=env, timeout=300)
        assert result.returncode == 0, result.stderr
        printed.append(result.stdout.strip())
        assert list((tmp_path / "cache").rglob("*.nbi")), "the kernel is cached"
    assert printed == ["3.0", "3.0", "5.0"]
    fused = {
        p.relative_to(Path(kernels.__file__).parents[1]).as_posix()
        for p in kernels._package_imports("wavelander.control.fused")
    }
    assert {"control/fused.py", "control/hover_thrust.py", "sim/kernels.py"} <= fused


def test_first_compile_holds_until_a_kernel_is_cached_for_this_version(tmp_path: Path) -> None:
    call = CALL.replace("print(out[0, 0, 0])", "print(k.first_compile())")
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    probe = [sys.executable, "-c", "from wavelander.sim import kernels as k; print(k.first_compile()); " + call]
    first = subprocess.run(probe, capture_output=True, text=True, env=env, timeout=300)
    assert first.stdout.split() == ["True", "False"], first.stderr  # before and after compiling one kernel
    again = subprocess.run(probe, capture_output=True, text=True, env=env, timeout=300)
    assert again.stdout.split() == ["False", "False"], again.stderr


@pytest.mark.slow
def test_the_first_eval_with_an_empty_cache_says_it_is_compiling_and_later_ones_do_not(tmp_path: Path) -> None:
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba"), "COLUMNS": "200"}
    env.pop("MLFLOW_TRACKING_URI", None)
    command = [sys.executable, "-m", "wavelander", "eval", "--seeds", "1", f"output_dir={tmp_path}"]
    command += [f"tracking.uri=sqlite:///{tmp_path}/mlflow.db", "eval.strategies=[constant]"]
    printed = []
    for _ in range(2):
        result = subprocess.run(command, capture_output=True, text=True, env=env, timeout=600)
        assert result.returncode == 0, result.stderr
        printed.append(result.stdout + result.stderr)
    assert printed[0].count(COMPILING) == 1 and COMPILING not in printed[1]
