# @package _global_
# PLACEHOLDER
defaults:
  - override /reward: recommended
ppo:
  gamma: 0.999
env:
  episode_length_s: 30.0
