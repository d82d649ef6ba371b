# A Crazyflie 2.1 as it flies with a battery part-discharged and a deck on: the builtin CF2 (model cf2, its MJCF and
# gains) with a thin thrust margin and lagging motors. Each figure's source, and what is an estimate:
# - rotor_thrust_max_n 0.10 N (thrust-to-weight 1.51 at the MJCF's 27 g): Bitcraze's thrust-stand measurements
#   (crazyflie-firmware docs, "PWM to Thrust", and Förster 2015, "System identification of the Crazyflie 2.0 nano
#   quadrocopter", ETH Zurich) give about 0.15-0.16 N per stock brushed motor at full PWM on a fresh battery, a
#   thrust-to-weight of about 2.3 for the bare vehicle. ESTIMATE: derated by the battery sagging from 4.2 V to
#   about 3.7 V in flight (thrust ~ V^2, x0.78) and by a 3-6 g expansion deck (x0.85-0.9 of the margin), which
#   Bitcraze's own 15 g payload limit bounds; 1.5 is also the thrust-to-weight of the independent Crazyflie plants
#   the shipped policy was checked on (issue 32).
# - rotor_tau_s 0.03 s: ESTIMATE within the 15-80 ms first-order motor delays that data-driven identification
#   recovers for small quadrotors (Eschmann, Albani, Loianno 2024, "Data-Driven System Identification of
#   Quadrotors Subject to Motor Delays"); coreless 7 mm motors with 45 mm props sit at the fast end.
defaults:
  - cf2
  - _self_
name: cf2_realistic
model: cf2
rotor_tau_s: 0.03
rotor_thrust_max_n: 0.10
