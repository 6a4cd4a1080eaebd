"""The walk's indices into the eight hinge angles (`kinematics.joint_angles`) and the six
motors, by side (0 left, 1 right), for its compiled laws."""

from __future__ import annotations

from biped_sim.robots.biped import MOTORS

HIP_ROLL = (0, 4)
HIP_PITCH = (1, 5)
ANKLE_PITCH = (2, 6)
ANKLE_ROLL = (3, 7)
U_ROLL = (MOTORS.index("left_ankle_roll"), MOTORS.index("right_ankle_roll"))
U_PITCH = (MOTORS.index("left_ankle_pitch"), MOTORS.index("right_ankle_pitch"))
U_SWING, U_SWAY = MOTORS.index("hip_swing"), MOTORS.index("hip_sway")
