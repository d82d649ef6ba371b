<!--
  Skydio X2 ("X2" of the paper), written for wavelander from published parameters.

  Frame: body origin at the centre of mass, x forward, y left, z up.
  Sources of the numbers (Menagerie skydio_x2/x2.xml is the published model; values below are what it compiles
  to, re-expressed about the centre of mass):
  - mass 1.325 kg: Menagerie x2.xml (four rotors of 0.25 kg and a 0.325 kg core); Skydio lists about 1.3 kg.
  - inertia about the centre of mass: Ixx 0.036652, Iyy 0.025412, Izz 0.060528, Ixz -0.0021 kg m^2: compiled from
    Menagerie's geoms (centre of mass 0.054 m above Menagerie's body origin).
  - rotor positions: Menagerie sites thrust1..4 at (-+0.14, -+0.18, 0.05 / 0.08) m, i.e. x +-0.14, y +-0.18 and
    z -0.004 (rear) / +0.026 (front) relative to the centre of mass; arm length 0.228 m.
  - per-rotor thrust limit 13 N: Menagerie ctrlrange "0 13" (thrust-to-weight 4.0).
  - yaw moment coefficient 0.0201 m: Menagerie gear. Signs follow the corrected Menagerie model (upstream
    issue #219 / PR #220): diagonal rotors share a sign, so yaw is controllable (rank-4 allocation).
  - propeller radius 0.13 m: Menagerie rotor ellipsoids (size 0.13).
  - landing gear: Skydio publishes no gear drawing. Four feet at x +-0.10, y +-0.10 with their lowest point 0.09 m
    below the centre of mass (Menagerie's lowest collision box reaches 0.054 m below it) are a project
    assumption; foot radius 0.01 m. h is measured from the lowest gear point, z = -0.09 m.
  Motors are ideal (thrust follows the command instantly); drag and rotor dynamics are not modelled.
-->
<mujoco model="wavelander_x2">
  <compiler autolimits="true"/>
  <default>
    <default class="gear">
      <geom type="sphere" size="0.01" contype="1" conaffinity="1" rgba="0.2 0.2 0.2 1"/>
    </default>
    <default class="hull">
      <geom type="sphere" contype="1" conaffinity="1" rgba="0.6 0.6 0.7 1"/>
    </default>
    <default class="rotor">
      <motor ctrlrange="0 13"/>
    </default>
  </default>
  <worldbody>
    <body name="vehicle" pos="0 0 0.5">
      <freejoint/>
      <inertial pos="0 0 0" mass="1.325" fullinertia="0.036652 0.025412 0.060528 0 -0.0021 0"/>
      <geom name="core" type="box" size="0.11 0.04 0.03" contype="0" conaffinity="0" mass="0"
            rgba="0.15 0.15 0.15 1"/>
      <geom name="arm_a" type="capsule" fromto="-0.14 -0.18 -0.004 0.14 0.18 0.026" size="0.01" contype="0"
            conaffinity="0" mass="0" rgba="0.15 0.15 0.15 1"/>
      <geom name="arm_b" type="capsule" fromto="-0.14 0.18 -0.004 0.14 -0.18 0.026" size="0.01" contype="0"
            conaffinity="0" mass="0" rgba="0.15 0.15 0.15 1"/>
      <!-- landing gear: four feet, lowest point 0.09 m below the centre of mass -->
      <geom name="gear_1" class="gear" pos="0.10 -0.10 -0.08" mass="0"/>
      <geom name="gear_2" class="gear" pos="-0.10 -0.10 -0.08" mass="0"/>
      <geom name="gear_3" class="gear" pos="-0.10 0.10 -0.08" mass="0"/>
      <geom name="gear_4" class="gear" pos="0.10 0.10 -0.08" mass="0"/>
      <!-- hull points that can touch a steeply tilted pad: core corners, motor hubs, propeller tips -->
      <geom name="hull_core" class="hull" size="0.05" pos="0 0 -0.01" mass="0"/>
      <geom name="hull_hub_1" class="hull" size="0.02" pos="-0.14 -0.18 -0.004" mass="0"/>
      <geom name="hull_hub_2" class="hull" size="0.02" pos="-0.14 0.18 -0.004" mass="0"/>
      <geom name="hull_hub_3" class="hull" size="0.02" pos="0.14 0.18 0.026" mass="0"/>
      <geom name="hull_hub_4" class="hull" size="0.02" pos="0.14 -0.18 0.026" mass="0"/>
      <geom name="hull_tip_1" class="hull" size="0.01" pos="-0.219 -0.282 -0.004" mass="0"/>
      <geom name="hull_tip_2" class="hull" size="0.01" pos="-0.219 0.282 -0.004" mass="0"/>
      <geom name="hull_tip_3" class="hull" size="0.01" pos="0.219 0.282 0.026" mass="0"/>
      <geom name="hull_tip_4" class="hull" size="0.01" pos="0.219 -0.282 0.026" mass="0"/>
      <site name="rotor_1" pos="-0.14 -0.18 -0.004"/>
      <site name="rotor_2" pos="-0.14 0.18 -0.004"/>
      <site name="rotor_3" pos="0.14 0.18 0.026"/>
      <site name="rotor_4" pos="0.14 -0.18 0.026"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="rotor_1" class="rotor" site="rotor_1" gear="0 0 1 0 0 -0.0201"/>
    <motor name="rotor_2" class="rotor" site="rotor_2" gear="0 0 1 0 0 0.0201"/>
    <motor name="rotor_3" class="rotor" site="rotor_3" gear="0 0 1 0 0 -0.0201"/>
    <motor name="rotor_4" class="rotor" site="rotor_4" gear="0 0 1 0 0 0.0201"/>
  </actuator>
</mujoco>
