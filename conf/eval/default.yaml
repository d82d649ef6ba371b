# One cell: the composed vehicle and wave, WaveLander against constant descent on 100 paired seeds.
# Episode protocol (alignment criterion, initial state, time limit, physics step): see wavelander/config/evaluation.py.
name: default
seeds: 100
strategies: [wavelander, constant]
