# Skydio X2 (values to be sourced by the evaluation issue).
name: x2
mass_kg: 1.325
inertia: [0.0366, 0.0254, 0.0566]
arm_length_m: 0.228
max_rotor_thrust_n: 13.0
yaw_moment_coeff_m: 0.0201
gear_depth_m: 0.02
gear_half_span_m: 0.12
