# @package eval.disturbance
# Generalisation preset: the vehicle is 45 % heavier than its nominal model (training covers +-30 %); the
# controller starts from the nominal mass and learns the hover thrust in flight.
name: mass_heavy
mass_scale: 1.45
