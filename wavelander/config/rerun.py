"""The overrides that give a run's own config back: for `resume=<run>` and `--config <run>/config.yaml`.

A run folder records the overrides it was composed from (overrides.txt, stage defaults and flags included) and
the config they resolved to (config.yaml). Re-composing the recorded overrides, with the ones given beside them
last, restores the run's config and lets the new ones change it; the policy file the run flew (resolved before it
started, so only in config.yaml) is named explicitly, so that a newer export is never picked up instead.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

from omegaconf import OmegaConf

from wavelander.config.compose import quote_value
from wavelander.errors import ConfigError

OVERRIDES_FILE = "overrides.txt"
"""The run folder's record of the overrides it was composed from."""
CONFIG_FILE = "config.yaml"
"""The run folder's record of its resolved config."""
START_ONLY = ("resume", "init_from")
"""Recorded keys that said how the run started, not what it is: a re-run or resume does not repeat them."""
POLICY_KEYS = ("eval.policy", "deploy.policy")
"""Keys of the policy file a run flew, taken from its config.yaml."""


def _key(override: str) -> str:
    return override.lstrip("+~").split("=", 1)[0]


def recorded_overrides(run_dir: Path, given: list[str], drop: tuple[str, ...] = START_ONLY) -> list[str]:
    """The run's recorded overrides (less the `drop` keys and the keys given again) and the policy it flew,
    then `given`; a folder that is not a run folder is a one-line ConfigError."""
    overrides_file, config_file = run_dir / OVERRIDES_FILE, run_dir / CONFIG_FILE
    if not run_dir.is_dir():
        raise ConfigError(f"run folder {run_dir} does not exist", fix="give a run folder under outputs/")
    if not overrides_file.is_file() or not config_file.is_file():
        raise ConfigError(
            f"{run_dir} is not a wavelander run folder (no {OVERRIDES_FILE} and {CONFIG_FILE})",
            fix="give a folder a wavelander run wrote, e.g. outputs/train/<run>",
        )
    again = {_key(o) for o in given}
    try:
        text = overrides_file.read_text()
    except UnicodeDecodeError as error:
        raise ConfigError(
            f"{overrides_file} is not UTF-8 text (byte {error.start}): it was not written by wavelander, or was "
            "damaged since",
            fix="restore the run's overrides.txt (one override per line), or start a new run without resume=/--config",
        ) from None
    recorded = [line for line in text.splitlines() if line.strip()]
    kept = [o for o in recorded if _key(o) not in again and _key(o) not in drop]
    saved = OmegaConf.load(config_file)
    placed = OmegaConf.select(saved, "output_dir", default=None)
    if placed is not None and not any(_key(o) == "output_dir" for o in [*kept, *given]):
        kept.append(f"output_dir={quote_value(placed)}")  # an emptied overrides.txt still writes where the run did
    for key in POLICY_KEYS:
        value = OmegaConf.select(saved, key, default=None)
        if value is not None and key not in again:
            kept = [o for o in kept if _key(o) != key] + [f"{key}={quote_value(value)}"]
    return [*kept, *given]


def edited(run_dir: Path) -> bool:
    """Whether run_dir's overrides.txt differs from what the run wrote (provenance.json records its hash; a run
    from before that record is taken as unedited)."""
    try:
        recorded = json.loads((run_dir / "provenance.json").read_text()).get("overrides_sha256")
        text = (run_dir / OVERRIDES_FILE).read_bytes()
    except (OSError, ValueError, AttributeError):
        return False
    return recorded is not None and hashlib.sha256(text).hexdigest() != recorded


def run_folder_of(config_yaml: Path) -> Path:
    """The run folder of `--config <run>/config.yaml` (or of the folder itself)."""
    path = Path(config_yaml)
    if path.is_dir():
        return path
    if path.name != CONFIG_FILE or not path.is_file():
        raise ConfigError(
            f"--config {config_yaml} is not a run's {CONFIG_FILE}", fix="give outputs/<stage>/<run>/config.yaml"
        )
    return path.parent


def _leaves(node: object, prefix: str = "") -> dict[str, object]:
    if isinstance(node, dict):
        found: dict[str, object] = {}
        for key, value in node.items():
            found.update(_leaves(value, f"{prefix}{key}."))
        return found
    return {prefix[:-1]: node}


def drift(run_dir: Path, config: object, given: list[str]) -> list[str]:
    """Keys whose re-composed value differs from the run's config.yaml though nobody gave them again (a preset
    or a default changed since the run): the re-run is then not the run's own config, and the caller says so."""
    saved = _leaves(OmegaConf.to_container(OmegaConf.load(run_dir / CONFIG_FILE)))
    now = _leaves(OmegaConf.to_container(OmegaConf.structured(config)))
    changed = {_key(o) for o in given}
    ignored = ("output_dir", "tracking.", "run_name", *START_ONLY, *POLICY_KEYS)
    return [
        key
        for key in sorted(set(saved) | set(now))
        if saved.get(key) != now.get(key)
        and not key.startswith(ignored)
        and not any(key == c or key.startswith(f"{c}.") for c in changed)
    ]
