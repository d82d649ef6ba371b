# Bitcraze Crazyflie 2 (values to be sourced by the evaluation issue).
name: cf2
