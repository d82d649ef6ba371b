# Generalisation preset (never used in training): a sea that grows from sea state 4 to sea state 6 within the
# first 10 s of the episode (a variance-preserving cross-fade of the two random seas), on a lightly damped vessel
# whose roll period (11 s full scale, zeta 0.05) lies between the two seas' modal periods, waves 60 deg off the bow.
# Calm fraction (tilt <= 0.10 rad) falls from about 0.7 in the first 5 s to about 0.45 after the growth.
name: growing_sea
kind: spectrum
sea:
  sea_state: 4
  grow_to_sea_state: 6
  growth_s: 10.0
  gamma: 3.3
  heading_deg: 60.0
  spreading: 2
  froude_scale: 0.1
  roll_period_s: 11.0
  roll_damping: 0.05
