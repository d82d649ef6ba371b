# @package eval.disturbance
# Generalisation preset: observation noise three times the training noise (std 0.02 on h, hdot and 0.01 on tilt,
# tilt rate): this extra noise is sqrt(3^2 - 1) = 2.83 x those, so with eval.obs_noise=true the total is 3x.
name: noisy
obs_noise_height: 0.0566
obs_noise_attitude: 0.0283
