"""The biped's names, read once from its MJCF (`biped.xml`): its motors, load cells and hinges,
and the one encoding of its sides and supports that every module addresses it by."""

from __future__ import annotations

import mujoco

from biped_sim.paths import ROBOT_DIR

_SPEC = mujoco.MjSpec.from_file(str(ROBOT_DIR / "biped" / "biped.xml"))  # parsed, not compiled
MOTORS = tuple(a.name for a in _SPEC.actuators)
"""The six motors, in actuator order; their encoders are the controller's joint angles."""
CELLS = tuple(s.name for s in _SPEC.sensors if s.type == mujoco.mjtSensor.mjSENS_TOUCH)
"""The eight load cells (the `touch` sensors), left foot first."""
HINGES = tuple(j.name for j in _SPEC.joints if j.type == mujoco.mjtJoint.mjJNT_HINGE)
"""The eight hinges in qpos order (after the free joint)."""
SIDES = ("left", "right")
"""A side's index everywhere (a foot, a sole, a leg's motors): 0 left, 1 right."""
LEFT, RIGHT = range(len(SIDES))
SUPPORTS = ("double", *SIDES, "none")
"""A support's code everywhere (the true support, the gait's phase): 0 both feet, then a
side's index plus one for single support on it, 3 none."""
DOUBLE, LEFT_SUPPORT, RIGHT_SUPPORT, NO_SUPPORT = range(len(SUPPORTS))
