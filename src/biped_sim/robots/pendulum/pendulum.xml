<!-- Two-link model of Ito et al., Fig. 2: a body segment on an ankle hinge at the sole's level,
     a foot symmetric fore-aft touching the ground at its heel (-x) and toe (+x). See README.md. -->
<mujoco model="pendulum">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.0005" integrator="implicitfast"/>

  <default>
    <default class="contact">
      <geom condim="3" friction="1" solref="0.004 1" solimp="0.95 0.99 0.001"/>
    </default>
    <default class="visual">
      <geom group="2" contype="0" conaffinity="0" mass="0"/>
    </default>
    <default class="ankle">
      <!-- No armature or damping: the ideal joint of Fig. 2, so eqs. (3) and (8) hold as written. -->
      <joint axis="0 1 0" armature="0" damping="0" range="-1.2 1.2"/>
      <motor ctrlrange="-8 8" forcerange="-8 8"/>
    </default>
  </default>

  <worldbody>
    <body name="foot" pos="0 0 0">
      <!-- The foot moves in the sagittal plane only, so it can slide, lift or tip over its heel or toe. -->
      <joint name="foot_x" type="slide" axis="1 0 0"/>
      <joint name="foot_z" type="slide" axis="0 0 1"/>
      <joint name="foot_pitch" type="hinge" axis="0 1 0"/>
      <inertial pos="0 0 0.01" mass="1.0" diaginertia="0.0005 0.0022 0.0025"/>
      <geom name="foot_plate" class="visual" type="box" size="0.08 0.03 0.004" pos="0 0 0.008" rgba="0.3 0.3 0.35 1"/>
      <geom name="heel" class="contact" type="sphere" size="0.004" pos="-0.08 0 0.004" rgba="0.8 0.3 0.2 1"/>
      <geom name="toe" class="contact" type="sphere" size="0.004" pos="0.08 0 0.004" rgba="0.2 0.3 0.8 1"/>
      <site name="heel" type="sphere" size="0.006" pos="-0.08 0 0.004"/>
      <site name="toe" type="sphere" size="0.006" pos="0.08 0 0.004"/>
      <body name="body" pos="0 0 0">
        <!-- The ankle axis lies at the sole's level (z = 0), as in Fig. 2. -->
        <joint name="ankle" class="ankle"/>
        <inertial pos="0 0 0.22" mass="3.12" diaginertia="0.016 0.016 0.004"/>
        <geom name="body" class="visual" type="capsule" fromto="0 0 0.03 0 0 0.28" size="0.03" rgba="0.7 0.7 0.75 1"/>
        <site name="body_com" pos="0 0 0.22" size="0.01"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="ankle" joint="ankle" class="ankle"/>
  </actuator>

  <sensor>
    <touch name="F_H" site="heel"/>
    <touch name="F_T" site="toe"/>
    <jointpos name="ankle_pos" joint="ankle"/>
    <jointvel name="ankle_vel" joint="ankle"/>
  </sensor>
</mujoco>
