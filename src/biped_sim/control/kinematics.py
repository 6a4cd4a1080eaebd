"""The biped's geometry from its encoders: forward kinematics of the robot-only model.

This is what the real robot knows of itself: its own links and masses, and the six motor
angles. The free joint is held at the identity, so every position here is in the torso frame;
`SoleFrame` re-expresses them in a sole's frame. Nothing here knows the floor.

MuJoCo does the forward kinematics (`mj_kinematics`, `mj_comPos` on a private `MjData`); the
results come out as tuples of Python floats, because the control loop's small vector sums cost
less as float arithmetic than as numpy calls on 3-vectors. Rates (how a point or the CoM moves,
seen from a sole, when hinges turn with the torso still) are the hinges' screw motions, the
columns of MuJoCo's point Jacobians (`mj_jac`), taken relative to the sole.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import NamedTuple

import mujoco
import numpy as np

from biped_sim.sim.model import CELLS

Vec = tuple[float, float, float]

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


def joint_angles(motor_q: Sequence[float]) -> list[float]:
    """The eight hinge angles (qpos order) from the six motor angles, by the hip coupling.

    qpos order: left hip roll, left hip pitch, left ankle pitch, left ankle roll, then the right.
    hip_sway drives both hip rolls equally; hip_swing drives left pitch +, right pitch -.
    """
    la_roll, la_pitch, ra_roll, ra_pitch, swing, sway = motor_q
    return [sway, swing, la_pitch, la_roll, sway, -swing, ra_pitch, ra_roll]


class SoleFrame(NamedTuple):
    """A sole's frame in the torso frame: origin at the sole's centre, axes of the foot."""

    origin: Vec
    axes: tuple[Vec, Vec, Vec]  # the sole's x, y, z axes in the torso frame

    @classmethod
    def from_rows(cls, origin: Sequence[float], xmat: Sequence[float]) -> SoleFrame:
        """From a site's position and its row-major rotation matrix (columns: the axes)."""
        r = xmat
        axes = ((r[0], r[3], r[6]), (r[1], r[4], r[7]), (r[2], r[5], r[8]))
        return cls((origin[0], origin[1], origin[2]), axes)

    @property
    def rot(self) -> np.ndarray:
        """(3, 3), columns are the sole's axes in the torso frame."""
        return np.array(self.axes).T

    def vector(self, v: Sequence[float]) -> Vec:
        """A direction (or a rate) from the torso frame's axes to this sole's."""
        (xx, xy, xz), (yx, yy, yz), (zx, zy, zz) = self.axes
        a, b, c = v
        return (a * xx + b * xy + c * xz, a * yx + b * yy + c * yz, a * zx + b * zy + c * zz)

    def point(self, p: Sequence[float]) -> Vec:
        """A point in the torso frame to this sole's frame: `vector(p - origin)`, inlined."""
        (xx, xy, xz), (yx, yy, yz), (zx, zy, zz) = self.axes
        o = self.origin
        a, b, c = p[0] - o[0], p[1] - o[1], p[2] - o[2]
        return (a * xx + b * xy + c * xz, a * yx + b * yy + c * yz, a * zx + b * zy + c * zz)


POSE = ("site_xpos", "xpos", "xipos", "xaxis", "xanchor", "subtree_com")
"""The `MjData` arrays the accessors read, as lists of rows once per pose."""


class Kinematics:
    """Forward kinematics from the motor encoders on a private `MjData` of the robot-only model.

    `set_joints` runs MuJoCo's kinematics; the accessors read that pose as tuples of floats in
    the torso frame (each array turned into Python lists once per pose, when first needed).
    """

    def __init__(self, model: mujoco.MjModel) -> None:
        self.model = model
        self.data = mujoco.MjData(model)
        self.data.qpos[:7] = [0, 0, 0, 1, 0, 0, 0]
        adr = [int(model.joint(j).qposadr[0]) for j in HINGES]
        if adr != list(range(adr[0], adr[0] + len(HINGES))):
            raise ValueError(f"the hinges {HINGES} are not consecutive in qpos")
        self.hinges = slice(adr[0], adr[0] + len(HINGES))
        self.joint = {name: int(model.joint(name).id) for name in HINGES}
        self.cell_sites = [int(model.site(c).id) for c in CELLS]
        self.sole_sites = {side: int(model.site(f"{side}_sole").id) for side in ("left", "right")}
        self.sole_bodies = {s: int(model.site_bodyid[i]) for s, i in self.sole_sites.items()}
        self.foot_bodies = {side: int(model.body(f"{side}_foot").id) for side in ("left", "right")}
        self.torso = int(model.body("torso").id)
        self.masses = model.body_mass.tolist()
        self.subtree_masses = model.body_subtreemass.tolist()
        self.total_mass = self.subtree_masses[self.torso]
        self.joint_bodies = model.jnt_bodyid.tolist()
        # moves[j][b]: hinge j turns body b (b is in the subtree of the hinge's body).
        parent = model.body_parentid.tolist()

        def chain(b: int) -> set[int]:
            return {b} | (chain(parent[b]) if b else set())

        self.moves = [
            [int(self.joint_bodies[j] in chain(b)) for b in range(model.nbody)]
            for j in range(model.njnt)
        ]
        # signs[side][j][b]: seen from the `side` sole, hinge j turns body b by +1, -1 or 0
        # times its angle (it turns the body and not the sole, the sole and not the body, or both
        # or neither).
        self.signs = {
            side: [[row[b] - row[sole] for b in range(model.nbody)] for row in self.moves]
            for side, sole in self.sole_bodies.items()
        }
        self._qpos, self._site_xmat = self.data.qpos, self.data.site_xmat
        self._arrays = {name: getattr(self.data, name) for name in POSE}
        self._pose: dict[str, list[list[float]]] = {}
        self._soles: dict[str, SoleFrame] = {}

    def update(self, motor_q: Sequence[float]) -> None:
        """Set the pose from the six motor angles."""
        self.set_joints(joint_angles(motor_q))

    def set_joints(self, q: Sequence[float]) -> None:
        """Set the pose from the eight hinge angles (qpos order, see `joint_angles`)."""
        self._qpos[self.hinges] = q
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_comPos(self.model, self.data)  # the subtree CoMs
        self._pose, self._soles = {}, {}

    def rows(self, name: str) -> list[list[float]]:
        """The `MjData` array `name` (one of `POSE`) at this pose, as a list of rows."""
        rows = self._pose.get(name)
        if rows is None:
            rows = self._pose[name] = self._arrays[name].tolist()
        return rows

    def sole(self, side: str) -> SoleFrame:
        frame = self._soles.get(side)
        if frame is None:
            site = self.sole_sites[side]
            frame = SoleFrame.from_rows(
                self.rows("site_xpos")[site], self._site_xmat[site].tolist()
            )
            self._soles[side] = frame
        return frame

    def cells(self) -> list[list[float]]:
        """The eight load cells' positions in the torso frame."""
        sites = self.rows("site_xpos")
        return [sites[i] for i in self.cell_sites]

    def ankle(self, side: str) -> list[float]:
        """The ankle joint centre (the foot body's origin) in the torso frame."""
        return self.rows("xpos")[self.foot_bodies[side]]

    def com(self, without: tuple[str, ...] = ()) -> Vec:
        """The CoM of the robot, or of the robot without the named feet, in the torso frame."""
        x, y, z = self.rows("subtree_com")[self.torso]
        if not without:
            return (x, y, z)
        m = self.total_mass
        x, y, z = m * x, m * y, m * z
        for side in without:
            b = self.foot_bodies[side]
            mb, (fx, fy, fz) = self.masses[b], self.rows("xipos")[b]
            x, y, z, m = x - mb * fx, y - mb * fy, z - mb * fz, m - mb
        return (x / m, y / m, z / m)

    def mass_without(self, *sides: str) -> float:
        """[kg] the robot's mass without the named feet (the mass above a support ankle)."""
        return self.total_mass - sum([self.masses[self.foot_bodies[s]] for s in sides])

    def com_rate(self, side: str, rates: Mapping[str, float], without: tuple[str, ...] = ()) -> Vec:
        """How the CoM (of the robot, or of the robot without the named feet) moves seen from the
        `side` sole, in the torso frame's axes, for the hinge rates `rates` (name -> rad per
        unit) with the torso still: per hinge, rate * axis x (the first mass moment about its
        anchor of what it turns relative to the sole), over the mass; from MuJoCo's subtree
        CoMs. `SoleFrame.vector` takes it to the sole's axes."""
        axes, anchors, sub_com = self.rows("xaxis"), self.rows("xanchor"), self.rows("subtree_com")
        sole_body, signs = self.sole_bodies[side], self.signs[side]
        cx, cy, cz = sub_com[self.torso]
        feet = [(b, self.rows("xipos")[b]) for b in (self.foot_bodies[f] for f in without)]
        x = y = z = 0.0
        for name, rate in rates.items():
            j = self.joint[name]
            px, py, pz = anchors[j]
            body = self.joint_bodies[j]
            m, (bx, by, bz) = self.subtree_masses[body], sub_com[body]
            mx, my, mz = m * (bx - px), m * (by - py), m * (bz - pz)
            if self.moves[j][sole_body]:  # it turns the sole: the rest turns the other way
                m = self.total_mass
                mx, my, mz = mx - m * (cx - px), my - m * (cy - py), mz - m * (cz - pz)
            for b, (fx, fy, fz) in feet:  # the removed feet's own moments
                m = signs[j][b] * self.masses[b]
                mx, my, mz = mx - m * (fx - px), my - m * (fy - py), mz - m * (fz - pz)
            ax, ay, az = axes[j]
            x += rate * (ay * mz - az * my)
            y += rate * (az * mx - ax * mz)
            z += rate * (ax * my - ay * mx)
        mass = self.mass_without(*without)
        return (x / mass, y / mass, z / mass)
