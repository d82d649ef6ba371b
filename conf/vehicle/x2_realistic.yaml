# A Skydio X2-class vehicle as it flies with a payload: the builtin X2 (model x2, its MJCF and gains) with a
# thrust-to-weight of 2.0 instead of Menagerie's 4.0 and lagging motors. Each figure's source, and what is an estimate:
# - rotor_thrust_max_n 6.5 N (thrust-to-weight 2.0 at the MJCF's 1.325 kg): Menagerie's skydio_x2 gives 13 N per
#   rotor (4.0), a model figure, not a measured one. Skydio publishes the X2D's take-off weight (about 1.3 kg) but
#   no thrust figure. ESTIMATE: 2.0 is the usual design margin of camera/inspection multirotors of this class
#   (PX4's hover-thrust default MPC_THR_HOVER 0.5 is a thrust-to-weight of 2), and what a payload or a cold
#   battery leaves of a larger one.
# - rotor_tau_s 0.05 s: ESTIMATE; larger props and motors lag more than a Crazyflie's (first-order delays of
#   15-80 ms, Eschmann, Albani, Loianno 2024, "Data-Driven System Identification of Quadrotors Subject to Motor
#   Delays").
defaults:
  - x2
  - _self_
name: x2_realistic
model: x2
rotor_tau_s: 0.05
rotor_thrust_max_n: 6.5
