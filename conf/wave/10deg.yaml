# The tilt sweep's bound of 10 deg per axis (`wavelander eval --grid tilt_sweep`): the paper's wave model of
# conf/wave/30deg.yaml with only the roll and pitch bound changed.
defaults:
  - 30deg
  - _self_
name: 10deg
tilt_bound_deg: 10.0
