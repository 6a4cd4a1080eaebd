<mujoco model="biped scene">
  <include file="biped.xml"/>

  <statistic center="0 0 0.15" extent="0.6"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global azimuth="110" elevation="-10"/>
  </visual>

  <asset>
    <texture name="skybox" type="skybox" builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0"
             width="512" height="3072"/>
    <texture name="grid" type="2d" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4"
             rgb2="0.1 0.2 0.3" markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="grid" texture="grid" texrepeat="10 10" texuniform="true" reflectance="0.2"/>
  </asset>

  <worldbody>
    <light pos="0 0 1.5" dir="0 0 -1" directional="true"/>
    <!-- A plane through the origin. The loader tilts it with spec.geom('floor').quat and rotates
         the robot's free-joint pose about the origin by the same rotation. -->
    <geom name="floor" type="plane" size="5 5 0.05" material="grid" condim="3" friction="1"
          solref="0.004 1" solimp="0.95 0.99 0.001"/>
  </worldbody>

  <keyframe>
    <!-- All joints zero; the torso frame (hip axis) 0.230 m up puts the bottoms of the eight
         sole spheres exactly at z = 0. -->
    <key name="home" qpos="0 0 0.23 1 0 0 0  0 0 0 0  0 0 0 0" ctrl="0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
