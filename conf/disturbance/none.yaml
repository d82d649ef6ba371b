# @package eval.disturbance
# No sensing or actuation disturbance (the evaluation as in the paper).
name: none
