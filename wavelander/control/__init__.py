"""The cascaded flight controller shared by every vertical strategy (paper, "Platform-Relative Perception ...")."""
