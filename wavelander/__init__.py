"""wavelander: learned vertical landing control for UAVs on wave-disturbed decks."""

__version__ = "0.1.0"
