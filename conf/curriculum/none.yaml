# No curriculum: the full training tilt distribution from the first iteration.
name: none
start_scale: 1.0
ramp_fraction: 0.0
