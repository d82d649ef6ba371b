"""What `--dry-run` prints: the composed config, as a user reads it on a terminal or a program reads it from a
pipe."""

from __future__ import annotations

import sys


def print_config(config) -> None:
    """Highlighted YAML on a terminal; plain YAML, every line whole, into a pipe or a file; tracking.uri without
    its credentials, as the run records it."""
    from omegaconf import OmegaConf
    from rich.console import Console
    from rich.syntax import Syntax

    from wavelander.runtime.redact import redact_config

    text = OmegaConf.to_yaml(OmegaConf.structured(redact_config(config)))
    console = Console()
    if console.is_terminal:
        console.print(Syntax(text, "yaml"))
    else:
        sys.stdout.write(text)
