"""wavelander: learned vertical landing control for UAVs on wave-disturbed decks."""

from pathlib import Path

__version__ = "0.1.0"

_CHECKOUT = Path(__file__).resolve().parent.parent
if (_CHECKOUT / "pyproject.toml").is_file() and (_CHECKOUT / "cli" / "main.py").is_file():
    # A source checkout: its top-level cli/ folder is wavelander.cli, as pyproject's package-dir installs it.
    __path__.append(str(_CHECKOUT))
