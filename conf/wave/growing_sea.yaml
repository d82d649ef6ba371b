# Generalisation preset (never used in training): a sea that grows from sea state 3 to sea state 6 over the 30 s
# episode (a variance-preserving cross-fade of the two random seas), ship-like deck motion as ship_ss*.
name: growing_sea
kind: spectrum
sea:
  sea_state: 3
  grow_to_sea_state: 6
  growth_s: 30.0
  gamma: 3.3
  heading_deg: 45.0
  spreading: 2
  froude_scale: 0.1
