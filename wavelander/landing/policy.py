"""Exported WaveLander policies: find, validate and run a TorchScript policy batched over episodes.

Contract (the training stage's export): <run>/exported/policy.pt, forward(obs [B, 4] float32, hidden [L, B, H])
-> (raw action mean [B, 1], hidden), normaliser baked in; policy.json beside it with observation, action_clip,
control_dt, rnn_num_layers, rnn_hidden_dim and obs_size, and command_rate_max where the policy was trained with a
slew-rate limit on its command (landing/command.py), which act() then applies as the training env did.

Any ONNX policy flies too (`--policy x.onnx`, OnnxModule): input `obs` [B, 4], output `actions` [B, 1] in m/s, and
optional recurrent pairs `h_in<suffix>` -> `h_out<suffix>` (zeros at episode start). policy.json is optional there:
without it the task's defaults hold (action clip 0.45 m/s, control_dt 0.02 s, no slew-rate limit); one beside the
file sets action_clip, control_dt and command_rate_max. Every field of policy.json is range-checked when it is
read (landing/policy_meta.py).
"""

from __future__ import annotations

import time
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch

from wavelander.errors import CheckpointError
from wavelander.landing.command import limit_command
from wavelander.landing.observation import OBSERVATION_NAMES, observation_kind, observation_size
from wavelander.landing.onnx_policy import ACTION_OUTPUT, OBS_INPUT, OnnxModule
from wavelander.landing.policy_meta import read_meta
from wavelander.policies import SHIPPED, shipped_policy

CHUNK = 128
"""Rows per policy call: inference always runs on [CHUNK, 4] blocks so that a row's action never depends on how
many other episodes share the call (BLAS kernels are chosen by shape)."""


PROBE_ROWS = 16
"""Observations in the load-time probe batch."""
PROBE_STEPS = 8
"""Control steps of the load-time probe (so that the recurrent state is exercised too)."""
SPEED_WARMUP_STEPS = 3
"""Control steps run before the speed probe times any (first calls compile or allocate)."""
SPEED_PROBE_STEPS = 9
"""Control steps of one episode the speed probe times (their median is compared with the control period)."""


@dataclass(frozen=True)
class PolicyChoice:
    """The policy.pt a stage flies and why that one: given, the newest export, or the shipped policy."""

    path: Path
    origin: str
    checkpoint: bool = False
    """True when path is a training checkpoint (model_<it>.pt, best.pt), to be exported before it flies."""
    loaded: ExportedPolicy | None = field(default=None, compare=False, repr=False)
    """The policy, once loaded and checked (the CLI loads it before the run and hands it to the stage)."""

    def line(self) -> str:
        """One line for the terminal: which policy, and why."""
        return f"policy: {self.path} ({self.origin})"


EXPORT_RUNS = ("train/*/exported/policy.pt", "export/*/exported/policy.pt")
"""Where an implicit pick looks under output_dir: the exports of `train` and `export` runs only, never an
ablation cell's (a sweep's test policies live under ablate/)."""


def choose_policy(path: str | None, output_dir: str, backend: str = "torchscript", search: bool = True) -> PolicyChoice:
    """The policy to fly, in this order: `path` (a file, or a folder holding policy.pt or exported/policy.pt;
    policy.onnx for the onnx backend; `shipped` names the shipped one, as init_from=shipped does), else (with
    `search`) the newest export of a train or export run under output_dir, else the shipped one. `fly` passes
    search=False: a real vehicle flies only what it was given or the shipped policy."""
    name = "policy.onnx" if backend == "onnx" else "policy.pt"
    if path == "shipped":
        return PolicyChoice(shipped_policy().with_name(name), "the shipped policy")
    if path is not None:
        candidate = Path(path)
        for option in (candidate, candidate / name, candidate / "exported" / name):
            if option.is_file():
                if is_training_checkpoint(option):
                    return PolicyChoice(option, "a training checkpoint, exported into this run's folder", True)
                shipped = option.resolve().parent.parent == SHIPPED
                return PolicyChoice(option, "the shipped policy" if shipped else "as given")
        best = candidate / "checkpoints" / "best.pt"
        if best.is_file():
            return PolicyChoice(best, "the training run's best checkpoint, exported into this run's folder", True)
        if candidate.is_dir():
            raise CheckpointError(
                f"the folder {path} holds no policy (no policy.pt, no exported/policy.pt)",
                fix="pass --policy an exported policy.pt, its folder, or a run folder with exported/",
            )
        raise CheckpointError(
            f"policy file not found: {path}", fix="pass --policy PATH/TO/exported/policy.pt, or --policy shipped"
        )
    if not search:
        return PolicyChoice(shipped_policy().with_name(name), "the shipped policy; --policy picks another")
    root = Path(output_dir)
    found = sorted(
        (p.with_name(name) for pattern in EXPORT_RUNS for p in root.glob(pattern) if p.with_name(name).is_file()),
        key=lambda p: p.stat().st_mtime,
    )
    if found:
        return PolicyChoice(found[-1], f"the newest train/export run's under {output_dir}/; --policy picks another")
    return PolicyChoice(
        shipped_policy().with_name(name),
        f"no train/export run under {output_dir}/, so the shipped policy; --policy picks another",
    )


def is_training_checkpoint(path: Path) -> bool:
    """A file torch.save wrote (a training checkpoint), not a TorchScript module: TorchScript archives hold
    code/ and constants.pkl, checkpoints only data.pkl and tensors."""
    try:
        with zipfile.ZipFile(path) as archive:
            names = archive.namelist()
    except (OSError, zipfile.BadZipFile):
        return False
    return any(n.endswith("/data.pkl") for n in names) and not any("/code/" in n for n in names)


def is_torchscript_archive(path: Path) -> bool:
    """A file torch.jit.save wrote: a zip archive holding code/."""
    try:
        with zipfile.ZipFile(path) as archive:
            return any("/code/" in n for n in archive.namelist())
    except (OSError, zipfile.BadZipFile):
        return False


def find_policy(path: str | None, output_dir: str, backend: str = "torchscript") -> Path:
    """The policy file that `choose_policy` picks."""
    return choose_policy(path, output_dir, backend).path


BACKENDS = ("torchscript", "onnx")
"""How an exported policy runs: policy.pt through TorchScript, or policy.onnx through onnxruntime (no TorchScript
needed on a companion computer)."""


class ExportedPolicy:
    """A loaded policy with one GRU hidden state per episode row."""

    def __init__(self, module: torch.jit.ScriptModule | OnnxModule, meta: dict, path: Path) -> None:
        self.module = module
        self.meta = meta
        self.path = path
        self.action_clip = float(meta["action_clip"])
        self.control_dt = float(meta["control_dt"])
        self.observation = observation_kind(meta.get("observation", OBSERVATION_NAMES)) or "paper"
        self.obs_size = observation_size(self.observation)
        if isinstance(module, OnnxModule):
            self.hidden_shape = (1, module.state_size)
            self.chunk = module.fixed_batch or CHUNK
        else:
            self.hidden_shape = (int(meta["rnn_num_layers"]), int(meta["rnn_hidden_dim"]))
            self.chunk = CHUNK
        rate = meta.get("command_rate_max")
        self.command_rate_max = None if rate is None else float(rate)
        self.hidden = torch.zeros(self.hidden_shape[0], 0, self.hidden_shape[1])
        self.previous = np.zeros(0)

    def fresh(self) -> ExportedPolicy:
        """Another handle on the same module with its own hidden states (one per concurrently run batch)."""
        return ExportedPolicy(self.module, self.meta, self.path)

    def reset(self, n: int) -> None:
        """Zero hidden states and hover commands for n episode rows (episode start)."""
        self.hidden = torch.zeros(self.hidden_shape[0], n, self.hidden_shape[1])
        self.previous = np.zeros(n)

    def reset_rows(self, rows: np.ndarray) -> None:
        """Zero the hidden state and the previous command of some rows (those episodes start now)."""
        self.hidden[:, torch.as_tensor(rows, dtype=torch.long)] = 0.0
        self.previous[np.asarray(rows, dtype=np.int64)] = 0.0

    def keep(self, mask: np.ndarray) -> None:
        """Drop the rows where mask is False (batch compaction)."""
        self.hidden = self.hidden[:, torch.as_tensor(mask)]
        self.previous = self.previous[np.asarray(mask)]

    @torch.no_grad()
    def act(self, obs: np.ndarray, rows: np.ndarray | None = None) -> np.ndarray:
        """Vertical velocity commands [m] for observations [m, >= obs_size] of `rows` (all rows when None): the
        policy reads its own kind's leading columns (the paper's 4 of the 8 the attitude kind has); clipped, then
        slew-rate limited from each row's previous command when the policy was trained so."""
        rows = np.arange(self.hidden.shape[1]) if rows is None else np.asarray(rows)
        index = torch.as_tensor(rows, dtype=torch.long)
        hidden = self.hidden[:, index]
        x = torch.as_tensor(obs[:, : self.obs_size], dtype=torch.float32)
        actions, states = [], []
        chunk = self.chunk
        for start in range(0, len(rows), chunk):
            block = x[start : start + chunk]
            h = hidden[:, start : start + chunk]
            pad = chunk - block.shape[0]
            if pad:
                block = torch.cat([block, block.new_zeros(pad, block.shape[1])])
                h = torch.cat([h, h.new_zeros(h.shape[0], pad, h.shape[2])], dim=1)
            action, h = self.module(block, h)
            actions.append(action[: chunk - pad, 0])
            states.append(h[:, : chunk - pad])
        if rows.size:
            self.hidden[:, index] = torch.cat(states, dim=1)
            out = torch.cat(actions).double().numpy()
        else:
            out = np.zeros(0)
        command = limit_command(
            np.clip(out, -self.action_clip, self.action_clip), self.previous[rows], self.command_rate_max
        )
        self.previous[rows] = command
        return command


BARE_ONNX_META = {"action_clip": 0.45, "control_dt": 0.02, "command_rate_max": None}
"""What a bare ONNX policy (no policy.json beside it) runs with: the task's action clip and control period
(EnvConfig.action_clip, RootConfig.control_dt), no slew-rate limit."""


def load_policy(
    path: str | None, output_dir: str, backend: str = "torchscript", control_dt: float | None = None
) -> ExportedPolicy:
    """Find, load and validate a policy: an exported policy.pt (or with backend='onnx' the policy.onnx beside it),
    or any .onnx file given as the path (policy.json beside it optional), and, given the run's control_dt, check
    that it commands at the rate it was trained at; every failure is a one-line CheckpointError."""
    if backend not in BACKENDS:
        raise CheckpointError(f"unknown policy backend '{backend}'", fix=f"use one of: {', '.join(BACKENDS)}")
    file = find_policy(path, output_dir, backend)
    meta_file = file.with_name("policy.json")
    if file.suffix == ".onnx":
        backend = "onnx"
        meta = {**BARE_ONNX_META, **read_meta(meta_file, ())} if meta_file.is_file() else dict(BARE_ONNX_META)
    elif backend == "torchscript" and not is_torchscript_archive(file):
        raise CheckpointError(
            f"{file} is not a loadable TorchScript policy: no torch.jit.save archive of forward(obs [B, 4], hidden)",
            fix="pass an exported policy.pt (wavelander export <run>), a training run folder, or a policy .onnx",
        )
    elif not meta_file.is_file():
        raise CheckpointError(f"{meta_file} is missing", fix="re-export the policy (wavelander export)")
    else:
        meta = read_meta(meta_file, ("action_clip", "control_dt", "rnn_num_layers", "rnn_hidden_dim", "obs_size"))
    if backend == "onnx":
        file = file.with_name("policy.onnx") if file.suffix != ".onnx" else file
        if not file.is_file():
            raise CheckpointError(f"{file} is missing", fix="re-export the policy (wavelander export)")
    try:
        module = OnnxModule(file) if backend == "onnx" else torch.jit.load(str(file), map_location="cpu")
    except CheckpointError:
        raise
    except Exception as error:  # torch and onnxruntime raise RuntimeError, ValueError or pickle errors
        first = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
        kind = "ONNX" if backend == "onnx" else "TorchScript"
        raise CheckpointError(
            f"{file} is not a loadable {kind} policy ({first[:120]})", fix="re-export the policy"
        ) from None
    module.eval()
    policy = ExportedPolicy(module, meta, file)
    check_action_shape(policy)
    probe_finite(policy)
    if isinstance(module, OnnxModule):  # TorchScript's profiling executor makes its first calls no measure
        probe_speed(policy)
    if control_dt is not None and abs(policy.control_dt - control_dt) > 1e-9:
        raise CheckpointError(
            f"{file} was trained at control_dt={policy.control_dt} s, this run uses {control_dt} s",
            fix=f"set control_dt={policy.control_dt}",
        )
    return policy


def check_action_shape(policy: ExportedPolicy) -> None:
    """One call on a block of zero observations must return actions [B, 1]: act() flies column 0 of whatever comes
    back, so a [B, 2] output would fly silently, and a [B] one fail with a message about something else."""
    rows = policy.chunk
    hidden = torch.zeros(policy.hidden_shape[0], rows, policy.hidden_shape[1])
    onnx = isinstance(policy.module, OnnxModule)
    try:
        with torch.no_grad():
            action, _ = policy.module(torch.zeros(rows, policy.obs_size), hidden)
        shape = tuple(action.shape)
    except Exception as error:  # a module with another signature fails inside TorchScript with RuntimeError
        first = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
        size = policy.obs_size
        accepts = f"an '{OBS_INPUT}' [B, {size}] input" if onnx else f"obs [B, {size}] and its hidden state"
        raise CheckpointError(
            f"{policy.path} does not accept {accepts} ({first[:120]})",
            fix=f"export input '{OBS_INPUT}' [B, {size}] and output '{ACTION_OUTPUT}' [B, 1]"
            if onnx
            else f"export a policy with forward(obs [B, {size}], hidden [L, B, H]) -> (action [B, 1], hidden)",
        ) from None
    if shape != (rows, 1):
        named = "[" + ", ".join("B" if dim == rows else str(dim) for dim in shape) + "]"
        output = f"output '{ACTION_OUTPUT}'" if onnx else "action"
        raise CheckpointError(
            f"{policy.path}: its {output} has shape {named}, expected [B, 1] (the vertical velocity in m/s)",
            fix=f"export the {output} as [B, 1], one command per observation row",
        )


def probe_finite(policy: ExportedPolicy, steps: int = PROBE_STEPS) -> None:
    """Run a probe batch of observations across the range a landing meets for a few steps; a NaN or inf action
    means the exported network is broken, so it is refused before any episode flies it."""
    rng = np.random.default_rng(0)
    low = np.array([0.0, -1.0, 0.0, -2.0, -0.6, -0.6, -2.0, -2.0])[: policy.obs_size]
    high = np.array([2.0, 1.0, 0.6, 2.0, 0.6, 0.6, 2.0, 2.0])[: policy.obs_size]
    probe = ExportedPolicy(policy.module, policy.meta, policy.path)
    probe.reset(PROBE_ROWS)
    for step in range(steps):
        obs = rng.uniform(low, high, size=(PROBE_ROWS, policy.obs_size))
        with np.errstate(invalid="ignore"):
            actions = probe.act(obs)
        if not np.isfinite(actions).all():
            row = int(np.flatnonzero(~np.isfinite(actions))[0])
            raise CheckpointError(
                f"{policy.path} outputs a non-finite action ({actions[row]}) at probe step {step} for observation "
                f"{np.round(obs[row], 3).tolist()}",
                fix="re-export a policy from a checkpoint whose weights are finite (an earlier model_<iteration>.pt)",
            )


def probe_speed(policy: ExportedPolicy) -> None:
    """Time one episode's control step (the median of SPEED_PROBE_STEPS after a warm-up); an ONNX policy slower than
    its control period cannot command at the rate it was trained at, so it is refused before it flies."""
    probe = ExportedPolicy(policy.module, policy.meta, policy.path)
    probe.reset(1)
    obs = np.array([[1.0, 0.0, 0.05, 0.0, 0.03, 0.04, 0.0, 0.0][: policy.obs_size]])
    times = []
    for step in range(SPEED_WARMUP_STEPS + SPEED_PROBE_STEPS):
        start = time.perf_counter()
        probe.act(obs)
        if step >= SPEED_WARMUP_STEPS:
            times.append(time.perf_counter() - start)
    per_step = float(np.median(times))
    if per_step > policy.control_dt:
        raise CheckpointError(
            f"{policy.path} takes {per_step * 1e3:.3g} ms per control step of one episode here, more than its control "
            f"period of {policy.control_dt * 1e3:.3g} ms: it cannot command at the rate it was trained at",
            fix="export a lighter policy (fewer or narrower layers), or run it on a faster machine",
        )
