# @package eval.disturbance
# Generalisation preset: the vehicle is 40 % lighter than its nominal model (training covers +-30 %); the
# controller starts from the nominal mass and learns the hover thrust in flight.
name: mass_light
mass_scale: 0.6
