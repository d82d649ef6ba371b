# The tilt sweep's bound of 70 deg per axis (`wavelander eval --grid tilt_sweep`): the paper's wave model of
# conf/wave/30deg.yaml with only the roll and pitch bound changed.
defaults:
  - 30deg
  - _self_
name: 70deg
tilt_bound_deg: 70.0
