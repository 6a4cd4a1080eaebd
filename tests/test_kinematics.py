"""The encoder kinematics: frames and CoM against MuJoCo's arrays, the analytic rates (the hinges'
screw motions seen from a sole) against finite differences and MuJoCo's point Jacobians."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from biped_sim.control.kinematics import (
    Kinematics,
    com,
    com_rate,
    joint_angles,
    mass_without,
    point_in,
    sole_frame,
    vector_in,
)
from biped_sim.control.walk.sway import ROLLS, frontal_closure
from biped_sim.robots import load_robot
from biped_sim.robots.biped import HINGES, SIDES
from biped_sim.sim.model import G

POSES = [
    np.zeros(6),
    np.array([0.03, -0.05, 0.03, 0.05, 0.1, -0.04]),
    np.array([-0.06, 0.08, -0.06, -0.02, -0.08, 0.06]),
]
EPS = 1e-6  # [rad] central differences: error ~ EPS^2


@pytest.fixture(scope="module")
def kin() -> Kinematics:
    return Kinematics(load_robot())


def in_sole(kin: Kinematics, side: str, point: np.ndarray) -> np.ndarray:
    """Reference: a torso-frame point in the `side` sole's frame, straight from MuJoCo's arrays."""
    site = kin.sole_sites[side]
    rot = kin.data.site_xmat[site].reshape(3, 3)
    return (point - kin.data.site_xpos[site]) @ rot


def ids(feet: tuple[str, ...]) -> np.ndarray:
    """The compiled functions' `without`: the named feet's sides."""
    return np.array([SIDES.index(f) for f in feet], dtype=np.int64)


def com_without(kin: Kinematics, feet: tuple[str, ...]) -> np.ndarray:
    m = kin.model.body_mass.copy()
    m[[kin.foot_bodies[f] for f in feet]] = 0.0
    return m @ kin.data.xipos / m.sum()


def along(kin: Kinematics, q: np.ndarray, rates: dict[str, float], f) -> float | np.ndarray:
    """Central difference of f() with the hinges moved by `rates` (the torso still)."""
    step = np.array([rates.get(h, 0.0) for h in HINGES])
    kin.set_joints(q + EPS * step)
    plus = f()
    kin.set_joints(q - EPS * step)
    minus = f()
    kin.set_joints(q)
    return (plus - minus) / (2 * EPS)


@pytest.mark.parametrize("motors", POSES)
def test_frames_and_com_match_mujocos_arrays(kin: Kinematics, motors: np.ndarray) -> None:
    kin.update(motors)
    for side in ("left", "right"):
        sole = sole_frame(kin.pose, kin.tree, SIDES.index(side))
        site = kin.sole_sites[side]
        rot = np.array(sole.axes).T
        assert rot == pytest.approx(kin.data.site_xmat[site].reshape(3, 3), abs=1e-15)
        p = np.array([0.03, -0.02, 0.1])
        assert point_in(sole, p) == pytest.approx(in_sole(kin, side, p), abs=1e-15)
    for feet in ((), ("left",), ("left", "right")):
        assert com(kin.pose, kin.tree, ids(feet)) == pytest.approx(
            com_without(kin, feet), abs=1e-15
        )


@pytest.mark.parametrize("motors", POSES)
@pytest.mark.parametrize("side", ["left", "right"])
@pytest.mark.parametrize(
    "rates, feet",
    [
        ({"left_ankle_roll": 1.0}, ("left",)),
        ({"right_ankle_roll": 1.0}, ("right",)),
        ({"left_hip_roll": 1.0, "right_hip_roll": 1.0}, ()),
        (
            {
                "left_hip_roll": -0.9,
                "right_hip_roll": -1.1,
                "left_ankle_roll": 1.0,
                "right_ankle_roll": 1.0,
            },
            (),
        ),
        ({"left_hip_pitch": 0.7, "right_ankle_pitch": -0.3}, ("left", "right")),
    ],
)
def test_com_rate_is_the_derivative_seen_from_the_sole(
    kin: Kinematics, motors: np.ndarray, side: str, rates: dict[str, float], feet: tuple[str, ...]
) -> None:
    """The CoM's rate in the sole's frame, and the rate of the potential with gravity normal to
    the sole, against central differences of the positions MuJoCo computes."""
    q = joint_angles(motors)
    kin.set_joints(q)
    hinges, per_unit = np.array([HINGES.index(h) for h in rates]), np.array(list(rates.values()))
    s = SIDES.index(side)
    rate = com_rate(kin.pose, kin.tree, s, hinges, per_unit, ids(feet))
    rate = np.array(vector_in(sole_frame(kin.pose, kin.tree, s), rate))
    numeric = along(kin, q, rates, lambda: in_sole(kin, side, com_without(kin, feet)))
    assert rate == pytest.approx(numeric, abs=1e-9)
    mass = mass_without(kin.tree, ids(feet))
    potential = along(
        kin, q, rates, lambda: G * mass * in_sole(kin, side, com_without(kin, feet))[2]
    )
    assert G * mass * rate[2] == pytest.approx(potential, abs=1e-8)


@pytest.mark.parametrize("motors", POSES)
def test_frontal_closure_is_the_relative_site_jacobian(kin: Kinematics, motors: np.ndarray) -> None:
    """The screw columns equal MuJoCo's `mj_jacSite` of the right sole minus the left's, moved
    to the right sole and expressed in the left sole's axes (roll, y, z rows)."""
    kin.update(motors)
    m, d = kin.model, kin.data
    jac = {}
    for side in ("left", "right"):
        jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        mujoco.mj_jacSite(m, d, jp, jr, kin.sole_sites[side])
        cols = [m.joint(j).dofadr[0] for j in ROLLS]
        jac[side] = (jp[:, cols], jr[:, cols])
    left = kin.sole_sites["left"]
    rot = d.site_xmat[left].reshape(3, 3)
    offset = d.site_xpos[kin.sole_sites["right"]] - d.site_xpos[left]
    w = rot.T @ (jac["right"][1] - jac["left"][1])
    v = rot.T @ (jac["right"][0] - jac["left"][0] - np.cross(jac["left"][1].T, offset).T)
    expected = np.vstack([w[0], v[1], v[2]])
    assert frontal_closure(kin.pose, kin.tree) == pytest.approx(expected, abs=1e-14)
