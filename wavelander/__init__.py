"""wavelander: learned vertical landing control for UAVs on wave-disturbed decks."""

from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

try:
    __version__ = version("wavelander")
    """The installed distribution's version: pyproject.toml is its one source."""
except PackageNotFoundError:  # a source checkout on sys.path that was never installed
    __version__ = "0+unknown"

_CHECKOUT = Path(__file__).resolve().parent.parent
if (_CHECKOUT / "pyproject.toml").is_file() and (_CHECKOUT / "cli" / "main.py").is_file():
    # A source checkout: its top-level cli/ folder is wavelander.cli, as pyproject's package-dir installs it.
    __path__.append(str(_CHECKOUT))
