"""Policies shipped with the package: trained by this project's own `wavelander train`, exported, and recorded.

`default/` (the recommended recipe, experiment=recommended) and `paper/` (the paper's setup, reward=paper on the CPU
preset) each hold policy.pt, policy.onnx and policy.json, with TRAINING.md (the exact command, config, git commit,
wall time) and validation.csv (the validation curve) beside them.
"""

from __future__ import annotations

from pathlib import Path

from wavelander.errors import CheckpointError

SHIPPED = Path(__file__).resolve().parent
"""Folder of the shipped policies."""


def shipped_policy(name: str = "default") -> Path:
    """policy.pt of a shipped policy; a clear error if this install does not carry it."""
    path = SHIPPED / name / "policy.pt"
    if not path.is_file():
        raise CheckpointError(
            f"the shipped policy '{name}' is missing from this install ({path})",
            fix="reinstall wavelander, or pass --policy PATH/TO/exported/policy.pt",
        )
    return path
