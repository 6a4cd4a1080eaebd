"""Loading the MJCF scenes: the floor's slope, a payload, and the parameters read from the model.

Every mass, length and inertia the package uses comes from the compiled model here; none is typed
twice.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from biped_sim.arith import mat_mat
from biped_sim.paths import ROBOT_DIR
from biped_sim.robots import ROBOTS, plant_class
from biped_sim.scenario import Hardware, latency_steps
from biped_sim.sim.actuators import apply_drives

G = 9.81  # [m/s^2], the models' default gravity (checked at load)
IDEAL = Hardware()
"""The MJCF's own robot: ideal torque sources, exact sensors, no latency."""


def slope_quat(slope_deg: float, cross_slope_deg: float = 0.0) -> np.ndarray:
    """MuJoCo (w, x, y, z) rotation of the floor: about +y by -slope, so + rises toward +x, then
    about the slope's own x axis (the walking direction) by the cross-slope, + rises toward +y."""
    pitch, roll = -math.radians(slope_deg) / 2.0, math.radians(cross_slope_deg) / 2.0
    quat = np.empty(4)
    mujoco.mju_mulQuat(
        quat,
        np.array([math.cos(pitch), 0.0, math.sin(pitch), 0.0]),
        np.array([math.cos(roll), math.sin(roll), 0.0, 0.0]),
    )
    return quat


def load_scene(
    kind: str,
    slope_deg: float = 0.0,
    payload_kg: float = 0.0,
    cross_slope_deg: float = 0.0,
    friction: float | None = None,
    hardware: Hardware = IDEAL,
    timestep_s: float | None = None,
) -> mujoco.MjModel:
    """Compile `robots/<kind>/scene.xml` with its floor tilted, a payload on the body, if given
    the floor's sliding friction (the floor then takes priority in every contact, so its
    coefficient is the contact's; the other contact parameters are the same on both sides), and
    the drives of `hardware` (`actuators.drive`) for a timestep of `timestep_s` (None: the MJCF's)."""
    spec = mujoco.MjSpec.from_file(str(ROBOT_DIR / kind / "scene.xml"))
    step = timestep_s or spec.option.timestep
    apply_drives(spec, hardware, latency_steps(hardware, step, kind), step)
    floor = spec.geom("floor")
    floor.quat = slope_quat(slope_deg, cross_slope_deg)
    if friction is not None:
        floor.friction[0] = friction
        floor.priority = 1
    if payload_kg:
        spec.body(ROBOTS[kind].body).mass += payload_kg
    model = spec.compile()
    if not math.isclose(-model.opt.gravity[2], G):
        raise ValueError(f"{kind}: gravity {model.opt.gravity} differs from {G} m/s^2")
    return model


CONES = {"pyramidal": mujoco.mjtCone.mjCONE_PYRAMIDAL, "elliptic": mujoco.mjtCone.mjCONE_ELLIPTIC}


def set_physics(model: mujoco.MjModel, physics: Any) -> None:
    """Set the solver options and the floor contacts' torsion and impedance a scenario's
    `physics` table gives (`settings.Physics`); the others keep the MJCF's. Where the floor's
    are set, its priority makes them (and its friction, the MJCF's sole's) each contact's."""
    opt = model.opt
    if physics.timestep_s is not None:
        opt.timestep = physics.timestep_s
    if physics.cone is not None:
        opt.cone = CONES[physics.cone]
    for name in ("impratio", "iterations", "tolerance"):
        value = getattr(physics, name)
        if value is not None:
            setattr(opt, name, value)
    floor = model.geom("floor").id
    if physics.torsion_m is not None:  # the floor's condim and torsion rule each of its contacts
        model.geom_condim[floor] = 4
        model.geom_friction[floor, 1] = physics.torsion_m
        model.geom_priority[floor] = 1
    if physics.contact_solimp is not None:  # the floor's impedance rules each of its contacts
        model.geom_solimp[floor, : len(physics.contact_solimp)] = physics.contact_solimp
        model.geom_priority[floor] = 1
    if physics.contact_solref is not None:
        model.geom_solref[floor] = physics.contact_solref
        model.geom_priority[floor] = 1


def physics_of(model: mujoco.MjModel) -> dict[str, Any]:
    """The model's solver options, as a `physics` table's keys."""
    opt = model.opt
    cone = next(name for name, value in CONES.items() if value == opt.cone)
    return {
        "timestep_s": float(opt.timestep),
        "cone": cone,
        "impratio": float(opt.impratio),
        "iterations": int(opt.iterations),
        "tolerance": float(opt.tolerance),
        "torsion_m": torsion_m(model),
    }


def torsion_m(model: mujoco.MjModel) -> float | None:
    """The floor contacts' torsional friction [m] (`Physics.torsion_m`); None: point contacts."""
    floor = model.geom("floor").id
    return float(model.geom_friction[floor, 1]) if model.geom_condim[floor] >= 4 else None


def home_state(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    kind: str,
    slope_deg: float,
    cross_slope_deg: float = 0.0,
) -> None:
    """Reset to the `home` keyframe, square to the floor (robot `kind`'s plant's `home`)."""
    plant_class(kind).home(model, data, slope_deg, cross_slope_deg)


@dataclass(frozen=True)
class PendulumParams:
    """The two-link model's parameters (Fig. 2), read from the compiled model."""

    M: float  # [kg] body segment mass
    L: float  # [m] ankle to the body's CoM
    I: float  # [kg m^2] body's inertia about the ankle axis
    l: float  # [m] ankle to each end of the foot
    m: float  # [kg] foot mass

    @classmethod
    def from_model(cls, model: mujoco.MjModel) -> PendulumParams:
        body = model.body("body")
        ankle = model.joint("ankle")
        com = body.ipos - ankle.pos  # body frame, sagittal plane is x-z
        flat = np.empty(9)
        mujoco.mju_quat2Mat(flat, body.iquat)
        rot = flat.reshape(3, 3)
        inertia_com = mat_mat(mat_mat(rot, np.diag(body.inertia)), rot.T.copy())
        M = float(body.mass[0])
        heel, toe = model.site("heel").pos, model.site("toe").pos
        return cls(
            M=M,
            L=float(math.hypot(com[0], com[2])),
            I=float(inertia_com[1, 1] + M * (com[0] ** 2 + com[2] ** 2)),
            l=float(abs(toe[0] - heel[0]) / 2.0),
            m=float(model.body("foot").mass[0]),
        )

    @property
    def weight(self) -> float:
        """[N] the whole model's weight, (M + m) g."""
        return (self.M + self.m) * G
