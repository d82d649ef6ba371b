# @package eval.disturbance
# Generalisation preset: the vehicle is 45 % heavier than the controller believes (training covers +-30 %).
name: heavy
mass_scale: 1.45
