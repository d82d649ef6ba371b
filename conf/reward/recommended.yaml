# Table I of the paper.
name: recommended
sigma_h: 1.1
theta_safe: 0.08
sigma_theta: 0.012
sigma_td_theta: 0.10
sigma_td_hdot: 0.45
w_prog: 2.0
w_td: 1000.0
w_a: 0.1
w_time: 0.01
