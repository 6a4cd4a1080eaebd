"""The biped's geometry from its encoders: forward kinematics of the robot-only model.

This is what the real robot knows of itself: its own links and masses, and the six motor
angles. The free joint is held at the identity, so every position here is in the torso frame;
`SoleFrame` re-expresses them in a sole's frame. Nothing here knows the floor.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from biped_sim.model import G
from biped_sim.settings import MODEL_DIR

MOTORS = (
    "left_ankle_roll",
    "left_ankle_pitch",
    "right_ankle_roll",
    "right_ankle_pitch",
    "hip_swing",
    "hip_sway",
)
"""The six motors, in actuator order; their encoders are the controller's joint angles."""

CELLS = tuple(
    f"{side}_sole_{end}_{edge}"
    for side in ("left", "right")
    for end in ("front", "rear")
    for edge in ("outer", "inner")
)
"""The eight load cells, left foot first."""

HINGES = (
    "left_hip_roll",
    "left_hip_pitch",
    "left_ankle_pitch",
    "left_ankle_roll",
    "right_hip_roll",
    "right_hip_pitch",
    "right_ankle_pitch",
    "right_ankle_roll",
)
"""The eight hinges in qpos order (after the free joint)."""


def load_robot() -> mujoco.MjModel:
    """The robot alone (`models/biped/biped.xml`): no floor, no slope, no payload."""
    return mujoco.MjModel.from_xml_path(str(MODEL_DIR / "biped" / "biped.xml"))


def joint_angles(motor_q: np.ndarray) -> np.ndarray:
    """The eight hinge angles (qpos order) from the six motor angles, by the hip coupling.

    qpos order: left hip roll, left hip pitch, left ankle pitch, left ankle roll, then the right.
    hip_sway drives both hip rolls equally; hip_swing drives left pitch +, right pitch -.
    """
    la_roll, la_pitch, ra_roll, ra_pitch, swing, sway = motor_q
    return np.array([sway, swing, la_pitch, la_roll, sway, -swing, ra_pitch, ra_roll])


@dataclass(frozen=True)
class SoleFrame:
    """A sole's frame in the torso frame: origin at the sole's centre, axes of the foot."""

    origin: np.ndarray  # (3,)
    rot: np.ndarray  # (3, 3), columns are the sole's axes in the torso frame

    def point(self, p_in_torso: np.ndarray) -> np.ndarray:
        """Points (…, 3) in the torso frame to this sole's frame."""
        return (p_in_torso - self.origin) @ self.rot


class Kinematics:
    """Forward kinematics from the motor encoders on a private `MjData` of the robot-only model."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self.model = model
        self.data = mujoco.MjData(model)
        self.data.qpos[:7] = [0, 0, 0, 1, 0, 0, 0]
        self.hinge_adr = np.array([model.joint(j).qposadr[0] for j in HINGES])
        self.cell_sites = np.array([model.site(c).id for c in CELLS])
        self.sole_sites = {side: model.site(f"{side}_sole").id for side in ("left", "right")}
        self.foot_bodies = {side: model.body(f"{side}_foot").id for side in ("left", "right")}
        self.total_mass = float(model.body_subtreemass[model.body("torso").id])

    def update(self, motor_q: np.ndarray) -> None:
        """Set the pose from the six motor angles."""
        self.set_joints(joint_angles(motor_q))

    def set_joints(self, q: np.ndarray) -> None:
        """Set the pose from the eight hinge angles (qpos order, see `joint_angles`)."""
        self.data.qpos[self.hinge_adr] = q
        mujoco.mj_kinematics(self.model, self.data)

    def sole(self, side: str) -> SoleFrame:
        sid = self.sole_sites[side]
        return SoleFrame(
            self.data.site_xpos[sid].copy(), self.data.site_xmat[sid].reshape(3, 3).copy()
        )

    def cells(self) -> np.ndarray:
        """(8, 3) load-cell positions in the torso frame."""
        return self.data.site_xpos[self.cell_sites]

    def ankle(self, side: str) -> np.ndarray:
        """The ankle joint centre (the foot body's origin) in the torso frame."""
        return self.data.xpos[self.foot_bodies[side]]

    def com(self, without: tuple[str, ...] = ()) -> np.ndarray:
        """The CoM of the robot, or of the robot without the named feet, in the torso frame."""
        m = self.model.body_mass.copy()
        for side in without:
            m[self.foot_bodies[side]] = 0.0
        return m @ self.data.xipos / m.sum()

    def mass_without(self, *sides: str) -> float:
        """[kg] the robot's mass without the named feet (the mass above a support ankle)."""
        return self.total_mass - sum(
            float(self.model.body_mass[self.foot_bodies[s]]) for s in sides
        )

    def potential(self, side: str) -> float:
        """[J] the robot's potential energy with gravity taken normal to the `side` sole, from the
        encoders alone (the floor's slope is unknown to the robot)."""
        sole = self.sole(side)
        m = self.model.body_mass
        return G * float(sole.rot[:, 2] @ (m @ self.data.xipos - m.sum() * sole.origin))
