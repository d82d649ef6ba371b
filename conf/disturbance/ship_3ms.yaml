# @package eval.disturbance
# A ship steaming at 3 m/s (about 6 kn) along +x, with a 0.5 m sway every 12 s. The vehicle starts moving with the
# deck, as one that has been holding station over it; the pad's velocity is fed forward and the 0.5 m/s lateral
# speed limit applies to the approach relative to the pad, so no limit is raised.
name: ship_3ms
pad_speed_mps: 3.0
pad_heading_deg: 0.0
pad_sway_amplitude_m: 0.5
pad_sway_period_s: 12.0
