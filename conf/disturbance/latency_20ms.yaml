# @package eval.disturbance
# Generalisation preset: the strategy sees every observation 20 ms (one 50 Hz control tick) late.
name: latency_20ms
obs_latency_s: 0.02
