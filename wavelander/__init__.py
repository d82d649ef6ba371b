"""wavelander: learned vertical landing control for UAVs on wave-disturbed decks.

With the `rl` extra installed, importing the package registers `wavelander/Landing-v0` with Gymnasium, so that a
client given only the id (after `import wavelander`, or with the id `wavelander.gym:wavelander/Landing-v0`) makes it.
"""

from importlib.metadata import PackageNotFoundError, version
from importlib.util import find_spec

try:
    __version__ = version("wavelander")
    """The installed distribution's version: pyproject.toml is its one source."""
except PackageNotFoundError:  # a source checkout on sys.path that was never installed
    __version__ = "0+unknown"

if find_spec("gymnasium") is not None:
    import wavelander.gym  # noqa: F401 (registers wavelander/Landing-v0; Gymnasium is an optional extra)
