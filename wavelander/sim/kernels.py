"""Compiled (numba) row loops for the per-physics-step geometry of the batched scene.

At the evaluation's batch sizes the NumPy forms of these stages cost far more in interpreter and array-pass
overhead than in arithmetic, so each one is a single loop over the rows here. Every kernel does the NumPy form's
arithmetic in the same order (sums over a last axis of 3 or 4 left to right, as NumPy's own reduction does, and no
fused multiply-add), so it gives the same bits; tests/sim/test_sim_kernels.py checks that against the NumPy forms.
"""

from __future__ import annotations

import ast
import contextlib
import functools
import hashlib
import importlib.util
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar, cast

import numba
import numpy as np

F = TypeVar("F", bound=Callable[..., Any])

CACHE_DIR = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "wavelander" / "numba"
"""Where the compiled kernels are cached unless NUMBA_CACHE_DIR says otherwise: a user folder, not numba's default
beside the module, which writes into an installed package; `pip uninstall` leaves those files behind, and the
leftover folder then shadows a later editable install."""
CACHE_INDEXES: list[Path] = []
"""The cache index file of every kernel decorated so far with a cache (numba writes it on the first compile)."""


def jit(function: F) -> F:
    """Compile once per machine (cached in CACHE_DIR), release the GIL, keep IEEE arithmetic (no fastmath); typed
    as the plain function, so that callers are checked against its signature. numba fixes a function's cache folder
    when it is decorated, so the folder is set for the decoration only and other numba code keeps its own. The
    folder is one per cache_key of the function's module, since numba checks a cached kernel against its own file
    only. A cache folder that cannot be written means no cache (compiled in every process); a cache entry that
    cannot be read (corrupt, truncated) is dropped and compiled again."""
    config: Any = numba.config  # its settings are set at import, so type checkers do not see them
    chosen = config.CACHE_DIR
    folder = str(Path(chosen or CACHE_DIR) / cache_key(function.__module__))
    cache = _writable(folder)
    config.CACHE_DIR = folder
    try:
        compiled: Any = numba.njit(cache=cache, nogil=True)(function)
    finally:
        config.CACHE_DIR = chosen
    if cache:
        _recompile_bad_entries(compiled._cache)
        CACHE_INDEXES.append(Path(compiled._cache._cache_file._index_path))
    return cast(F, compiled)


def first_compile() -> bool:
    """Whether no kernel decorated so far has been compiled into the cache (a first run on this machine or with
    this package version): the run then spends about a minute compiling before its first episode, which is worth
    saying. False without a writable cache (every run compiles, so there is nothing first about it)."""
    return bool(CACHE_INDEXES) and not any(index.is_file() for index in CACHE_INDEXES)


@functools.cache
def cache_key(module: str) -> str:
    """16 hex digits of a hash of the package's version and of the source of `module` and of every module of its
    package that it imports, directly or through another: a kernel compiles in the constants it reads from them
    (control/fused.py reads control/hover_thrust.py's), so a change to any of them must be a cache miss."""
    digest = hashlib.sha256(str(getattr(sys.modules.get(module.split(".")[0]), "__version__", "")).encode())
    for path in sorted(_package_imports(module)):
        digest.update(path.as_posix().encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()[:16]


def _package_imports(module: str) -> set[Path]:
    """The source files of `module` and of the modules of its top-level package it imports, transitively."""
    root = module.split(".")[0]
    root_file = getattr(sys.modules.get(root), "__file__", None)
    if root_file is None:  # a namespace package: nothing to read
        return set()
    root_dir = Path(root_file).parent
    found: set[Path] = set()
    pending = [module]
    while pending:
        name = pending.pop()
        path = _source(root_dir, name)
        if path is None or path in found:
            continue
        found.add(path)
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_bytes())):
            if isinstance(node, ast.Import):
                pending += [alias.name for alias in node.names if alias.name.split(".")[0] == root]
            elif isinstance(node, ast.ImportFrom):
                base = importlib.util.resolve_name("." * node.level + (node.module or ""), package)
                if base.split(".")[0] == root:
                    pending += [base, *(f"{base}.{alias.name}" for alias in node.names)]
    return found


def _source(root_dir: Path, module: str) -> Path | None:
    """The source file of a module of the package in root_dir (None: not a module, e.g. a name in one)."""
    parts = module.split(".")[1:]
    candidates = [root_dir.joinpath(*parts).with_suffix(".py")] if parts else []
    return next((c for c in [*candidates, root_dir.joinpath(*parts, "__init__.py")] if c.is_file()), None)


def _writable(folder: str) -> bool:
    try:
        Path(folder).mkdir(parents=True, exist_ok=True)
    except OSError:
        return False
    return os.access(folder, os.W_OK | os.X_OK)


def _recompile_bad_entries(cache: Any) -> None:
    """Make a failed load of a cached overload a cache miss, after emptying the entry's index (so that the
    fresh compilation replaces it), instead of an error on every run until the folder is deleted."""
    load = cache.load_overload

    def load_or_miss(sig: Any, target_context: Any) -> Any:
        try:
            return load(sig, target_context)
        except Exception:
            with contextlib.suppress(Exception):
                cache.flush()
            return None

    cache.load_overload = load_or_miss


def floats(a: Any) -> np.ndarray:
    """a as a C-contiguous float64 array (a view where it already is one): what the kernels take."""
    return np.ascontiguousarray(a, dtype=float)


@jit
def quat_rows_to_mat(q: np.ndarray, out: np.ndarray) -> None:
    """Rotation matrices out [N, 3, 3] of unit quaternions q [N, 4] (w, x, y, z)."""
    for b in range(q.shape[0]):
        w, x, y, z = q[b, 0], q[b, 1], q[b, 2], q[b, 3]
        out[b, 0, 0] = 1 - 2 * (y * y + z * z)
        out[b, 0, 1] = 2 * (x * y - w * z)
        out[b, 0, 2] = 2 * (x * z + w * y)
        out[b, 1, 0] = 2 * (x * y + w * z)
        out[b, 1, 1] = 1 - 2 * (x * x + z * z)
        out[b, 1, 2] = 2 * (y * z - w * x)
        out[b, 2, 0] = 2 * (x * z - w * y)
        out[b, 2, 1] = 2 * (y * z + w * x)
        out[b, 2, 2] = 1 - 2 * (x * x + y * y)


@jit
def free_body_state(
    qpos: np.ndarray, qvel: np.ndarray, position: np.ndarray, rotation: np.ndarray, velocity: np.ndarray,
    omega: np.ndarray,
) -> None:  # fmt: skip
    """Position, rotation (from the renormalised quaternion), world velocity and body rate of free joints."""
    quat = np.empty((qpos.shape[0], 4))
    for b in range(qpos.shape[0]):
        norm = np.sqrt(
            qpos[b, 3] * qpos[b, 3] + qpos[b, 4] * qpos[b, 4] + qpos[b, 5] * qpos[b, 5] + qpos[b, 6] * qpos[b, 6]
        )
        for i in range(4):
            quat[b, i] = qpos[b, 3 + i] / norm
        for i in range(3):
            position[b, i] = qpos[b, i]
            velocity[b, i] = qvel[b, i]
            omega[b, i] = qvel[b, 3 + i]
    quat_rows_to_mat(quat, rotation)


@jit
def rotor_wrench(ctrl: np.ndarray, rotation: np.ndarray, allocation: np.ndarray, xfrc: np.ndarray) -> None:
    """World force and torque xfrc [B, 6] of rotor commands ctrl [B, nu], summed actuator by actuator."""
    wrench = np.empty(allocation.shape[0])
    for b in range(ctrl.shape[0]):
        for k in range(allocation.shape[0]):
            total = 0.0
            for j in range(allocation.shape[1]):
                total += ctrl[b, j] * allocation[k, j]
            wrench[k] = total
        for i in range(3):
            xfrc[b, i] = rotation[b, i, 2] * wrench[0]
            xfrc[b, 3 + i] = (
                rotation[b, i, 0] * wrench[1] + rotation[b, i, 1] * wrench[2] + rotation[b, i, 2] * wrench[3]
            )


@jit
def gear_motion(
    position: np.ndarray, rotation: np.ndarray, velocity: np.ndarray, omega: np.ndarray, point: np.ndarray,
    gear: np.ndarray, gear_velocity: np.ndarray,
) -> None:  # fmt: skip
    """World position and velocity [B, 3] of the body-frame point `point` [3]: p + R r and v + (R w) x (R r)."""
    arm = np.empty(3)
    spin = np.empty(3)
    for b in range(position.shape[0]):
        for i in range(3):
            arm[i] = rotation[b, i, 0] * point[0] + rotation[b, i, 1] * point[1] + rotation[b, i, 2] * point[2]
            spin[i] = (
                rotation[b, i, 0] * omega[b, 0] + rotation[b, i, 1] * omega[b, 1] + rotation[b, i, 2] * omega[b, 2]
            )
            gear[b, i] = position[b, i] + arm[i]
        gear_velocity[b, 0] = velocity[b, 0] + (spin[1] * arm[2] - spin[2] * arm[1])
        gear_velocity[b, 1] = velocity[b, 1] + (spin[2] * arm[0] - spin[0] * arm[2])
        gear_velocity[b, 2] = velocity[b, 2] + (spin[0] * arm[1] - spin[1] * arm[0])


@jit
def spheres_in_box(
    position: np.ndarray, rotation: np.ndarray, pad_position: np.ndarray, pad_rotation: np.ndarray,
    sphere_pos: np.ndarray, sphere_radius: np.ndarray, reach: float, lo: np.ndarray, hi: np.ndarray,
    touching: np.ndarray,
) -> None:  # fmt: skip
    """touching [B, S]: sphere centre within its radius of the pad box, tested only where the body origin is
    within `reach` of the pad plane (False elsewhere)."""
    delta = np.empty(3)
    for b in range(position.shape[0]):
        above = (
            (position[b, 0] - pad_position[b, 0]) * pad_rotation[b, 0, 2]
            + (position[b, 1] - pad_position[b, 1]) * pad_rotation[b, 1, 2]
            + (position[b, 2] - pad_position[b, 2]) * pad_rotation[b, 2, 2]
        )
        for s in range(sphere_pos.shape[0]):
            touching[b, s] = False
        if not above <= reach:
            continue
        for s in range(sphere_pos.shape[0]):
            for i in range(3):
                arm = (
                    rotation[b, i, 0] * sphere_pos[s, 0]
                    + rotation[b, i, 1] * sphere_pos[s, 1]
                    + rotation[b, i, 2] * sphere_pos[s, 2]
                )
                delta[i] = position[b, i] + arm - pad_position[b, i]
            gap2 = 0.0
            for i in range(3):
                local = (
                    pad_rotation[b, 0, i] * delta[0]
                    + pad_rotation[b, 1, i] * delta[1]
                    + pad_rotation[b, 2, i] * delta[2]
                )
                clipped = lo[i] if local < lo[i] else local
                clipped = hi[i] if clipped > hi[i] else clipped
                gap = local - clipped
                gap2 = gap * gap if i == 0 else gap2 + gap * gap
            touching[b, s] = gap2 <= sphere_radius[s] * sphere_radius[s]
