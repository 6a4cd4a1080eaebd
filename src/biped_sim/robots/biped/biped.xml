<!--
  Six-motor kneeless biped of Ito et al., "Biped balance control based on the feedback of
  ground reaction forces with gravity compensation". Robot only; see scene.xml for the floor.
  Sources of every number: README.md beside this file.

  Frames (zero pose): x forward, y to the robot's left, z up. Torso frame on the hip axis,
  0.230 m above the soles. All hinge axes point along +x (roll) or +y (pitch) on both sides,
  so every angle is right-handed about world x or y at the zero pose.
-->
<mujoco model="biped">
  <compiler angle="radian" autolimits="true"/>

  <option timestep="0.0005" integrator="implicitfast" cone="elliptic" impratio="100"/>

  <default>
    <default class="biped">
      <geom contype="0" conaffinity="0"/>
      <site group="4" rgba="1 0.3 0.3 0.4"/>
      <default class="hip">
        <joint armature="0.005" damping="0.05" range="-0.6 0.6"/>
        <motor ctrlrange="-8 8" forcerange="-8 8"/>
      </default>
      <default class="ankle">
        <joint armature="0.005" damping="0.05" range="-0.6 0.6"/>
        <motor ctrlrange="-4 4" forcerange="-4 4"/>
      </default>
      <!-- The drive of scenarios with hardware.actuators = "geared" (sim/actuators.py puts it on
           every actuator, which keeps its transmission and ranges; README.md beside this file):
           a maxon RE 25 class DC motor (24 V, K = 23.4 mN m/A, R = 2.32 Ohm, rotor 10.7 g cm^2)
           on a 100:1 planetary gearhead (0.7 g cm^2 at its input), on a current driver. At the
           joint: K = 100 x 23.4 mN m/A, armature (10.7 + 0.7) g cm^2 x 100^2, the supply voltage
           the driver's limit (controller Vmax); Coulomb and viscous friction of motor and gear. -->
      <default class="geared">
        <joint frictionloss="0.1"/>
        <dcmotor input="ff" motorconst="2.34 2.34" resistance="2.32" controller="0 0 0 0 0 24"
                 armature="0.0114" damping="0.01"/>
      </default>
      <default class="visual">
        <geom type="box" group="2" contype="0" conaffinity="0" mass="0" material="body"/>
      </default>
      <default class="collision">
        <geom group="3" contype="1" conaffinity="1" condim="3" friction="1"
              solref="0.004 1" solimp="0.95 0.99 0.001" mass="0" rgba="0.9 0.5 0.2 0.5"/>
        <default class="sole">
          <geom type="sphere" size="0.004"/>
        </default>
      </default>
      <default class="load_cell">
        <site type="sphere" size="0.006"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="body" rgba="0.75 0.75 0.78 1"/>
    <material name="motor" rgba="0.15 0.15 0.18 1"/>
    <material name="sole" rgba="0.25 0.35 0.6 1"/>
  </asset>

  <worldbody>
    <body name="torso" pos="0 0 0.23" childclass="biped">
      <freejoint name="root"/>
      <inertial pos="0 0 0.02" mass="2.2" diaginertia="0.008507 0.003007 0.009167"/>
      <geom name="torso_visual" class="visual" size="0.05 0.1 0.04" pos="0 0 0.02"/>
      <geom name="torso_collision" class="collision" type="box" size="0.05 0.1 0.04" pos="0 0 0.02"/>
      <site name="torso_com" pos="0 0 0.02" size="0.01"/>

      <body name="left_leg" pos="0 0.07 0">
        <inertial pos="0 0 -0.095" mass="0.46" diaginertia="0.001445 0.001445 0.0001227"/>
        <joint name="left_hip_roll" class="hip" axis="1 0 0"/>
        <joint name="left_hip_pitch" class="hip" axis="0 1 0"/>
        <geom name="left_hip_visual" class="visual" type="cylinder" size="0.02 0.02"
              quat="0.7071068 0.7071068 0 0" material="motor"/>
        <geom name="left_leg_visual" class="visual" size="0.02 0.02 0.085" pos="0 0 -0.095"/>

        <body name="left_foot" pos="0 0 -0.19">
          <inertial pos="0 0 -0.02" mass="0.5" diaginertia="0.0007708 0.001133 0.001771"/>
          <joint name="left_ankle_pitch" class="ankle" axis="0 1 0"/>
          <joint name="left_ankle_roll" class="ankle" axis="1 0 0"/>
          <geom name="left_ankle_visual" class="visual" size="0.025 0.025 0.016" pos="0 0 -0.016"
                material="motor"/>
          <geom name="left_sole_visual" class="visual" size="0.08 0.065 0.004" pos="0 0 -0.036"
                material="sole"/>
          <site name="left_sole" pos="0 0 -0.04" size="0.005"/>
          <geom name="left_sole_front_outer" class="sole" pos="0.07 0.055 -0.036"/>
          <geom name="left_sole_front_inner" class="sole" pos="0.07 -0.055 -0.036"/>
          <geom name="left_sole_rear_outer" class="sole" pos="-0.07 0.055 -0.036"/>
          <geom name="left_sole_rear_inner" class="sole" pos="-0.07 -0.055 -0.036"/>
          <site name="left_sole_front_outer" class="load_cell" pos="0.07 0.055 -0.036"/>
          <site name="left_sole_front_inner" class="load_cell" pos="0.07 -0.055 -0.036"/>
          <site name="left_sole_rear_outer" class="load_cell" pos="-0.07 0.055 -0.036"/>
          <site name="left_sole_rear_inner" class="load_cell" pos="-0.07 -0.055 -0.036"/>
        </body>
      </body>

      <body name="right_leg" pos="0 -0.07 0">
        <inertial pos="0 0 -0.095" mass="0.46" diaginertia="0.001445 0.001445 0.0001227"/>
        <joint name="right_hip_roll" class="hip" axis="1 0 0"/>
        <joint name="right_hip_pitch" class="hip" axis="0 1 0"/>
        <geom name="right_hip_visual" class="visual" type="cylinder" size="0.02 0.02"
              quat="0.7071068 0.7071068 0 0" material="motor"/>
        <geom name="right_leg_visual" class="visual" size="0.02 0.02 0.085" pos="0 0 -0.095"/>

        <body name="right_foot" pos="0 0 -0.19">
          <inertial pos="0 0 -0.02" mass="0.5" diaginertia="0.0007708 0.001133 0.001771"/>
          <joint name="right_ankle_pitch" class="ankle" axis="0 1 0"/>
          <joint name="right_ankle_roll" class="ankle" axis="1 0 0"/>
          <geom name="right_ankle_visual" class="visual" size="0.025 0.025 0.016" pos="0 0 -0.016"
                material="motor"/>
          <geom name="right_sole_visual" class="visual" size="0.08 0.065 0.004" pos="0 0 -0.036"
                material="sole"/>
          <site name="right_sole" pos="0 0 -0.04" size="0.005"/>
          <geom name="right_sole_front_outer" class="sole" pos="0.07 -0.055 -0.036"/>
          <geom name="right_sole_front_inner" class="sole" pos="0.07 0.055 -0.036"/>
          <geom name="right_sole_rear_outer" class="sole" pos="-0.07 -0.055 -0.036"/>
          <geom name="right_sole_rear_inner" class="sole" pos="-0.07 0.055 -0.036"/>
          <site name="right_sole_front_outer" class="load_cell" pos="0.07 -0.055 -0.036"/>
          <site name="right_sole_front_inner" class="load_cell" pos="0.07 0.055 -0.036"/>
          <site name="right_sole_rear_outer" class="load_cell" pos="-0.07 -0.055 -0.036"/>
          <site name="right_sole_rear_inner" class="load_cell" pos="-0.07 0.055 -0.036"/>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="torso" body2="left_foot"/>
    <exclude body1="torso" body2="right_foot"/>
    <exclude body1="left_foot" body2="right_foot"/>
  </contact>

  <tendon>
    <!-- Motor angles: with the equalities below holding, hip_sway = hip roll angle (both legs),
         hip_swing = left_hip_pitch = -right_hip_pitch. Positive hip_swing: left leg backward. -->
    <fixed name="hip_sway">
      <joint joint="left_hip_roll" coef="0.5"/>
      <joint joint="right_hip_roll" coef="0.5"/>
    </fixed>
    <fixed name="hip_swing">
      <joint joint="left_hip_pitch" coef="0.5"/>
      <joint joint="right_hip_pitch" coef="-0.5"/>
    </fixed>
  </tendon>

  <equality>
    <!-- joint1 = polycoef(joint2): legs stay parallel in the frontal plane, and swing
         symmetrically about the body in the sagittal plane. -->
    <joint name="hip_sway_coupling" joint1="left_hip_roll" joint2="right_hip_roll"
           polycoef="0 1 0 0 0" solref="0.002 1" solimp="0.999 0.9999 0.001"/>
    <joint name="hip_swing_coupling" joint1="left_hip_pitch" joint2="right_hip_pitch"
           polycoef="0 -1 0 0 0" solref="0.002 1" solimp="0.999 0.9999 0.001"/>
  </equality>

  <actuator>
    <motor name="left_ankle_roll" class="ankle" joint="left_ankle_roll"/>
    <motor name="left_ankle_pitch" class="ankle" joint="left_ankle_pitch"/>
    <motor name="right_ankle_roll" class="ankle" joint="right_ankle_roll"/>
    <motor name="right_ankle_pitch" class="ankle" joint="right_ankle_pitch"/>
    <motor name="hip_swing" class="hip" tendon="hip_swing"/>
    <motor name="hip_sway" class="hip" tendon="hip_sway"/>
  </actuator>

  <sensor>
    <touch name="left_sole_front_outer" site="left_sole_front_outer"/>
    <touch name="left_sole_front_inner" site="left_sole_front_inner"/>
    <touch name="left_sole_rear_outer" site="left_sole_rear_outer"/>
    <touch name="left_sole_rear_inner" site="left_sole_rear_inner"/>
    <touch name="right_sole_front_outer" site="right_sole_front_outer"/>
    <touch name="right_sole_front_inner" site="right_sole_front_inner"/>
    <touch name="right_sole_rear_outer" site="right_sole_rear_outer"/>
    <touch name="right_sole_rear_inner" site="right_sole_rear_inner"/>

    <jointpos name="left_hip_roll_pos" joint="left_hip_roll"/>
    <jointpos name="left_hip_pitch_pos" joint="left_hip_pitch"/>
    <jointpos name="left_ankle_pitch_pos" joint="left_ankle_pitch"/>
    <jointpos name="left_ankle_roll_pos" joint="left_ankle_roll"/>
    <jointpos name="right_hip_roll_pos" joint="right_hip_roll"/>
    <jointpos name="right_hip_pitch_pos" joint="right_hip_pitch"/>
    <jointpos name="right_ankle_pitch_pos" joint="right_ankle_pitch"/>
    <jointpos name="right_ankle_roll_pos" joint="right_ankle_roll"/>

    <jointvel name="left_hip_roll_vel" joint="left_hip_roll"/>
    <jointvel name="left_hip_pitch_vel" joint="left_hip_pitch"/>
    <jointvel name="left_ankle_pitch_vel" joint="left_ankle_pitch"/>
    <jointvel name="left_ankle_roll_vel" joint="left_ankle_roll"/>
    <jointvel name="right_hip_roll_vel" joint="right_hip_roll"/>
    <jointvel name="right_hip_pitch_vel" joint="right_hip_pitch"/>
    <jointvel name="right_ankle_pitch_vel" joint="right_ankle_pitch"/>
    <jointvel name="right_ankle_roll_vel" joint="right_ankle_roll"/>

    <!-- The hip motors' own encoders: the motor angle is the tendon length. -->
    <tendonpos name="hip_swing_pos" tendon="hip_swing"/>
    <tendonpos name="hip_sway_pos" tendon="hip_sway"/>
    <tendonvel name="hip_swing_vel" tendon="hip_swing"/>
    <tendonvel name="hip_sway_vel" tendon="hip_sway"/>
  </sensor>
</mujoco>
