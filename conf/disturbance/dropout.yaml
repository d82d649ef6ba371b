# @package eval.disturbance
# Generalisation preset: 20 % of the control ticks' observations are lost; the strategy holds the last one.
name: dropout
dropout_prob: 0.2
