"""The simulated robots: MuJoCo ids resolved once, sensors, the fall test and the ground truth.

A plant owns the `MjData`; the controller never sees it. The ground truth is for recording and
summaries only: each control step `record` copies the simulator's raw state (positions, frames,
sensors) into preallocated rows, and `truth` derives the series from them after the run.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from biped_sim.arith import arccos, arctan2, rotated, rows_times, times
from biped_sim.scenario import Scenario, load_cell_hold
from biped_sim.sim.controller import Robot
from biped_sim.sim.metrics import frame_sole, on_floor, support
from biped_sim.sim.model import (
    BODY,
    CELLS,
    MOTORS,
    G,
    PendulumParams,
    home_state,
    load_scene,
    set_physics,
    slope_quat,
)
from biped_sim.sim.robots import load_robot
from biped_sim.sim.sensing import (
    Encoders,
    LoadCellADC,
    LoadCellFaults,
    LoadCellNoise,
    LowPass,
    Sensors,
    cop_1d,
)

TIPPED_RAD = 0.05  # [rad] the pendulum's foot has tipped over its heel or toe
FALLEN_RAD = 0.6  # [rad] body (pendulum) or torso (biped) tilt from the floor's normal: fallen
NO_FORCE = np.zeros(3)


def push_window(scenario: Scenario, rate_hz: float) -> tuple[int, int, np.ndarray]:
    """The push as control steps [start, stop) and the force [N] that delivers its impulse
    exactly over them: impulse / ((stop - start) / rate)."""
    push = scenario.push
    start = round(push.start_s * rate_hz)
    steps = max(1, round(push.duration_s * rate_hz))
    return start, start + steps, np.array(push.impulse_ns) * rate_hz / steps


def scene_model(scenario: Scenario) -> mujoco.MjModel:
    """The compiled scene of a scenario: its model on its floor, with its payload and physics."""
    model = load_scene(
        scenario.model,
        scenario.slope_deg,
        scenario.payload_kg,
        scenario.cross_slope_deg,
        scenario.friction,
        scenario.hardware,
        scenario.physics.timestep_s,
    )
    set_physics(model, scenario.physics)
    return model


class Plant:
    """What every plant holds: the compiled scene, its data, the sensors and the pushed body."""

    kind: str
    joints: tuple[str, ...]
    cells: tuple[str, ...]
    raw: tuple[str, ...] = ("qpos", "sensordata", "actuator_force")
    """The `MjData` arrays `record` copies each step, for `truth`."""

    def __init__(self, scenario: Scenario, cutoff_hz: float, rate_hz: float) -> None:
        self.scenario = scenario
        self.model = scene_model(scenario)
        self.data = mujoco.MjData(self.model)
        hardware = scenario.hardware
        self.sensors = Sensors(
            self.model,
            self.joints,
            self.cells,
            LoadCellNoise(scenario.noise_n, len(self.cells), scenario.seed, scenario.replica),
            LowPass(cutoff_hz, rate_hz, len(self.cells)),
            LoadCellFaults(scenario.faults, self.cells, rate_hz, scenario.seed),
            Encoders(hardware.encoder_counts, rate_hz),
            LoadCellADC(
                load_cell_hold(hardware, rate_hz, "scenario"),
                hardware.adc_bits,
                hardware.adc_full_scale_n,
            ),
        )
        self.body_id = self.model.body(BODY[self.kind]).id
        self.force = np.array(scenario.force_n, dtype=float)
        self.push = push_window(scenario, rate_hz)
        self.dt = 1.0 / rate_hz  # [s] between recorded rows

    def apply_forces(self, k: int) -> None:
        """Set the external force at the body's CoM for control step `k`: the constant force
        from its start time, plus the push's force in its window."""
        start, stop, push = self.push
        force = self.force if self.data.time >= self.scenario.force_start_s else NO_FORCE
        self.data.xfrc_applied[self.body_id, :3] = force + push if start <= k < stop else force

    def robot(self, rate_hz: float) -> Robot:
        """What the robot's programmer knows (`describe`)."""
        return describe(self.kind, rate_hz)

    def reset(self) -> None:
        raise NotImplementedError

    def fallen(self) -> bool:
        raise NotImplementedError

    def start_recording(self, steps: int) -> None:
        """Preallocate `steps` rows of the raw state."""
        self.rows = {name: np.empty((steps, *getattr(self.data, name).shape)) for name in self.raw}
        self._sources = [(self.rows[name], getattr(self.data, name)) for name in self.raw]

    def record(self, k: int) -> None:
        """Copy this instant's raw state into row `k`."""
        for rows, source in self._sources:
            rows[k] = source

    def truth(self, n: int) -> dict[str, np.ndarray]:
        """The ground-truth series of the first `n` recorded rows."""
        raise NotImplementedError

    def model_summary(self) -> dict[str, float]:
        raise NotImplementedError


class PendulumPlant(Plant):
    """The two-link model of Fig. 2."""

    kind = "pendulum"
    joints = ("ankle",)
    cells = ("F_H", "F_T")

    def __init__(self, scenario: Scenario, cutoff_hz: float, rate_hz: float) -> None:
        super().__init__(scenario, cutoff_hz, rate_hz)
        self.params = PendulumParams.from_model(self.model)
        self.foot_pitch_adr = int(self.model.joint("foot_pitch").qposadr[0])
        self.ankle_adr = int(self.model.joint("ankle").qposadr[0])
        self.slope = math.radians(scenario.slope_deg)

    def reset(self) -> None:
        home_state(self.model, self.data, self.kind, self.scenario.slope_deg)
        self.data.qpos[self.ankle_adr] = self.slope + math.radians(self.scenario.initial_theta_deg)
        mujoco.mj_forward(self.model, self.data)

    def theta(self) -> float:
        """[rad] body angle from the world vertical, + leaning toward +x."""
        return float(self.data.qpos[self.foot_pitch_adr] + self.data.qpos[self.ankle_adr])

    def fallen(self) -> bool:
        tipped = abs(self.data.qpos[self.foot_pitch_adr] + self.slope) > TIPPED_RAD
        return tipped or abs(self.theta()) > FALLEN_RAD

    def truth(self, n: int) -> dict[str, np.ndarray]:
        qpos, sensors = self.rows["qpos"][:n], self.rows["sensordata"][:n]
        f_heel, f_toe = sensors[:, self.sensors.cell_adr].T
        return {
            "theta": qpos[:, self.foot_pitch_adr] + qpos[:, self.ankle_adr],
            "ankle_torque": self.rows["actuator_force"][:n, 0],
            "cop": np.array(
                [cop_1d(h, t, self.params.l) for h, t in zip(f_heel, f_toe, strict=True)]
            ),
            "F_H": f_heel,
            "F_T": f_toe,
            "qpos": qpos,
        }

    def model_summary(self) -> dict[str, float]:
        p = self.params
        return {"M_kg": p.M, "L_m": p.L, "I_kgm2": p.I, "l_m": p.l, "m_kg": p.m}


class BipedPlant(Plant):
    """The six-motor biped on its (possibly tilted) floor."""

    kind = "biped"
    joints = MOTORS
    cells = CELLS
    raw = ("qpos", "sensordata", "xpos", "xmat")

    def __init__(self, scenario: Scenario, cutoff_hz: float, rate_hz: float) -> None:
        super().__init__(scenario, cutoff_hz, rate_hz)
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, slope_quat(scenario.slope_deg, scenario.cross_slope_deg))
        self.floor_axes = rot.reshape(3, 3)  # columns: along the slope, lateral, floor normal
        self.weight = float(self.model.body_subtreemass[self.body_id]) * G
        self.sole_geoms = np.array(
            [[self.model.geom(c).id for c in CELLS[:4]], [self.model.geom(c).id for c in CELLS[4:]]]
        )
        self.sole_radius = float(self.model.geom_size[self.sole_geoms[0, 0], 0])
        self.foot_bodies = [int(self.model.geom_bodyid[g[0]]) for g in self.sole_geoms]
        soles = [self.model.site(f"{side}_sole") for side in ("left", "right")]
        self.sole_pos = np.array([s.pos for s in soles])  # in each foot body
        self.sole_rot = np.empty((2, 9))
        for rot, site in zip(self.sole_rot, soles, strict=True):
            mujoco.mju_quat2Mat(rot, site.quat)
        self.floor_normal = self.floor_axes[:, 2].tolist()
        self._torso_pos, self._torso_xmat = (
            self.data.xpos[self.body_id],
            self.data.xmat[self.body_id],
        )

    def reset(self) -> None:
        sc = self.scenario
        home_state(self.model, self.data, self.kind, sc.slope_deg, sc.cross_slope_deg)

    def tilt(self) -> float:
        """[rad] the torso's z axis from the world vertical."""
        return math.acos(min(1.0, float(self._torso_xmat[8])))

    def fallen(self) -> bool:
        x, y, z = self._torso_pos.tolist()
        nx, ny, nz = self.floor_normal
        return self.tilt() > FALLEN_RAD or x * nx + y * ny + z * nz < 0.12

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


PLANTS: dict[str, type[Plant]] = {"pendulum": PendulumPlant, "biped": BipedPlant}


def describe(kind: str, rate_hz: float) -> Robot:
    """What the programmer of robot `kind` knows, from its robot-only model (no floor, no
    payload): the motors and their limits, the cells and their positions on the feet, the rate."""
    plant, model = PLANTS[kind], load_robot(kind)
    sites = [model.site(model.sensor(c).objid[0]) for c in plant.cells]
    return Robot(
        motors=plant.joints,
        torque_limits=model.actuator_ctrlrange[:, 1].copy(),
        cells=plant.cells,
        cell_positions=np.array([site.pos for site in sites]),
        rate_hz=rate_hz,
        model=model,
    )
