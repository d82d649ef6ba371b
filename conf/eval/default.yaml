# One cell: the composed vehicle and wave, WaveLander against constant descent on 100 paired seeds.
name: default
seeds: 100
strategies: [wavelander, constant]
