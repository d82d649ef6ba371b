# The paper's grid: CF2 and X2 x 30/40/60 deg x WaveLander and constant descent x 100 paired seeds (1200 episodes).
# Run it with `wavelander eval --grid paper` (or the override eval=paper). Every other vehicle.* / wave.* override
# of the run applies to each listed preset. Episode protocol (alignment, initial state, time limit): EvalConfig.
name: paper
seeds: 100
strategies: [wavelander, constant]
vehicles: [cf2, x2]
waves: [30deg, 40deg, 60deg]
