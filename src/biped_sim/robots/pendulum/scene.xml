<mujoco model="pendulum scene">
  <include file="pendulum.xml"/>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.2 0.3 0.4" rgb2="0.1 0.2 0.3" width="512" height="512"/>
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0.1"/>
  </asset>

  <worldbody>
    <light name="sun" pos="0 -1 2" dir="0 0.5 -1" directional="true"/>
    <geom name="floor" type="plane" size="2 2 0.05" material="grid" condim="3" friction="1"
          solref="0.004 1" solimp="0.95 0.99 0.001"/>
  </worldbody>

  <keyframe>
    <key name="home" qpos="0 0 0 0" ctrl="0"/>
  </keyframe>
</mujoco>
