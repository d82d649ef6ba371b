# The project's recommended reward: Table I of the paper with two changes, each decided by a 3-seed sweep
# (docs/experiments/): a sharper touchdown-tilt scale (sigma_td_theta 0.10 -> 0.06, so that a 0.13 rad near miss earns
# 0.10 of a level touchdown instead of 0.43) and a time penalty that bites (w_time 0.01 -> 0.5: 15 reward units over
# 30 s against 20 for a level touchdown), which ends the 60 deg hovering of the patient policy.
name: recommended
sigma_h: 1.1
theta_safe: 0.08
sigma_theta: 0.012
sigma_td_theta: 0.06
sigma_td_hdot: 0.45
w_prog: 10.0
w_td: 1000.0
w_a: 0.1
w_time: 0.5
