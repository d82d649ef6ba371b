# Training distribution (paper, "Training Setup"): wave parameters resampled every episode, covering the number
# of components, the frequency range and the OU intensity; tilt magnitudes randomised from calm up to the bound,
# which the tilt curriculum widens from a fraction of 60 deg to all of it.
name: train
tilt_bound_deg: 60.0
heave_bound_m: 0.2
components_min: 3
components_max: 8
freq_min_hz: 0.04
freq_max_hz: 1.2
band_jitter: 0.5
ou_rho: 0.99
ou_sigma_min: 0.0
ou_sigma_max: 0.04
smoothing_alpha: 0.05
dt: 0.01
amplitude_scale_min: 0.0
