# @package eval.disturbance
# Generalisation preset: the vehicle is 40 % lighter than the controller believes (training covers +-30 %).
name: light
mass_scale: 0.6
