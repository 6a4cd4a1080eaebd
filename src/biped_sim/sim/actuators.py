"""The motors as the scene drives them: the MJCF's ideal torque sources, or its `geared` DC
motors on current drivers; and the command's latency.

`geared` gives every actuator the dynamics of the MJCF's `geared` default class: a `dcmotor`
whose input is the torque (`input="ff"`), MuJoCo's current-driven DC motor, which delivers the
commanded torque until its drive voltage meets the supply (the torque-speed line), and the
class's damping (viscous friction, on the actuator's joint or tendon). Each actuator keeps its
transmission, gear 1, and its `ctrlrange` and `forcerange` (the driver's peak current); its
joint or tendon takes the class's joint `frictionloss` (Coulomb friction). The class's armature,
the rotor's and gearhead's inertia reflected through the gear, goes on the joints the actuator
moves, times each one's |coef| (1 for a joint transmission), replacing the MJCF's own armature
and damping there (the ideal model's stand-in for the same drive): a hip tendon's joints move
together through their equality, so each taking half is the motor's inertia on its own
coordinate, where MuJoCo 4.0.1 would project an actuator's or tendon's armature on the
kinematic tree and drop the term between the legs (half of it on the coupled motion).
"""

from __future__ import annotations

import mujoco

from biped_sim.scenario import Hardware

GEARED = "geared"
"""The MJCF default class that holds the geared drive."""
DRIVE = (
    "dyntype",
    "gaintype",
    "biastype",
    "dynprm",
    "gainprm",
    "biasprm",
    "actearly",
    "ctrlspec",
    "damping",
)
"""The actuator fields the geared drive sets; the others stay the actuator's own."""


def apply_drives(
    spec: mujoco.MjSpec, hardware: Hardware, latency_steps: int, timestep_s: float
) -> None:
    """Set the scene's drives from `hardware`: geared or ideal, the armature scaled, and each
    command read `latency_steps` physics steps of `timestep_s` late."""
    if hardware.actuators == GEARED:
        gear(spec, hardware.armature_scale)
    if latency_steps:
        delay(spec, latency_steps, timestep_s)


def gear(spec: mujoco.MjSpec, armature_scale: float) -> None:
    """Every actuator geared (module docstring), its reflected inertia times `armature_scale`."""
    geared = spec.find_default(GEARED)
    armature = geared.actuator.armature * armature_scale
    for act in spec.actuators:
        for name in DRIVE:
            setattr(act, name, getattr(geared.actuator, name))
        joint = act.trntype == mujoco.mjtTrn.mjTRN_JOINT
        (spec.joint if joint else spec.tendon)(act.target).frictionloss = geared.joint.frictionloss
    for name, coef in driven_joints(spec.compile()):
        joint = spec.joint(name)
        joint.armature = armature * abs(coef)
        joint.damping[0] = 0.0


def driven_joints(model: mujoco.MjModel) -> list[tuple[str, float]]:
    """The joints the actuators move, each with its coefficient: an actuator's joint (1), or the
    joints of its fixed tendon (their `coef`)."""
    out = []
    for i in range(model.nu):
        target = int(model.actuator_trnid[i, 0])
        if model.actuator_trntype[i] == mujoco.mjtTrn.mjTRN_JOINT:
            out.append((model.joint(target).name, 1.0))
            continue
        adr = int(model.tendon_adr[target])
        for w in range(adr, adr + int(model.tendon_num[target])):
            if model.wrap_type[w] == mujoco.mjtWrap.mjWRAP_JOINT:
                out.append((model.joint(int(model.wrap_objid[w])).name, float(model.wrap_prm[w])))
    return out


def delay(spec: mujoco.MjSpec, steps: int, timestep_s: float) -> None:
    """Each actuator reads its command `steps` physics steps late: MuJoCo's history buffer of
    `steps` samples, read at `time - steps * timestep_s` (exact in whole physics steps)."""
    for act in spec.actuators:
        act.nsample = steps
        act.delay = steps * timestep_s
