# Tilt curriculum: a quarter of the training tilt bound at first, the full bound after half the iterations.
name: linear
start_scale: 0.25
ramp_fraction: 0.5
