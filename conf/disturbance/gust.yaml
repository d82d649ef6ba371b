# @package eval.disturbance
# Generalisation preset: one horizontal 1-cosine wind gust per episode, peak 3 m/s^2 on the vehicle (about 0.3 g)
# for 1.5 s, onset 2-8 s after the start, random direction.
name: gust
gust_accel: 3.0
gust_duration_s: 1.5
gust_start_min_s: 2.0
gust_start_max_s: 8.0
