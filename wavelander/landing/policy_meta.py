"""policy.json: the fields that say how an exported policy flies, each range-checked when it is loaded.

The file beside policy.pt and policy.onnx is not informational: its action clip, control period, slew-rate limit
and recurrent-state shape are applied to the network's output wherever the policy flies. A hand-edited or
corrupt value would override what the network says without a word (an action_clip of 0 times every episode out,
a negative one pins a constant descent), so every field that changes a command, and the recorded provenance
numbers, must lie in its range or the file is refused in one line.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from wavelander.errors import CheckpointError
from wavelander.landing.observation import OBSERVATION_NAMES, OBSERVATIONS, observation_kind

ACTION_CLIP_MAX = 5.0
"""m/s: the largest vertical velocity command a landing policy may clip to (the task's is 0.45 m/s)."""
CONTROL_DT_MAX = 1.0
"""s: the longest control period (the task's is 0.02 s, 50 Hz)."""
RATE_CLIP_TIME_MAX = 10.0
"""s: command_rate_max must let the command go from hover to the clip in at most this long; a slower limit is no
landing command (1e-300 m/s per step would pin the vehicle at hover)."""
RNN_NUM_LAYERS_MAX = 16
"""The most GRU layers a policy file may declare."""
RNN_HIDDEN_DIM_MAX = 4096
"""The widest GRU state a policy file may declare."""
RNN_TYPES = ("gru",)
"""Recurrent cells an exported policy's explicit hidden state [L, B, H] can carry."""
FIX = "re-export the policy (wavelander export <training run>), or correct the value in policy.json"


def _number(meta_file: Path, meta: dict[str, Any], key: str, low: float, high: float, integer: bool = False) -> None:
    """meta[key] is a finite number (an integer where `integer`) in [low, high]."""
    value = meta[key]
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise CheckpointError(f"{meta_file}: {key}={value!r} is not a number", fix=FIX)
    if integer and value != int(value):
        raise CheckpointError(f"{meta_file}: {key}={value!r} is not an integer", fix=FIX)
    if not low <= value <= high:
        raise CheckpointError(f"{meta_file}: {key}={value!r} is out of range (it must lie in [{low}, {high}])", fix=FIX)


def _positive(meta_file: Path, meta: dict[str, Any], key: str, high: float, unit: str, meaning: str) -> None:
    """meta[key] is a finite number in (0, high]."""
    value = meta[key]
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise CheckpointError(f"{meta_file}: {key}={value!r} is not a number", fix=FIX)
    if not 0 < value <= high:
        raise CheckpointError(
            f"{meta_file}: {key}={value!r} is out of range: {meaning}, it must be > 0 and at most {high} {unit}",
            fix=FIX,
        )


def check_meta(meta_file: Path, meta: dict[str, Any]) -> None:
    """Refuse a field of policy.json that lies outside its range, in one line naming it."""
    if "action_clip" in meta:
        _positive(meta_file, meta, "action_clip", ACTION_CLIP_MAX, "m/s", "the clip of the vertical velocity command")
    if "control_dt" in meta:
        _positive(meta_file, meta, "control_dt", CONTROL_DT_MAX, "s", "the policy's control period")
    rate = meta.get("command_rate_max")
    if rate is not None:
        if isinstance(rate, bool) or not isinstance(rate, int | float) or not math.isfinite(rate) or rate <= 0:
            raise CheckpointError(f"{meta_file}: command_rate_max={rate!r} is not a positive number or null", fix=FIX)
        floor = float(meta.get("action_clip", 0.45)) * float(meta.get("control_dt", 0.02)) / RATE_CLIP_TIME_MAX
        if rate < floor:
            raise CheckpointError(
                f"{meta_file}: command_rate_max={rate!r} m/s per step is out of range: the command would take more "
                f"than {RATE_CLIP_TIME_MAX:g} s to reach the action clip from hover (it must be at least {floor:.3g}, "
                "or null for no limit)",
                fix=FIX,
            )
    if "rnn_type" in meta and meta["rnn_type"] not in RNN_TYPES:
        raise CheckpointError(
            f"{meta_file}: rnn_type={meta['rnn_type']!r} is not one of {', '.join(RNN_TYPES)}", fix=FIX
        )
    if "rnn_num_layers" in meta:
        _number(meta_file, meta, "rnn_num_layers", 1, RNN_NUM_LAYERS_MAX, integer=True)
    if "rnn_hidden_dim" in meta:
        _number(meta_file, meta, "rnn_hidden_dim", 1, RNN_HIDDEN_DIM_MAX, integer=True)
    if "iteration" in meta and meta["iteration"] is not None:
        _number(meta_file, meta, "iteration", 0, math.inf, integer=True)
    if "validation_success" in meta and meta["validation_success"] is not None:
        _number(meta_file, meta, "validation_success", 0.0, 1.0)
    if "obs_size" in meta:
        _number(meta_file, meta, "obs_size", 0, math.inf, integer=True)
    names = list(meta.get("observation", OBSERVATION_NAMES))
    kind = observation_kind(names)
    if kind is None or meta.get("obs_size", len(names)) != len(names):
        known = "; ".join(f"{name}: {list(entries)}" for name, (entries, _) in OBSERVATIONS.items())
        raise CheckpointError(
            f"{meta_file} expects a {meta.get('obs_size', len(names))}-entry observation {names}, which is no "
            f"observation this version builds ({known})",
            fix="export a policy trained on one of these observations (env.observation)",
        )
    if "units" in meta and list(meta["units"]) != list(OBSERVATIONS[kind][1]):
        raise CheckpointError(
            f"{meta_file}: units={meta['units']!r} are not the observation's {list(OBSERVATIONS[kind][1])}", fix=FIX
        )


def read_meta(meta_file: Path, required: tuple[str, ...]) -> dict[str, Any]:
    """policy.json as a JSON object holding the required keys, every field in its range (check_meta)."""
    try:
        meta = json.loads(meta_file.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        reason = error.msg if isinstance(error, json.JSONDecodeError) else error.reason
        raise CheckpointError(f"{meta_file} is not valid JSON ({reason})", fix="re-export the policy") from None
    if not isinstance(meta, dict):
        raise CheckpointError(f"{meta_file} is not a JSON object", fix="re-export the policy")
    missing = [k for k in required if k not in meta]
    if missing:
        raise CheckpointError(f"{meta_file} lacks {', '.join(missing)}", fix="re-export the policy")
    check_meta(meta_file, meta)
    return meta
