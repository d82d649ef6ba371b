# @package _global_
# The project's recommended recipe (docs/experiments/README.md has the sweeps that decided each part):
# - a discount horizon as long as the episode: gamma 0.995 -> 0.999 (a 20 s horizon at 50 Hz instead of 4 s);
# - training episodes as long as the evaluation's time limit: env.episode_length_s 20 -> 30 (the paper gives none);
# - reward=recommended (sharper touchdown-tilt scale, a time penalty that bites);
# - 300 iterations, and the exported checkpoint chosen by its mean success on the paper's bounds (30/40/60 deg) in
#   the training env, not by success under the training distribution: 25 min of training and 6 min of selection on
#   the shared 2-core CPU (ppo=cpu, 1024 envs x 32 steps).
# Use: wavelander train experiment=recommended (any key given after it still wins).
defaults:
  - override /reward: recommended
ppo:
  gamma: 0.999
  max_iterations: 300
  select_checkpoint: bounds
env:
  episode_length_s: 30.0
