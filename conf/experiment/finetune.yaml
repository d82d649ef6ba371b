# @package _global_
# Stage 2 of the recommended recipe (docs/experiments/README.md, 05, 06 and 08): experiment=smooth (from a trained
# recommended run's weights, the velocity command slew-rate limited to 0.2 m/s per control step, the pad at its full
# tilt bound) with contact where a square landing gear of half-span 0.02-0.12 m, drawn per episode, meets the tilted
# pad, instead of at the gear's centre: this covers CF2 (0.028 m) and X2 (0.10 m); and 200 iterations instead of
# smooth's 100, which lifts the three training seeds' mean at 30 and 40 deg (08).
# Use: wavelander train experiment=finetune init_from=outputs/train/<run>/checkpoints/model_<it>.pt seed=<the run's>
defaults:
  - smooth
  - _self_
env:
  gear_half_span_min: 0.02
  gear_half_span_max: 0.12
ppo:
  max_iterations: 200
