# The paper's grid: CF2 and X2 x 30/40/60 deg x WaveLander and constant descent x 100 paired seeds.
name: paper
seeds: 100
strategies: [wavelander, constant]
vehicles: [cf2, x2]
waves: [30deg, 40deg, 60deg]
