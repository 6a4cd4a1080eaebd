"""The biped's geometry from its encoders: forward kinematics of the robot-only model.

This is what the real robot knows of itself: its own links and masses, and the six motor
angles. The free joint is held at the identity, so every position here is in the torso frame;
a `SoleFrame` re-expresses them in a sole's frame. Nothing here knows the floor.

MuJoCo does the forward kinematics (`mj_kinematics`, `mj_comPos` on a private `MjData`, called
from compiled code by address: `sim.native`, `forward`). The geometry on its arrays is compiled (`biped_sim.jit`): as Python, a walking step's few hundred
float operations on 3-vectors cost some 20 us, compiled about 1. The compiled functions take the
pose, MuJoCo's arrays (`Kinematics.pose`), and the tree, the model's constants
(`Kinematics.tree`), as plain tuples (numba receives them faster than named ones), read by the
named indices below. Rates (how a point or the CoM moves, seen from a sole, when hinges turn
with the torso still) are the hinges' screw motions, the columns of MuJoCo's point Jacobians
(`mj_jac`), taken relative to the sole.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import mujoco
import numpy as np

from biped_sim.jit import njit
from biped_sim.robots.biped import CELLS, HINGES, SIDES
from biped_sim.sim import native

Vec = tuple[float, float, float]

POSE = ("site_xpos", "site_xmat", "xpos", "xipos", "xaxis", "xanchor", "subtree_com")
"""The `MjData` arrays of `Kinematics.pose`, by the indices below."""
SITE_XPOS, SITE_XMAT, XPOS, XIPOS, XAXIS, XANCHOR, SUBTREE_COM = range(len(POSE))
# `Kinematics.tree`, the model's constants, by these indices:
(
    SOLE_SITES,  # (2,) each side's sole site
    SOLE_BODIES,  # (2,) the body each sole site is on
    FOOT_BODIES,  # (2,)
    CELL_SITES,  # (8,) the load cells' sites, in CELLS order
    TORSO,  # the torso's body id
    TOTAL_MASS,  # [kg]
    MASSES,  # [kg] (nbody,)
    SUBTREE_MASSES,  # [kg] (nbody,)
    HINGE_JOINTS,  # (8,) the joint id of each of HINGES
    JOINT_BODIES,  # (njnt,)
    MOVES,  # (njnt, nbody): hinge j turns body b (b is in the subtree of the hinge's body)
    SIGNS,  # (2, njnt, nbody): seen from a sole, hinge j turns body b by +1, -1 or 0 times its
    # angle (it turns the body and not the sole, the sole and not the body, or both or neither)
) = range(12)


@njit
def joint_angles(motor_q: np.ndarray) -> np.ndarray:
    """The eight hinge angles (qpos order) from the six motor angles, by the hip coupling.

    qpos order: left hip roll, left hip pitch, left ankle pitch, left ankle roll, then the right.
    hip_sway drives both hip rolls equally; hip_swing drives left pitch +, right pitch -.
    """
    la_roll, la_pitch, ra_roll, ra_pitch, swing, sway = motor_q
    return np.array([sway, swing, la_pitch, la_roll, sway, -swing, ra_pitch, ra_roll])


@njit
def set_hinges(qpos: np.ndarray, start: int, motor_q: np.ndarray) -> None:
    """Write `joint_angles(motor_q)` into `qpos` from index `start`."""
    q = joint_angles(motor_q)
    for i in range(len(q)):
        qpos[start + i] = q[i]


class SoleFrame(NamedTuple):
    """A sole's frame in the torso frame: origin at the sole's centre, axes of the foot."""

    origin: Vec
    axes: tuple[Vec, Vec, Vec]  # the sole's x, y, z axes in the torso frame


@njit
def sole_frame(pose: Any, tree: Any, side: int) -> SoleFrame:
    """The `side` sole's frame, from its site's position and row-major rotation matrix (whose
    columns are the axes)."""
    site = tree[SOLE_SITES][side]
    o, r = pose[SITE_XPOS][site], pose[SITE_XMAT][site]
    return SoleFrame(
        (o[0], o[1], o[2]), ((r[0], r[3], r[6]), (r[1], r[4], r[7]), (r[2], r[5], r[8]))
    )


@njit
def vector_in(frame: SoleFrame, v: Any) -> Vec:
    """A direction (or a rate) from the torso frame's axes to the sole's."""
    (xx, xy, xz), (yx, yy, yz), (zx, zy, zz) = frame.axes
    a, b, c = v[0], v[1], v[2]
    return (a * xx + b * xy + c * xz, a * yx + b * yy + c * yz, a * zx + b * zy + c * zz)


@njit
def point_in(frame: SoleFrame, p: Any) -> Vec:
    """A point in the torso frame to the sole's frame: `vector_in(p - origin)`."""
    o = frame.origin
    return vector_in(frame, (p[0] - o[0], p[1] - o[1], p[2] - o[2]))


@njit
def cells(pose: Any, tree: Any) -> np.ndarray:
    """[m] (8, 3) the load cells' positions in the torso frame."""
    return pose[SITE_XPOS][tree[CELL_SITES]]


@njit
def ankle(pose: Any, tree: Any, side: int) -> np.ndarray:
    """The `side` ankle joint's centre (the foot body's origin) in the torso frame."""
    return pose[XPOS][tree[FOOT_BODIES][side]]


@njit
def mass_without(tree: Any, without: np.ndarray) -> float:
    """[kg] the robot's mass without the feet of sides `without` (the mass above an ankle)."""
    masses, foot_bodies = tree[MASSES], tree[FOOT_BODIES]
    feet = 0.0
    for side in without:
        feet += masses[foot_bodies[side]]
    return tree[TOTAL_MASS] - feet


@njit
def com(pose: Any, tree: Any, without: np.ndarray) -> Vec:
    """The CoM of the robot, or of the robot without the feet of sides `without`, in the torso
    frame."""
    xipos, subtree_com = pose[XIPOS], pose[SUBTREE_COM]
    foot_bodies, masses, m = tree[FOOT_BODIES], tree[MASSES], tree[TOTAL_MASS]
    x, y, z = subtree_com[tree[TORSO]]
    if len(without) == 0:
        return (x, y, z)
    x, y, z = m * x, m * y, m * z
    for side in without:
        b = foot_bodies[side]
        mb, (fx, fy, fz) = masses[b], xipos[b]
        x, y, z, m = x - mb * fx, y - mb * fy, z - mb * fz, m - mb
    return (x / m, y / m, z / m)


@njit
def com_rate(
    pose: Any, tree: Any, side: int, hinges: np.ndarray, rates: Any, without: np.ndarray
) -> Vec:
    """How the CoM (of the robot, or of the robot without the feet of sides `without`) moves
    seen from the `side` sole, in the torso frame's axes, for the rates `rates` [rad per unit] of
    the hinges `hinges` (indices into HINGES) with the torso still: per hinge, rate * axis x (the
    first mass moment about its anchor of what it turns relative to the sole), over the mass;
    from MuJoCo's subtree CoMs. `vector_in` takes it to the sole's axes."""
    xipos, xaxis, xanchor, subtree_com = pose[XIPOS], pose[XAXIS], pose[XANCHOR], pose[SUBTREE_COM]
    masses, subtree_masses, foot_bodies = tree[MASSES], tree[SUBTREE_MASSES], tree[FOOT_BODIES]
    sole_body, moves, signs = tree[SOLE_BODIES][side], tree[MOVES], tree[SIGNS][side]
    cx, cy, cz = subtree_com[tree[TORSO]]
    x = y = z = 0.0
    for k in range(len(hinges)):
        j = tree[HINGE_JOINTS][hinges[k]]
        px, py, pz = xanchor[j]
        body = tree[JOINT_BODIES][j]
        m, (bx, by, bz) = subtree_masses[body], subtree_com[body]
        mx, my, mz = m * (bx - px), m * (by - py), m * (bz - pz)
        if moves[j, sole_body]:  # it turns the sole: the rest turns the other way
            m = tree[TOTAL_MASS]
            mx, my, mz = mx - m * (cx - px), my - m * (cy - py), mz - m * (cz - pz)
        for foot in without:  # the removed feet's own moments
            b = foot_bodies[foot]
            m, (fx, fy, fz) = signs[j, b] * masses[b], xipos[b]
            mx, my, mz = mx - m * (fx - px), my - m * (fy - py), mz - m * (fz - pz)
        ax, ay, az = xaxis[j]
        rate = rates[k]
        x += rate * (ay * mz - az * my)
        y += rate * (az * mx - ax * mz)
        z += rate * (ax * my - ay * mx)
    mass = mass_without(tree, without)
    return (x / mass, y / mass, z / mass)


class Native(NamedTuple):
    """What `forward` needs of a `Kinematics`: MuJoCo's functions, the model's and data's
    addresses (`sim.native`), the data's qpos and where the hinges start in it."""

    functions: tuple[int, ...]
    model: int
    data: int
    qpos: np.ndarray
    start: int


@njit
def forward(kin: Native, motor_q: np.ndarray) -> None:
    """The pose from the six motor angles: the hinges set (`set_hinges`), then MuJoCo's
    `mj_kinematics` and `mj_comPos` (the subtree CoMs)."""
    set_hinges(kin.qpos, kin.start, motor_q)
    native.call(kin.functions[native.MJ_KINEMATICS], kin.model, kin.data)
    native.call(kin.functions[native.MJ_COMPOS], kin.model, kin.data)


class Kinematics:
    """Forward kinematics from the motor encoders on a private `MjData` of the robot-only model.

    `update` (or `set_joints`) runs MuJoCo's kinematics; `pose` and `tree` are what the compiled
    functions above read, `native` what `forward` reads.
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
        self.sole_sites = {side: int(model.site(f"{side}_sole").id) for side in SIDES}
        self.foot_bodies = {side: int(model.body(f"{side}_foot").id) for side in SIDES}
        sole_bodies = [int(model.site_bodyid[self.sole_sites[s]]) for s in SIDES]
        parent = model.body_parentid.tolist()

        def chain(b: int) -> set[int]:
            return {b} | (chain(parent[b]) if b else set())

        moves = np.array(
            [
                [model.jnt_bodyid[j] in chain(b) for b in range(model.nbody)]
                for j in range(model.njnt)
            ],
            dtype=np.int64,
        )
        torso = int(model.body("torso").id)
        self.total_mass = float(model.body_subtreemass[torso])
        self.tree = (  # in the order of the indices at the top
            np.array([self.sole_sites[s] for s in SIDES]),
            np.array(sole_bodies),
            np.array([self.foot_bodies[s] for s in SIDES]),
            np.array([model.site(c).id for c in CELLS]),
            torso,
            self.total_mass,
            model.body_mass.copy(),
            model.body_subtreemass.copy(),
            np.array([self.joint[h] for h in HINGES]),
            model.jnt_bodyid.astype(np.int64),
            moves,
            np.array([moves - moves[:, [sole]] for sole in sole_bodies]),
        )
        self.pose = tuple(getattr(self.data, name) for name in POSE)  # views, set in place
        self._qpos = self.data.qpos
        self.native = Native(
            native.functions(),
            native.address(model),
            native.address(self.data),
            self._qpos,
            self.hinges.start,
        )

    def update(self, motor_q: np.ndarray) -> None:
        """Set the pose from the six motor angles (`forward`)."""
        forward(self.native, motor_q)

    def set_joints(self, q: np.ndarray) -> None:
        """Set the pose from the eight hinge angles (qpos order, see `joint_angles`)."""
        self._qpos[self.hinges] = q
        self._forward()

    def _forward(self) -> None:
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_comPos(self.model, self.data)  # the subtree CoMs
