"""Platform motion: the paper's multisine waves, ship-like deck spectra, recorded replays, their statistics."""
