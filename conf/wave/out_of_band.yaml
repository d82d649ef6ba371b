# Generalisation preset (never used in training): the paper's multisine with every frequency above the training
# band (0.04-1.2 Hz): uniform in [1.2, 2.5] Hz. Bound 45 deg: its calm fraction (tilt <= 0.10 rad, about 0.27 on
# 40 seeds) matches the paper's 30deg preset's, so it is as hard in calm time and only faster.
# smoothing_alpha is raised from 0.05 to 0.3 per 10 ms step: the paper's smoothing (time constant ~0.2 s) would
# remove most of this band (gain ~0.4 at 1.5 Hz); with 0.3 the gain is ~0.85-0.95 across it.
# The OU term is off: its spectrum (time constant ~1 s) lies inside the training band.
name: out_of_band
kind: multisine
tilt_bound_deg: 45.0
heave_bound_m: 0.2
components_min: 6
components_max: 6
freq_min_hz: 1.2
freq_max_hz: 2.5
band_jitter: 0.0
ou_rho: 0.99
ou_sigma_min: 0.0
ou_sigma_max: 0.0
smoothing_alpha: 0.3
dt: 0.01
amplitude_scale_min: 1.0
