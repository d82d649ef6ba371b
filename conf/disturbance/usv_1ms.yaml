# @package eval.disturbance
# A small uncrewed surface vessel making way slowly at 1 m/s along +x, with a 0.3 m sway across its track every 8 s
# (an estimate of a station-keeping USV in a seaway). The lateral speed limit applies to the approach relative to
# the pad; the pad's own velocity is fed forward on top of it (vehicle.lateral_feedforward), so no limit is raised.
name: usv_1ms
pad_speed_mps: 1.0
pad_heading_deg: 0.0
pad_sway_amplitude_m: 0.3
pad_sway_period_s: 8.0
