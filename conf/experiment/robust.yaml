# @package _global_
# Fine-tuning across real vehicles' thrust margins and rotor lag (issue 32): experiment=finetune (stage 2 of the
# recommended recipe: command limit 0.2 m/s per step, gear half-span 0.02-0.12 m, full tilt bound, 200 iterations,
# selection on the paper's bounds) with, drawn per episode in the 1-D env (wavelander/training/vertical.py):
# - a thrust limit: thrust-to-weight 1.4-2.5 of the nominal vehicle (the vehicle of mass scale m_s climbs at most
#   g (r / m_s - 1)), idle thrust 5 % of the maximum. The realistic presets fly 1.51 (cf2_realistic) and 2.0
#   (x2_realistic); a fresh Crazyflie is about 2.3;
# - a rotor lag of 15-80 ms (cf2_realistic 30 ms, x2_realistic 50 ms), beside today's tau and 0-3 steps of delay.
# Validation and the checkpoint selection fly the same randomised vehicles.
# Use, from the shipped policy itself (its export: actor and normaliser; a fresh critic, the action noise below):
#   wavelander train experiment=robust seed=1 init_from=shipped
# or from a training checkpoint (actor, critic and noise as trained), e.g. stage 2's model_100.pt of training seed
# 1, which the two commands in wavelander/policies/default/TRAINING.md make again (bit for bit at commit 418fa66,
# 54 min on 2 cores):
#   wavelander train experiment=robust seed=1 init_from=outputs/train/<the stage-2 run>/checkpoints/model_100.pt
# (about 25 min on 2 cores, alone on the machine; on a machine without CUDA it composes wave=train ppo=cpu).
# ppo.init_noise_std 0.3 applies to the start from an export only (a checkpoint brings its own noise): the
# recipe's 1.5 would explore far from the policy it starts from.
defaults:
  - finetune
  - _self_
env:
  thrust_to_weight_min: 1.4
  thrust_to_weight_max: 2.5
  idle_thrust_fraction: 0.05
  rotor_tau_min_s: 0.015
  rotor_tau_max_s: 0.08
ppo:
  init_noise_std: 0.3
