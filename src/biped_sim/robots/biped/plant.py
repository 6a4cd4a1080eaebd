"""The biped's plant: its six motor encoders and eight load cells, the fall test (the torso
tilted past the limit or low over the floor) and the ground truth from the recorded body frames:
the torso in the floor's frame, each sole's clearance, the true CoP in each sole's frame."""

from __future__ import annotations

import math
from typing import NamedTuple

import mujoco
import numpy as np

from biped_sim.arith import arccos, arctan2, rotated, rows_times, times
from biped_sim.jit import njit
from biped_sim.robots.biped import CELLS, MOTORS, SIDES
from biped_sim.robots.biped.metrics import frame_sole, on_floor, support
from biped_sim.scenario import Scenario
from biped_sim.sim.model import G, slope_quat
from biped_sim.sim.periods import compiled_fall
from biped_sim.sim.plant import FALLEN_RAD, Plant

LOW_M = 0.12  # [m] the torso's origin this close to the floor plane: fallen


class FallTest(NamedTuple):
    """What the fall test reads: the torso's position and frame (views of `MjData`) and the
    floor's normal."""

    torso_pos: np.ndarray
    torso_xmat: np.ndarray
    floor_normal: tuple[float, float, float]


@compiled_fall(FallTest)
@njit
def fallen(test: FallTest) -> bool:
    """The torso tilted past `FALLEN_RAD` from the world vertical, or its origin within
    `LOW_M` of the floor plane."""
    x, y, z = test.torso_pos[0], test.torso_pos[1], test.torso_pos[2]
    nx, ny, nz = test.floor_normal
    tilt = math.acos(min(1.0, test.torso_xmat[8]))
    return tilt > FALLEN_RAD or x * nx + y * ny + z * nz < LOW_M


class BipedPlant(Plant):
    """The six-motor biped on its (possibly tilted) floor."""

    kind = "biped"
    joints = MOTORS
    cells = CELLS
    raw = ("qpos", "sensordata", "xpos", "xmat")
    truth_series = (
        ("torso", "[m] (n, 3) the torso's position in the floor's frame (x along the walk)"),
        ("tilt", "[rad] (n,) the torso's tilt from upright"),
        ("pitch", "[rad] (n,) the torso's pitch, + leaning forward"),
        ("load_raw", "[N] (n, cells) the load cells before noise, fault and filter"),
        ("clearance", "[m] (n, 2) each sole's (left, right) lowest point above the floor plane"),
        ("on_floor", "(n, 2) bool: each sole on the floor by its four true cells"),
        ("support", "(n,) the true support: 0 double, 1 left, 2 right, 3 none"),
        ("cop_in_sole", "[m] (n, 2, 2) the true CoP (eq. 23), x and y in each sole's frame"),
        ("other_sole", "[m] (n, 2, 2) the other sole's centre, x and y in each sole's frame"),
        ("soles", "[m] (n, 2, 3) each sole's centre in the floor's frame"),
        ("true_cop", "[m] (n, 2) the true CoP in the frame of the sole it is judged in"),
        ("qpos", "(n, nq) MuJoCo's qpos: the free root (position, quaternion), then the joints"),
    )
    panels = (
        (
            "lateral CoP [mm]",
            (
                ("cop", 1, 1000.0, "P_CoP (controller)"),
                ("judged_cop", None, 1000.0, "P_CoP (true cells)"),
                ("p_d", None, 1000.0, "P_d"),
            ),
        ),
        (
            "phase",
            (
                ("phase", None, 1.0, "controller: 0 double, 1 left, 2 right"),
                ("support", None, 1.0, "true support"),
            ),
        ),
        ("foot loads [N]", (("load_left", None, 1.0, "left"), ("load_right", None, 1.0, "right"))),
        (
            "motor torques [N m]",
            tuple(
                ("ctrl", k, 1.0, n)
                for k, n in enumerate(("l roll", "l pitch", "r roll", "r pitch", "swing", "sway"))
            ),
        ),
        ("torso tilt [deg]", (("tilt", None, math.degrees(1.0), "tilt"),)),
    )

    def __init__(
        self,
        scenario: Scenario,
        cutoff_hz: float,
        rate_hz: float,
        scene: tuple[mujoco.MjModel, mujoco.MjData] | None = None,
    ) -> None:
        super().__init__(scenario, cutoff_hz, rate_hz, scene)
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, slope_quat(scenario.slope_deg, scenario.cross_slope_deg))
        self.floor_axes = rot.reshape(3, 3)  # columns: along the slope, lateral, floor normal
        self.weight = float(self.model.body_subtreemass[self.body_id]) * G
        self.sole_geoms = np.array(
            [[self.model.geom(c).id for c in CELLS[:4]], [self.model.geom(c).id for c in CELLS[4:]]]
        )
        self.sole_radius = float(self.model.geom_size[self.sole_geoms[0, 0], 0])
        self.foot_bodies = [int(self.model.geom_bodyid[g[0]]) for g in self.sole_geoms]
        soles = [self.model.site(f"{side}_sole") for side in SIDES]
        self.sole_pos = np.array([s.pos for s in soles])  # in each foot body
        self.sole_rot = np.empty((2, 9))
        for rot, site in zip(self.sole_rot, soles, strict=True):
            mujoco.mju_quat2Mat(rot, site.quat)
        normal = self.floor_axes[:, 2].tolist()
        self.test = FallTest(self.data.xpos[self.body_id], self.data.xmat[self.body_id], (*normal,))

    @staticmethod
    def home(model: mujoco.MjModel, data: mujoco.MjData, slope_deg: float, cross: float) -> None:
        """The `home` keyframe rotated with the floor about the world origin."""
        mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
        rot = slope_quat(slope_deg, cross)
        adr = model.joint("root").qposadr[0]
        pos = np.empty(3)
        mujoco.mju_rotVecQuat(pos, data.qpos[adr : adr + 3].copy(), rot)
        quat = np.empty(4)
        mujoco.mju_mulQuat(quat, rot, data.qpos[adr + 3 : adr + 7].copy())
        data.qpos[adr : adr + 3] = pos
        data.qpos[adr + 3 : adr + 7] = quat
        mujoco.mj_forward(model, data)

    def reset(self) -> None:
        sc = self.scenario
        self.home(self.model, self.data, sc.slope_deg, sc.cross_slope_deg)

    def fallen(self) -> bool:
        return bool(fallen(self.test))

    def fall_test(self) -> FallTest:
        return self.test

    def truth(self, n: int) -> dict[str, np.ndarray]:
        """The torso in the floor frame, its tilt and pitch, the raw load cells, each sole's
        clearance, which soles are on the floor (`metrics.on_floor`, `metrics.support`), the true
        CoP in each sole's frame and in the sole `metrics.frame_sole` picks, each sole's centre
        in the other's frame and in the floor's, and qpos, from the
        recorded body frames and the cells before noise, fault and filter."""
        r = self.rows
        xpos, xmat = r["xpos"][:n], r["xmat"][:n].reshape(n, -1, 3, 3)
        torso = xmat[:, self.body_id]
        load_raw = r["sensordata"][:n, self.sensors.cell_adr]
        floor = on_floor(load_raw, self.dt)
        cop_in_sole = self.cop_in_sole(xpos, xmat, load_raw)
        return {
            "torso": times(xpos[:, self.body_id], self.floor_axes),
            "tilt": arccos(np.minimum(1.0, torso[:, 2, 2])),
            "pitch": arctan2(torso[:, 0, 2].copy(), torso[:, 2, 2].copy()),
            "load_raw": load_raw,
            "clearance": self.clearance(xpos, xmat),
            "on_floor": floor,
            "support": support(floor),
            "cop_in_sole": cop_in_sole,
            "other_sole": self.other_sole(xpos, xmat),
            "soles": times(
                np.stack([self.sole_origin(xpos, xmat, f) for f in (0, 1)], 1), self.floor_axes
            ),
            "true_cop": cop_in_sole[np.arange(n), frame_sole(floor, self.dt)],
            "qpos": r["qpos"][:n],
        }

    def cop_in_sole(self, xpos: np.ndarray, xmat: np.ndarray, load_raw: np.ndarray) -> np.ndarray:
        """[m] (n, 2, 2) the CoP of the eight true cells (eq. 23 on each axis), x and y in the
        frame of each sole (left, right); NaN where nothing touches."""
        m = self.model
        cells = np.concatenate(
            [
                self.on_foot(xpos, xmat, body, m.geom_pos[g])
                for body, g in zip(self.foot_bodies, self.sole_geoms, strict=True)
            ],
            axis=1,
        )
        total = load_raw.sum(axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            point = rows_times(load_raw, cells) / total[:, None]
        point[~(total > 0.0)] = np.nan
        return self.in_soles(xpos, xmat, point)

    def other_sole(self, xpos: np.ndarray, xmat: np.ndarray) -> np.ndarray:
        """[m] (n, 2, 2) the other sole's centre, x and y in the frame of each sole."""
        centres = [self.sole_origin(xpos, xmat, foot) for foot in (0, 1)]
        return np.stack(
            [self.in_soles(xpos, xmat, centres[1 - foot])[:, foot] for foot in (0, 1)], axis=1
        )

    def sole_origin(self, xpos: np.ndarray, xmat: np.ndarray, foot: int) -> np.ndarray:
        """[m] (n, 3) the centre of sole `foot` (0 left, 1 right) in the world."""
        return self.on_foot(xpos, xmat, self.foot_bodies[foot], self.sole_pos[foot][None])[:, 0]

    def in_soles(self, xpos: np.ndarray, xmat: np.ndarray, point: np.ndarray) -> np.ndarray:
        """[m] (n, 2, 2) world points (n, 3), x and y in the frame of each sole (left, right)."""
        out = np.empty((len(point), 2, 2))
        for foot, body in enumerate(self.foot_bodies):
            axes = times(xmat[:, body], self.sole_rot[foot].reshape(3, 3))
            relative = point - self.sole_origin(xpos, xmat, foot)
            out[:, foot] = rows_times(relative, axes)[:, :2]
        return out

    def on_foot(
        self, xpos: np.ndarray, xmat: np.ndarray, body: int, local: np.ndarray
    ) -> np.ndarray:
        """(n, k, 3) world positions of points `local` (k, 3) fixed in `body`, per recorded row."""
        return xpos[:, None, body] + rotated(xmat[:, body], np.asarray(local, dtype=float))

    def clearance(self, xpos: np.ndarray, xmat: np.ndarray) -> np.ndarray:
        """[m] (n, 2) (left, right): each sole's lowest point above the floor plane."""
        m = self.model
        heights = [
            times(
                self.on_foot(xpos, xmat, int(m.geom_bodyid[g[0]]), m.geom_pos[g]),
                self.floor_axes[:, 2],
            )
            for g in self.sole_geoms
        ]
        return np.stack([h.min(axis=1) for h in heights], axis=1) - self.sole_radius

    def model_summary(self) -> dict[str, float]:
        return {"M_kg": self.weight / G, "weight_n": self.weight}
