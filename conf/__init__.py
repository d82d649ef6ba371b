"""Hydra presets, one folder per config group; installed as wavelander.conf."""
