<!--
  Bitcraze Crazyflie 2.x ("CF2" of the paper), written for wavelander from published parameters.

  Frame: body origin at the centre of mass, x forward, y left, z up (MuJoCo world is z-up).
  Sources of the numbers:
  - mass 0.027 kg: Bitcraze Crazyflie 2.1 datasheet (27 g take-off weight); also Menagerie cf2.xml.
  - inertia diag(2.3951e-5, 2.3951e-5, 3.2347e-5) kg m^2: Landry, "Planning and control for quadrotor flight
    through cluttered environments", MIT 2015 (system identification), as used by Menagerie cf2.xml.
  - arm length 0.0397 m, X configuration (rotors at +-0.028 m on x and y): gym-pybullet-drones cf2x.urdf
    (arm = 0.0397, prop links at xyz = +-0.028 +-0.028 0).
  - per-rotor thrust limit 0.1488 N: cf2x.urdf kf = 3.16e-10 N/rpm^2 at max 21702 rpm (kf * rpm^2), i.e. a
    thrust-to-weight ratio of 2.25 (cf2x.urdf thrust2weight).
  - yaw moment coefficient 0.0251 m: cf2x.urdf km / kf = 7.94e-12 / 3.16e-10.
  - propeller radius 0.0231 m: cf2x.urdf prop_radius 2.31348e-2.
  - landing gear: the Crazyflie stands on its four motor mounts under the rotors. Foot depth 0.015 m below the
    centre of mass is a project estimate from Bitcraze's drawings (29 mm overall height, motors mounted below
    the frame); foot radius 0.003 m likewise. h is measured from the lowest gear point, z = -0.015 m.
  Rotor order and spin: 1 front-right, 2 back-right, 3 back-left, 4 front-left; diagonal rotors share a spin
  direction, so the yaw gear signs alternate (-, +, -, +) and the allocation matrix has full rank.
  Motors are ideal (thrust follows the command instantly); drag and rotor dynamics are not modelled.
-->
<mujoco model="wavelander_cf2">
  <compiler autolimits="true"/>
  <default>
    <default class="gear">
      <geom type="sphere" size="0.003" contype="1" conaffinity="1" rgba="0.2 0.2 0.2 1"/>
    </default>
    <default class="hull">
      <geom type="sphere" contype="1" conaffinity="1" rgba="0.6 0.6 0.7 1"/>
    </default>
    <default class="rotor">
      <motor ctrlrange="0 0.1488"/>
    </default>
  </default>
  <worldbody>
    <body name="vehicle" pos="0 0 0.5">
      <freejoint/>
      <inertial pos="0 0 0" mass="0.027" diaginertia="2.3951e-5 2.3951e-5 3.2347e-5"/>
      <geom name="frame" type="box" size="0.015 0.015 0.004" contype="0" conaffinity="0" mass="0"
            rgba="0.1 0.1 0.1 1"/>
      <geom name="arm_a" type="capsule" fromto="-0.028 -0.028 0 0.028 0.028 0" size="0.002" contype="0"
            conaffinity="0" mass="0" rgba="0.1 0.1 0.1 1"/>
      <geom name="arm_b" type="capsule" fromto="-0.028 0.028 0 0.028 -0.028 0" size="0.002" contype="0"
            conaffinity="0" mass="0" rgba="0.1 0.1 0.1 1"/>
      <!-- landing gear: the four motor mounts, lowest point 0.015 m below the centre of mass -->
      <geom name="gear_1" class="gear" pos="0.028 -0.028 -0.012" mass="0"/>
      <geom name="gear_2" class="gear" pos="-0.028 -0.028 -0.012" mass="0"/>
      <geom name="gear_3" class="gear" pos="-0.028 0.028 -0.012" mass="0"/>
      <geom name="gear_4" class="gear" pos="0.028 0.028 -0.012" mass="0"/>
      <!-- hull points that can touch a steeply tilted pad: motor hubs and propeller tips -->
      <geom name="hull_hub_1" class="hull" size="0.004" pos="0.028 -0.028 0" mass="0"/>
      <geom name="hull_hub_2" class="hull" size="0.004" pos="-0.028 -0.028 0" mass="0"/>
      <geom name="hull_hub_3" class="hull" size="0.004" pos="-0.028 0.028 0" mass="0"/>
      <geom name="hull_hub_4" class="hull" size="0.004" pos="0.028 0.028 0" mass="0"/>
      <geom name="hull_tip_1" class="hull" size="0.002" pos="0.0444 -0.0444 0" mass="0"/>
      <geom name="hull_tip_2" class="hull" size="0.002" pos="-0.0444 -0.0444 0" mass="0"/>
      <geom name="hull_tip_3" class="hull" size="0.002" pos="-0.0444 0.0444 0" mass="0"/>
      <geom name="hull_tip_4" class="hull" size="0.002" pos="0.0444 0.0444 0" mass="0"/>
      <site name="rotor_1" pos="0.028 -0.028 0"/>
      <site name="rotor_2" pos="-0.028 -0.028 0"/>
      <site name="rotor_3" pos="-0.028 0.028 0"/>
      <site name="rotor_4" pos="0.028 0.028 0"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="rotor_1" class="rotor" site="rotor_1" gear="0 0 1 0 0 -0.0251"/>
    <motor name="rotor_2" class="rotor" site="rotor_2" gear="0 0 1 0 0 0.0251"/>
    <motor name="rotor_3" class="rotor" site="rotor_3" gear="0 0 1 0 0 -0.0251"/>
    <motor name="rotor_4" class="rotor" site="rotor_4" gear="0 0 1 0 0 0.0251"/>
  </actuator>
</mujoco>
