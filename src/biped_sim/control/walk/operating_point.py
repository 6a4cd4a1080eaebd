"""The linear model of a walking phase at its operating point, from the robot's own model
(`control.walk.stability` says what it is): each phase's posture as a function of its one
coordinate q, and MuJoCo's inertia, damping, CoP and gravity moment along it."""

from __future__ import annotations

import copy
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import mujoco
import numpy as np

from biped_sim.arith import dot, mat_vec, solve
from biped_sim.control.kinematics import Kinematics, com_rate, sole_frame, vector_in
from biped_sim.control.references import blend, lift_bump
from biped_sim.control.settings import GravityTerm
from biped_sim.control.walk.settings import WalkController
from biped_sim.robots import ROBOTS
from biped_sim.robots.biped import CELLS, HINGES, LEFT, RIGHT
from biped_sim.sim.model import G

WalkPhase = Literal["double", "single"]
PHASES: tuple[WalkPhase, ...] = ("double", "single")
STEP_RAD = 1e-4  # [rad] central differences of Q_g along the motion
HINGE_DOFS = slice(6, 6 + len(HINGES))  # after the free joint's six


@dataclass(frozen=True)
class OperatingPoint:
    """The linear model of one phase at one posture (`control.walk.stability`)."""

    phase: WalkPhase
    q: float  # [rad] phi (double support) or the support ankle roll (single)
    inertia: float  # I [kg m^2] along q
    damping: float  # c [N m s/rad] the joints' viscous damping along q
    cop_rate: float  # a [m/rad] the static CoP's shift with q
    cop_accel: float  # b [m s^2/rad] the CoP's shift with q''
    gravity_stiffness: float  # K_g = dQ_g/dq [N m/rad]
    cop_mass: float  # [kg] the M of the slope form M g P_CoP (the mass above the ankles)
    weight: float  # W [N]
    com_height: float  # z_c [m] over the sole
    cop: float  # P0 [m] the static CoP (the CoM's projection) in the sole's frame
    kp_scale: float  # k: the kp term's error per radian of -q
    lever_arm: float  # l [m] half the distance between the sole's two rows of cells, across it

    def effective(self, gravity: GravityTerm) -> tuple[float, float]:
        """(I', K - kp): the inertia and the stiffness besides kp of the closed loop."""
        if gravity == "model":
            return self.inertia, 0.0
        if gravity == "none":
            return self.inertia, -self.gravity_stiffness
        mg = self.cop_mass * G
        return self.inertia + mg * self.cop_accel, mg * self.cop_rate - self.gravity_stiffness


# --- the phases' postures ------------------------------------------------------------------------


def double_support_posture(phi: float, swing: float) -> np.ndarray:
    """The eight hinges (kinematics.HINGES) of double support: both soles flat and square to the
    level torso, the legs parallel and leaning by phi (ankle rolls phi, hip rolls -phi), the
    hip_swing motor at `swing` [rad]."""
    return np.array([-phi, swing, -swing, phi, -phi, -swing, swing, phi])


def single_support_posture(
    support: int, roll: float, swing: float, torso_roll: float
) -> np.ndarray:
    """The eight hinges of single support on `support` with its ankle roll `roll`, the hips rigid at
    their targets (hip_swing `swing`, the torso rolled by `torso_roll` relative to the support
    sole: hip rolls -roll - torso_roll), the swing sole parallel to the support sole and both
    square to the torso."""
    hip = -roll - torso_roll
    return np.array([hip, swing, -swing, roll, hip, -swing, swing, roll])


@dataclass(frozen=True)
class Motion:
    """One phase's posture as a function of q, the sole that stays still (P is in its frame), the
    joint whose equation is the loop's (single support: the support ankle roll; None: along J)
    and the mass of the slope form M g P_CoP."""

    phase: WalkPhase
    posture: Callable[[float], np.ndarray]
    sole: int
    ankle: str | None
    cop_mass: float  # [kg]


def motion(
    model: mujoco.MjModel,
    s: WalkController,
    phase: WalkPhase,
    side: int,
    swing_rad: float | None = None,
) -> Motion:
    """The gait's own posture in `phase` from the settings: double support after a step onto
    `side` (hip_swing at its end, +-swing_rad, or `swing_rad`; P in that sole's frame), single
    support on `side` at the middle of the lift bump (hip_swing halfway, the torso's roll at its
    peak)."""
    toward = 1.0 if side == LEFT else -1.0
    h = s.hips
    name = ("left", "right")[side]
    feet = [float(model.body(f"{n}_foot").mass[0]) for n in ("left", "right")]
    total = float(model.body_subtreemass[model.body(ROBOTS["biped"].body).id])
    if phase == "double":
        swing = toward * h.swing_rad if swing_rad is None else swing_rad
        return Motion(
            phase, lambda q: double_support_posture(q, swing), side, None, total - sum(feet)
        )
    t = h.lift_s / 2
    swing = blend(-toward * h.swing_rad, toward * h.swing_rad, h.swing_s, t)[0]
    torso_roll = -toward * lift_bump(h.lift_rad, h.lift_s, t)
    return Motion(
        phase,
        lambda q: single_support_posture(side, q, swing, torso_roll),
        side,
        f"{name}_ankle_roll",
        total - feet[side],
    )


# --- the operating point from MuJoCo -------------------------------------------------------------


class _Rates:
    """The robot's momenta for a unit rate along a motion, its sole still (MuJoCo on a private
    `MjData` of the robot-only model, the free joint carrying the base)."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self.model, self.data = model, mujoco.MjData(model)
        self.torso = int(model.body(ROBOTS["biped"].body).id)
        self.mass = float(model.body_subtreemass[self.torso])
        self.sites = [int(model.site(f"{n}_sole").id) for n in ("left", "right")]

    def at(
        self, hinges: np.ndarray, rates: np.ndarray, sole: int, ankle: str | None = None
    ) -> dict[str, float]:
        """In the sole's frame: the CoM (y, z) and its velocity (y, z), the angular momentum about
        the CoM (x), half the distance between the sole's two rows of cells across it (l); along `rates` the inertia and damping, J^T M J and J^T D J, or with `ankle`
        that joint's: the angular momentum about its axis (the body above it turning by +rate)
        plus its armature, its damping, and the gravity moment about it of what it carries."""
        m, d = self.model, self.data
        d.qpos[:7] = [0, 0, 0, 1, 0, 0, 0]
        d.qpos[7:] = hinges
        d.qvel[:] = 0.0
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        mujoco.mj_jacSite(m, d, jacp, jacr, self.sites[sole])
        jac = np.vstack([jacp, jacr])
        qvel = np.zeros(m.nv)
        qvel[HINGE_DOFS] = rates
        qvel[:6] = solve(jac[:, :6], -mat_vec(jac[:, HINGE_DOFS], rates))  # the sole still
        d.qvel[:] = qvel
        mujoco.mj_forward(m, d)
        mujoco.mj_subtreeVel(m, d)
        rot = d.site_xmat[self.sites[sole]].reshape(3, 3)  # columns: the sole's axes
        com_w = d.subtree_com[self.torso]
        com = mat_vec(rot.T, com_w - d.site_xpos[self.sites[sole]])
        v_w, h_w = d.subtree_linvel[self.torso], d.subtree_angmom[self.torso]
        v, h = mat_vec(rot.T, v_w), mat_vec(rot.T, h_w)
        cells = [
            mat_vec(rot.T, d.site_xpos[m.site(c).id] - d.site_xpos[self.sites[sole]])[1]
            for c in CELLS[4 * sole : 4 * sole + 4]
        ]
        out = {"y": com[1], "z": com[2], "vy": v[1], "vz": v[2], "hx": h[0]}
        out["l"] = (max(cells) - min(cells)) / 2
        out = {k: float(x) for k, x in out.items()}
        if ankle is None:
            mq = np.zeros(m.nv)
            mujoco.mj_mulM(m, d, mq, qvel)
            return out | {
                "inertia": dot(qvel, mq),
                "damping": dot(qvel, m.dof_damping * qvel),
            }
        j = m.joint(ankle)
        dof, foot = int(j.dofadr[0]), int(j.bodyid[0])
        e, anchor = -d.xaxis[j.id], d.xanchor[j.id]  # the body above turns about -axis
        above = self.mass - float(m.body_mass[foot])
        com_above = (self.mass * com_w - m.body_mass[foot] * d.xipos[foot]) / above
        # The foot is still: everything's angular momentum about the anchor is that above it.
        h_anchor = h_w + np.cross(com_w - anchor, self.mass * v_w)
        gravity = np.cross(com_above - anchor, -above * G * rot[:, 2])
        return out | {
            "inertia": dot(e, h_anchor) + float(m.dof_armature[dof]),
            "damping": float(m.dof_damping[dof]),
            "gravity": dot(e, gravity),
        }


def operating_point(model: mujoco.MjModel, m: Motion, q: float) -> OperatingPoint:
    """The linear model of motion `m` at q [rad] (module docstring): the rates are the posture's
    derivative; Q_g is -W v_c,z along J, or the ankle's gravity moment; K_g its central
    difference; k, in single support, a over the controller's rate (`kinematics.com_rate` of the
    support ankle roll alone)."""
    rates = _Rates(model)
    weight = rates.mass * G
    direction = (m.posture(q + STEP_RAD) - m.posture(q - STEP_RAD)) / (2 * STEP_RAD)
    here = rates.at(m.posture(q), direction, m.sole, m.ankle)
    q_g = []
    for e in (-STEP_RAD, STEP_RAD):
        there = rates.at(m.posture(q + e), direction, m.sole, m.ankle)
        q_g.append(there["gravity"] if m.ankle else -weight * there["vz"])
    kp_scale = 1.0
    if m.ankle is not None:
        kin = Kinematics(model)
        kin.set_joints(m.posture(q))
        foot, roll = np.array([m.sole]), np.array([HINGES.index(m.ankle)])
        rate = com_rate(kin.pose, kin.tree, m.sole, roll, np.ones(1), foot)
        own = vector_in(sole_frame(kin.pose, kin.tree, m.sole), rate)[1] * m.cop_mass / rates.mass
        kp_scale = here["vy"] / float(own)
    return OperatingPoint(
        phase=m.phase,
        q=q,
        inertia=here["inertia"],
        damping=here["damping"],
        cop_rate=here["vy"],
        cop_accel=(here["hx"] - here["z"] * rates.mass * here["vy"]) / weight,
        gravity_stiffness=(q_g[1] - q_g[0]) / (2 * STEP_RAD),
        cop_mass=m.cop_mass,
        weight=weight,
        com_height=here["z"],
        cop=here["y"],
        kp_scale=kp_scale,
        lever_arm=here["l"],
    )


def equilibrium(model: mujoco.MjModel, m: Motion, p_d: float, q0: float = 0.0) -> float:
    """The q [rad] at which the static CoP (the CoM's projection) sits at `p_d` [m] in the sole's
    frame: where eq. (24)'s integral comes to rest (Newton's method on a)."""
    q = float(q0)
    for _ in range(20):
        point = operating_point(model, m, q)
        step = (p_d - point.cop) / point.cop_rate
        q += step
        if abs(step) < 1e-10:
            break
    return q


def with_payload(model: mujoco.MjModel, payload_kg: float) -> mujoco.MjModel:
    """A copy of the robot-only model with `payload_kg` more on the torso at its CoM (as a
    scenario's payload is), its subtree masses recomputed."""
    out = copy.deepcopy(model)
    out.body_mass[out.body(ROBOTS["biped"].body).id] += payload_kg
    mujoco.mj_setConst(out, mujoco.MjData(out))
    return out


def nominal_target(model: mujoco.MjModel, s: WalkController, phase: WalkPhase, side: int) -> float:
    """The phase's constant P_d [m] in its sole's frame: double support the midpoint between the
    soles' centres, single support p_d_m inward of the support sole's centre (before the slant),
    or with eq. (2) that centre (where its integral rests)."""
    if phase == "single":
        ss = s.single_support
        return 0.0 if ss.feedback == "force" else (1.0 if side == RIGHT else -1.0) * ss.p_d_m
    rates = _Rates(model)
    rates.at(double_support_posture(0.0, 0.0), np.zeros(len(HINGES)), side)
    d = rates.data
    sites = rates.sites
    rot = d.site_xmat[sites[side]].reshape(3, 3)
    return float(mat_vec(rot.T, d.site_xpos[sites[1 - side]] - d.site_xpos[sites[side]])[1] / 2)
