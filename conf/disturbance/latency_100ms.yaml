# @package eval.disturbance
# Generalisation preset: the strategy sees every observation 100 ms (five 50 Hz control ticks) late.
name: latency_100ms
obs_latency_s: 0.1
