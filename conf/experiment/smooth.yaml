# @package _global_
# Fine-tuning for a smooth command (docs/experiments/README.md, 05): the recommended recipe, started from a trained
# recommended run's weights (init_from=<run>/checkpoints/<the checkpoint it exported>), for 100 more iterations with
# the velocity command slew-rate limited to 0.2 m/s per control step (10 m/s^2) and the pad at its full tilt bound
# from the first iteration. The exported policy applies the same limit wherever it flies (policy.json).
# Use: wavelander train experiment=smooth init_from=outputs/train/<run>/checkpoints/model_<it>.pt seed=<the run's>
defaults:
  - recommended
  - override /curriculum: none
  - _self_
init_from_required: true
env:
  command_rate_max: 0.2
ppo:
  max_iterations: 100
