# @package eval.disturbance
# A deck that drifts as the WaveLander authors' MuJoCo pad does (SITIOKLONG/Lander_mujoco main.py: 0.2 m/s in x and
# in y): 0.28 m/s at 45 deg, on top of the wave's heave, roll and pitch. The lateral loop's default speed limit
# (0.5 m/s, on the approach relative to the pad) and pad-velocity feed-forward suffice.
name: drift_0.2
pad_speed_mps: 0.2828
pad_heading_deg: 45.0
