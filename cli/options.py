"""The options every command shares (overrides, --dry-run, --config, --policy), typed once for Typer."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer


def _complete_override(ctx: typer.Context, incomplete: str) -> list[str]:
    """Shell completion of an override: group=option and dotted keys of the schema, given the overrides before."""
    from wavelander.config.completion import complete_override

    return complete_override(incomplete, list(ctx.params.get("overrides") or []))


Overrides = Annotated[
    list[str] | None,
    typer.Argument(help="Hydra overrides, e.g. wave=60deg reward.sigma_theta=0.02", autocompletion=_complete_override),
]
DryRun = Annotated[bool, typer.Option("--dry-run", help="Print the composed config and exit without work.")]
Rerun = Annotated[
    Path | None,
    typer.Option(
        "--config",
        help="A run's config.yaml (or its folder): run again with that run's own overrides, the ones given here last.",
    ),
]
POLICY_HELP = "Exported policy.pt or its folder, or any ONNX policy file (obs [B, 4] -> actions [B, 1]; default: {})."
Policy = Annotated[
    Path | None, typer.Option(help=POLICY_HELP.format("the newest export under output_dir, else shipped"))
]
ShippedPolicy = Annotated[
    Path | None, typer.Option(help=POLICY_HELP.format("the shipped one, never an export not given"))
]
