# Success against the wave state: the paper's wave model with its per-axis roll/pitch bound swept from 10 to 70 deg
# in 10 deg steps, both vehicles, WaveLander against constant descent and the wait-calm rule, 100 paired seeds
# (4200 episodes). `wavelander eval --grid tilt_sweep` draws tilt_sweep.png: success against the bound, a curve
# with its Wilson 95 % band per strategy and vehicle.
name: tilt_sweep
seeds: 100
strategies: [wavelander, constant, wait_calm]
vehicles: [cf2, x2]
waves: [10deg, 20deg, 30deg, 40deg, 50deg, 60deg, 70deg]
