# Tilt curriculum: a quarter of the training tilt bound at first, the full bound after a fifth of the iterations.
# A fifth rather than a half by measurement (ppo=cpu, 2-core CPU): with the ramp over half of 300 iterations the
# deterministic validation never rose above constant descent (best 0.47 vs 0.49); over a fifth it did.
name: linear
start_scale: 0.25
ramp_fraction: 0.2
